#version 460
// Slice pass: cuts the fuzzy texture's box with planes facing the eye (planes
// of constant distance along the view direction), spaced by the texture's
// resolution along the view, and writes each slice polygon as up to four
// triangles with 3D texture coordinates, plus the indirect draw arguments.
#extension GL_GOOGLE_include_directive : require
#include "shared/bindings.h"
#include "shared/shared_types.h"

layout(local_size_x = 64) in;
layout(set = 0, binding = VKH_BOX_SLICE_FRAME) uniform Frame { FrameUniforms u; };
layout(set = 0, binding = VKH_BOX_SLICE_VERTICES, std430) writeonly buffer Vertices { SliceVertex vertices[]; };
layout(set = 0, binding = VKH_BOX_SLICE_INDIRECT, std430) writeonly buffer Indirect { uint indirect[4]; };

const ivec2 kEdges[12] = ivec2[](ivec2(0, 1), ivec2(2, 3), ivec2(4, 5), ivec2(6, 7),
                                 ivec2(0, 2), ivec2(1, 3), ivec2(4, 6), ivec2(5, 7),
                                 ivec2(0, 4), ivec2(1, 5), ivec2(2, 6), ivec2(3, 7));

vec3 corner(int i) { return vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1); }

void main() {
    float dmin = u.boxRange.x, dmax = u.boxRange.y;
    float spacing = u.forward.w;
    uint maxSlices = uint(u.volume.w);
    uint count = uint(clamp(ceil((dmax - dmin) / spacing), 0.0, float(maxSlices)));
    if (gl_GlobalInvocationID.x == 0) {
        indirect[0] = count * VKH_SLICE_VERTICES; // vertexCount
        indirect[1] = 1;                          // instanceCount
        indirect[2] = 0;
        indirect[3] = 0;
    }
    for (uint s = gl_GlobalInvocationID.x; s < count; s += gl_NumWorkGroups.x * 64) {
        // Plane: dot(p - eye, forward) = d, through the slab's middle.
        float d = dmin + (float(s) + 0.5) * spacing;
        vec3 pts[6];
        vec3 tex[6];
        int n = 0;
        float dist[8];
        for (int i = 0; i < 8; ++i) {
            vec3 w = (u.texToWorld * vec4(corner(i), 1.0)).xyz;
            dist[i] = dot(w - u.eye.xyz, u.forward.xyz) - d;
        }
        for (int e = 0; e < 12 && n < 6; ++e) {
            float a = dist[kEdges[e].x], b = dist[kEdges[e].y];
            if ((a < 0.0) != (b < 0.0)) {
                float f = a / (a - b);
                vec3 t = mix(corner(kEdges[e].x), corner(kEdges[e].y), f);
                tex[n] = t;
                pts[n] = (u.texToWorld * vec4(t, 1.0)).xyz;
                ++n;
            }
        }
        bool usable = n >= 3 && d > u.eye.w;
        // Order the corners by angle around their centroid in the plane.
        vec3 c = vec3(0.0);
        for (int i = 0; i < n; ++i) c += pts[i];
        c /= float(max(n, 1));
        vec3 ax = abs(u.forward.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0);
        vec3 bu = normalize(cross(u.forward.xyz, ax));
        vec3 bv = cross(u.forward.xyz, bu);
        float ang[6];
        for (int i = 0; i < n; ++i) ang[i] = atan(dot(pts[i] - c, bv), dot(pts[i] - c, bu));
        for (int i = 1; i < n; ++i)
            for (int j = i; j > 0 && ang[j - 1] > ang[j]; --j) {
                float ta = ang[j]; ang[j] = ang[j - 1]; ang[j - 1] = ta;
                vec3 tp = pts[j]; pts[j] = pts[j - 1]; pts[j - 1] = tp;
                vec3 tt = tex[j]; tex[j] = tex[j - 1]; tex[j - 1] = tt;
            }
        // Slices are drawn far to near, so each pixel's list (newest first)
        // usually arrives sorted near to far; near to far when asked (a test
        // of resolve's general sorting path).
        uint slot = (u.flags.x & VKH_FRAME_NEAR_TO_FAR) != 0u ? s : count - 1u - s;
        uint base = slot * VKH_SLICE_VERTICES;
        // Each slice stands for a slab `spacing` thick along the view.
        float slabCells = spacing / (u.volume.z * u.volume.x);
        // The box's axes, as long as the box is along each relative to z
        // (SliceVertex::frameN).
        float boxZ = length(u.texToWorld[2].xyz);
        vec3 frameN = u.texToWorld[0].xyz / boxZ;
        vec3 frameB = u.texToWorld[1].xyz / boxZ;
        for (int k = 0; k < 4; ++k) {
            bool tri = usable && k + 2 < n;
            int i0 = 0, i1 = k + 1, i2 = k + 2;
            for (int v = 0; v < 3; ++v) {
                int idx = v == 0 ? i0 : (v == 1 ? i1 : i2);
                SliceVertex sv;
                // Unused triangles collapse onto one point: no fragments.
                sv.world = vec4(tri ? pts[idx] : c, slabCells);
                sv.tex = vec4(tri ? tex[idx] : vec3(0.0), 0.0); // material 0
                sv.frameN = vec4(frameN, 0.0);
                sv.frameB = vec4(frameB, 0.0);
                sv.slabNormal = vec4(u.forward.xyz, 0.0);
                sv.subTex12 = vec4(0.0);
                sv.subTex3 = vec4(0.0);
                sv.subSlab = vec4(0.0); // one slice, not merged
                sv.subRay = vec4(1.0);
                vertices[base + uint(k * 3 + v)] = sv;
            }
        }
    }
}
