// Kajiya–Kay hair shading (thesis eq. 6.1, 6.2), one definition for the GPU
// shaders and the CPU reference renderer (GLSL, or C++ with glm).
//
// t: unit hair tangent (either sign), l: unit vector to the light, e: unit
// vector to the eye. Diffuse Kd·sin(t,l). Specular Ks·cos^p of the angle
// between e and the cone of mirror directions around t: with l and e both
// pointing away from the hair, that cosine is sin(t,l)·sin(t,e) − (t·l)(t·e).
// (The thesis prints a plus sign, which holds when l points towards the hair.)
#ifndef VKHAIR_KAJIYA_KAY_H
#define VKHAIR_KAJIYA_KAY_H

#ifdef __cplusplus
#include <glm/exponential.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#define VKH_INLINE inline
namespace vkh::gpu {
using glm::asin;
using glm::clamp;
using glm::dot;
using glm::exp;
using glm::max;
using glm::pow;
using glm::sqrt;
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
#else
#define VKH_INLINE
#endif

// Returns (diffuse, specular) factors for one light.
VKH_INLINE vec2 kajiyaKay(vec3 t, vec3 l, vec3 e, float kd, float ks, float p) {
    float tl = dot(t, l);
    float te = dot(t, e);
    float sinTL = sqrt(max(0.0f, 1.0f - tl * tl));
    float sinTE = sqrt(max(0.0f, 1.0f - te * te));
    float cone = max(0.0f, sinTL * sinTE - tl * te);
    return vec2(kd * sinTL, ks * pow(cone, p));
}

// A hair model with separate lobes, in the practical form of Scheuermann
// (2004) after Marschner et al. (2003), longitudinal angles θ = asin(t·x)
// measured from the normal plane, t pointing root to tip:
//   R   (reflection, white)       Ks · M(θl + θe − α, β) · |cos(φ/2)|
//   TRT (internal reflection,     0.6·Ks · albedo · M(θl + θe + 1.5α, 2β)
//        tinted, its directions leaning tipwards)
//   TT  (transmission, for back   tt · albedo · M(θl + θe + α/2, β/2) · sin^20(φ/2)
//        light)
// with M(x, w) = exp(−x²/2w²) and φ the azimuth between l and e round the
// strand; α is negative (the R lobe's directions lean towards the root, so
// its band on a lock lies tipwards of Kajiya–Kay's), β its
// width. Diffuse is Kajiya–Kay's, Kd·sin(t,l)·albedo. lobes = (model, α, β,
// tt) with model 0 for Kajiya–Kay (sh = ambient, Kd, Ks, p). Returns what
// the light's colour is multiplied by.
VKH_INLINE vec3 hairResponse(vec3 t, vec3 l, vec3 e, vec3 albedo, vec4 sh, vec4 lobes) {
    if (lobes.x < 0.5) {
        vec2 ds = kajiyaKay(t, l, e, sh.y, sh.z, sh.w);
        return albedo * ds.x + vec3(ds.y);
    }
    float tl = clamp(dot(t, l), -1.0f, 1.0f), te = clamp(dot(t, e), -1.0f, 1.0f);
    float h = asin(tl) + asin(te); // 0 on the mirror cone
    float sinTL = sqrt(max(0.0f, 1.0f - tl * tl));
    vec3 lp = l - tl * t, ep = e - te * t;
    float cosPhi = dot(lp, ep) / sqrt(max(1e-12f, dot(lp, lp) * dot(ep, ep)));
    float a = lobes.y, b = max(lobes.z, 1e-3f);
    float xr = h - a, xtrt = h + 1.5f * a, xtt = h + 0.5f * a;
    float mR = exp(-xr * xr / (2.0f * b * b));
    float mTRT = exp(-xtrt * xtrt / (8.0f * b * b));
    float mTT = exp(-xtt * xtt / (0.5f * b * b));
    float nR = sqrt(max(0.0f, 0.5f + 0.5f * cosPhi));
    float nTT = pow(max(0.0f, 0.5f - 0.5f * cosPhi), 10.0f);
    return albedo * (sh.y * sinTL) + vec3(sh.z * mR * nR) + albedo * (0.6f * sh.z * mTRT) +
           albedo * (lobes.w * mTT * nTT);
}

// The lobes widen where the hair's directions spread: β grows to 3β as the
// texture's coherence c (0..1; nodes carry it in thirds) falls to 0. Model 0
// (Kajiya–Kay) ignores β.
VKH_INLINE vec4 coherentLobes(vec4 lobes, float c) {
    return vec4(lobes.x, lobes.y, lobes.z * (3.0f - 2.0f * c), lobes.w);
}

#ifdef __cplusplus
} // namespace vkh::gpu
#endif

#endif
