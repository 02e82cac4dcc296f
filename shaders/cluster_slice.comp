#version 460
// Cluster slice pass (thesis §5.4): for every stretch of a generalized
// cylinder between two neighbouring contours, slices facing the eye: chords of
// both contours at angles nearest ± φ from the contour point nearest the eye,
// φ = (k + ½)·step, so the slabs [k·step, (k+1)·step] cover the contour once
// at equal arc-length (angle) spacing. Each slice is a quad (two triangles)
// carrying, per vertex, its unit-disk cross-section point and texture r (the
// fragment stage maps the point to (s, t) by eq. 5.9 radially,
// shared/cluster_mapping.h) and the contour frame for the tangents.
// engine/geometry/generalized_cylinder.h holds the same geometry on the CPU
// (sliceStretch), which the tests compare against.
#extension GL_GOOGLE_include_directive : require
#include "shared/bindings.h"
#include "shared/shared_types.h"
#include "shared/cluster_disks.h"

layout(local_size_x = 64) in;
layout(set = 0, binding = VKH_CLUSTER_SLICE_FRAME) uniform Frame { FrameUniforms u; };
layout(set = 0, binding = VKH_CLUSTER_SLICE_RINGS, std430) readonly buffer Rings { ClusterRing rings[]; };
// Per stretch: x first ring, y first slot, z slices, w pieces a slice |
// span << 8 | disks << 16 | merge << 24 (chosen by the engine, cluster_lod.h): the stretch
// runs from ring x to ring x + span, skipping the rings between (a span of
// stretches that the level of detail joined).
layout(set = 0, binding = VKH_CLUSTER_SLICE_STRETCHES, std430) readonly buffer Stretches { uvec4 stretches[]; };
layout(set = 0, binding = VKH_CLUSTER_SLICE_VERTICES, std430) writeonly buffer Vertices { SliceVertex vertices[]; };
layout(set = 0, binding = VKH_CLUSTER_SLICE_INDIRECT, std430) writeonly buffer Indirect { uint indirect[4]; };
layout(push_constant) uniform Push { ClusterSlicePush pc; };

const float kPi = 3.14159265358979;

// A point on ring r's contour plane in its own coordinates: x along the
// normal, y along the binormal; a bent ring moves it towards −normal by
// bend·y²/2 (ClusterShape::bend).
vec3 ringPoint(ClusterRing r, vec2 xy) {
    float x = xy.x - 0.5 * r.shape.x * xy.y * xy.y;
    return r.origin.xyz + x * r.normal.xyz + xy.y * r.binormal.xyz;
}

// Ring r's texture frame (SliceVertex::frameN, frameB): texture x spans the
// contour's 2·radius along the normal, y its 2·radius·aspect along the
// binormal (shared by the tiles across it), each relative to the length z
// spans along the axis.
void textureFrame(ClusterRing r, out vec4 frameN, out vec4 frameB) {
    float across = float(ringTilesAcross(uint(r.params.z)));
    float width = 2.0 * r.normal.w / max(r.shape.z, 1e-20);
    frameN = vec4(r.normal.xyz * width, r.params.z);
    frameB = vec4(r.binormal.xyz * (width * r.binormal.w / across), r.params.w);
}

// The contour point at angle theta as a unit-disk coordinate (what a slice
// vertex carries for the fragment stage: shared/cluster_mapping.h).
vec2 unitContour(float theta) { return vec2(cos(theta), sin(theta)); }

vec2 contourXY(ClusterRing r, float theta) {
    return vec2(r.normal.w * cos(theta), r.normal.w * r.binormal.w * sin(theta));
}

float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// Merged slices: the unit-disk point where the eye's ray through the point xy
// of ring r's contour plane (its own coordinates, before the bend; eye2 is the eye
// projected into that plane) crosses the chord between contour angles th0 and
// th1. The fraction along that chord is extrapolated past its ends, where the
// ray misses the contour and the point leaves the disk (the fragment stage
// finds no hair there). Chords of one ring are parallel, and rays from
// the eye between parallel lines scale uniformly, so interpolating these
// across the drawn slice gives each pixel its own crossing.
vec3 subTexCoord(ClusterRing r, vec2 eye2, vec2 xy, float th0, float th1) {
    vec2 c0 = contourXY(r, th0), c1 = contourXY(r, th1);
    vec2 d1 = xy - eye2, d2 = c1 - c0;
    float den = cross2(d2, d1);
    if (abs(den) <= 1e-7 * length(d1) * length(d2))
        return vec3(-1.0, -1.0, 1.0); // the ray runs along the chord: no crossing
    float w = cross2(eye2 - c0, d1) / den;
    // The crossing as a multiple of the way from the eye to xy (the same in 3D
    // along the ray, whose projection into the plane this is).
    float along = cross2(c0 - eye2, d2) / -den;
    return vec3(mix(unitContour(th0), unitContour(th1), w), along);
}

