#version 460
// Append pass for explicit strands (scene `strands`, vkhair export's .hair):
// every segment a camera-facing ribbon of its world width, drawn at least a
// pixel wide (a sample's cell of a pixel, u.strandLod.y); a thinner strand covers that fraction of its pixel (coverage
// antialiasing), which becomes the node's opacity in hair_append.frag
// (kStrands). Points: xyz as float bits and w packed (shared/strand_points.h).
//
// Level of detail (stochastic simplification, Cook, Halstead, Planck and
// Ryu 2007), when u.strandLod.x = E > 0: a segment whose strand is w < E
// pixels wide is kept with probability p = w / E (its strand's rank against
// p) and drawn w / p = E pixels wide. A pixel's expected transmittance
// through each strand, 1 − p·(w/p) = 1 − w, is the full strands' exactly;
// the frame draws and lists about p of the fragments. Every vertex of a
// segment decides alike (from the segment's two points), so a segment is
// drawn whole or not at all.
#extension GL_GOOGLE_include_directive : require
#include "shared/bindings.h"
#include "shared/shared_types.h"
#include "shared/strand_points.h"

layout(set = 0, binding = VKH_APPEND_FRAME) uniform Frame { FrameUniforms u; };
layout(set = 0, binding = VKH_APPEND_VERTICES, std430) readonly buffer Points { uvec4 points[]; };
layout(location = 0) out vec3 outTex; // x coverage
layout(location = 1) out vec3 outWorld;
layout(location = 2) out vec3 outFrameN; // the strand's direction
layout(location = 3) out vec3 outFrameB;
layout(location = 4) flat out vec4 outSlab;
layout(location = 5) out float outAlong;
layout(location = 6) flat out uint outMaterial;
layout(location = 7) flat out vec4 outSlot;
layout(location = 12) flat out float outSlotX;
layout(location = 8) out vec4 outSubTex12; // merged slices only: unused
layout(location = 9) out vec2 outSubTex3;
layout(location = 10) flat out vec4 outSubSlab;
layout(location = 11) flat out vec4 outSubRay;

const float kAlong[6] = float[](0.0, 1.0, 1.0, 0.0, 1.0, 0.0);
const float kAcross[6] = float[](-1.0, -1.0, 1.0, -1.0, 1.0, 1.0);

// The world width w at p, in frame pixels (perp: unit, across the ribbon).
float pixelsWide(vec3 p, vec3 perp, float w) {
    vec4 c = u.viewProj * vec4(p, 1.0), c2 = u.viewProj * vec4(p + perp * w, 1.0);
    return length((c2.xy / c2.w - c.xy / c.w) * 0.5 * vec2(u.counts.zw));
}

// The fraction of strands this segment stands among that are drawn (1: all).
float keptFraction(vec3 p0, vec3 p1, vec3 perp, float w0, float w1) {
    float e = u.strandLod.x;
    if (e <= 0.0)
        return 1.0;
    float wPx = max(pixelsWide(p0, perp, w0), pixelsWide(p1, perp, w1));
    return clamp(wPx / e, 1.0 / float(VKH_STRAND_RANKS), 1.0);
}

void dropSegment() {
    outTex = vec3(0.0);
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0); // outside the far plane: clipped whole
}

void main() {
    uint seg = uint(gl_VertexIndex) / 6u, corner = uint(gl_VertexIndex) % 6u;
    uvec4 a = points[seg], b = points[seg + 1u];
    vec3 p0 = uintBitsToFloat(a.xyz), p1 = uintBitsToFloat(b.xyz);
    float s = kAlong[corner], side = kAcross[corner];
    vec3 p = mix(p0, p1, s);
    float width = mix(strandPointWidth(a.w), strandPointWidth(b.w), s);
    vec3 t = p1 - p0;
    t = dot(t, t) > 1e-20 ? normalize(t) : vec3(0.0, 1.0, 0.0);
    vec3 perp = cross(t, u.eye.xyz - p);
    perp = dot(perp, perp) > 1e-20 ? normalize(perp) : normalize(cross(t, vec3(0.3, 0.5, 0.8)));
    vec4 c = u.viewProj * vec4(p, 1.0);
    vec4 q0 = u.viewProj * vec4(p0, 1.0), q1 = u.viewProj * vec4(p1, 1.0);
    outMaterial = fragmentWord(strandPointMaterial(a.w), packRingWord(VKH_TILING_ONCE, 1u, 0u, 0u));
    outSlot = vec4(0.0);
    outSlotX = 0.0;
    outSubTex12 = vec4(0.0);
    outSubTex3 = vec2(0.0);
    outSubSlab = vec4(0.0);
    outSubRay = vec4(1.0);
    outAlong = 0.0;
    outSlab = vec4(perp, 1.0);
    outFrameN = t;
    outFrameB = perp;
    outWorld = p;
    // The last point of a strand starts no segment; nor does one behind the eye.
    if (strandPointEnds(a.w) || c.w <= 1e-6 || q0.w <= 1e-6 || q1.w <= 1e-6) {
        dropSegment();
        return;
    }
    // The level of detail: the segment's perpendicular from its middle, so
    // that all six vertices decide alike.
    vec3 mid = 0.5 * (p0 + p1), perpMid = cross(t, u.eye.xyz - mid);
    perpMid = dot(perpMid, perpMid) > 1e-20 ? normalize(perpMid) : perp;
    float kept = keptFraction(p0, p1, perpMid, strandPointWidth(a.w), strandPointWidth(b.w));
    if ((float(strandPointRank(a.w)) + 0.5) / float(VKH_STRAND_RANKS) >= kept) {
        dropSegment();
        return;
    }
    vec2 size = vec2(u.counts.zw);
    float widthPx = pixelsWide(p, perp, width) / kept;
    float drawnPx = max(widthPx, u.strandLod.y);
    vec2 d = (q1.xy / q1.w - q0.xy / q0.w) * size;
    vec2 n = dot(d, d) > 1e-12 ? normalize(vec2(-d.y, d.x)) : vec2(1.0, 0.0);
    c.xy += n * (side * drawnPx / size) * c.w;
    outTex = vec3(clamp(widthPx / drawnPx, 0.0, 1.0), side, 0.0);
    gl_Position = c;
}
