// How a cluster's density fades towards its ends and its edge, one definition
// for hair_append.frag (what is drawn), the shadow grid (what casts shadow,
// engine/light/shadow_volume.cpp) and the strand export (how wide each
// exported strand is where, engine/scene/strand_export.cpp), GLSL or C++.
//
//   float rho = texel.w * lengthFade(u, rootFade, tip) * edgeFade(maxNorm);   // a density
//   rho *= raggedFade(tipFade(u, tip), fadeColumn(s, t), VKH_FADE_SALT_TIP);  // strand by strand
#ifndef VKHAIR_CLUSTER_FADES_H
#define VKHAIR_CLUSTER_FADES_H

#ifdef __cplusplus
#include <algorithm>
#include <cmath>
#include <cstdint>
#define VKH_FADES_INLINE inline
namespace vkh::gpu {
using uint = uint32_t;
VKH_FADES_INLINE float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}
VKH_FADES_INLINE float clampFade(float x, float lo, float hi) {
    return std::clamp(x, lo, hi);
}
#else
#define VKH_FADES_INLINE
float clampFade(float x, float lo, float hi) {
    return clamp(x, lo, hi);
}
#endif

// The share of a cluster's length its tip fades out over unless it says
// otherwise (HairAttributes::tipFade; exported strands end one by one
// there, strand_export.h). Fitted clusters say 0: their textures, baked
// from the strands themselves, hold where each strand ends.
#define VKH_DEFAULT_TIP_FADE 0.15
// Where the fuzzy edge of a cross-section begins: the texture square's
// Chebyshev radius |st − ½|·2 beyond which density fades to 0 at the border.
#define VKH_EDGE_FADE_START 0.88

// Along the cluster, u its arc-length fraction: out over the last
// `fade` of the length (0: no tip fade), and in over the first rootFade of
// the length for grown clusters (0: no root fade).
VKH_FADES_INLINE float tipFade(float u, float fade) {
    return fade > 0.0f ? 1.0f - smoothstep(1.0f - fade, 1.0f, u) : 1.0f;
}
VKH_FADES_INLINE float rootFadeAt(float u, float rootFade) {
    return rootFade > 0.0f ? smoothstep(0.0f, rootFade, u) : 1.0f;
}
// Both: the share of the cluster's strands running at u (what the shadow
// grid, a density, uses).
VKH_FADES_INLINE float lengthFade(float u, float rootFade, float tipFadeLength) {
    return tipFade(u, tipFadeLength) * rootFadeAt(u, rootFade);
}

// Ragged ends: the drawn volume fades strand by strand, not as one front cut
// square across the cluster. The cross-section is cut into
// VKH_FADE_COLUMNS² columns, each given a hash h in [0, 1) (one per fade,
// `salt`); a column is there while the fade exceeds its h, so it ends at its
// own u (the exported strands end alike, strand_export.cpp) and, over many
// columns, the share still there is the fade itself. Within
// VKH_FADE_SOFTNESS of its end a column thins linearly, so a strand end is
// not a step inside one texel.
#define VKH_FADE_COLUMNS 48.0
#define VKH_FADE_SOFTNESS 0.06
// The column of cross-section point (s, t), mixed into one word once; each
// fade's hash then adds its salt.
VKH_FADES_INLINE uint fadeColumn(float s, float t) {
    uint cs = uint(int(floor(clampFade(s, -8.0f, 8.0f) * float(VKH_FADE_COLUMNS)) + 1024));
    uint ct = uint(int(floor(clampFade(t, -8.0f, 8.0f) * float(VKH_FADE_COLUMNS)) + 1024));
    return cs * 0x9E3779B1u ^ (ct + 0x7F4A7C15u) * 0x85EBCA77u;
}
// PCG-style integer hash of the column and the salt, in [0, 1).
VKH_FADES_INLINE float columnHash(uint column, uint salt) {
    uint h = column ^ salt * 0xC2B2AE3Du;
    h ^= h >> 16;
    h *= 0x7FEB352Du;
    h ^= h >> 15;
    h *= 0x846CA68Bu;
    h ^= h >> 16;
    return float(h >> 8) * (1.0f / 16777216.0f);
}
// The share of `column` there under `fade` (hashed only where it fades).
VKH_FADES_INLINE float raggedFade(float fade, uint column, uint salt) {
    if (fade >= 1.0f)
        return 1.0f; // not fading: every column there, soft edge or not
    float h = columnHash(column, salt);
    return clampFade((fade - h) / float(VKH_FADE_SOFTNESS) + 0.5f, 0.0f, 1.0f);
}
// Where a cluster's texture tiles along it, texel tangents turn towards the
// axis within this much of a tile's ends (hair_append.frag, filteredTangent).
#define VKH_SEAM_BAND 0.25
#define VKH_FADE_SALT_TIP 1u
#define VKH_FADE_SALT_ROOT 2u
#define VKH_FADE_SALT_EDGE 3u

// Across it, maxNorm = max(|s − ½|, |t − ½|)·2 (0 on the axis, 1 on the contour).
VKH_FADES_INLINE float edgeFade(float maxNorm) {
    return 1.0f - smoothstep(float(VKH_EDGE_FADE_START), 1.0f, maxNorm);
}

#ifdef __cplusplus
} // namespace vkh::gpu
#endif

#endif