// The vertex of ring r at fraction w along the chord between contour angles
// nearest ∓ φ of the drawn slice kr: position and unit-disk point
// interpolated across the flat chord, then the position bent with the ring.
// The drawn slice stands for sub-slices k0 … k0 + subs − 1 (slabs: their
// thickness in cells), whose disk points it carries for the fragment stage.
SliceVertex chordVertex(ClusterRing r, float nearest, float step, uint kr, uint k0, uint subs,
                        float w, vec4 slabs, vec3 slabNormal) {
    SliceVertex v;
    float phi = (float(kr) + 0.5) * step;
    float th0 = nearest - phi, th1 = nearest + phi;
    vec2 xy = mix(contourXY(r, th0), contourXY(r, th1), w);
    v.world = vec4(ringPoint(r, xy), slabs.x);
    vec2 eye2 = vec2(dot(u.eye.xyz - r.origin.xyz, r.normal.xyz),
                     dot(u.eye.xyz - r.origin.xyz, r.binormal.xyz));
    vec3 st[VKH_MAX_SLICE_MERGE];
    for (uint j = 0u; j < VKH_MAX_SLICE_MERGE; ++j) {
        uint k = k0 + j;
        float pk = (float(k) + 0.5) * step;
        st[j] = j >= subs ? vec3(-1.0, -1.0, 1.0)
                : k == kr ? vec3(mix(unitContour(th0), unitContour(th1), w), 1.0)
                          : subTexCoord(r, eye2, xy, nearest - pk, nearest + pk);
    }
    v.tex = vec4(st[0].xy, r.origin.w, r.params.x);
    v.subTex12 = vec4(st[1].xy, st[2].xy);
    v.subTex3 = vec4(st[3].xy, 0.0, 0.0);
    v.subSlab = vec4(slabs.yzw, float(subs));
    v.subRay = vec4(st[0].z, st[1].z, st[2].z, st[3].z);
    textureFrame(r, v.frameN, v.frameB);
    v.slabNormal = vec4(slabNormal, 1.0 + r.shape.y);
    if (r.shape.x != 0.0) {
        // The bend shears the slab: its normal (nx, ny) becomes (nx, ny + bend·y·nx).
        vec2 ln = vec2(dot(slabNormal, r.normal.xyz), dot(slabNormal, r.binormal.xyz));
        ln.y += r.shape.x * xy.y * ln.x;
        v.slabNormal.xyz = normalize(ln.x * r.normal.xyz + ln.y * r.binormal.xyz);
    }
    return v;
}

// Cross-section disks (for stretches seen along their axis): ring c between
// a and b at fraction f, frames renormalized.
ClusterRing mixRing(ClusterRing a, ClusterRing b, float f) {
    ClusterRing r = a;
    r.origin = mix(a.origin, b.origin, f);
    r.normal = vec4(normalize(mix(a.normal.xyz, b.normal.xyz, f)), mix(a.normal.w, b.normal.w, f));
    r.binormal = vec4(normalize(mix(a.binormal.xyz, b.binormal.xyz, f)), mix(a.binormal.w, b.binormal.w, f));
    r.shape = mix(a.shape, b.shape, f);
    return r;
}

