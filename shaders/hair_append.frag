#version 460
// Append pass, fragment stage: density is opacity; empty samples leave before
// any atomic; the rest push {tangent, alpha, depth} onto their pixel's linked
// list (heads: 64 bits a pixel in a storage buffer — cheaper than image
// atomics on CPU drivers). Shading waits for resolve, which only shades
// nodes that still show.
// Early depth tests reject hair behind meshes before anything runs.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_vote : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_EXT_control_flow_attributes : require
#include "shared/bindings.h"
#include "shared/shared_types.h"
#include "shared/node_packing.h"
#include "shared/cluster_fades.h"
#include "shared/cluster_mapping.h"

layout(early_fragment_tests) in;
// One counter atomic per subgroup instead of one per fragment. Only safe where
// helper lanes never take part in subgroup operations (their atomics have no
// effect, so an elected helper would lose the whole subgroup's nodes): the
// engine turns it on for lavapipe, whose uncovered lanes are inactive and which
// cannot query gl_HelperInvocation at all. Elsewhere per-fragment atomics are
// used, and helper lanes' atomics are simply ignored.
layout(constant_id = VKH_APPEND_SPEC_SUBGROUP_ATOMICS) const bool kSubgroupAtomics = false;
// Counting pre-pass: only count the nodes each screen tile would get, so the
// frame can be cut into buckets that fit the node pool before any is drawn.
layout(constant_id = VKH_APPEND_SPEC_COUNT_ONLY) const bool kCountOnly = false;
// Where the device has pipeline statistics, the engine counts rasterized
// fragments with a query: an atomic for every fragment, even once per
// subgroup, cost a third of this pass on lavapipe.
layout(constant_id = VKH_APPEND_SPEC_COUNT_FRAGMENTS) const bool kCountFragments = true;
// Explicit strands (strand_append.vert): no texture; the opacity is the
// strand's pixel coverage, the tangent its direction (inFrameN).
layout(constant_id = VKH_APPEND_SPEC_STRANDS) const bool kStrands = false;
// Merged slices (the clusters' draw, when the level of detail merges them):
// VKH_MAX_SLICE_MERGE samples a fragment; otherwise one (the box, shells,
// unmerged clusters), where more would only be fetched and masked off.
layout(constant_id = VKH_APPEND_SPEC_MERGED) const bool kMerged = false;

layout(set = 0, binding = VKH_APPEND_FRAME) uniform Frame { FrameUniforms u; };
// Tangent xyz (texture space) and density w of every fuzzy texture, in one
// atlas (u.volumeSlot): one fetch, whichever texture a slice uses. A trilinear
// fetch is most of a fragment's cost on CPU drivers, and a branch per texture
// would run every fetch there.
layout(set = 0, binding = VKH_APPEND_VOLUME) uniform sampler3D volumeTex;
layout(set = 0, binding = VKH_APPEND_HEADS, std430) coherent buffer Heads { uint64_t heads[]; };
layout(set = 0, binding = VKH_APPEND_NODES, std430) writeonly buffer Nodes { uvec4 nodes[]; };
layout(set = 0, binding = VKH_APPEND_COUNTERS, std430) coherent buffer Counters { uint counters[]; };
layout(set = 0, binding = VKH_APPEND_TILE_COUNTS, std430) coherent buffer TileCounts { uint tileCounts[]; };
layout(set = 0, binding = VKH_APPEND_UNSORTED, std430) writeonly buffer Unsorted { uint unsorted[]; };

layout(location = 0) in vec3 inTex;
layout(location = 1) in vec3 inWorld;
layout(location = 2) in vec3 inFrameN;
layout(location = 3) in vec3 inFrameB;
// The slice's slab: unit normal and thickness in cells, the same at every
// corner of a slice, so flat (not interpolated, not renormalized).
layout(location = 4) flat in vec4 inSlab;
layout(location = 5) in float inAlong;         // 1 + u along a cluster, 0 for the box
// The fragment word: material and ring word (shared/material_word.h).
layout(location = 6) flat in uint inMaterial;
layout(location = 7) flat in vec4 inSlot;     // u.volumeSlot of that texture
layout(location = 12) flat in float inSlotX;  // u.volumeOrigin[…].x: its column
// Merged slices (shared_types.h SliceVertex::subTex12): the other sub-slices'
// (s, t), their slabs in cells, and how many there are (0 or 1: one slice).
layout(location = 8) in vec4 inSubTex12;
layout(location = 9) in vec2 inSubTex3;
layout(location = 10) flat in vec4 inSubSlab;
layout(location = 11) flat in vec4 inSubRay; // where each crosses the ray (SliceVertex::subRay)

