// Explicit strands' points as the GPU reads them (shared by C++ and GLSL):
// uvec4 {x, y, z as float bits, w}; w = width (world units, half float, low
// 16 bits) | material << 16 (8 bits) | rank << 24 (7 bits) | 1 << 31 on a
// strand's last point. The rank, the same on every point of a strand, is a
// random draw in 0 … VKH_STRAND_RANKS − 1: the strand level of detail keeps a
// strand where (rank + ½) / VKH_STRAND_RANKS is below the fraction it keeps
// (strand_append.vert), and a scene's strands come sorted by it, so the kept
// ones start the buffer.
#ifndef VKH_STRAND_POINTS_H
#define VKH_STRAND_POINTS_H

#define VKH_STRAND_END_BIT 0x80000000u
#define VKH_STRAND_RANK_SHIFT 24u
#define VKH_STRAND_RANKS 128u

#ifndef __cplusplus
float strandPointWidth(uint w) {
    return unpackHalf2x16(w & 0xffffu).x;
}
uint strandPointMaterial(uint w) {
    return (w >> 16) & 0xffu;
}
bool strandPointEnds(uint w) {
    return (w & VKH_STRAND_END_BIT) != 0u;
}
uint strandPointRank(uint w) {
    return (w >> VKH_STRAND_RANK_SHIFT) & (VKH_STRAND_RANKS - 1u);
}
#else
#include <cstdint>
#include <glm/common.hpp>
#include <glm/gtc/packing.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace vkh::gpu {
// The one packing and unpacking on the CPU (scene set-up, the shadow grid,
// the CPU reference, tests):
//   points.push_back(packStrandPoint(p, width, material, i + 1 == count, rank));
inline glm::uvec4 packStrandPoint(glm::vec3 p, float width, uint32_t material, bool last,
                                  uint32_t rank = 0) {
    return glm::uvec4(glm::floatBitsToUint(p.x), glm::floatBitsToUint(p.y),
                      glm::floatBitsToUint(p.z),
                      glm::packHalf1x16(width) | (material & 0xffu) << 16 |
                          (rank & (VKH_STRAND_RANKS - 1u)) << VKH_STRAND_RANK_SHIFT |
                          (last ? VKH_STRAND_END_BIT : 0u));
}
inline glm::vec3 strandPointPosition(const glm::uvec4& p) {
    return {glm::uintBitsToFloat(p.x), glm::uintBitsToFloat(p.y), glm::uintBitsToFloat(p.z)};
}
inline float strandPointWidth(const glm::uvec4& p) {
    return glm::unpackHalf1x16(uint16_t(p.w & 0xffffu));
}
inline uint32_t strandPointRank(const glm::uvec4& p) {
    return (p.w >> VKH_STRAND_RANK_SHIFT) & (VKH_STRAND_RANKS - 1u);
}
inline bool strandPointEnds(const glm::uvec4& p) {
    return (p.w & VKH_STRAND_END_BIT) != 0u;
}
} // namespace vkh::gpu
#endif

#endif
