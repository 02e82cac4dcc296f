#pragma once
// The C++ side of shaders/shared/shared_types.h, with the layout checks that
// keep it in step with std140/std430 on the GLSL side.
#include <cstddef>

#include "shared/shared_types.h"

namespace vkh::gpu {
static_assert(sizeof(FrameUniforms) == 4 * 64 + 4 * 16 + 2 * VKH_MAX_LIGHTS * 16 + 4 * 16);
static_assert(offsetof(FrameUniforms, texToWorld) == 128);
static_assert(offsetof(FrameUniforms, eye) == 256);
static_assert(offsetof(FrameUniforms, forward) == 272);
static_assert(offsetof(FrameUniforms, shading) == 304);
static_assert(offsetof(FrameUniforms, lightVec) == 320);
static_assert(offsetof(FrameUniforms, lightColor) == 320 + 16 * VKH_MAX_LIGHTS);
static_assert(offsetof(FrameUniforms, background) == 320 + 32 * VKH_MAX_LIGHTS);
static_assert(offsetof(FrameUniforms, counts) == 336 + 32 * VKH_MAX_LIGHTS);
static_assert(offsetof(FrameUniforms, volume) == 352 + 32 * VKH_MAX_LIGHTS);
static_assert(offsetof(FrameUniforms, boxMinD) == 368 + 32 * VKH_MAX_LIGHTS);
static_assert(sizeof(SliceVertex) == 32 && offsetof(SliceVertex, tex) == 16);
static_assert(sizeof(BucketRect) == 16);
// A list node: uvec4 {tangent 10:10:10, alpha16 | material << 16, depth bits, next}.
constexpr size_t kNodeBytes = 16;
} // namespace vkh::gpu