// Texture coordinate x in tiles: where it falls within its tile, every other
// tile backwards when `mirror` (`flipped` says so: its tangent component is
// then reflected), kept halfTexel inside the tile so that filtering never
// reaches the atlas neighbour.
float tiled(float x, bool mirror, float halfTexel, out bool flipped) {
    float tile = floor(x), within = x - tile;
    flipped = mirror && (int(tile) & 1) != 0;
    return clamp(flipped ? 1.0 - within : within, halfTexel, 1.0 - halfTexel);
}

// What the fragment found along its ray: opacity, tangent (texture space,
// scaled by coherence) and the depth its node sorts and is shadowed at.
struct Sample {
    vec4 texel;
    float alpha;
    float depth;
};

// Where this fragment reads its texture (texture space, before the atlas;
// a cluster's xy is still its unit-disk point, mapped per sample in
// sampleSlices): along a cluster the texture tiles, mirrored tiles keeping density
// continuous at every tile boundary (their tangents are then reflected:
// `mirrored`, `mirroredXY`). Tiles clamp to their texel centres (the
// neighbour in the atlas is the zero padding); the bare box keeps that
// border, so it fades out.
vec3 textureCoord(uint tiling, out bool mirrored, out bvec2 mirroredXY) {
    vec3 tc = inTex;
    mirrored = false;
    mirroredXY = bvec2(false);
    if (tiling == VKH_TILING_SHELL || tiling == VKH_TILING_FIN) {
        // Short hair: (s, t) tile across the head, mirrored like r along a
        // cluster; r runs once up the height.
        vec2 tileXY = floor(tc.xy), w = tc.xy - tileXY;
        mirroredXY = notEqual(ivec2(tileXY) & 1, ivec2(0));
        vec2 halfXY = 0.5 * u.volumeAtlas.xy / inSlot.xy;
        tc.xy = clamp(mix(w, 1.0 - w, mirroredXY), halfXY, 1.0 - halfXY);
        float halfZ = 0.5 * u.volumeAtlas.z / inSlot.w;
        tc.z = clamp(tc.z, halfZ, 1.0 - halfZ);
    } else if (tiling != VKH_TILING_ONCE) {
        float halfTexel = 0.5 * u.volumeAtlas.z / inSlot.w;
        tc.z = tiled(tc.z, tiling == VKH_TILING_MIRROR, halfTexel, mirrored);
    }
    return tc;
}

// The density scale and what does not change along the ray through this
// slice: the material's scale, and for short
// hair the tip fade and the shell/fin weights.
float densityScale(uint material, uint ring, vec3 ray) {
    float scale = u.materialColor[material].w;
    uint tiling = ringTiling(ring);
    if (tiling == VKH_TILING_SHELL || tiling == VKH_TILING_FIN) {
        // Tips fade over the top 15% of the height. Shells (along the head)
        // carry the optical depth where the head is seen face-on, fins
        // (standing on the cells' edges) where it is seen edge-on, each fin
        // family by how squarely the ray crosses it: weights that sum to 1,
        // so a ray integrates the density once whichever way it looks.
        scale *= 1.0 - smoothstep(0.85, 1.0, inAlong - 1.0);
        vec3 headN = normalize(cross(inFrameN, inFrameB));
        float wShells = smoothstep(0.15, 0.45, abs(dot(ray, headN)));
        if (tiling == VKH_TILING_SHELL) {
            scale *= wShells;
        } else {
            float ca = abs(dot(ray, inSlab.xyz)), cb = abs(dot(ray, cross(headN, inSlab.xyz)));
            scale *= (1.0 - wShells) * ca * ca / max(ca * ca + cb * cb, 1e-6);
        }
    }
    // Clusters fade at their ends column by column, in sampleSlices.
    return scale;
}

