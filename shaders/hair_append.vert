#version 460
// Append pass, vertex stage: pulls slice vertices written by slice.comp.
#extension GL_GOOGLE_include_directive : require
#include "shared/shared_types.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms u; };
layout(set = 0, binding = 6, std430) readonly buffer Vertices { SliceVertex vertices[]; };
layout(location = 0) out vec3 outTex;
layout(location = 1) out vec3 outWorld;

void main() {
    SliceVertex v = vertices[gl_VertexIndex];
    outTex = v.tex.xyz;
    outWorld = v.world.xyz;
    gl_Position = u.viewProj * v.world;
}