// A disk vertex: the ring's centre (centre = true) or its contour point at
// angle theta; the slab is the disk's share of the stretch, along the axis.
SliceVertex diskVertex(ClusterRing r, bool centre, float theta, float slabCells, vec3 axis) {
    SliceVertex v;
    vec2 xy = centre ? vec2(0.0) : contourXY(r, theta);
    v.world = vec4(ringPoint(r, xy), slabCells);
    v.tex = vec4(centre ? vec2(0.0) : unitContour(theta), r.origin.w, r.params.x);
    textureFrame(r, v.frameN, v.frameB);
    v.slabNormal = vec4(axis, 1.0 + r.shape.y);
    v.subTex12 = vec4(0.0);
    v.subTex3 = vec4(0.0);
    v.subSlab = vec4(0.0); // one slice, not merged
    v.subRay = vec4(1.0);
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
        ClusterRing a = rings[st.x], b = rings[st.x + max((st.w >> 8) & 0xffu, 1u)];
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
        const uint used = st.z, pieces = st.w & 0xffu, disks = (st.w >> 16) & 0xffu;
        const float step = kPi / float(used);
        vec3 slabNormal = normalize(ex * n + ey * bn);
        // Seen near the axis the chords turn edge-on; the engine then planned
        // disks too, and the two families split the optical depth.
        vec3 axis = b.origin.xyz - a.origin.xyz;
        float len = length(axis);
        axis = len > 0.0 ? axis / len : vec3(0.0, 0.0, 1.0);
        float wDisks = disks > 0u ? axialWeight(abs(dot(toEye, axis)) / max(length(toEye), 1e-12)) : 0.0;
        // Merged slices: each drawn slice stands for `merge` consecutive ones
        // (the fragment stage samples them all along its ray) and is drawn
        // where the longest of them lies, so that it covers the others.
        const uint merge = clamp((st.w >> 24) & 0xfu, 1u, VKH_MAX_SLICE_MERGE);
        const uint groups = (used + merge - 1u) / merge;
        for (uint g = 0u; g < groups; ++g) {
            uint k0 = g * merge, subs = min(merge, used - k0), kr = k0;
            float longest = -1.0;
            vec4 slabs = vec4(0.0);
            for (uint j = 0u; j < subs; ++j) {
                uint k = k0 + j;
                float sn = sin((float(k) + 0.5) * step);
                if (sn > longest)
                    longest = sn, kr = k;
                // The slab between contour angles k·step and (k+1)·step is
                // (nx/2)(cos k·step − cos (k+1)·step) cells thick along the
                // projected eye direction (a texture cell is 2R/nx across).
                slabs[j] = 0.5 * a.params.y * (cos(float(k) * step) - cos(min(float(k + 1u) * step, kPi))) *
                           (1.0 - wDisks);
            }
            // Far slices first within a stretch (lists then arrive near to far),
            // or near first when testing the general resolve path. A bent
            // stretch cuts each slice into st.w pieces across.
            uint gg = pc.counts.z == 1u ? g : groups - 1u - g;
            for (uint j = 0u; j < pieces; ++j) {
                float w0 = float(j) / float(pieces), w1 = float(j + 1u) / float(pieces);
                SliceVertex c0 = chordVertex(a, nearestA, step, kr, k0, subs, w0, slabs, slabNormal);
                SliceVertex c1 = chordVertex(a, nearestA, step, kr, k0, subs, w1, slabs, slabNormal);
                SliceVertex c2 = chordVertex(b, nearestB, step, kr, k0, subs, w1, slabs, slabNormal);
                SliceVertex c3 = chordVertex(b, nearestB, step, kr, k0, subs, w0, slabs, slabNormal);
                if (wDisks >= 1.0) // the disks carry it all: no area, nothing rasterized
                    c1 = c0, c2 = c0, c3 = c0;
                uint base = (st.y + gg * pieces + j) * 6u;
                vertices[base + 0u] = c0;
                vertices[base + 1u] = c1;
                vertices[base + 2u] = c2;
                vertices[base + 3u] = c0;
                vertices[base + 4u] = c2;
                vertices[base + 5u] = c3;
            }
        }
        // Disks, far to near along the axis, after the chords' slots: each
        // the stretch's cross-section at the middle of its share of the
        // length, a fan of VKH_DISK_SEGMENTS triangles in two-triangle quads.
        const float radius = max(1e-6, 0.5 * (a.normal.w + b.normal.w));
        const float diskCells = len * a.params.y / (2.0 * radius) / float(max(disks, 1u)) * wDisks;
        const bool towardsB = dot(toEye, axis) > 0.0;
        for (uint d = 0u; d < disks; ++d) {
            uint dd = (towardsB != (pc.counts.z == 1u)) ? d : disks - 1u - d;
            ClusterRing r = mixRing(a, b, (float(dd) + 0.5) / float(disks));
            SliceVertex centre = diskVertex(r, true, 0.0, diskCells, axis);
            for (uint j = 0u; j < VKH_DISK_SEGMENTS / 2u; ++j) {
                const float seg = 2.0 * kPi / float(VKH_DISK_SEGMENTS);
                SliceVertex p0 = diskVertex(r, false, float(2u * j) * seg, diskCells, axis);
                SliceVertex p1 = diskVertex(r, false, float(2u * j + 1u) * seg, diskCells, axis);
                SliceVertex p2 = diskVertex(r, false, float(2u * j + 2u) * seg, diskCells, axis);
                uint base = (st.y + groups * pieces + d * (VKH_DISK_SEGMENTS / 2u) + j) * 6u;
                vertices[base + 0u] = centre;
                vertices[base + 1u] = p0;
                vertices[base + 2u] = p1;
                vertices[base + 3u] = centre;
                vertices[base + 4u] = p1;
                vertices[base + 5u] = p2;
            }
        }
    }
}
