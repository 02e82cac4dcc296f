#pragma once
// Which slices each cluster gets this frame (Vulkan-free, planned on the CPU):
// stretches (the pieces between two contours) ordered far to near, so most
// pixels' lists arrive sorted, and a slice count per cluster from its size on
// screen — the level of detail of RenderSettings::clusterSlicePixels.
//
//   ClusterStretches st = ClusterStretches::from(rings);      // once per upload
//   StretchPlan plan = planStretches(st, settings, settings.clusterSlicePixels);
//   // plan.perStretch[i] = (first ring, first slot, slices,
//   //                       pieces | span << 8 | disks << 16 | merge << 24), in order
//
// Along a cluster the same level of detail joins stretches into spans: a
// span from ring a to ring a + span is sliced as one stretch, its slices
// quads from ring a's chords to ring b's, wherever every ring it skips lies
// within RenderSettings::clusterSpanPixels of where the span puts it (its
// centre, its contour's axes and its bend, seen at its own depth) and its
// frame within kSpanFrameDegrees. Long thin clusters are mostly straight
// on screen, and on CPU drivers a slice costs by its quads, not its pixels.
//
// Seen near its axis, a stretch's slices (chords that contain the axis) turn
// edge-on and show as comb stripes; such stretches also get disks, cross-
// sections perpendicular to the axis, and the two families share the optical
// depth by axialWeight() (docs/rendering.md, "Slices seen along the axis").
#include "engine/frame/render_settings.h"
#include "engine/scene/cluster_geometry.h"
#include "shared/cluster_disks.h"

#include <algorithm>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

namespace vkh {

// Slices a cluster gets at full detail for a contour angle between slices
// (clamped to 0.5° at least): the one conversion from degrees.
uint32_t clusterSlicesForDegrees(float degrees);

// How many pieces each slice of the stretch between rings a and b is cut into
// across, so that a bent contour's slices follow the bend (1 unbent).
uint32_t clusterSlicePieces(const gpu::ClusterRing& a, const gpu::ClusterRing& b);

// How much of a stretch's optical depth its cross-section disks carry
// (shaders/shared/cluster_disks.h, shared with cluster_slice.comp).
using gpu::axialWeight;
constexpr uint32_t kDiskSegments = VKH_DISK_SEGMENTS; // contour points of a disk
constexpr uint32_t kDiskSlots = kDiskSegments / 2;    // quads (two fan triangles) a disk
constexpr uint32_t kMaxDisksPerStretch = 8;
constexpr uint32_t kMaxSpan = 32;         // stretches a span joins at most
constexpr float kSpanFrameDegrees = 2.0f; // how far a skipped ring's frame may turn
// Disks a stretch gets when seen along its axis: one per ~8 texture cells of
// its length, 1 to kMaxDisksPerStretch (planStretches also keeps them to at
// most half the stretch's slices).
uint32_t stretchDisks(float cellsAlong);
inline uint32_t stretchSpan(glm::uvec4 planned) {
    return (planned.w >> 8) & 0xffu;
}
inline uint32_t stretchDisksOf(glm::uvec4 planned) {
    return (planned.w >> 16) & 0xffu;
}
inline uint32_t stretchMerge(glm::uvec4 planned) {
    return std::clamp((planned.w >> 24) & 0xfu, 1u, uint32_t(VKH_MAX_SLICE_MERGE));
}
// Quads a planned stretch fills: its drawn slices' pieces (each drawn slice
// stands for up to stretchMerge() of its slices), then its disks'.
inline uint32_t stretchSlots(glm::uvec4 planned) {
    const uint32_t merge = stretchMerge(planned);
    return (planned.z + merge - 1) / merge * (planned.w & 0xffu) +
           stretchDisksOf(planned) * kDiskSlots;
}

struct ClusterStretches {
    std::vector<uint32_t> firstRing;     // as given
    std::vector<glm::vec3> middle;       // for ordering far to near
    std::vector<float> radius;           // widest contour radius, for the level of detail
    std::vector<uint32_t> pieces;        // across each slice (more where contours bend)
    std::vector<uint32_t> cluster;       // which cluster each belongs to
    std::vector<glm::vec3> axis;         // unit, first ring to second
    std::vector<float> cellsAlong;       // length in cross-section cells (2·radius / nx each)
    std::vector<gpu::ClusterRing> rings; // as given, for joining stretches into spans
    static ClusterStretches from(const ClusterRings& rings);
    uint32_t size() const { return uint32_t(firstRing.size()); }
};

struct StretchPlan {
    // Sorted far to near: first ring, first slot, slices,
    // pieces | span << 8 | disks << 16 | merge << 24.
    // One entry a span (at most one a stretch).
    std::vector<glm::uvec4> perStretch;
    uint32_t slices = 0;      // slices in all (each sampled; drawn merged)
    uint32_t drawnSlices = 0; // slices drawn: merged ones count once
    uint32_t slots = 0;       // quads they make (a bent slice is several; disks)
    uint32_t disks = 0;       // cross-sections in all, for stretches seen end-on
    uint32_t merge = 1;       // slices a drawn slice stands for (at most; 1: none merged)
};

// slicePixels 0: every stretch gets the full count, and stretches are never
// joined (the thesis's slicing). disks false: none (the last resort of a
// frame too large for one storage binding).
StretchPlan planStretches(const ClusterStretches& st, const RenderSettings& s, float slicePixels,
                          bool disks = true);
// The quads the coarsest plan needs (the fewest slices, no disks): what must
// fit one storage binding for planStretches to be able to fit any frame.
uint64_t coarsestSlots(const ClusterStretches& st, const RenderSettings& s);

} // namespace vkh
