#pragma once
// Which slices each cluster gets this frame (Vulkan-free, planned on the CPU):
// stretches (the pieces between two contours) ordered far to near, so most
// pixels' lists arrive sorted, and a slice count per cluster from its size on
// screen — the level of detail of RenderSettings::clusterSlicePixels.
//
//   ClusterStretches st = ClusterStretches::from(rings);      // once per upload
//   StretchPlan plan = planStretches(st, settings, settings.clusterSlicePixels);
//   // plan.perStretch[i] = (first ring, first slot, slices, pieces | disks << 16), in order
//
// Seen near its axis, a stretch's slices (chords that contain the axis) turn
// edge-on and show as comb stripes; such stretches also get disks, cross-
// sections perpendicular to the axis, and the two families share the optical
// depth by axialWeight() (docs/rendering.md, "Slices seen along the axis").
#include "engine/scene/cluster_geometry.h"
#include "engine/scene/render_settings.h"
#include "shared/cluster_disks.h"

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
// Disks a stretch gets when seen along its axis: one per ~8 texture cells of
// its length, 1 to kMaxDisksPerStretch (planStretches also keeps them to at
// most half the stretch's slices).
uint32_t stretchDisks(float cellsAlong);
// Quads a planned stretch fills: its slices' pieces, then its disks'.
inline uint32_t stretchSlots(glm::uvec4 planned) {
    return planned.z * (planned.w & 0xffffu) + (planned.w >> 16) * kDiskSlots;
}

struct ClusterStretches {
    std::vector<uint32_t> firstRing; // as given
    std::vector<glm::vec3> middle;   // for ordering far to near
    std::vector<float> radius;       // widest contour radius, for the level of detail
    std::vector<uint32_t> pieces;    // across each slice (more where contours bend)
    std::vector<uint32_t> cluster;   // which cluster each belongs to
    std::vector<glm::vec3> axis;     // unit, first ring to second
    std::vector<float> cellsAlong;   // length in cross-section cells (2·radius / nx each)
    static ClusterStretches from(const ClusterRings& rings);
    uint32_t size() const { return uint32_t(firstRing.size()); }
};

struct StretchPlan {
    std::vector<glm::uvec4> perStretch; // sorted: first ring, first slot, slices, pieces
    uint32_t slices = 0;                // slices in all
    uint32_t slots = 0;                 // quads they make (a bent slice is several; disks)
    uint32_t disks = 0;                 // cross-sections in all, for stretches seen end-on
};

// slicePixels 0: every stretch gets the full count. disks false: none (the
// last resort of a frame too large for one storage binding).
StretchPlan planStretches(const ClusterStretches& st, const RenderSettings& s, float slicePixels,
                          bool disks = true);
// The quads the coarsest plan needs (the fewest slices, no disks): what must
// fit one storage binding for planStretches to be able to fit any frame.
uint64_t coarsestSlots(const ClusterStretches& st, const RenderSettings& s);

} // namespace vkh
