// Cross-section disks for cluster stretches seen along their axis: how much
// of a stretch's optical depth they carry (the chord slices carry the rest),
// one definition for cluster_slice.comp and the engine's planner
// (engine/hair/cluster_lod.h), GLSL or C++.
//
// 0 until the eye is within ~46° of the axis (cosAxis = |axis · to-eye| 0.7),
// 1 from ~26° (0.9), smooth between.
#ifndef VKHAIR_CLUSTER_DISKS_H
#define VKHAIR_CLUSTER_DISKS_H

#ifdef __cplusplus
#include <algorithm>
#define VKH_DISKS_INLINE inline
namespace vkh::gpu {
using std::clamp;
#else
#define VKH_DISKS_INLINE
#endif

VKH_DISKS_INLINE float axialWeight(float cosAxis) {
    float t = clamp((cosAxis - 0.7f) / (0.9f - 0.7f), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

#ifdef __cplusplus
} // namespace vkh::gpu
#endif

#endif
