#pragma once
// Accumulate pass (compute): progressive refinement. The frame the resolve
// pass wrote (one sample a pixel, at one place in the pixel) is averaged
// into a running image of the same size; sample k weighs 1/(k+1).
//
//   auto acc = AccumulatePass::create(device);
//   acc->writeDescriptors(writes, targets.output.view(), running.view());
//   acc->record(cmd, width, height, k);  // both images: GENERAL
#include "common/result.h"
#include "engine/vk/device.h"
#include "engine/vk/pipeline.h"

namespace vkh {

class AccumulatePass {
  public:
    static Result<AccumulatePass> create(Device& dev);
    void writeDescriptors(DescriptorWrites& w, VkImageView frame, VkImageView running) const;
    // Sample k (0 starts the running image again). Waits for the resolve
    // pass's writes; what follows reads the running image after its own barrier.
    void record(VkCommandBuffer cmd, uint32_t width, uint32_t height, uint32_t sample) const;

  private:
    UniqueShaderModule m_cs;
    DescriptorLayout m_setLayout;
    UniquePipelineLayout m_layout;
    UniquePipeline m_pipe;
    VkDescriptorSet m_set = VK_NULL_HANDLE;
};

} // namespace vkh
