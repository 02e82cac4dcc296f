#pragma once
// Resolve pass (compute): each pixel's list walked, shaded (shared/kajiya_kay.h,
// with light through hair) and blended front to back over the mesh image;
// lists that arrived in depth order take the fast path (resolve.comp), the
// rest are queued and sorted by a second dispatch sized on the GPU
// (resolve_sort.comp, stable tie-break on colour).
//
//   auto resolve = ResolvePass::create(device);
//   resolve->writeDescriptors(writes, inputs);
//   resolve->record(cmd, bucket, pointLights, shadows, counters);  // output: GENERAL
#include "common/result.h"
#include "engine/hair/bucket_plan.h"
#include "engine/hair/frame_targets.h"
#include "engine/vk/pipeline.h"

namespace vkh {

class ResolvePass {
  public:
    static Result<ResolvePass> create(Device& dev);
    void writeDescriptors(DescriptorWrites& w, const FrameInputs& in) const;
    // `counters` holds the sorting dispatch's size (VKH_COUNTER_SORT_DISPATCH).
    void record(VkCommandBuffer cmd, PixelRect r, bool pointLights, bool shadows,
                VkBuffer counters) const;

  private:
    UniqueShaderModule m_cs, m_sortCs;
    DescriptorLayout m_setLayout;
    UniquePipelineLayout m_layout;
    // [point lights][shadows]: CPU drivers run both sides of a branch, so code
    // for lights or shadows the frame does not have is not free.
    UniquePipeline m_pipe[2][2], m_sortPipe[2][2];
    VkDescriptorSet m_set = VK_NULL_HANDLE;
};

} // namespace vkh
