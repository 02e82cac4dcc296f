// Descriptor bindings of every pass, named once: the GLSL declares
// `layout(set = 0, binding = VKH_RESOLVE_HEADS)`, the C++ layouts and writes
// (engine/hair/*_pass.cpp) use the same names. Each pass has one set (0).
#ifndef VKHAIR_BINDINGS_H
#define VKHAIR_BINDINGS_H

// slice.comp: the bare texture box's slices.
#define VKH_BOX_SLICE_FRAME 0    // uniform FrameUniforms
#define VKH_BOX_SLICE_VERTICES 1 // SliceVertex[] written
#define VKH_BOX_SLICE_INDIRECT 2 // VkDrawIndirectCommand written

// cluster_slice.comp: generalized-cylinder clusters' slices.
#define VKH_CLUSTER_SLICE_FRAME 0
#define VKH_CLUSTER_SLICE_RINGS 1     // ClusterRing[]
#define VKH_CLUSTER_SLICE_STRETCHES 2 // uvec4 per stretch: first ring, first slot, slices, pieces
#define VKH_CLUSTER_SLICE_VERTICES 3
#define VKH_CLUSTER_SLICE_INDIRECT 4

// hair_append.vert/.frag: slices rasterised into per-pixel lists (and the
// counting pre-pass, the same shaders).
#define VKH_APPEND_FRAME 0
#define VKH_APPEND_VOLUME 1      // sampler3D: the fuzzy-texture atlas
#define VKH_APPEND_HEADS 2       // uint64 per pixel: depth-tagged list head
#define VKH_APPEND_NODES 3       // uvec4 node pool
#define VKH_APPEND_COUNTERS 4    // VKH_COUNTER_*
#define VKH_APPEND_VERTICES 5    // SliceVertex[] (box or clusters)
#define VKH_APPEND_TILE_COUNTS 6 // nodes per VKH_COUNT_TILE² tile (counting pass)
#define VKH_APPEND_UNSORTED 7    // 1 per pixel whose list arrives out of depth order

// resolve.comp / resolve_sort.comp: lists sorted, shaded, composited.
#define VKH_RESOLVE_FRAME 0
#define VKH_RESOLVE_HEADS 1
#define VKH_RESOLVE_NODES 2
#define VKH_RESOLVE_COUNTERS 3
#define VKH_RESOLVE_OUTPUT 4 // rgba32f image written
#define VKH_RESOLVE_UNSORTED 5
#define VKH_RESOLVE_UNDER 6     // rgba16f image: meshes over the background
#define VKH_RESOLVE_SORT_LIST 7 // pixels queued for resolve_sort.comp
#define VKH_RESOLVE_SHADOW 8    // sampler3D: light through hair (ShadowVolume)

// accumulate.comp: progressive refinement, the frame averaged into the running image.
#define VKH_ACCUMULATE_FRAME 0   // rgba32f image read: this sample's frame
#define VKH_ACCUMULATE_RUNNING 1 // rgba32f image read and written: the mean so far

// mesh.vert/.frag: opaque meshes.
#define VKH_MESH_FRAME 0
#define VKH_MESH_TEXTURES 1 // sampler2D[VKH_MAX_MESH_TEXTURES] base colours
#define VKH_MESH_SHADOW 2   // sampler3D: light through hair

// baseline_fill.frag (benchmarks only, engine/bench/).
#define VKH_BASELINE_DENSITY 0 // sampler3D

// Specialization constants (all bool), named once like the bindings: the
// GLSL declares `layout(constant_id = VKH_APPEND_SPEC_STRANDS)`, the C++
// passes {VKH_APPEND_SPEC_STRANDS, true} to BoolSpecialization.
// hair_append.frag:
#define VKH_APPEND_SPEC_SUBGROUP_ATOMICS 0 // one counter atomic a subgroup (lavapipe)
#define VKH_APPEND_SPEC_COUNT_ONLY 1       // the counting pre-pass
#define VKH_APPEND_SPEC_COUNT_FRAGMENTS 2  // count every fragment exactly
#define VKH_APPEND_SPEC_STRANDS 3          // explicit strands (strand_append.vert)
#define VKH_APPEND_SPEC_MERGED 4           // merged cluster slices
// resolve.comp / resolve_sort.comp:
#define VKH_RESOLVE_SPEC_POINT_LIGHTS 0
#define VKH_RESOLVE_SPEC_SHADOWS 1

#endif
