#version 460
// Baseline for the benchmark: a textured, alpha-blended fragment (premultiplied).
#extension GL_GOOGLE_include_directive : require
#include "shared/bindings.h"
layout(set = 0, binding = VKH_BASELINE_DENSITY) uniform sampler3D densityTex;
layout(location = 0) in vec3 inTex;
layout(location = 0) out vec4 outColor;
void main() {
    float a = 0.02 + 0.1 * textureLod(densityTex, inTex, 0.0).r;
    outColor = vec4(vec3(0.8, 0.6, 0.4) * a, a);
}
