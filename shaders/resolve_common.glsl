// Shared by resolve.comp and resolve_sort.comp: their bindings, the node
// order and Kajiya–Kay shading of a node.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "shared/bindings.h"
#include "shared/shared_types.h"
#include "shared/kajiya_kay.h"
#include "shared/node_packing.h"

layout(set = 0, binding = VKH_RESOLVE_FRAME) uniform Frame { FrameUniforms u; };
layout(set = 0, binding = VKH_RESOLVE_HEADS, std430) readonly buffer Heads { uint64_t heads[]; };
layout(set = 0, binding = VKH_RESOLVE_NODES, std430) readonly buffer Nodes { uvec4 nodes[]; };
layout(set = 0, binding = VKH_RESOLVE_COUNTERS, std430) coherent buffer Counters { uint counters[]; };
layout(set = 0, binding = VKH_RESOLVE_OUTPUT, rgba32f) uniform writeonly image2D outImage;
layout(set = 0, binding = VKH_RESOLVE_UNSORTED, std430) readonly buffer Unsorted { uint unsorted[]; };
layout(set = 0, binding = VKH_RESOLVE_UNDER, rgba16f) uniform readonly image2D under; // meshes over background
// Pixels (x | y << 16) whose lists need sorting, for resolve_sort.comp.
layout(set = 0, binding = VKH_RESOLVE_SORT_LIST, std430) coherent buffer SortList { uint sortList[]; };
layout(push_constant) uniform Push { BucketRect bucket; };
// Light through hair (engine/light/shadow_volume.h): x, y transmittance to
// the lights u.shadowLights.x, .y; z ambient visibility.
layout(set = 0, binding = VKH_RESOLVE_SHADOW) uniform sampler3D shadowVolume;
// Whether any light is a point light, and whether shadows are on (one
// pipeline each: CPU drivers run both sides of a branch).
layout(constant_id = VKH_RESOLVE_SPEC_POINT_LIGHTS) const bool kPointLights = false;
layout(constant_id = VKH_RESOLVE_SPEC_SHADOWS) const bool kShadows = false;

// Depths are non-negative floats: their bit patterns order like them.
bool farther(uvec4 a, uvec4 b) {
    if (a.z != b.z) return a.z > b.z;
    if (a.y != b.y) return a.y > b.y;
    return a.x > b.x;
}

vec3 pixelNdc(uvec2 p) { return vec3((vec2(p) + 0.5) / vec2(u.counts.zw) * 2.0 - 1.0, 0.0); }

// Every node of a pixel lies on the pixel's ray, so the eye vector e is the
// same for all of them.
vec3 pixelEye(vec3 ndc) {
    vec4 farPoint = u.invViewProj * vec4(ndc.xy, 1.0, 1.0);
    return normalize(u.eye.xyz - farPoint.xyz / farPoint.w);
}

// What lies under the hair at p (meshes over the background), with the
// coverage report's count: region pixels, and those whose hair (opacity
// hairAlpha) leaves them less than half covered.
vec4 underHair(uvec2 p, float hairAlpha) {
    vec4 below = imageLoad(under, ivec2(p));
    if (below.a > 0.5 * (1.0 + VKH_REGION_ALPHA)) {
        below.a = 1.0;
        atomicAdd(counters[VKH_COUNTER_REGION_PIXELS], 1u);
        if (hairAlpha < 0.5)
            atomicAdd(counters[VKH_COUNTER_REGION_BARE], 1u);
    }
    return below;
}

// The node's position is rebuilt only for point lights.
vec4 shade(uvec4 node, vec3 pixelNdc, vec3 e) {
    float alpha = float(node.y & 0xffffu) / 65535.0;
    vec3 pos = vec3(0.0);
    if (kPointLights || kShadows) {
        vec4 w = u.invViewProj * vec4(pixelNdc.xy, uintBitsToFloat(node.z), 1.0);
        pos = w.xyz / w.w;
    }
    vec3 t = normalize(unpackTangent(node.x));
    uint m = min(node.y >> 16, uint(VKH_MAX_MATERIALS - 1));
    vec3 albedo = u.materialColor[m].rgb;
    float coherence = unpackCoherence(node.x);
    vec4 sh = coherentShading(u.materialShading[m], u.materialLobes[m], coherence);
    vec4 lobes = coherentLobes(u.materialLobes[m], coherence);
    vec4 light = vec4(1.0);
    if (kShadows)
        light = texture(shadowVolume, (u.worldToShadow * vec4(pos, 1.0)).xyz);
    vec3 rgb = albedo * sh.x * light.z;
    for (uint i = 0; i < u.counts.x; ++i) {
        vec4 lv = u.lightVec[i];
        vec3 l = kPointLights && lv.w > 0.5 ? normalize(lv.xyz - pos) : lv.xyz;
        float through = int(i) == u.shadowLights.x ? light.x : int(i) == u.shadowLights.y ? light.y : 1.0;
        rgb += u.lightColor[i].rgb * through *
               hairResponse(t, l, e, albedo, withSpecular(sh, u.lightColor[i].w), lobes);
    }
    return vec4(rgb * alpha, alpha);
}
