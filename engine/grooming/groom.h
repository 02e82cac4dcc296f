#pragma once
// What a scene's hair is before it is drawn, below the scene format that
// reads it: the attributes inherited down a scene's nodes, a cluster (a
// generalized cylinder and its attributes), and the rules that grow clusters
// on a mesh (cluster_growth.h) and drape short hair over it (cloth_drape.h,
// drape_shell.h). engine/scene/ parses them out of scene files; the grooming
// passes here turn rules into clusters and shells and know nothing of files.
//
//   GrowRule rule;  rule.count = 45;  rule.length = 0.32;
//   auto clusters = growClusters(rule, &scalp, obstacle);   // vector<SceneCluster>
#include "engine/frame/render_settings.h"
#include "engine/geometry/generalized_cylinder.h"
#include "engine/grooming/cloth_drape.h"
#include "engine/grooming/drape_shell.h"
#include "shared/cluster_fades.h"

#include <algorithm>
#include <glm/mat4x4.hpp>
#include <optional>
#include <string>

namespace vkh {

// Inherited down the hierarchy; a node overrides what it names.
struct HairAttributes {
    Shading shading;
    std::string texture;        // name in Scene::textures
    double repeatLength = 0.25; // world length of one texture tile along a cluster
    // Tiles the texture is advanced by at the root, so that neighbouring
    // clusters' waves and highlights do not line up (growth draws one per
    // cluster); unused with Tiling::kOnce.
    double textureOffset = 0.0;
    // How tiles follow each other along a cluster (VKH_TILING_*): mirrored
    // (default: no seams), repeated, or the texture once over the whole
    // cluster as in thesis eq. 5.9 (r = u; repeatLength unused).
    enum class Tiling { kOnce = 0, kRepeat = 1, kMirror = 2 } tiling = Tiling::kMirror;
    // Mirrored tiles of the texture across a cluster's wide axis (texture
    // +y, the binormal), so that a flattened cluster (aspect A) shows strands
    // of their own width rather than A times it: 1 (default) …
    // kMaxTilesAcross (the ring word's 4 bits, shared/material_word.h).
    static constexpr int kMaxTilesAcross = 16;
    int tilesAcross = 1;
    // tilesAcross within [1, kMaxTilesAcross], as the renderer, the shadow
    // splat and the strand export all tile (a scene refuses others).
    int acrossTiles() const { return std::clamp(tilesAcross, 1, kMaxTilesAcross); }
    // Density fades in over this fraction of a cluster's length from its
    // start, [0, kMaxRootFade] (clusterRootFade: unset, grown clusters fade
    // in over kGrownRootFade, placed ones start cut). A grown cluster starts
    // behind its root, on the scalp; cut, its first cross-section shows there
    // as a pale shard with straight edges.
    std::optional<double> rootFade;
    // Density fades out over this fraction of a cluster's length at its tip,
    // [0, kMaxTipFade] (clusterTipFade: unset, kDefaultTipFade). Fitted
    // scenes set 0: their textures, baked from the strands, hold where each
    // strand ends, and a fade over that cut the longest tips off.
    std::optional<double> tipFade;
};
constexpr double kMaxRootFade = 0.25;
constexpr double kGrownRootFade = 0.02;
constexpr double kMaxTipFade = 0.25;
constexpr double kDefaultTipFade = VKH_DEFAULT_TIP_FADE;

struct SceneCluster {
    std::string node;   // owning node's name
    ClusterShape shape; // trajectory already in world space
    HairAttributes attributes;
    // Grown clusters: the point of the region the cluster grows from (its
    // trajectory starts just off it, clear of the surface); given ones: none.
    std::optional<glm::dvec3> root;
};

// The fraction of c's length its density fades in over (HairAttributes::rootFade).
inline double clusterRootFade(const SceneCluster& c) {
    return c.attributes.rootFade.value_or(c.root ? kGrownRootFade : 0.0);
}

// The fraction of c's length its density fades out over (HairAttributes::tipFade).
inline double clusterTipFade(const SceneCluster& c) {
    return c.attributes.tipFade.value_or(kDefaultTipFade);
}

// Clusters grown from a mesh region or a sphere (thesis §5.5), lying on the
// head (docs/scene-format.md, "grow"): roots spread over the region, paths
// that follow the surface at an offset while gravity holds them on it and
// fall free below, never entering the obstacle (the scene's meshes, or the sphere).
struct GrowTie {
    bool enabled = false;
    glm::vec3 point{0.0f}; // world point the clusters are gathered at
    double radius = 0.02;  // radius of the gathered bundle at the tie
    double at = 0.4;       // fraction of each cluster's length spent reaching the tie
    double spread = 1.5;   // the bundle's radius at the tips, as a multiple of `radius`
    bool braid = false;    // below the tie: three plaits twisting round each other
    double braidTurns = 3; // full crossings of each plait over the hanging length
};

struct GrowRule {
    std::string node;
    std::string mesh;     // node name of a mesh, or "" for a sphere
    std::string material; // glTF material (or primitive) name on that mesh, e.g. "scalp"
    glm::vec3 sphereCenter{0.0f};
    float sphereRadius = 0.0f;
    uint32_t count = 5;
    uint64_t seed = 1;
    double length = 0.3;
    double gravity = 0.5;   // 0: combed along the surface, no pull; 1: falls as soon as it can
    glm::vec3 comb{0.0f};   // world direction strands are combed towards (along the surface)
    double curl = 0.0;      // sideways wave amplitude, as a fraction of the length
    double curlWaves = 1.5; // waves over the length
    // Cross-section across the surface at root and tip; 0 = from the count, so
    // that the roots' footprints cover the region.
    double rootRadius = 0.0, tipRadius = 0.0;
    double tipScale = 0.6; // tip radius / root radius when the radius comes from the count
    double flatten = 1.0;  // width across the surface / thickness off it (≥ 1)
    double wrap = 1.0;     // 0..1: how far the wide axis bends to follow the head's curvature
    double lift = 0.15;    // how steeply a cluster leaves its root (0 along the surface, 1 at 45°)
    double gap = 0.002;    // clearance kept between a cluster's volume and the obstacle
    double backstep = 0.7; // the cluster starts this many root radii behind its root
    double clump = 0.0;    // 0..1: tips drawn towards their neighbours' mean
    // Parting plane (world): hair is combed away from it on both sides, over
    // the top of the head; the push fades where the head faces down or the
    // way `comb` points, so a parting ends at the crown (docs/scene-format.md).
    bool parting = false;
    glm::vec3 partingPoint{0.0f}, partingNormal{1.0f, 0.0f, 0.0f};
    double partingWeight = 1.0; // strength of the push away from the parting
    bool partingRoots = false; // roots along the parting, evenly spaced, instead of over the region
    // Roots only where the region lies inside this world box (all when empty).
    bool within = false;
    glm::vec3 withinMin{0.0f}, withinMax{0.0f};
    GrowTie tie;
    glm::mat4 transform{1.0f};
    HairAttributes attributes;
    std::string where; // file:line:col of the rule, for errors found while growing
};

// Short hair by cloth drape (thesis ch. 4; docs/scene-format.md, "drape"): a
// grid dropped over a mesh, settled, and its cells that rest on the region
// extruded into shells of fuzzy texture.
struct DrapeRule {
    std::string where; // file:line:col of the rule, for errors
    std::string node;
    std::string mesh;     // node name of the mesh it falls on (every mesh is an obstacle)
    std::string material; // the hair region on it; "" for the whole mesh
    DrapeSettings drape;  // world units
    ShellSettings shell;
    HairAttributes attributes;
};

} // namespace vkh
