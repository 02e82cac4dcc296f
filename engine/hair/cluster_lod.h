#pragma once
// Which slices each cluster gets this frame (Vulkan-free, planned on the CPU):
// stretches (the pieces between two contours) ordered far to near, so most
// pixels' lists arrive sorted, and a slice count per cluster from its size on
// screen — the level of detail of RenderSettings::clusterSlicePixels.
//
//   ClusterStretches st = ClusterStretches::from(rings);      // once per upload
//   StretchPlan plan = planStretches(st, settings, settings.clusterSlicePixels);
//   // plan.perStretch[i] = (first ring, first slot, slices, pieces), drawn in order
#include "engine/scene/cluster_geometry.h"
#include "engine/scene/render_settings.h"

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

struct ClusterStretches {
    std::vector<uint32_t> firstRing; // as given
    std::vector<glm::vec3> middle;   // for ordering far to near
    std::vector<float> radius;       // widest contour radius, for the level of detail
    std::vector<uint32_t> pieces;    // across each slice (more where contours bend)
    std::vector<uint32_t> cluster;   // which cluster each belongs to
    static ClusterStretches from(const ClusterRings& rings);
    uint32_t size() const { return uint32_t(firstRing.size()); }
};

struct StretchPlan {
    std::vector<glm::uvec4> perStretch; // sorted: first ring, first slot, slices, pieces
    uint32_t slices = 0;                // slices in all
    uint32_t slots = 0;                 // quads they make (a bent slice is several)
};

// slicePixels 0: every stretch gets the full count.
StretchPlan planStretches(const ClusterStretches& st, const RenderSettings& s, float slicePixels);

} // namespace vkh
