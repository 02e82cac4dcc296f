#version 460
// Mesh pass (thesis §6.1.2): glTF meshes, already in world space.
#extension GL_GOOGLE_include_directive : require
#include "shared/bindings.h"
#include "shared/shared_types.h"

layout(set = 0, binding = VKH_MESH_FRAME) uniform Frame { FrameUniforms u; };
// Vertex attributes rather than pulling from a buffer: lavapipe fetches them
// through its fixed vertex path, measurably faster for a 50 k-triangle head.
layout(location = 0) in vec4 inPosition; // MeshVertex.position
layout(location = 1) in vec4 inNormal;   // MeshVertex.normal
layout(location = 0) out vec3 outNormal;
layout(location = 1) out vec3 outWorld;
layout(location = 2) out vec2 outUv;

void main() {
    outNormal = inNormal.xyz;
    outWorld = inPosition.xyz;
    outUv = vec2(inPosition.w, inNormal.w);
    gl_Position = u.viewProj * vec4(inPosition.xyz, 1.0);
}