// The tangent a cluster's sample shades with, filtered towards the axis
// (texture +z, along the cluster) where the hair's directions disagree:
//  * within the texels a pixel's sample spans: tangents are stored scaled by
//    their coherence and trilinear filtering shortens those that diverge, so
//    the length a texel's tangent lacks (1 − |t|) is made up along the axis;
//    a coherent texel (|t| = 1) keeps its own direction. Noisy directions
//    had lit as speckles, not as a band along the hair.
//  * across a tile seam: a strand's slant across the cluster changes sign
//    there (mirrored tiles reflect it; repeated ones jump to another
//    strand), and a highlight switched on one side and off the other drew a
//    straight line across the hair; within VKH_SEAM_BAND of a seam the slant
//    is scaled down (`slantKept`), as strands through it run on average.
// Its length (the coherence, which widens the lobes) stays.
vec3 filteredTangent(vec3 t, float slantKept) {
    float c = length(t);
    float axis = t.z < 0.0 ? -1.0 : 1.0; // the texture's tangents are sign-free
    vec3 turned = vec3(t.xy * slantKept, t.z + axis * max(1.0 - c, 0.0));
    float len = length(turned);
    return len > 1e-6 ? turned * (c / len) : t;
}

// A cluster texel's tangent carried through the radial mapping at unit-disk
// point p (diskTangentAt), as the straight frame's coefficients that
// worldTangent turns to the world: the strands a texture holds run across
// the cluster as its exported strands do (texture y spans `across` tiles).
// Its length, the coherence, stays.
vec3 throughMapping(vec3 t, DiskPoint p, float across) {
    vec2 ab = diskTangentAt(p, vec2(t.x, t.y / across));
    vec3 mapped = vec3(ab.x, ab.y * across, t.z);
    float len = length(mapped);
    return len > 1e-12 ? mapped * (length(t) / len) : t;
}

// How much of a texel's slant is kept at texture z of its tile (0 to 1).
float slantAtSeam(float z) { return smoothstep(0.0, VKH_SEAM_BAND, min(z, 1.0 - z)); }

// Sub-slice j's (s, t) (a cluster's: its unit-disk point), slab thickness in
// cells, and where it crosses the ray (0 is the drawn slice; the others exist
// only when merged).
vec2 subTex(uint j) { return j == 0u ? inTex.xy : j == 1u ? inSubTex12.xy : j == 2u ? inSubTex12.zw : inSubTex3; }

