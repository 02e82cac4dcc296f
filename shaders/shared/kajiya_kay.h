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
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#define VKH_INLINE inline
namespace vkh::gpu {
using glm::dot;
using glm::max;
using glm::pow;
using glm::sqrt;
using vec2 = glm::vec2;
using vec3 = glm::vec3;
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

#ifdef __cplusplus
} // namespace vkh::gpu
#endif

#endif
