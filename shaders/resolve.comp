#version 460
// Resolve pass, first half: blends each pixel's nodes front to back, shaded
// with Kajiya–Kay, over what the mesh pass drew (meshes over the background):
// the compositor of thesis §6.1.3.
// Lists usually arrive nearest first (the head is the last fragment drawn,
// slices are drawn far to near, and drivers such as lavapipe keep primitive
// order on each pixel). The append pass checks that order exactly as it
// builds the list (see hair_append.frag). A list it found in strict
// near-to-far order is walked here, shading only until the pixel is 99.9%
// opaque (what lies behind changes no 8-bit value), and not walked further
// unless full list statistics are asked for. Any other pixel is queued for
// resolve_sort.comp, dispatched indirectly right after.
//
// The sorting path lives in its own pipeline on purpose: its 256-node private
// array, merely present in this shader, made every invocation ~20× slower on
// lavapipe (40 ms of fixed cost at 512², measured), sorted lists or not.
#include "resolve_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

void main() {
    uvec2 p = bucket.rect.xy + gl_GlobalInvocationID.xy;
    if (p.x >= bucket.rect.z || p.y >= bucket.rect.w)
        return;
    uint pixel = p.y * u.counts.z + p.x;
    if (unsorted[pixel] != 0u) {
        uint slot = atomicAdd(counters[VKH_COUNTER_UNSORTED], 1u);
        sortList[slot] = p.x | (p.y << 16);
        // The indirect dispatch covers every queued pixel: ⌈count / group⌉.
        if (slot % VKH_SORT_GROUP == 0u) {
            atomicMax(counters[VKH_COUNTER_SORT_DISPATCH], slot / VKH_SORT_GROUP + 1u);
            counters[VKH_COUNTER_SORT_DISPATCH + 1] = 1u;
            counters[VKH_COUNTER_SORT_DISPATCH + 2] = 1u;
        }
        return;
    }
    vec3 ndc = pixelNdc(p);
    vec3 e = pixelEye(ndc);
    const bool fullStats = (u.flags.x & VKH_FRAME_FULL_STATS) != 0u;
    uint cap = u.counts.y;
    vec4 front = vec4(0.0);
    uint count = 0u;
    for (uint at = uint(heads[pixel] & 0xffffffffUL); at != VKH_LIST_END && at < cap;) {
        if (front.a >= 0.999 && !fullStats)
            break;
        uvec4 node = nodes[at];
        at = node.w;
        if (front.a < 0.999)
            front += (1.0 - front.a) * shade(node, ndc, e);
        ++count;
    }
    imageStore(outImage, ivec2(p), front + (1.0 - front.a) * underHair(p, front.a));
    if (count > 0u) {
        atomicAdd(counters[VKH_COUNTER_HAIR_PIXELS], 1u);
        atomicMax(counters[VKH_COUNTER_MAX_LIST], count);
        atomicAdd(counters[VKH_COUNTER_RESOLVED], count);
    }
}