// Samples the slice — or, merged (cluster_slice.comp), the sub-slices it
// stands for, where this pixel's ray crosses each, near to far — and
// composites them into one node: its opacity, its tangent as the samples'
// weighted by what each adds, and its depth in front of where its opacity
// lies (see the node's depth below).
Sample sampleSlices(uint ring, vec3 tc, bool mirrored, bvec2 mirroredXY, float scale, vec3 ray) {
    const bool shell = ringTiling(ring) == VKH_TILING_SHELL || ringTiling(ring) == VKH_TILING_FIN;
    const bool seamed = !shell && inAlong > 0.5 && ringTiling(ring) != VKH_TILING_ONCE;
    // Path length through a slab, in cells: a slab is so many cells thick
    // along its normal, and the ray crosses it obliquely.
    float cosRay = max(abs(dot(ray, inSlab.xyz)), 1e-3);
    const uint subs = clamp(uint(inSubSlab.w), 1u, VKH_MAX_SLICE_MERGE);
    // Tiles across a flattened cluster's wide axis (HairAttributes::
    // tilesAcross), mirrored like those along it; 1 leaves t as it is.
    const float across = float(ringTilesAcross(ring));
    const float halfY = 0.5 * u.volumeAtlas.y / inSlot.y;
    float trans = 1.0, raySum = 0.0, rayWeight = 0.0;
    vec3 tangentSum = vec3(0.0);
    Sample smp;
    smp.depth = gl_FragCoord.z;
    // Merged: always VKH_MAX_SLICE_MERGE samples, unrolled, with constant
    // indices; one past a lane's own `subs` has no slab, so it adds
    // nothing (lavapipe runs every lane to the longest trip count
    // anyway). Unmerged: one sample, no loop. The loop to `subs` it
    // replaces indexed the varyings dynamically and kept a loop mask:
    // fur's shells took 22-34% longer to append (docs/BENCHMARKS.md).
    [[unroll]] for (uint j = 0u; j < VKH_MAX_SLICE_MERGE; ++j) {
        if (j > 0u && !kMerged)
            break;
        // A cluster's slices carry unit-disk points, mapped here
        // (shared/cluster_mapping.h): the same texel at the same place in
        // the cluster from every side.
        const bool cluster = !shell && inAlong > 0.5;
        vec2 disk = j == 0u ? tc.xy : subTex(j);
        DiskPoint mapped = mapDisk(disk);
        vec2 st = cluster ? mapped.st : disk;
        float slab = j == 0u ? inSlab.w : j < subs ? inSubSlab[j - 1u] : 0.0;
        // Explicit LOD: 3D textures have one level and no derivatives are needed.
        bool flipY = false;
        vec2 fetch = vec2(st.x, across > 1.0 ? tiled(st.y * across, true, halfY, flipY) : st.y);
        vec4 t = textureLod(volumeTex,
                            vec3(vec2(inSlotX, 0.0) + fetch * inSlot.xy, inSlot.z + tc.z * inSlot.w),
                            0.0);
        if (flipY)
            t.y = -t.y;
        // A mirrored tile runs the texture's height backwards: its strands
        // are reflected, and walked from the root they go as -t's x and y
        // with t's z. Tangents point root to tip for the lobes model, whose
        // highlight bands lean tipwards or rootwards (negating z instead
        // drew the same line pointed tip to root: every mirrored tile's band
        // moved, and stopped at the tile's edge as a straight-edged patch).
        if (mirrored)
            t.xy = -t.xy;
        if (mirroredXY.x)
            t.x = -t.x;
        if (mirroredXY.y)
            t.y = -t.y;
        if (cluster) {
            t.xyz = filteredTangent(t.xyz, seamed ? slantAtSeam(tc.z) : 1.0);
            t.xyz = throughMapping(t.xyz, mapped, across);
        }
        float rho = t.w * scale;
        if (cluster) {
            // Clusters end in tips, not cut-offs, and grown ones
            // (HairAttributes::rootFade) fade in from their start on the
            // scalp; the volume has a fuzzy edge; each fade ragged, column
            // by column of the cross-section, as strands end one by one
            // (shared/cluster_fades.h). A merged sample whose ray misses the
            // contour (st off the square) finds none.
            vec2 edge = abs(st - 0.5) * 2.0;
            float along = inAlong - 1.0;
            // (Columns of the texture as fetched: tiles across mirror them too.)
            const uint column = fadeColumn(fetch.x, fetch.y);
            rho *= raggedFade(tipFade(along, ringTipFade(ring)), column, VKH_FADE_SALT_TIP) *
                   raggedFade(rootFadeAt(along, ringRootFade(ring)), column, VKH_FADE_SALT_ROOT) *
                   raggedFade(edgeFade(max(edge.x, edge.y)), column, VKH_FADE_SALT_EDGE);
            if (subs > 1u && max(edge.x, edge.y) > 1.0)
                rho = 0.0;
        }
        float a = 1.0 - exp(-rho * slab / cosRay);
        tangentSum += (trans * a) * t.xyz;
        raySum += (trans * trans * a) * inSubRay[j];
        rayWeight += trans * trans * a;
        trans *= 1.0 - a;
        if (j < subs)
            smp.texel = t;
    }
    smp.alpha = 1.0 - trans;
    if (subs > 1u && smp.alpha > 0.0) {
        smp.texel.xyz = tangentSum / smp.alpha;
        // The node lies where what it shows does: the samples' crossings
        // weighted by what each adds (trans·a) and once more by what lies in
        // front of it (trans). That depth orders it and places it in the
        // shadow grid, and light falls off into the hair as exp(−τ), which
        // is convex: the mean of the samples' light lies in front of their
        // mean crossing (weighted by trans·a alone, fig7_9 came out 0.009
        // darker in red than its strands at 512² from the front; 0.007 so).
        vec4 clip = u.viewProj * vec4(u.eye.xyz + (raySum / max(rayWeight, 1e-12)) * (inWorld - u.eye.xyz), 1.0);
        smp.depth = clamp(clip.z / clip.w, 0.0, 1.0);
    }
    return smp;
}

// Counts the fragment (kCountFragments), one atomic a subgroup where safe.
void countFragment() {
    if (kSubgroupAtomics) {
        uint frags = subgroupAdd(1u);
        if (subgroupElect())
            atomicAdd(counters[VKH_COUNTER_FRAGMENTS], frags);
    } else {
        atomicAdd(counters[VKH_COUNTER_FRAGMENTS], 1u);
    }
}

