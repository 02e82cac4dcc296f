#pragma once
// The C++ side of shaders/shared/shared_types.h, with the layout checks that
// keep it in step with std140/std430 on the GLSL side.
#include "shared/shared_types.h"

#include <cstddef>

namespace vkh::gpu {
static_assert(sizeof(FrameUniforms) == 4 * 64 + 2 * 16 + 2 * VKH_MAX_LIGHTS * 16 + 5 * 16 +
                                           3 * VKH_MAX_MATERIALS * 16 + VKH_MAX_HAIR_TEXTURES * 16 +
                                           16 + 64 + 16 + 16 + VKH_MAX_HAIR_TEXTURES * 16);
static_assert(offsetof(FrameUniforms, texToWorld) == 128);
static_assert(offsetof(FrameUniforms, eye) == 256);
static_assert(offsetof(FrameUniforms, forward) == 272);
static_assert(offsetof(FrameUniforms, lightVec) == 288);
static_assert(offsetof(FrameUniforms, lightColor) == 288 + 16 * VKH_MAX_LIGHTS);
static_assert(offsetof(FrameUniforms, background) == 288 + 32 * VKH_MAX_LIGHTS);
static_assert(offsetof(FrameUniforms, counts) == 304 + 32 * VKH_MAX_LIGHTS);
static_assert(offsetof(FrameUniforms, volume) == 320 + 32 * VKH_MAX_LIGHTS);
static_assert(offsetof(FrameUniforms, boxRange) == 336 + 32 * VKH_MAX_LIGHTS);
static_assert(offsetof(FrameUniforms, flags) == 352 + 32 * VKH_MAX_LIGHTS);
static_assert(offsetof(FrameUniforms, materialColor) == 368 + 32 * VKH_MAX_LIGHTS);
static_assert(offsetof(FrameUniforms, materialShading) ==
              368 + 32 * VKH_MAX_LIGHTS + 16 * VKH_MAX_MATERIALS);
static_assert(offsetof(FrameUniforms, volumeSlot) ==
              368 + 32 * VKH_MAX_LIGHTS + 48 * VKH_MAX_MATERIALS);
static_assert(offsetof(FrameUniforms, volumeAtlas) ==
              368 + 32 * VKH_MAX_LIGHTS + 48 * VKH_MAX_MATERIALS + 16 * VKH_MAX_HAIR_TEXTURES);
static_assert(sizeof(SliceVertex) == 144 && offsetof(SliceVertex, tex) == 16 &&
              offsetof(SliceVertex, slabNormal) == 64 && offsetof(SliceVertex, subSlab) == 112);
static_assert(sizeof(ClusterRing) == 80 && offsetof(ClusterRing, shape) == 64);
static_assert(sizeof(ClusterSlicePush) == 16);
static_assert(sizeof(MeshVertex) == 32 && sizeof(MeshPush) == 32);
static_assert(sizeof(BucketRect) == 16);
static_assert(sizeof(AccumulatePush) == 16);
// A list node: uvec4 {tangent 10:10:10, alpha16 | material << 16, depth bits, next}.
constexpr size_t kNodeBytes = 16;
} // namespace vkh::gpu
