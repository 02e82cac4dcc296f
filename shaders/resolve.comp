#version 460
// Resolve pass: sorts each pixel's nodes by depth, shades them (Kajiya–Kay)
// and blends them front to back over what the mesh pass drew (meshes over
// the background): the compositor of thesis §6.1.3.
// - Lists of up to VKH_EXACT_SORT_NODES nodes are sorted exactly; beyond that
//   the nearest VKH_EXACT_SORT_NODES stay sorted and the rest (the tail) are
//   blended behind them as one layer of their average colour and combined
//   opacity (documented approximation; counted in VKH_COUNTER_TAIL).
// - Shading and blending stop once the pixel is 99.9% opaque: what lies
//   behind changes no 8-bit value.
// - Ties in depth are broken on the node's other bits, so the order — and the
//   image — does not depend on the order in which fragments reached the list.
// Fast path: lists usually arrive nearest first (the head is the last
// fragment drawn, slices are drawn far to near, and drivers such as lavapipe
// keep primitive order on each pixel). The append pass checks that order
// exactly as it builds the list (see hair_append.frag); a list it found in
// strict near-to-far order is walked front to back, shading only until the
// pixel is opaque, and not walked further unless full list statistics are
// asked for. Any other list takes the general path, which sorts into an array
// kept in descending depth.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "shared/shared_types.h"
#include "shared/kajiya_kay.h"
#include "shared/node_packing.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform Frame { FrameUniforms u; };
layout(set = 0, binding = 1, std430) readonly buffer Heads { uint64_t heads[]; };
layout(set = 0, binding = 2, std430) readonly buffer Nodes { uvec4 nodes[]; };
layout(set = 0, binding = 3, std430) coherent buffer Counters { uint counters[]; };
layout(set = 0, binding = 4, rgba32f) uniform writeonly image2D outImage;
layout(set = 0, binding = 5, std430) readonly buffer Unsorted { uint unsorted[]; };
layout(set = 0, binding = 6, rgba16f) uniform readonly image2D under; // meshes over background
layout(push_constant) uniform Push { BucketRect bucket; };

// Depths are non-negative floats: their bit patterns order like them.
bool farther(uvec4 a, uvec4 b) {
    if (a.z != b.z) return a.z > b.z;
    if (a.y != b.y) return a.y > b.y;
    return a.x > b.x;
}

// Every node of a pixel lies on the pixel's ray, so the eye vector e is the
// same for all of them; the node's position is rebuilt only for point lights.
vec4 shade(uvec4 node, vec3 pixelNdc, vec3 e, bool pointLights) {
    float alpha = float(node.y & 0xffffu) / 65535.0;
    vec3 pos = vec3(0.0);
    if (pointLights) {
        vec4 w = u.invViewProj * vec4(pixelNdc.xy, uintBitsToFloat(node.z), 1.0);
        pos = w.xyz / w.w;
    }
    vec3 t = normalize(unpackTangent(node.x));
    uint m = min(node.y >> 16, uint(VKH_MAX_MATERIALS - 1));
    vec3 albedo = u.materialColor[m].rgb;
    vec4 sh = u.materialShading[m];
    vec3 rgb = albedo * sh.x;
    for (uint i = 0; i < u.counts.x; ++i) {
        vec4 lv = u.lightVec[i];
        vec3 l = lv.w > 0.5 ? normalize(lv.xyz - pos) : lv.xyz;
        vec2 ds = kajiyaKay(t, l, e, sh.y, sh.z, sh.w);
        rgb += u.lightColor[i].rgb * (albedo * ds.x + vec3(ds.y));
    }
    return vec4(rgb * alpha, alpha);
}

void main() {
    uvec2 p = bucket.rect.xy + gl_GlobalInvocationID.xy;
    if (p.x >= bucket.rect.z || p.y >= bucket.rect.w)
        return;
    vec3 ndc = vec3((vec2(p) + 0.5) / vec2(u.counts.zw) * 2.0 - 1.0, 0.0);
    vec4 farPoint = u.invViewProj * vec4(ndc.xy, 1.0, 1.0);
    vec3 e = normalize(u.eye.xyz - farPoint.xyz / farPoint.w);
    bool pointLights = false;
    for (uint i = 0; i < u.counts.x; ++i)
        pointLights = pointLights || u.lightVec[i].w > 0.5;
    uint pixel = p.y * u.counts.z + p.x;
    uint head = uint(heads[pixel] & 0xffffffffUL);
    const bool fullStats = u.boxMinD.w > 0.5;
    uint cap = u.counts.y;
    if (unsorted[pixel] == 0u) {
        vec4 front = vec4(0.0);
        uint count = 0u;
        for (uint at = head; at != VKH_LIST_END && at < cap;) {
            if (front.a >= 0.999 && !fullStats)
                break;
            uvec4 node = nodes[at];
            at = node.w;
            if (front.a < 0.999)
                front += (1.0 - front.a) * shade(node, ndc, e, pointLights);
            ++count;
        }
        imageStore(outImage, ivec2(p), front + (1.0 - front.a) * imageLoad(under, ivec2(p)));
        if (count > 0u) {
            atomicMax(counters[VKH_COUNTER_MAX_LIST], count);
            atomicAdd(counters[VKH_COUNTER_RESOLVED], count);
        }
        return;
    }
    uvec4 sorted[VKH_EXACT_SORT_NODES]; // descending depth: nearest last
    uint n = 0u, total = 0u;
    vec4 tailSum = vec4(0.0);
    uint idx = head;
    while (idx != VKH_LIST_END && idx < cap) {
        uvec4 node = nodes[idx];
        idx = node.w;
        ++total;
        if (n == uint(VKH_EXACT_SORT_NODES)) {
            // Full: the farthest kept node is sorted[0].
            if (farther(node, sorted[0])) {
                tailSum += shade(node, ndc, e, pointLights);
                continue;
            }
            tailSum += shade(sorted[0], ndc, e, pointLights);
            for (uint k = 1u; k < n; ++k)
                sorted[k - 1u] = sorted[k];
            --n;
        }
        uint j = n;
        while (j > 0u && farther(node, sorted[j - 1u])) {
            sorted[j] = sorted[j - 1u];
            --j;
        }
        sorted[j] = node;
        ++n;
    }
    vec4 acc = vec4(0.0);
    for (uint i = n; i > 0u && acc.a < 0.999; --i)
        acc += (1.0 - acc.a) * shade(sorted[i - 1u], ndc, e, pointLights);
    if (total > n && acc.a < 0.999) {
        // The tail as one layer: its average colour at its combined opacity.
        uint m = total - n;
        vec4 avg = tailSum / float(m);
        float a = 1.0 - pow(max(1.0 - avg.a, 0.0), float(m));
        vec3 rgb = avg.a > 0.0 ? avg.rgb / avg.a * a : vec3(0.0);
        acc += (1.0 - acc.a) * vec4(rgb, a);
    }
    if (total > n)
        atomicAdd(counters[VKH_COUNTER_TAIL], total - n);
    acc += (1.0 - acc.a) * imageLoad(under, ivec2(p));
    imageStore(outImage, ivec2(p), acc);
    if (total > 0u) {
        atomicMax(counters[VKH_COUNTER_MAX_LIST], total);
        atomicAdd(counters[VKH_COUNTER_RESOLVED], total);
    }
}
