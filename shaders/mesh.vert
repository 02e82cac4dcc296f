#version 460
// Mesh pass (thesis §6.1.2): glTF meshes, already in world space.
#extension GL_GOOGLE_include_directive : require
#include "shared/shared_types.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms u; };
layout(set = 0, binding = 1, std430) readonly buffer Vertices { MeshVertex vertices[]; };
layout(location = 0) out vec3 outNormal;
layout(location = 1) out vec3 outWorld;
layout(location = 2) out vec2 outUv;

void main() {
    MeshVertex v = vertices[gl_VertexIndex];
    outNormal = v.normal.xyz;
    outWorld = v.position.xyz;
    outUv = vec2(v.position.w, v.normal.w);
    gl_Position = u.viewProj * vec4(v.position.xyz, 1.0);
}
