// Explicit strands' points as the GPU reads them (shared by C++ and GLSL):
// uvec4 {x, y, z as float bits, w}; w = width (world units, half float, low
// 16 bits) | material << 16 (8 bits) | 1 << 31 on a strand's last point.
#ifndef VKH_STRAND_POINTS_H
#define VKH_STRAND_POINTS_H

#define VKH_STRAND_END_BIT 0x80000000u

#ifndef __cplusplus
float strandPointWidth(uint w) { return unpackHalf2x16(w & 0xffffu).x; }
uint strandPointMaterial(uint w) { return (w >> 16) & 0xffu; }
bool strandPointEnds(uint w) { return (w & VKH_STRAND_END_BIT) != 0u; }
#endif

#endif
