#pragma once
// Close-ups: clusters drawn as the strands they stand for. A fuzzy texture
// holds its strands in a fixed number of cells across a cluster; seen so
// close that one cell covers more than a couple of pixels, the volume shows
// how it is made (curls as soft paper ribbons, strands as smears), while
// the texture's own strands — what `vkhair export --hair` writes — hold up
// at any size, and are few where a handful of clusters fill the frame. So a
// cluster whose texture cells cover more than `cellPixels` pixels of the
// frame is exported (strand_export.h: the same strands, ends and widths as
// the whole scene's export gives it, sampled as finely as the frame needs)
// and drawn as explicit strands with its material, into the same per-pixel
// lists and light through hair; the rest stay volumes.
//
//   auto ready = prepareScene(*scene);
//   CloseUpStats st = drawCloseUpsAsStrands(*ready, 2.0f);  // before its shadow volume
//   std::printf("%zu clusters as %zu strands\n", st.clusters, st.strands);
#include "engine/scene/scene_setup.h"

#include <string>

namespace vkh {

struct CloseUpStats {
    size_t clusters = 0;            // drawn as strands
    size_t strands = 0;             // they made
    size_t keptNoRecipe = 0;        // close enough, but their texture has no recipe
    size_t keptTooMany = 0;         // close enough, but their strands would not fit a scene
    std::string why;                // why those were kept: the export's refusal
    float largestCellPixels = 0.0f; // over every cluster
};

// The size in pixels of cluster ci's texture cells across it (its contour
// over the texture's width, per tile across), the largest along its length,
// as `settings`' camera sees it at the image's height; 0 where every point
// of it is behind the eye.
float clusterCellPixels(const PreparedScene& scene, size_t ci, const RenderSettings& settings);

// Polyline points a texture control-point span the close-ups' strands take
// when their largest cells cover `cellPixels` pixels: one (through the
// control points) up to 4 pixels, where a span is some 10 pixels and the
// curve through its ends is smooth to the eye — a third of the segments,
// which on lavapipe are what strands cost (fig7_7 at 1024²: 7.4 s a frame
// against 16.0 s at the export's 3) — then one more every 4 pixels, up to
// the export's own.
int closeUpSamplesPerSpan(float cellPixels);

// Clusters of `scene` whose cells cover more than `cellPixels` pixels of
// scene.settings' frame become explicit strands (0: none do); the rings and
// bounds follow. A cluster whose texture records no recipe (baked from
// strands, as `vkhair fit` bakes them) stays a volume: only a recipe
// regrows the strands; nor do any where their strands would be more points
// than a scene's strands may have (kMaxStrandPoints with those already in
// it): the frame is drawn as volumes, and the stats say why.
CloseUpStats drawCloseUpsAsStrands(PreparedScene& scene, float cellPixels);

} // namespace vkh
