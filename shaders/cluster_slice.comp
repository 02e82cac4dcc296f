#version 460
// Cluster slice pass (thesis §5.4): for every stretch of a generalized
// cylinder between two neighbouring contours, slices facing the eye: chords of
// both contours at angles nearest ± φ from the contour point nearest the eye,
// φ = (k + ½)·step, so the slabs [k·step, (k+1)·step] cover the contour once
// at equal arc-length (angle) spacing. Each slice is a quad (two triangles)
// with 3D texture coordinates from the cylindrical mapping (eq. 5.9) and the
// contour frame for the tangents. engine/generalized_cylinder.h holds the same
// geometry on the CPU (sliceStretch), which the tests compare against.
#extension GL_GOOGLE_include_directive : require
#include "shared/bindings.h"
#include "shared/shared_types.h"

layout(local_size_x = 64) in;
layout(set = 0, binding = VKH_CLUSTER_SLICE_FRAME) uniform Frame { FrameUniforms u; };
layout(set = 0, binding = VKH_CLUSTER_SLICE_RINGS, std430) readonly buffer Rings { ClusterRing rings[]; };
// Per stretch: x first ring, y first slot, z slices, w pieces a slice (chosen by the engine).
layout(set = 0, binding = VKH_CLUSTER_SLICE_STRETCHES, std430) readonly buffer Stretches { uvec4 stretches[]; };
layout(set = 0, binding = VKH_CLUSTER_SLICE_VERTICES, std430) writeonly buffer Vertices { SliceVertex vertices[]; };
layout(set = 0, binding = VKH_CLUSTER_SLICE_INDIRECT, std430) writeonly buffer Indirect { uint indirect[4]; };
layout(push_constant) uniform Push { ClusterSlicePush pc; };

const float kPi = 3.14159265358979;

// Eq. 5.9, as cylinderTexCoord() in engine/generalized_cylinder.cpp.
vec2 cylinderTexCoord(float theta) {
    float th = mod(theta, 2.0 * kPi);
    const float q = kPi / 2.0;
    if (th >= 7.0 * kPi / 4.0) return vec2(1.0, (th - 7.0 * kPi / 4.0) / q);
    if (th <= kPi / 4.0) return vec2(1.0, (th + kPi / 4.0) / q);
    if (th <= 3.0 * kPi / 4.0) return vec2(1.0 - (th - kPi / 4.0) / q, 1.0);
    if (th <= 5.0 * kPi / 4.0) return vec2(0.0, 1.0 - (th - 3.0 * kPi / 4.0) / q);
    return vec2((th - 5.0 * kPi / 4.0) / q, 0.0);
}

// A point on ring r's contour plane in its own coordinates: x along the
// normal, y along the binormal; a bent ring moves it towards −normal by
// bend·y²/2 (ClusterShape::bend).
vec3 ringPoint(ClusterRing r, vec2 xy) {
    float x = xy.x - 0.5 * r.shape.x * xy.y * xy.y;
    return r.origin.xyz + x * r.normal.xyz + xy.y * r.binormal.xyz;
}

vec2 contourXY(ClusterRing r, float theta) {
    return vec2(r.normal.w * cos(theta), r.normal.w * r.binormal.w * sin(theta));
}

// The vertex of ring r at fraction w along the chord between contour angles
// th0 and th1: position and texture coordinate interpolated across the flat
// chord, then the position bent with the ring.
SliceVertex chordVertex(ClusterRing r, float th0, float th1, float w, float slabCells, vec3 slabNormal) {
    SliceVertex v;
    vec2 xy = mix(contourXY(r, th0), contourXY(r, th1), w);
    v.world = vec4(ringPoint(r, xy), slabCells);
    v.tex = vec4(mix(cylinderTexCoord(th0), cylinderTexCoord(th1), w), r.origin.w, r.params.x);
    v.frameN = vec4(r.normal.xyz, r.params.z);
    v.frameB = vec4(r.binormal.xyz, r.params.w);
    v.slabNormal = vec4(slabNormal, 1.0 + r.shape.y);
    if (r.shape.x != 0.0) {
        // The bend shears the slab: its normal (nx, ny) becomes (nx, ny + bend·y·nx).
        vec2 ln = vec2(dot(slabNormal, r.normal.xyz), dot(slabNormal, r.binormal.xyz));
        ln.y += r.shape.x * xy.y * ln.x;
        v.slabNormal.xyz = normalize(ln.x * r.normal.xyz + ln.y * r.binormal.xyz);
    }
    return v;
}

