#pragma once
// A scene's hair as explicit strands (vkhair export): each cluster's fuzzy
// texture's own strands — regrown from the recipe the texture records —
// mapped through the cluster's generalized cylinder, tile by tile as the
// renderer tiles the texture along it (repeat, mirror or once, with the
// cluster's offset), each texture strand written whole through the tiles
// where its ends meet (mirrored tiles always do). A texture point
// (x, y, z) goes to arc-length fraction u from z and its tile, and across
// to the contour: the square's boundary to the contour by the inverse of
// eq. 5.9's mapping (cylinderTexCoord), the inside radially (Chebyshev
// radius of (x, y) about the centre). Where the renderer fades a cluster's
// density (its tip, tipFade of the length, and a grown cluster's root,
// HairAttributes::rootFade) strands end one by one instead, each texture
// strand at its own place, so that the share of them running at each point
// is the renderer's fade (seeded by the cluster and
// strand: the same scene exports the same strands).
//
// Widths: a cluster's strands hold its hair — their Σ width × length is the
// ∫σ dV the shadow grid splats for it (clusterHairVolume, shadow_volume.h) —
// each strand as wide as the local radius allows and thinning to nothing
// over the texture's fuzzy edge (shared/cluster_fades.h), as the rendered
// density does. Colour is the cluster's hair colour. Short hair (drapes) is
// not exported.
//
//   auto m = exportSceneStrands(prepared, {});     // Result<StrandModel>
//   VKH_TRY(writeCyHair("hair.hair", *m));
//   VKH_TRY(writePbrtCurves("hair.pbrt", *m));
#include "common/result.h"
#include "engine/scene/scene_setup.h"
#include "interchange/strand_files.h"
#include "shared/cluster_fades.h"
#include "shared/shared_types.h"

namespace vkh {

// The most points an export writes (1.9 GB of points, widths and colours):
// a scene that would make more is refused before anything is allocated.
constexpr uint64_t kMaxExportPoints = uint64_t(1) << 26;

struct StrandExportOptions {
    int samplesPerSpan = 3;                // polyline points per texture control-point span
    uint64_t maxPoints = kMaxExportPoints; // refuse a scene that would write more
    // Only the clusters marked here (indices into PreparedScene::clusters);
    // empty: every cluster. Each keeps the strands a whole export gives it.
    std::vector<bool> only;
};

struct StrandExportStats {
    size_t clusters = 0, tiles = 0, textureStrands = 0;
    std::vector<uint32_t> strandCluster; // the cluster each strand written came from
};

Result<StrandModel> exportSceneStrands(const PreparedScene& scene,
                                       const StrandExportOptions& options = {},
                                       StrandExportStats* stats = nullptr);

// pbrt-v4 text: one `Shape "curve"` a strand — cubic Bézier segments that
// pass through every point (pbrtBezierThrough), so a strand starts on the
// scalp and reaches its tip; cylinder type, its root and tip thickness as
// width0 and width1 — inside an AttributeBegin with a `Material "hair"` of
// each colour's reflectance, in the scene's (glTF) axes. Meant to be
// `Include`d in a pbrt-v4 scene.
Status writePbrtCurves(const std::string& path, const StrandModel& m);

// The control points of the Catmull–Rom curve through `points` as pbrt's
// "bezier" basis wants them: 3·(n − 1) + 1, every third one a point (one
// point: a degenerate segment on it).
std::vector<glm::vec3> pbrtBezierThrough(const std::vector<glm::vec3>& points);

} // namespace vkh