// The counting pre-pass: drawn at 1/VKH_COUNT_SCALE resolution, each
// fragment stands for VKH_COUNT_SCALE² pixels of the real frame's tile.
void countTileNode() {
    const uint lowTile = VKH_COUNT_TILE / VKH_COUNT_SCALE;
    uvec2 tile = uvec2(gl_FragCoord.xy) / lowTile;
    uint ti = tile.y * ((u.counts.z + VKH_COUNT_TILE - 1u) / VKH_COUNT_TILE) + tile.x;
    const uint weight = VKH_COUNT_SCALE * VKH_COUNT_SCALE;
    if (kSubgroupAtomics && subgroupAllEqual(ti)) {
        uint n = subgroupBallotBitCount(subgroupBallot(true));
        if (subgroupElect())
            atomicAdd(tileCounts[ti], n * weight);
    } else {
        atomicAdd(tileCounts[ti], weight);
    }
}

// Texture tangent to world through the slice's frame (SliceVertex::frameN:
// texture x, y, z along N, B and N × B, scaled as the texture is
// stretched): the box's axes, or a cluster's contour frame. Tangents are
// stored scaled by the texture's coherence, and filtering shortens
// diverging ones, so |texel| is that coherence (returned in w).
vec4 worldTangent(vec3 tt) {
    float coherence = min(length(tt), 1.0);
    vec3 t = tt.x * inFrameN + tt.y * inFrameB + tt.z * normalize(cross(inFrameN, inFrameB));
    float len2 = dot(t, t);
    t = len2 > 1e-24 ? t * inversesqrt(len2) : vec3(0.0, 1.0, 0.0);
    return vec4(t, coherence);
}

// Pushes {tangent, alpha | material, depth, next} onto this pixel's list.
void appendNode(vec4 tangent, float alpha, uint material, float depth) {
    uint index;
    if (kSubgroupAtomics) {
        uvec4 ballot = subgroupBallot(true);
        uint n = subgroupBallotBitCount(ballot);
        uint base = 0u;
        if (subgroupElect())
            base = atomicAdd(counters[VKH_COUNTER_NODES], n);
        base = subgroupBroadcastFirst(base);
        index = base + subgroupBallotExclusiveBitCount(ballot);
    } else {
        index = atomicAdd(counters[VKH_COUNTER_NODES], 1u);
    }
    if (index >= u.counts.y)
        return; // pool full: counted, so the frame is redone in buckets
    // The head holds {depth, index} in one 64-bit word, so swapping in the new
    // node also tells, race-free, whether it is strictly nearer than the node
    // it now points to. If not, the pixel is marked unsorted and resolve sorts
    // it; otherwise resolve may walk it front to back and stop when opaque.
    uint pixel = uint(gl_FragCoord.y) * u.counts.z + uint(gl_FragCoord.x);
    uint depthBits = floatBitsToUint(depth);
    uint64_t prev = atomicExchange(heads[pixel], (uint64_t(depthBits) << 32) | uint64_t(index));
    uint next = uint(prev & 0xffffffffUL);
    if (next != VKH_LIST_END && !(depthBits < uint(prev >> 32)))
        unsorted[pixel] = 1u;
    uint a16 = uint(round(clamp(alpha, 0.0, 1.0) * 65535.0)) | (material << 16);
    nodes[index] = uvec4(packTangent(tangent.xyz) | packCoherence(tangent.w), a16, depthBits, next);
}

void main() {
    const uint material = fragmentMaterial(inMaterial), ring = fragmentRing(inMaterial);
    Sample smp;
    if (kStrands) {
        // Explicit strands: along the frame's N (the strand), their coverage.
        smp = Sample(vec4(1.0, 0.0, 0.0, 1.0), inTex.x, gl_FragCoord.z);
    } else {
        bool mirrored;
        bvec2 mirroredXY;
        const vec3 tc = textureCoord(ringTiling(ring), mirrored, mirroredXY);
        const vec3 ray = normalize(inWorld - u.eye.xyz);
        smp = sampleSlices(ring, tc, mirrored, mirroredXY, densityScale(material, ring, ray), ray);
    }
    if (kCountFragments)
        countFragment();
    if (!(smp.alpha > u.volume.y))
        return;
    if (kCountOnly) {
        countTileNode();
        return;
    }
    appendNode(worldTangent(smp.texel.xyz), smp.alpha, material, smp.depth);
}