// The contour angle nearest the eye on ring r (in the ring's own frame).
float nearestAngle(ClusterRing r) {
    vec3 toEye = u.eye.xyz - r.origin.xyz;
    return atan(dot(toEye, r.binormal.xyz) / r.binormal.w, dot(toEye, r.normal.xyz));
}

void main() {
    if (gl_GlobalInvocationID.x == 0u) {
        indirect[0] = pc.counts.y * 6u;
        indirect[1] = 1u;
        indirect[2] = 0u;
        indirect[3] = 0u;
    }
    // One invocation a stretch, sorted far to near by the engine, which also
    // chose how many slices each gets (level of detail: a contour D pixels
    // across needs about D / 4 of them, not the full angle step's) and where
    // they go: slots are packed, so unused slices cost nothing.
    for (uint s = gl_GlobalInvocationID.x; s < pc.counts.x; s += gl_NumWorkGroups.x * 64u) {
        uvec4 st = stretches[s];
        ClusterRing a = rings[st.x], b = rings[st.x + 1u];
        vec3 mid = 0.5 * (a.origin.xyz + b.origin.xyz);
        vec3 n = normalize(a.normal.xyz + b.normal.xyz);
        vec3 bn = normalize(a.binormal.xyz + b.binormal.xyz);
        vec3 toEye = u.eye.xyz - mid;
        float ex = dot(toEye, n), ey = dot(toEye, bn);
        float aspect = 0.5 * (a.binormal.w + b.binormal.w);
        // Each ring's chords are placed by that ring's own nearest angle, so a
        // stretch's slices meet the next stretch's exactly at the ring they
        // share: the volume is continuous along the cluster (no shingles).
        float nearestA = nearestAngle(a), nearestB = nearestAngle(b);
        nearestB = nearestA + (mod(nearestB - nearestA + kPi, 2.0 * kPi) - kPi);
        const uint used = st.z;
        const float step = kPi / float(used);
        vec3 slabNormal = normalize(ex * n + ey * bn);
        for (uint k = 0u; k < used; ++k) {
            float phi = (float(k) + 0.5) * step;
            // The slab between contour angles k·step and (k+1)·step is
            // (nx/2)(cos k·step − cos (k+1)·step) cells thick along the
            // projected eye direction (a texture cell is 2R/nx across).
            float slabCells = 0.5 * a.params.y * (cos(float(k) * step) - cos(min(float(k + 1u) * step, kPi)));
            // Far slices first within a stretch (lists then arrive near to far),
            // or near first when testing the general resolve path. A bent
            // stretch cuts each slice into st.w pieces across.
            uint kk = pc.counts.z == 1u ? k : used - 1u - k;
            const uint pieces = st.w;
            for (uint j = 0u; j < pieces; ++j) {
                float w0 = float(j) / float(pieces), w1 = float(j + 1u) / float(pieces);
                float a0 = nearestA - phi, a1 = nearestA + phi, b0 = nearestB - phi, b1 = nearestB + phi;
                SliceVertex c0 = chordVertex(a, a0, a1, w0, slabCells, slabNormal);
                SliceVertex c1 = chordVertex(a, a0, a1, w1, slabCells, slabNormal);
                SliceVertex c2 = chordVertex(b, b0, b1, w1, slabCells, slabNormal);
                SliceVertex c3 = chordVertex(b, b0, b1, w0, slabCells, slabNormal);
                uint base = (st.y + kk * pieces + j) * 6u;
                vertices[base + 0u] = c0;
                vertices[base + 1u] = c1;
                vertices[base + 2u] = c2;
                vertices[base + 3u] = c0;
                vertices[base + 4u] = c2;
                vertices[base + 5u] = c3;
            }
        }
    }
}
