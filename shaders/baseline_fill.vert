#version 460
// Baseline for the benchmark: full-screen quads, one per instance.
layout(location = 0) out vec3 outTex;
void main() {
    vec2 q = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    outTex = vec3(q * 0.5, fract(float(gl_InstanceIndex) * 0.37));
    gl_Position = vec4(q * 2.0 - 1.0, 0.5, 1.0);
}
