// Structs shared by C++ and GLSL, defined once. Included by shaders (GLSL 4.6
// with GL_GOOGLE_include_directive) and by engine/ C++ (with glm), where
// shaders/shared/gpu_types.h static_asserts every size and offset.
//
// Layout rules: only vec4, uvec4, mat4 and 4-byte scalars in groups of four, so
// std140 (uniform) and std430 (storage) agree with C++ without padding tricks.
#ifndef VKHAIR_SHARED_TYPES_H
#define VKHAIR_SHARED_TYPES_H

#include "material_word.h"

#ifdef __cplusplus
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
namespace vkh::gpu {
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using mat4 = glm::mat4;
using ivec4 = glm::ivec4;
using uint = uint32_t;
#endif

#define VKH_MAX_LIGHTS 4
#define VKH_MAX_MATERIALS 8
#define VKH_MAX_HAIR_TEXTURES 64 // fuzzy textures one frame can use (clusters pick one each)
#define VKH_SLICE_VERTICES 12    // a slice polygon has at most 6 corners: 4 triangles
#define VKH_LIST_END 0xffffffffu
#define VKH_EXACT_SORT_NODES 256 // lists up to this long are sorted exactly

// Counters written by the hair passes (a storage buffer of uints).
#define VKH_COUNTER_NODES 0     // nodes requested (may exceed the pool)
#define VKH_COUNTER_FRAGMENTS 1 // fragments rasterized by the append pass
#define VKH_COUNTER_MAX_LIST                                                                       \
    2 // longest per-pixel list seen by resolve (exact with full statistics)
#define VKH_COUNTER_RESOLVED 3      // nodes read by resolve
#define VKH_COUNTER_TAIL 4          // nodes beyond the exact-sort limit (approximated)
#define VKH_COUNTER_UNSORTED 5      // pixels whose lists resolve had to sort
#define VKH_COUNTER_REGION_PIXELS 6 // pixels where a hair-growing mesh region is the nearest mesh
#define VKH_COUNTER_REGION_BARE 7   // ...of those, covered by hair of opacity < 0.5
// VkDispatchIndirectCommand of the sorting resolve pass (x, y, z), 16-byte aligned.
#define VKH_COUNTER_SORT_DISPATCH 8
#define VKH_COUNTER_HAIR_PIXELS 11 // pixels (samples) whose list holds a node: hair covers them
#define VKH_COUNTER_COUNT 12
#define VKH_SORT_GROUP 64u // invocations a group in resolve_sort.comp
#define VKH_COUNT_TILE 32u // pixels per side of a tile in the counting pre-pass
#define VKH_COUNT_SCALE 4u // the counting pre-pass runs at 1/4 of the resolution

struct FrameUniforms {
    mat4 viewProj;
    mat4 invViewProj; // clip (Vulkan NDC, depth 0..1) to world
    mat4 texToWorld;  // fuzzy-texture cube [0,1]^3 to world
    mat4 worldToTex;
    vec4 eye;     // xyz world eye position, w = near plane distance
    vec4 forward; // xyz unit view direction, w = slice spacing (world, along forward)
    vec4 lightVec[VKH_MAX_LIGHTS];   // xyz: direction to light (w = 0) or position (w = 1)
    vec4 lightColor[VKH_MAX_LIGHTS]; // rgb intensity, w its highlights' scale (Light::specular)
    vec4 background;                 // premultiplied linear RGBA
    uvec4 counts;                    // x lights, y node capacity, z width, w height
    vec4 volume;   // x cell size (texture units, geometric mean), y alpha cut-off,
                   // z texture-to-world scale, w max slices
    vec4 boxRange; // x nearest, y farthest corner of the texture's box along forward
    uvec4 flags;   // x: VKH_FRAME_* bits
    vec4 materialColor[VKH_MAX_MATERIALS];   // rgb linear albedo, w = density scale
    vec4 materialShading[VKH_MAX_MATERIALS]; // x ambient, y Kd, z Ks, w Phong exponent p
    // x model (0 Kajiya–Kay, 1 R/TRT/TT lobes), y R shift α, z R width β (radians),
    // w TT strength (shared/kajiya_kay.h, hairResponse)
    vec4 materialLobes[VKH_MAX_MATERIALS];
    // The fuzzy textures share one 3D atlas, stacked in height in columns,
    // with a texel of zeros around each: texture i's (s, t, r) in [0, 1]³
    // samples the atlas at (volumeOrigin[i].x + s·x, t·y, z + r·w) of
    // volumeSlot[i]. Filled by the renderer.
    vec4 volumeSlot[VKH_MAX_HAIR_TEXTURES];
    vec4 volumeAtlas; // xyz 1 / atlas size in texels
    // Light through hair (engine/light/shadow_volume.h), when VKH_FRAME_SHADOWS:
    // world to the shadow grid's [0, 1]³, and the lights the grid's channels
    // x and y shadow (−1: none).
    mat4 worldToShadow;
    ivec4 shadowLights;
    // Explicit strands' level of detail (strand_append.vert): x the width, in
    // frame pixels, below which strands are drawn as a random subset widened
    // to keep their expected coverage; 0 draws every strand as it is.
    // y: the narrowest a strand is drawn, in frame pixels (1, or 1/n for one
    // sample of an n × n grid: SubPixel).
    vec4 strandLod;
    // x: where texture i's column starts in the atlas (its texel of zeros
    // excluded), in atlas texture coordinates: it samples (x + s·slot.x, …).
    vec4 volumeOrigin[VKH_MAX_HAIR_TEXTURES];
};

// FrameUniforms::flags.x
#define VKH_FRAME_NEAR_TO_FAR 1u // box slices drawn near to far (testing the sort)
#define VKH_FRAME_FULL_STATS 2u  // resolve walks whole lists for exact statistics
#define VKH_FRAME_SHADOWS 4u     // light through hair applied

// A list node (uvec4): x = world tangent as snorm 10:10:10 (2 bits spare),
// y = alpha as unorm16 | material index << 16, z = depth bits, w = next.
// Shading is deferred to resolve, which shades only nodes that still show.

// One slice-polygon vertex, written by slice.comp (the texture's box) or
// cluster_slice.comp (generalized cylinders), read by hair_append.vert.
struct SliceVertex {
    vec4 world; // xyz world position, w = the slab's thickness in cells
    // xyz texture coordinate, w = material index. A cluster's (cluster_slice.comp)
    // xy is its unit-disk cross-section point instead, which the fragment stage
    // maps to (s, t) (shared/cluster_mapping.h); the box's and short hair's is (s, t).
    vec4 tex;
    // The texture's frame: xyz of frameN and frameB are the world directions of
    // texture +x and +y, each as long as one texture unit along it spans in
    // the world relative to one along +z, whose direction is N × B. A texel's
    // tangent (x, y, z) points along x·N + y·B + z·normalize(N × B) in the
    // world: a texture stretched along a cluster keeps its strands' true
    // slant there (a wave of amplitude 0.08 in the unit cube tilts by 14° on
    // a 3 cm cluster tiled every 12 cm, not by 45°).
    vec4 frameN;     // xyz texture +x as above, w = ClusterRing::params.z
    vec4 frameB;     // xyz texture +y as above; w = texture index
    vec4 slabNormal; // xyz unit normal of the slab this slice stands for, w 1 + u along a
                     // cluster (arc-length fraction, for the fade at its tip), 0 for the box
    // Merged cluster slices (RenderSettings::clusterSliceMerge): one drawn slice
    // stands for up to VKH_MAX_SLICE_MERGE consecutive ones (sub-slices, near to
    // far), sampled along the eye ray. tex.xy is sub-slice 0's disk point where
    // the ray through this vertex crosses it; these are the others', and their slabs.
    vec4 subTex12; // disk points of sub-slices 1 and 2
    vec4 subTex3;  // xy disk point of sub-slice 3, zw unused
    vec4 subSlab;  // xyz slab thickness in cells of sub-slices 1..3 (0's is world.w),
                   // w sub-slices (0 or 1: an ordinary slice)
    vec4 subRay;   // where each sub-slice crosses the eye's ray through this vertex:
                   // eye + subRay[j]·(world − eye) (1 for the drawn slice)
};
#define VKH_MAX_SLICE_MERGE 4u

// One contour of a cluster, uploaded by the engine for cluster_slice.comp.
struct ClusterRing {
    vec4 origin;   // xyz trajectory point, w = texture r (arc length / repeat length)
    vec4 normal;   // xyz contour axis of texture +x (twist applied), w = radius
    vec4 binormal; // xyz contour axis of texture +y, w = aspect (binormal / normal radius)
    vec4 params;   // x material index, y texture resolution across (nx),
                   // z the ring word (shared/material_word.h: tiling, tiles
                   // across, root fade),
                   // w texture index
    vec4 shape;    // x bend: curvature of the wide axis towards −normal (ClusterShape::bend),
                   // y u: arc-length fraction along the cluster, z the world length one
                   // texture unit spans along the axis (the repeat length, or the
                   // cluster's length when the texture runs once)
};

#define VKH_MAX_MESH_TEXTURES 8

// A mesh vertex (world space), for the mesh pass.
struct MeshVertex {
    vec4 position; // xyz, w = texture u
    vec4 normal;   // xyz unit normal, w = texture v
};

struct MeshPush {
    vec4 baseColor; // linear RGBA factor
    uvec4 texture;  // x: base-colour texture slot (0: none; slot 0 is a white texel),
                    // y: 1 = hair grows from this mesh (marked in the mesh image, see
                    //    VKH_REGION_ALPHA)
};

// The mesh pass writes this alpha (instead of 1) where a hair-growing region
// is the nearest mesh; resolve counts those pixels for the coverage report and
// composites them as opaque.
#define VKH_REGION_ALPHA 2.0

// Contour points of a cross-section disk (cluster_lod.h, kDiskSegments).
#define VKH_DISK_SEGMENTS 16u

struct ClusterSlicePush {
    uvec4 counts; // x stretches, y slices in all, z 1 = near to far (testing)
};

// Progressive refinement (accumulate.comp): x width, y height, z the
// sample's index k (the running image becomes the mean of samples 0 … k).
struct AccumulatePush {
    uvec4 counts;
};

// Region of the frame a bucket covers, in pixels: [x0, x1) × [y0, y1).
struct BucketRect {
    uvec4 rect;
};

#ifdef __cplusplus
} // namespace vkh::gpu
#endif

#endif
