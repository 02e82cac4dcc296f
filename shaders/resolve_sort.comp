#version 460
// Resolve pass, second half: the pixels resolve.comp queued because their
// lists were not in near-to-far order. Each list is sorted by depth and
// blended front to back over the mesh image.
// - Lists of up to VKH_EXACT_SORT_NODES nodes are sorted exactly (insertion
//   sort in place, nearest first). Longer lists keep the nodes up to the
//   largest depth that leaves at most VKH_EXACT_SORT_NODES of them (found by
//   bisection) and sort those; the rest (the tail) are blended behind them as
//   one layer of their average colour and combined opacity (documented
//   approximation; counted in VKH_COUNTER_TAIL).
// - Ties in depth are broken on the node's other bits, so the order — and the
//   image — does not depend on the order in which fragments reached the list.
#include "resolve_common.glsl"

layout(local_size_x = VKH_SORT_GROUP) in;

// Node order on {depth, index} entries: by depth, and on a tie by the nodes'
// other bits (fetched: ties are rare), never by the index, which depends on
// arrival order.
bool fartherEntry(uvec2 a, uvec2 b) {
    if (a.x != b.x)
        return a.x > b.x;
    return farther(nodes[a.y], nodes[b.y]);
}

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

    // Entries are {depth bits, node index}: half the private memory of whole
    // nodes, which matters on CPU drivers (each lane's array lives in memory).
    uvec2 sorted[VKH_EXACT_SORT_NODES];
    uint n = 0u, total = 0u;
    vec4 tailSum = vec4(0.0);
    vec4 acc = vec4(0.0);
    const uint head = uint(heads[pixel] & 0xffffffffUL);
    // Copied in arrival order (lists up to the limit: nearly all of them).
    for (uint at = head; at != VKH_LIST_END && at < cap; ++total) {
        uvec4 node = nodes[at];
        if (total < uint(VKH_EXACT_SORT_NODES))
            sorted[total] = uvec2(node.z, at);
        at = node.w;
    }
    n = min(total, uint(VKH_EXACT_SORT_NODES));
    if (total > uint(VKH_EXACT_SORT_NODES)) {
        // Long lists (rare): the largest depth T with at most
        // VKH_EXACT_SORT_NODES nodes at or before it, by bisection on the
        // depth bits (non-negative floats order like their bits); those nodes
        // are kept and sorted, the rest is the tail. Chosen by depth alone,
        // so the split does not depend on arrival order.
        uint lo = 0u, hi = 0xffffffffu; // count(≤ lo) ≤ limit < count(≤ hi) once narrowed
        uint below = 0u;
        for (uint at = head; at != VKH_LIST_END && at < cap; at = nodes[at].w)
            below += nodes[at].z == 0u ? 1u : 0u;
        if (below > uint(VKH_EXACT_SORT_NODES))
            hi = 0u; // everything at depth 0: nothing fits; all tail
        while (hi - lo > 1u) {
            uint mid = lo + (hi - lo) / 2u, count = 0u;
            for (uint at = head; at != VKH_LIST_END && at < cap;) {
                uvec4 node = nodes[at];
                at = node.w;
                count += node.z <= mid ? 1u : 0u;
            }
            if (count <= uint(VKH_EXACT_SORT_NODES))
                lo = mid;
            else
                hi = mid;
        }
        n = 0u;
        for (uint at = head; at != VKH_LIST_END && at < cap;) {
            uvec4 node = nodes[at];
            if (hi != 0u && node.z <= lo)
                sorted[n++] = uvec2(node.z, at);
            else
                tailSum += shade(node, ndc, e);
            at = node.w;
        }
    }
    // Sorted in place nearest first. Lists arrive mostly near to far (out of
    // order only where clusters interleave), so insertion sort moves few
    // entries.
    for (uint k = 1u; k < n; ++k) {
        uvec2 entry = sorted[k];
        uint j = k;
        while (j > 0u && fartherEntry(sorted[j - 1u], entry)) {
            sorted[j] = sorted[j - 1u];
            --j;
        }
        sorted[j] = entry;
    }
    for (uint k = 0u; k < n && acc.a < 0.999; ++k)
        acc += (1.0 - acc.a) * shade(nodes[sorted[k].y], ndc, e);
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
    acc += (1.0 - acc.a) * underHair(p, acc.a);
    imageStore(outImage, ivec2(p), acc);
    if (total > 0u) {
        atomicAdd(counters[VKH_COUNTER_HAIR_PIXELS], 1u);
        atomicMax(counters[VKH_COUNTER_MAX_LIST], total);
        atomicAdd(counters[VKH_COUNTER_RESOLVED], total);
    }
}
