#version 460
// Append pass, vertex stage: pulls slice vertices written by slice.comp.
#extension GL_GOOGLE_include_directive : require
#include "shared/bindings.h"
#include "shared/shared_types.h"

layout(set = 0, binding = VKH_APPEND_FRAME) uniform Frame { FrameUniforms u; };
layout(set = 0, binding = VKH_APPEND_VERTICES, std430) readonly buffer Vertices { SliceVertex vertices[]; };
layout(location = 0) out vec3 outTex;
layout(location = 1) out vec3 outWorld;
layout(location = 2) out vec3 outFrameN;
layout(location = 3) out vec3 outFrameB;
layout(location = 4) flat out vec4 outSlab; // unit normal, thickness in cells
layout(location = 5) out float outAlong;    // 1 + u along a cluster, 0 for the box
layout(location = 6) flat out uint outMaterial;
layout(location = 7) flat out vec4 outSlot; // the texture's place in the atlas (FrameUniforms::volumeSlot)
layout(location = 12) flat out float outSlotX; // and its column's (FrameUniforms::volumeOrigin)
layout(location = 8) out vec4 outSubTex12;    // merged slices (SliceVertex::subTex12)
layout(location = 9) out vec2 outSubTex3;
layout(location = 10) flat out vec4 outSubSlab;
layout(location = 11) flat out vec4 outSubRay;

void main() {
    SliceVertex v = vertices[gl_VertexIndex];
    outTex = v.tex.xyz;
    outWorld = v.world.xyz;
    outFrameN = v.frameN.xyz;
    outFrameB = v.frameB.xyz;
    outSlab = vec4(normalize(v.slabNormal.xyz), v.world.w);
    outAlong = v.slabNormal.w;
    outSubTex12 = v.subTex12;
    outSubTex3 = v.subTex3.xy;
    outSubSlab = v.subSlab;
    outSubRay = v.subRay;
    outMaterial = fragmentWord(uint(v.tex.w), uint(v.frameN.w)); // shared/material_word.h
    // Looked up per vertex, not per fragment: flat varyings cost nothing to
    // interpolate, a uniform array indexed per lane is a gather.
    const uint texture = min(uint(v.frameB.w), uint(VKH_MAX_HAIR_TEXTURES - 1));
    outSlot = u.volumeSlot[texture];
    outSlotX = u.volumeOrigin[texture].x;
    gl_Position = u.viewProj * vec4(v.world.xyz, 1.0);
}
