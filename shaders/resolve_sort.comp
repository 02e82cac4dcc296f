#version 460
// Resolve pass, second half: the pixels resolve.comp queued because their
// lists were not in near-to-far order. Each list is sorted by depth and
// blended front to back over the mesh image.
// - Lists of up to VKH_EXACT_SORT_NODES nodes are sorted exactly (insertion
//   into an array kept in descending depth); beyond that the nearest
//   VKH_EXACT_SORT_NODES stay sorted and the rest (the tail) are blended
//   behind them as one layer of their average colour and combined opacity
//   (documented approximation; counted in VKH_COUNTER_TAIL).
// - Ties in depth are broken on the node's other bits, so the order — and the
//   image — does not depend on the order in which fragments reached the list.
#include "resolve_common.glsl"

layout(local_size_x = VKH_SORT_GROUP) in;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= counters[VKH_COUNTER_UNSORTED])
        return;
    uint packed = sortList[i];
    uvec2 p = uvec2(packed & 0xffffu, packed >> 16);
    uint pixel = p.y * u.counts.z + p.x;
    vec3 ndc = pixelNdc(p);
    vec3 e = pixelEye(ndc);
    uint cap = u.counts.y;

    uvec4 sorted[VKH_EXACT_SORT_NODES]; // descending depth: nearest last
    uint n = 0u, total = 0u;
    vec4 tailSum = vec4(0.0);
    uint idx = uint(heads[pixel] & 0xffffffffUL);
    while (idx != VKH_LIST_END && idx < cap) {
        uvec4 node = nodes[idx];
        idx = node.w;
        ++total;
        if (n == uint(VKH_EXACT_SORT_NODES)) {
            // Full: the farthest kept node is sorted[0].
            if (farther(node, sorted[0])) {
                tailSum += shade(node, ndc, e);
                continue;
            }
            tailSum += shade(sorted[0], ndc, e);
            for (uint k = 1u; k < n; ++k)
                sorted[k - 1u] = sorted[k];
            --n;
        }
        uint j = n;
        while (j > 0u && farther(node, sorted[j - 1u])) {
            sorted[j] = sorted[j - 1u];
            --j;
        }
        sorted[j] = node;
        ++n;
    }
    vec4 acc = vec4(0.0);
    for (uint i = n; i > 0u && acc.a < 0.999; --i)
        acc += (1.0 - acc.a) * shade(sorted[i - 1u], ndc, e);
    if (total > n && acc.a < 0.999) {
        // The tail as one layer: its average colour at its combined opacity.
        uint m = total - n;
        vec4 avg = tailSum / float(m);
        float a = 1.0 - pow(max(1.0 - avg.a, 0.0), float(m));
        vec3 rgb = avg.a > 0.0 ? avg.rgb / avg.a * a : vec3(0.0);
        acc += (1.0 - acc.a) * vec4(rgb, a);
    }
    if (total > n)
        atomicAdd(counters[VKH_COUNTER_TAIL], total - n);
    acc += (1.0 - acc.a) * imageLoad(under, ivec2(p));
    imageStore(outImage, ivec2(p), acc);
    if (total > 0u) {
        atomicMax(counters[VKH_COUNTER_MAX_LIST], total);
        atomicAdd(counters[VKH_COUNTER_RESOLVED], total);
    }
}
