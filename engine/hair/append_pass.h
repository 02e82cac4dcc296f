#pragma once
// Append pass (raster, thesis §6.1–6.2): the slices' fragments sample the
// fuzzy-texture atlas; density is opacity, empty samples leave first, and the
// rest go into per-pixel linked lists (atomic counter, a depth-tagged 64-bit
// head per pixel, one node pool) — unshaded: resolve shades only what shows.
// The same shaders at a quarter of the resolution are the counting pre-pass,
// which only counts the nodes each VKH_COUNT_TILE² tile will get.
//
//   auto append = AppendPass::create(device);
//   append->writeDescriptors(writes, inputs, box.vertices(), clusters.vertices(), shells);
//   append->record(cmd, AppendPass::Mode::kAppend, bucket, settings, targets, draws);
#include "common/result.h"
#include "engine/frame/render_settings.h"
#include "engine/hair/bucket_plan.h"
#include "engine/hair/frame_targets.h"
#include "engine/vk/pipeline.h"

namespace vkh {

class AppendPass {
  public:
    enum class Mode {
        kAppend,         // lists; fragments counted by a pipeline-statistics query
        kAppendCounting, // lists, and every fragment counted exactly (an atomic each)
        kCount,          // the counting pre-pass: tile counts only, no depth test
    };
    // What to draw: the box's slices and/or the clusters' (indirect draws).
    struct Draws {
        VkBuffer boxIndirect = VK_NULL_HANDLE;     // null: no box
        VkBuffer clusterIndirect = VK_NULL_HANDLE; // null: no clusters
        uint32_t shellVertices = 0;                // short hair's static shells and fins (0: none)
        uint32_t strandPoints = 0;                 // explicit strands' points (0: none)
        bool mergedClusters = false;               // the clusters' drawn slices stand for several
    };
    static Result<AppendPass> create(Device& dev);
    // Without pipeline statistics every frame counts fragments exactly.
    bool hasUncountedPipeline() const { return bool(m_pipes[kSlices].append); }
    // clusterVertices, shellVertices null: no clusters, no short hair.
    void writeDescriptors(DescriptorWrites& w, const FrameInputs& in, VkBuffer boxVertices,
                          VkBuffer clusterVertices, VkBuffer shellVertices,
                          VkBuffer strandPoints = VK_NULL_HANDLE) const;
    // Within `r`. kCount draws at 1/VKH_COUNT_SCALE of the resolution.
    void record(VkCommandBuffer cmd, Mode mode, PixelRect r, const RenderSettings& s,
                const FrameTargets& t, Draws draws) const;

  private:
    // The fragment shader specialized three ways: slices sampled once (the
    // box, short hair's shells, clusters when nothing is merged), merged
    // slices sampled VKH_MAX_SLICE_MERGE times, and explicit strands
    // (ribbons from strand_append.vert, no texture).
    enum Variant { kSlices, kMergedSlices, kStrands, kVariants };
    // Each variant's pipelines, one a Mode (kAppend: null without pipeline
    // statistics).
    struct Pipes {
        UniquePipeline append, appendCounting, count;
        VkPipeline of(Mode mode) const;
    };
    UniqueShaderModule m_vs, m_fs, m_strandVs;
    DescriptorLayout m_setLayout; // a set each: the box, clusters, shells, strands
    UniquePipelineLayout m_layout;
    Pipes m_pipes[kVariants];
    VkDescriptorSet m_boxSet = VK_NULL_HANDLE, m_clusterSet = VK_NULL_HANDLE,
                    m_shellSet = VK_NULL_HANDLE, m_strandSet = VK_NULL_HANDLE;
};

} // namespace vkh
