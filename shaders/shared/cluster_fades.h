// How a cluster's density fades towards its ends and its edge, one definition
// for hair_append.frag (what is drawn), the shadow grid (what casts shadow,
// engine/scene/shadow_volume.cpp) and the strand export (how wide each
// exported strand is where, engine/scene/strand_export.cpp), GLSL or C++.
//
//   float rho = texel.w * lengthFade(u, rootFade) * edgeFade(maxNorm);
#ifndef VKHAIR_CLUSTER_FADES_H
#define VKHAIR_CLUSTER_FADES_H

#ifdef __cplusplus
#include <algorithm>
#define VKH_FADES_INLINE inline
namespace vkh::gpu {
VKH_FADES_INLINE float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}
#else
#define VKH_FADES_INLINE
#endif

// A cluster's tip fades out from this fraction of its length on (exported
// strands end one by one there, strand_export.h).
#define VKH_TIP_FADE_START 0.85
// Where the fuzzy edge of a cross-section begins: the texture square's
// Chebyshev radius |st − ½|·2 beyond which density fades to 0 at the border.
#define VKH_EDGE_FADE_START 0.88

// Along the cluster, u its arc-length fraction: out over the tip, and in
// over the first rootFade of the length for grown clusters (0: no root fade).
VKH_FADES_INLINE float lengthFade(float u, float rootFade) {
    float f = 1.0f - smoothstep(float(VKH_TIP_FADE_START), 1.0f, u);
    return rootFade > 0.0f ? f * smoothstep(0.0f, rootFade, u) : f;
}

// Across it, maxNorm = max(|s − ½|, |t − ½|)·2 (0 on the axis, 1 on the contour).
VKH_FADES_INLINE float edgeFade(float maxNorm) {
    return 1.0f - smoothstep(float(VKH_EDGE_FADE_START), 1.0f, maxNorm);
}

#ifdef __cplusplus
} // namespace vkh::gpu
#endif

#endif
