#include "engine/hair/resolve_pass.h"

#include "shared/bindings.h"
#include "shared/gpu_types.h"

namespace vkh {

Result<ResolvePass> ResolvePass::create(Device& device) {
    VkDevice dev = device.device();
    ResolvePass p;
    auto cs = loadShader(dev, "resolve.comp");
    if (!cs)
        return cs.error();
    auto sortCs = loadShader(dev, "resolve_sort.comp");
    if (!sortCs)
        return sortCs.error();
    p.m_cs = std::move(*cs), p.m_sortCs = std::move(*sortCs);
    const auto c = VK_SHADER_STAGE_COMPUTE_BIT;
    const auto sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, si = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    p.m_setLayout = DescriptorLayout::create(
        dev, {{VKH_RESOLVE_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, c},
              {VKH_RESOLVE_HEADS, sb, c},
              {VKH_RESOLVE_NODES, sb, c},
              {VKH_RESOLVE_COUNTERS, sb, c},
              {VKH_RESOLVE_OUTPUT, si, c},
              {VKH_RESOLVE_UNSORTED, sb, c},
              {VKH_RESOLVE_UNDER, si, c},
              {VKH_RESOLVE_SORT_LIST, sb, c},
              {VKH_RESOLVE_SHADOW, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, c}});
    p.m_set = p.m_setLayout.allocate();
    p.m_layout = makePipelineLayout(dev, p.m_setLayout.get(), sizeof(gpu::BucketRect));
    for (int point = 0; point < 2; ++point)
        for (int shadows = 0; shadows < 2; ++shadows) {
            BoolSpecialization spec{{VKH_RESOLVE_SPEC_POINT_LIGHTS, point != 0},
                                    {VKH_RESOLVE_SPEC_SHADOWS, shadows != 0}};
            p.m_pipe[point][shadows] =
                makeCompute(dev, p.m_layout.get(), p.m_cs.get(), spec.info());
            p.m_sortPipe[point][shadows] =
                makeCompute(dev, p.m_layout.get(), p.m_sortCs.get(), spec.info());
        }
    return p;
}

void ResolvePass::writeDescriptors(DescriptorWrites& w, const FrameInputs& in) const {
    // Every binding written: lavapipe crashes on an unwritten sampler visible to compute.
    const auto sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, si = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    w.buffer(m_set, VKH_RESOLVE_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.frameUniforms);
    w.buffer(m_set, VKH_RESOLVE_HEADS, sb, in.targets->heads.get());
    w.buffer(m_set, VKH_RESOLVE_NODES, sb, in.nodes);
    w.buffer(m_set, VKH_RESOLVE_COUNTERS, sb, in.counters);
    w.image(m_set, VKH_RESOLVE_OUTPUT, si, in.targets->output.view(), VK_IMAGE_LAYOUT_GENERAL);
    w.buffer(m_set, VKH_RESOLVE_UNSORTED, sb, in.targets->unsorted.get());
    w.image(m_set, VKH_RESOLVE_UNDER, si, in.targets->under.view(), VK_IMAGE_LAYOUT_GENERAL);
    w.buffer(m_set, VKH_RESOLVE_SORT_LIST, sb, in.targets->sortList.get());
    w.image(m_set, VKH_RESOLVE_SHADOW, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, in.shadow,
            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, in.shadowSampler);
}

void ResolvePass::record(VkCommandBuffer cmd, PixelRect r, bool pointLights, bool shadows,
                         VkBuffer counters) const {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m_pipe[pointLights][shadows].get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m_layout.get(), 0, 1, &m_set, 0,
                            nullptr);
    gpu::BucketRect br{glm::uvec4(r.x0, r.y0, r.x1, r.y1)};
    vkCmdPushConstants(cmd, m_layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof br, &br);
    vkCmdDispatch(cmd, (r.x1 - r.x0 + 7) / 8, (r.y1 - r.y0 + 7) / 8, 1);
    // Then the pixels it queued for sorting, as many groups as it asked for.
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                  VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT |
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m_sortPipe[pointLights][shadows].get());
    vkCmdDispatchIndirect(cmd, counters, VKH_COUNTER_SORT_DISPATCH * 4);
}

} // namespace vkh
