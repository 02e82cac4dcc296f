// Packing of per-pixel list nodes (see shared_types.h), GLSL only.
#ifndef VKHAIR_NODE_PACKING_H
#define VKHAIR_NODE_PACKING_H

uint packTangent(vec3 t) {
    ivec3 q = ivec3(round(clamp(t, -1.0, 1.0) * 511.0));
    uvec3 u = uvec3(q) & 1023u;
    return u.x | (u.y << 10) | (u.z << 20);
}

// The two spare bits: the tangent's coherence, 0..3 (0 spread, 3 parallel).
uint packCoherence(float c) {
    return uint(round(clamp(c, 0.0, 1.0) * 3.0)) << 30;
}
float unpackCoherence(uint p) {
    return float(p >> 30) / 3.0;
}

vec3 unpackTangent(uint p) {
    // Sign-extend each 10-bit field.
    ivec3 q = ivec3(int(p << 22) >> 22, int(p << 12) >> 22, int(p << 2) >> 22);
    return vec3(q) / 511.0;
}

#endif
