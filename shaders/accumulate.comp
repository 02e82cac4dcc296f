#version 460
// Progressive refinement: the frame just resolved (one sample a pixel, at
// its sample's place in the pixel: SubPixel) averaged into the running
// image. Sample k weighs 1/(k+1), so after n² samples the running image is
// their mean: the n× supersampled frame box-filtered down
// (HairRenderer::renderProgressive).
#extension GL_GOOGLE_include_directive : require

#include "shared/bindings.h"
#include "shared/shared_types.h"

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = VKH_ACCUMULATE_FRAME, rgba32f) uniform readonly image2D frame;
layout(set = 0, binding = VKH_ACCUMULATE_RUNNING, rgba32f) uniform image2D running;
layout(push_constant) uniform Push {
    AccumulatePush push;
};

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= int(push.counts.x) || p.y >= int(push.counts.y))
        return;
    vec4 sampled = imageLoad(frame, p);
    uint k = push.counts.z;
    // The first sample replaces whatever was there (the image starts
    // undefined: no mix with it, which would keep a NaN).
    if (k == 0u) {
        imageStore(running, p, sampled);
        return;
    }
    vec4 before = imageLoad(running, p);
    imageStore(running, p, before + (sampled - before) / float(k + 1u));
}
