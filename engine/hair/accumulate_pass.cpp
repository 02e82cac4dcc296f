#include "engine/hair/accumulate_pass.h"

#include "engine/vk/gpu_resources.h"
#include "shared/bindings.h"
#include "shared/gpu_types.h"

namespace vkh {

Result<AccumulatePass> AccumulatePass::create(Device& device) {
    VkDevice dev = device.device();
    AccumulatePass p;
    auto cs = loadShader(dev, "accumulate.comp");
    if (!cs)
        return cs.error();
    p.m_cs = std::move(*cs);
    const auto c = VK_SHADER_STAGE_COMPUTE_BIT;
    const auto si = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    p.m_setLayout = DescriptorLayout::create(
        dev, {{VKH_ACCUMULATE_FRAME, si, c}, {VKH_ACCUMULATE_RUNNING, si, c}});
    p.m_set = p.m_setLayout.allocate();
    p.m_layout = makePipelineLayout(dev, p.m_setLayout.get(), sizeof(gpu::AccumulatePush));
    p.m_pipe = makeCompute(dev, p.m_layout.get(), p.m_cs.get());
    return p;
}

void AccumulatePass::writeDescriptors(DescriptorWrites& w, VkImageView frame,
                                      VkImageView running) const {
    const auto si = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    w.image(m_set, VKH_ACCUMULATE_FRAME, si, frame, VK_IMAGE_LAYOUT_GENERAL);
    w.image(m_set, VKH_ACCUMULATE_RUNNING, si, running, VK_IMAGE_LAYOUT_GENERAL);
}

void AccumulatePass::record(VkCommandBuffer cmd, uint32_t width, uint32_t height,
                            uint32_t sample) const {
    // The resolve (and sort) dispatches wrote the frame.
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                  VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m_pipe.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m_layout.get(), 0, 1, &m_set, 0,
                            nullptr);
    const gpu::AccumulatePush push{glm::uvec4(width, height, sample, 0u)};
    vkCmdPushConstants(cmd, m_layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(cmd, (width + 7) / 8, (height + 7) / 8, 1);
}

} // namespace vkh
