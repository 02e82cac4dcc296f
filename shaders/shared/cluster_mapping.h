// Where a point of a cluster's cross-section reads its fuzzy texture: one
// definition for hair_append.frag (what is drawn) and the C++ tests, the
// same mapping the strand export (engine/scene/strand_export.cpp), the fit
// (engine/fit/cylinder_fit.cpp) and the shadow grid
// (engine/light/shadow_volume.cpp) use through contourTexCoord.
//
// A cross-section point is carried as its unit-disk coordinate q: its offset
// from the axis along the contour's normal over the radius, and along its
// binormal over radius × aspect (cluster_slice.comp writes q per slice
// vertex; q is linear in the world, so the rasterizer interpolates it
// exactly). Its texture (s, t) is eq. 5.9's square boundary point at q's
// angle, scaled in by q's length (the Chebyshev radius of (s, t) about the
// centre) — a fixed 3D mapping, whichever way the cluster is seen.
// (Interpolating (s, t) itself along each slice's chord, as the thesis
// does, maps a chord's inside by the eye's angle: texels drifted across the
// cluster as the view turned, by 6% of its width in
// Engine.ATexelLiesAtTheSamePlaceFromEverySide, and the hybrid's detail
// matched no fixed set of strands, docs/rendering.md.)
//
//   DiskPoint p = mapDisk(q);                            // p.st: (s, t) in [0, 1]²
//   vec2 ab = diskTangentAt(p, vec2(t.x, t.y));         // a texel tangent, through it
#ifndef VKHAIR_CLUSTER_MAPPING_H
#define VKHAIR_CLUSTER_MAPPING_H

#ifdef __cplusplus
#include <cmath>
#include <glm/vec2.hpp>
#define VKH_MAPPING_INLINE inline
namespace vkh::gpu {
using vec2 = glm::vec2;
VKH_MAPPING_INLINE float mappingLength(vec2 v) {
    return std::sqrt(v.x * v.x + v.y * v.y);
}
#else
#define VKH_MAPPING_INLINE
float mappingLength(vec2 v) {
    return length(v);
}
#endif

#define VKH_MAPPING_PI 3.14159265358979

// atan(x) for |x| ≤ 1, within 2e-5 rad: an odd polynomial, no branches
// (the fragment stage runs it for every sample; GLSL's atan reduces its
// range with branches, which CPU drivers run on both sides).
VKH_MAPPING_INLINE float atanUnit(float x) {
    const float x2 = x * x;
    return x * (0.99997726f +
                x2 * (-0.33262347f +
                      x2 * (0.19354346f +
                            x2 * (-0.11643287f + x2 * (0.05265332f + x2 * -0.01172120f)))));
}

// A unit-disk point, mapped: its texture (s, t), the unit direction (cos θ,
// sin θ) of its angle θ, which side of the square that angle reaches
// (0: s = 1, 1: t = 1, 2: s = 0, 3: t = 0) and the angle φ ∈ [−π/4, π/4]
// from that side's middle, θ = side·π/2 + φ.
struct DiskPoint {
    vec2 st;
    vec2 dir;
    float phi;
    int side;
};

// Unit-disk point q to texture (s, t): eq. 5.9's boundary point at q's
// angle, scaled in by |q|; outside the disk (|q| > 1), outside the square, by
// the same rule.
VKH_MAPPING_INLINE DiskPoint mapDisk(vec2 q) {
    DiskPoint p;
    const float rho = mappingLength(q);
    if (rho < 1e-7f) {
        p.st = vec2(0.5f, 0.5f);
        p.dir = vec2(1.0f, 0.0f);
        p.phi = 0.0f;
        p.side = 0;
        return p;
    }
    const bool xMajor = q.x * q.x >= q.y * q.y;
    p.side = xMajor ? (q.x > 0.0f ? 0 : 2) : (q.y > 0.0f ? 1 : 3);
    p.phi = atanUnit(xMajor ? q.y / q.x : -q.x / q.y);
    // The boundary point about the centre: (½, 2φ/π) on side 0, turned by side·90°.
    const float along = p.phi * float(2.0 / VKH_MAPPING_PI);
    const vec2 b = p.side == 0   ? vec2(0.5f, along)
                   : p.side == 1 ? vec2(-along, 0.5f)
                   : p.side == 2 ? vec2(-0.5f, -along)
                                 : vec2(along, -0.5f);
    p.st = vec2(0.5f + rho * b.x, 0.5f + rho * b.y);
    p.dir = vec2(q.x / rho, q.y / rho);
    return p;
}

VKH_MAPPING_INLINE vec2 diskToTexture(vec2 q) {
    return mapDisk(q).st;
}

// A texel tangent's cross-section part d = (ds, dt) (texture units) carried
// through the mapping at p: the coefficients (a, b) of the world step
// a·∂x/∂s + b·∂x/∂t of the straight (linear) frame that the mapping's own
// derivative makes. Turned to side 0 (s − ½ ≥ |t − ½|), where radius
// ρ = 2(s − ½) and φ = (π/4)(t − ½)/(s − ½), a step is
// du·(r̂ − φ·θ̂) + (π/4)·dv·θ̂, r̂ and θ̂ the radial and angular unit steps
// (the contour's own, in the straight frame's units). Independent of ρ; it
// kinks on the square's diagonals, as the mapping does.
VKH_MAPPING_INLINE vec2 diskTangentAt(DiskPoint p, vec2 d) {
    const vec2 uv = p.side == 0   ? d
                    : p.side == 1 ? vec2(d.y, -d.x)
                    : p.side == 2 ? vec2(-d.x, -d.y)
                                  : vec2(-d.y, d.x);
    const float c = p.dir.x, s = p.dir.y, q4 = float(0.25 * VKH_MAPPING_PI);
    return vec2(uv.x * (c + p.phi * s) - q4 * uv.y * s, uv.x * (s - p.phi * c) + q4 * uv.y * c);
}

VKH_MAPPING_INLINE vec2 diskTangent(vec2 q, vec2 d) {
    return diskTangentAt(mapDisk(q), d);
}

#ifdef __cplusplus
} // namespace vkh::gpu
#endif

#endif
