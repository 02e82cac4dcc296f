// How a slice tells the fragment stage how to draw its texture: one packing
// for C++ (engine/scene/cluster_geometry.cpp, drape_shell.cpp) and GLSL
// (cluster_slice.comp, hair_append.vert/.frag, strand_append.vert).
//
// The ring word (ClusterRing::params.z, copied to SliceVertex::frameN.w; 24
// bits, exact in a float):
//   bits 0–3   tiling, VKH_TILING_*
//   bits 4–7   tiles across − 1 (HairAttributes::tilesAcross, 1 … 16)
//   bits 8–15  root fade: its fraction of the length × VKH_FADE_SCALE
//   bits 16–23 tip fade: its fraction of the length × VKH_FADE_SCALE
// The fragment word (hair_append.vert's outMaterial) is the material index
// in bits 0–7 and the ring word above it:
//   uint w = fragmentWord(material, packRingWord(VKH_TILING_MIRROR, 1u, 0u, 153u));
//   if (ringTiling(fragmentRing(w)) == VKH_TILING_MIRROR) …
#ifndef VKHAIR_MATERIAL_WORD_H
#define VKHAIR_MATERIAL_WORD_H

#ifdef __cplusplus
#include <cstdint>
#define VKH_WORD_INLINE inline
namespace vkh::gpu {
using uint = uint32_t;
#else
#define VKH_WORD_INLINE
#endif

// How texture r (along a cluster) maps into the texture's height [0, 1].
#define VKH_TILING_ONCE 0u   // r is already in [0, 1] (the bare box; thesis eq. 5.9: r = u)
#define VKH_TILING_REPEAT 1u // fract(r): a seam at every tile
#define VKH_TILING_MIRROR 2u // every other tile mirrored: continuous, no seam
// Short hair (engine/grooming/drape_shell.h): (s, t) tile mirrored across the
// head, r once up the height; shells lie along the head, fins stand on it.
#define VKH_TILING_SHELL 3u
#define VKH_TILING_FIN 4u
// The root and tip fades: a fraction f of the length as f × this (f ≤
// 0.25, HairAttributes::rootFade and tipFade), 8 bits each.
#define VKH_FADE_SCALE 1020.0

VKH_WORD_INLINE uint packRingWord(uint tiling, uint tilesAcross, uint rootFade, uint tipFade) {
    return (tiling & 0xfu) | ((tilesAcross - 1u) & 0xfu) << 4 | (rootFade & 0xffu) << 8 |
           (tipFade & 0xffu) << 16;
}
VKH_WORD_INLINE uint ringTiling(uint ring) {
    return ring & 0xfu;
}
VKH_WORD_INLINE uint ringTilesAcross(uint ring) {
    return ((ring >> 4) & 0xfu) + 1u;
}
// The root fade as a fraction of the length (0: none).
VKH_WORD_INLINE float ringRootFade(uint ring) {
    return float((ring >> 8) & 0xffu) / float(VKH_FADE_SCALE);
}
// The tip fade as a fraction of the length (0: none).
VKH_WORD_INLINE float ringTipFade(uint ring) {
    return float((ring >> 16) & 0xffu) / float(VKH_FADE_SCALE);
}

VKH_WORD_INLINE uint fragmentWord(uint material, uint ring) {
    return (material & 0xffu) | ring << 8;
}
VKH_WORD_INLINE uint fragmentMaterial(uint word) {
    return word & 0xffu;
}
VKH_WORD_INLINE uint fragmentRing(uint word) {
    return word >> 8;
}

#ifdef __cplusplus
} // namespace vkh::gpu
#endif

#endif
