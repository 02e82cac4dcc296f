#version 460
// Mesh pass: base colour (factor times texture) with simple lighting (ambient plus Lambert from the
// scene's lights), opaque, with depth — hair behind it is rejected by the
// append pass's early depth test, and resolve lays hair over this image.
#extension GL_GOOGLE_include_directive : require
#include "shared/bindings.h"
#include "shared/shared_types.h"

layout(set = 0, binding = VKH_MESH_FRAME) uniform Frame { FrameUniforms u; };
layout(set = 0, binding = VKH_MESH_TEXTURES) uniform sampler2D baseColorTex[VKH_MAX_MESH_TEXTURES];
// Light through hair: w is the transmittance through hair alone to the light
// u.shadowLights.x (a mesh's own shading already faces away from it), z ambient.
layout(set = 0, binding = VKH_MESH_SHADOW) uniform sampler3D shadowVolume;
layout(push_constant) uniform Push { MeshPush pc; };
layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec3 inWorld;
layout(location = 2) in vec2 inUv;
layout(location = 0) out vec4 outColor;

void main() {
    vec3 n = normalize(inNormal);
    vec3 toEye = normalize(u.eye.xyz - inWorld);
    if (dot(n, toEye) < 0.0)
        n = -n; // two-sided: the crop leaves open edges
    vec4 through = vec4(1.0);
    if ((u.flags.x & VKH_FRAME_SHADOWS) != 0u)
        through = texture(shadowVolume, (u.worldToShadow * vec4(inWorld, 1.0)).xyz);
    vec3 light = vec3(0.15) * through.z;
    for (uint i = 0; i < u.counts.x; ++i) {
        vec4 lv = u.lightVec[i];
        vec3 l = lv.w > 0.5 ? normalize(lv.xyz - inWorld) : lv.xyz;
        float t = int(i) == u.shadowLights.x ? through.w : 1.0;
        light += u.lightColor[i].rgb * t * max(dot(n, l), 0.0);
    }
    vec3 base = pc.baseColor.rgb;
    if (pc.texture.x > 0u) // sRGB texture views decode to linear here
        base *= texture(baseColorTex[pc.texture.x], inUv).rgb;
    outColor = vec4(base * light, pc.texture.y != 0u ? VKH_REGION_ALPHA : 1.0);
}
