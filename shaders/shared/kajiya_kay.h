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

// One light's share of the highlights (Light::specular, the light colour's
// w): Ks scaled, for Kajiya–Kay's highlight and the lobes model's R and TRT
// alike; diffuse, ambient and transmission stay.
VKH_INLINE vec4 withSpecular(vec4 sh, float specular) {
    return vec4(sh.x, sh.y, sh.z * specular, sh.w);
}

// The lobes widen where the hair's directions spread: β grows to 3β as the
// texture's coherence c (0..1; nodes carry it in thirds) falls to 0. Model 0
// (Kajiya–Kay) ignores β.
VKH_INLINE vec4 coherentLobes(vec4 lobes, float c) {
    return vec4(lobes.x, lobes.y, lobes.z * (3.0f - 2.0f * c), lobes.w);
}

// Kajiya–Kay over directions that spread by σ² a side about t (as Toksvig
// treats filtered normals, for tangents): the mean of their highlights is a
// wider, dimmer one. The lobe cos^p of the angle to the mirror cone is about
// a Gaussian of variance 1/p; tilting the tangent by δ tilts the cone by 2δ,
// so the variance becomes 1/p + 4σ², and Ks keeps the lobe's integral
// (∝ 1/√p: the lobe is one-dimensional about the cone).
VKH_INLINE vec4 spreadKajiyaKay(vec4 sh, float sigma2) {
    float p = max(sh.w, 1e-3f);
    float q = 1.0f / (1.0f / p + 4.0f * max(sigma2, 0.0f));
    return vec4(sh.x, sh.y, sh.z * sqrt(q / p), q);
}

// The share of a texel's spread of directions that a pixel's sample sees:
// its coherence c (λ1/trace = 1 − 2σ², mapped from 1/3 … 1 to 0 … 1, so
// σ² = (1 − c)/3) is over every strand through the cell, front to back,
// while a sample is mostly its front strands. Measured, not derived: fitted
// locks against their strands at 512² (docs/rendering.md, "Highlights where
// directions spread"), the whole spread made most views worse, none of it
// left the blotches, 0.3 came closest.
#define VKH_SPREAD_SEEN 0.3f

// Kajiya–Kay where a texture's directions spread: a texel whose strands
// disagree lights as a wider, dimmer highlight, not as one strand along
// their principal direction, which drew a lock's highlight as a bright
// blotch wherever that direction caught the light where its strands draw
// streaks. The lobes model widens β instead (coherentLobes); its shading is
// returned unchanged, as is a coherent texel's (c = 1: explicit strands).
VKH_INLINE vec4 coherentShading(vec4 sh, vec4 lobes, float c) {
    if (lobes.x >= 0.5 || c >= 1.0f)
        return sh;
    return spreadKajiyaKay(sh, VKH_SPREAD_SEEN * (1.0f - clamp(c, 0.0f, 1.0f)) / 3.0f);
}

#ifdef __cplusplus
} // namespace vkh::gpu
#endif

#endif
