#include "engine/bench/baseline_fill.h"

#include "engine/vk/vk_check.h"
#include "shared/bindings.h"

#include <algorithm>

namespace vkh {

Result<std::unique_ptr<BaselineFill>> BaselineFill::create(Device& device,
                                                           const texelgen::FuzzyTexture& tex) {
    VkDevice dev = device.device();
    std::unique_ptr<BaselineFill> f(new BaselineFill(device));
    auto vs = loadShader(dev, "baseline_fill.vert");
    if (!vs)
        return vs.error();
    auto fs = loadShader(dev, "baseline_fill.frag");
    if (!fs)
        return fs.error();
    f->m_vs = std::move(*vs), f->m_fs = std::move(*fs);
    f->m_setLayout = DescriptorLayout::create(
        dev, {{VKH_BASELINE_DENSITY, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
               VK_SHADER_STAGE_FRAGMENT_BIT}});
    f->m_set = f->m_setLayout.allocate();
    f->m_layout = makePipelineLayout(dev, f->m_setLayout.get(), 0);
    GraphicsDesc d;
    d.vert = f->m_vs.get(), d.frag = f->m_fs.get(), d.layout = f->m_layout.get();
    d.colorFormat = VK_FORMAT_R8G8B8A8_UNORM;
    d.blendPremultiplied = true;
    f->m_pipe = makeGraphics(dev, d);
    f->m_sampler = makeLinearSampler(dev, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER);
    f->m_density =
        Image::create(device, VK_IMAGE_TYPE_3D, {tex.nx, tex.ny, tex.nz}, VK_FORMAT_R16_SFLOAT,
                      VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    uploadImage(device, f->m_density, tex.density.data(), tex.density.size() * 2);
    DescriptorWrites w;
    w.image(f->m_set, VKH_BASELINE_DENSITY, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
            f->m_density.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, f->m_sampler.get());
    w.submit(dev);
    return f;
}

BaselineFill::Measure BaselineFill::run(uint32_t width, uint32_t height, uint64_t fragments) {
    if (!m_target.get() || m_target.extent().width != width || m_target.extent().height != height)
        m_target = Image::create(m_dev, VK_IMAGE_TYPE_2D, {width, height, 1},
                                 VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
    const uint64_t perQuad = uint64_t(width) * height;
    const uint32_t quads = uint32_t(std::max<uint64_t>(1, (fragments + perQuad / 2) / perQuad));
    VkCommandBuffer cmd = m_dev.beginCommands();
    m_timer.clear();
    transitionImage(cmd, m_target.get(), VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    m_timer.begin(cmd);
    VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    ca.imageView = m_target.view();
    ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {width, height}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &ca;
    vkCmdBeginRendering(cmd, &ri);
    VkViewport vp{0, 0, float(width), float(height), 0, 1};
    VkRect2D sc{{0, 0}, {width, height}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &sc);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_pipe.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_layout.get(), 0, 1, &m_set, 0,
                            nullptr);
    vkCmdDraw(cmd, 3, quads, 0, 0); // one covering triangle per "quad"
    vkCmdEndRendering(cmd);
    m_timer.stamp(cmd, "fill");
    m_dev.submitAndWait(cmd);
    m_timer.collect();
    return {m_timer.ms("fill"), perQuad * quads};
}

} // namespace vkh
