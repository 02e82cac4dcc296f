#include "engine/hair/mesh_pass.h"

#include "common/check.h"
#include "engine/vk/vk_check.h"
#include "shared/bindings.h"
#include "shared/gpu_types.h"

#include <cstring>

namespace vkh {

Result<MeshPass> MeshPass::create(Device& device) {
    VkDevice dev = device.device();
    MeshPass p;
    auto vs = loadShader(dev, "mesh.vert");
    if (!vs)
        return vs.error();
    auto fs = loadShader(dev, "mesh.frag");
    if (!fs)
        return fs.error();
    p.m_vs = std::move(*vs), p.m_fs = std::move(*fs);
    const auto frag = VK_SHADER_STAGE_FRAGMENT_BIT;
    const auto sampled = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    p.m_setLayout = DescriptorLayout::create(
        dev,
        {{VKH_MESH_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_VERTEX_BIT | frag},
         {VKH_MESH_TEXTURES, sampled, frag, VKH_MAX_MESH_TEXTURES},
         {VKH_MESH_SHADOW, sampled, frag}});
    p.m_set = p.m_setLayout.allocate();
    // The mesh colour and texture slot are fragment push constants.
    p.m_layout = makePipelineLayout(dev, p.m_setLayout.get(), sizeof(gpu::MeshPush), frag);
    GraphicsDesc d;
    d.vert = p.m_vs.get(), d.frag = p.m_fs.get(), d.layout = p.m_layout.get();
    d.colorFormat = kUnderFormat, d.depthFormat = kDepthFormat;
    d.depthWrite = true, d.meshVertices = true;
    p.m_pipe = makeGraphics(dev, d);
    p.m_sampler = makeLinearSampler(dev, VK_SAMPLER_ADDRESS_MODE_REPEAT);
    p.setMeshes(device, {}, {});
    return p;
}

std::vector<MeshLodChain> meshLods(const std::vector<MeshPrimitive>& meshes) {
    std::vector<MeshLodChain> lods;
    for (const MeshPrimitive& p : meshes)
        lods.push_back(buildMeshLods(p.positions, p.indices));
    return lods;
}

void MeshPass::setMeshes(Device& dev, const std::vector<MeshPrimitive>& meshes,
                         const std::vector<MeshImage>& images) {
    setMeshes(dev, meshes, images, meshLods(meshes));
}

void MeshPass::setMeshes(Device& dev, const std::vector<MeshPrimitive>& meshes,
                         const std::vector<MeshImage>& images, std::vector<MeshLodChain> lods) {
    VKH_ASSERT_EQ(lods.size(), meshes.size());
    dev.waitIdle();
    std::vector<gpu::MeshVertex> verts;
    std::vector<uint32_t> indices;
    m_draws.clear();
    m_textures.clear();
    m_vertexCounts.clear();
    auto addTexture = [&](uint32_t w, uint32_t h, const uint8_t* rgba) {
        Image im = Image::create(dev, VK_IMAGE_TYPE_2D, {w, h, 1}, VK_FORMAT_R8G8B8A8_SRGB,
                                 VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
        uploadImage(dev, im, rgba, size_t(w) * h * 4);
        m_textures.push_back(std::move(im));
    };
    const uint8_t white[4] = {255, 255, 255, 255};
    addTexture(1, 1, white);
    std::vector<uint32_t> slotOf(images.size(), 0);
    for (size_t i = 0; i < images.size(); ++i)
        if (images[i].width > 0 && m_textures.size() < VKH_MAX_MESH_TEXTURES) {
            addTexture(images[i].width, images[i].height, images[i].rgba.data());
            slotOf[i] = uint32_t(m_textures.size() - 1);
        }
    for (size_t m = 0; m < meshes.size(); ++m) {
        const MeshPrimitive& p = meshes[m];
        const uint32_t base = uint32_t(verts.size());
        m_vertexCounts.push_back(uint32_t(p.positions.size()));
        const bool textured = p.baseColorImage >= 0 && size_t(p.baseColorImage) < images.size() &&
                              slotOf[size_t(p.baseColorImage)] > 0 &&
                              p.uvs.size() == p.positions.size();
        for (size_t i = 0; i < p.positions.size(); ++i) {
            glm::vec2 uv = textured ? p.uvs[i] : glm::vec2(0.0f);
            verts.push_back({glm::vec4(p.positions[i], uv.x), glm::vec4(p.normals[i], uv.y)});
        }
        Draw d{std::move(lods[m]), p.baseColor, textured ? slotOf[size_t(p.baseColorImage)] : 0u,
               p.hairRegion, uint32_t(m_vertexCounts.size() - 1)};
        if (d.lods.levels.empty())
            continue;
        for (MeshLodLevel& lv : d.lods.levels)
            lv.firstIndex += uint32_t(indices.size());
        for (uint32_t idx : d.lods.indices)
            indices.push_back(base + idx);
        d.lods.indices.clear();
        m_draws.push_back(std::move(d));
    }
    if (verts.empty())
        return;
    m_vertices = Buffer::create(dev, verts.size() * sizeof(gpu::MeshVertex),
                                VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, kHostVisible);
    std::memcpy(m_vertices.mapped(), verts.data(), verts.size() * sizeof(gpu::MeshVertex));
    m_indices =
        Buffer::create(dev, indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, kHostVisible);
    std::memcpy(m_indices.mapped(), indices.data(), indices.size() * 4);
}

void MeshPass::moveMeshes(Device& dev, const std::vector<MeshPrimitive>& meshes) {
    VKH_ASSERT_EQ(meshes.size(), m_vertexCounts.size());
    dev.waitIdle();
    auto* verts = static_cast<gpu::MeshVertex*>(m_vertices.mapped());
    size_t base = 0;
    for (size_t m = 0; m < meshes.size(); ++m) {
        const MeshPrimitive& p = meshes[m];
        VKH_ASSERT_EQ(p.positions.size(), size_t(m_vertexCounts[m]));
        for (size_t i = 0; i < p.positions.size(); ++i) { // the uvs in w stay
            verts[base + i].position = glm::vec4(p.positions[i], verts[base + i].position.w);
            verts[base + i].normal = glm::vec4(p.normals[i], verts[base + i].normal.w);
        }
        base += p.positions.size();
    }
    for (Draw& d : m_draws)
        boundingSphere(meshes[d.primitive].positions, d.lods.center, d.lods.radius);
}

void MeshPass::writeDescriptors(DescriptorWrites& w, const FrameInputs& in) const {
    w.buffer(m_set, VKH_MESH_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.frameUniforms);
    std::vector<VkImageView> views;
    for (uint32_t i = 0; i < VKH_MAX_MESH_TEXTURES; ++i)
        views.push_back(m_textures[i < m_textures.size() ? i : 0].view());
    w.images(m_set, VKH_MESH_TEXTURES, views, m_sampler.get());
    w.image(m_set, VKH_MESH_SHADOW, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, in.shadow,
            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, in.shadowSampler);
}

void MeshPass::record(VkCommandBuffer cmd, const FrameTargets& t, const RenderSettings& s,
                      glm::vec4 background) const {
    transitionImage(
        cmd, t.under.get(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT,
        VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    ca.imageView = t.under.view();
    ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    ca.clearValue.color = {{background.r, background.g, background.b, background.a}};
    VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    da.imageView = t.depth.view();
    da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    da.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {s.width, s.height}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &ca;
    ri.pDepthAttachment = &da;
    vkCmdBeginRendering(cmd, &ri);
    if (!m_draws.empty()) {
        VkViewport vp{0, 0, float(s.width), float(s.height), 0, 1};
        VkRect2D sc{{0, 0}, {s.width, s.height}};
        vkCmdSetViewport(cmd, 0, 1, &vp);
        vkCmdSetScissor(cmd, 0, 1, &sc);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_pipe.get());
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_layout.get(), 0, 1, &m_set,
                                0, nullptr);
        vkCmdBindIndexBuffer(cmd, m_indices.get(), 0, VK_INDEX_TYPE_UINT32);
        VkBuffer vbuf = m_vertices.get();
        VkDeviceSize zero = 0;
        vkCmdBindVertexBuffers(cmd, 0, 1, &vbuf, &zero);
        for (const Draw& d : m_draws) {
            gpu::MeshPush pc{d.color, glm::uvec4(d.textureSlot, d.hairRegion ? 1u : 0u, 0, 0)};
            vkCmdPushConstants(cmd, m_layout.get(), VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof pc,
                               &pc);
            const MeshLodLevel& lv =
                d.lods.levels[selectMeshLod(d.lods, s.camera, s.height, s.meshLodPixels)];
            vkCmdDrawIndexed(cmd, lv.indexCount, 1, lv.firstIndex, 0, 0);
        }
    }
    vkCmdEndRendering(cmd);
    transitionImage(cmd, t.under.get(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                    VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
}

} // namespace vkh
