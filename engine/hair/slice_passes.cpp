#include "engine/hair/slice_passes.h"

#include "common/check.h"
#include "shared/bindings.h"
#include "shared/gpu_types.h"

#include <algorithm>
#include <cstring>

namespace vkh {

Result<BoxSlicePass> BoxSlicePass::create(Device& device) {
    VkDevice dev = device.device();
    BoxSlicePass p;
    auto cs = loadShader(dev, "slice.comp");
    if (!cs)
        return cs.error();
    p.m_cs = std::move(*cs);
    const auto c = VK_SHADER_STAGE_COMPUTE_BIT;
    const auto sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    p.m_setLayout =
        DescriptorLayout::create(dev, {{VKH_BOX_SLICE_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, c},
                                       {VKH_BOX_SLICE_VERTICES, sb, c},
                                       {VKH_BOX_SLICE_INDIRECT, sb, c}});
    p.m_set = p.m_setLayout.allocate();
    p.m_layout = makePipelineLayout(dev, p.m_setLayout.get(), 0);
    p.m_pipe = makeCompute(dev, p.m_layout.get(), p.m_cs.get());
    p.m_vertices = Buffer::create(
        device, VkDeviceSize(kMaxSlices) * VKH_SLICE_VERTICES * sizeof(gpu::SliceVertex),
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, kDeviceLocal);
    p.m_indirect = Buffer::create(
        device, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
        kDeviceLocal);
    return p;
}

void BoxSlicePass::writeDescriptors(DescriptorWrites& w, const FrameInputs& in) const {
    const auto sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w.buffer(m_set, VKH_BOX_SLICE_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.frameUniforms);
    w.buffer(m_set, VKH_BOX_SLICE_VERTICES, sb, m_vertices.get());
    w.buffer(m_set, VKH_BOX_SLICE_INDIRECT, sb, m_indirect.get());
}

void BoxSlicePass::record(VkCommandBuffer cmd) const {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m_pipe.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m_layout.get(), 0, 1, &m_set, 0,
                            nullptr);
    vkCmdDispatch(cmd, 8, 1, 1);
}

Result<ClusterSlicePass> ClusterSlicePass::create(Device& device) {
    VkDevice dev = device.device();
    ClusterSlicePass p;
    auto cs = loadShader(dev, "cluster_slice.comp");
    if (!cs)
        return cs.error();
    p.m_cs = std::move(*cs);
    const auto c = VK_SHADER_STAGE_COMPUTE_BIT;
    const auto sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    p.m_setLayout = DescriptorLayout::create(
        dev, {{VKH_CLUSTER_SLICE_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, c},
              {VKH_CLUSTER_SLICE_RINGS, sb, c},
              {VKH_CLUSTER_SLICE_STRETCHES, sb, c},
              {VKH_CLUSTER_SLICE_VERTICES, sb, c},
              {VKH_CLUSTER_SLICE_INDIRECT, sb, c}});
    p.m_set = p.m_setLayout.allocate();
    p.m_layout = makePipelineLayout(dev, p.m_setLayout.get(), sizeof(gpu::ClusterSlicePush));
    p.m_pipe = makeCompute(dev, p.m_layout.get(), p.m_cs.get());
    return p;
}

void ClusterSlicePass::setClusters(Device& dev, const ClusterRings& r) {
    dev.waitIdle();
    m_stretches = ClusterStretches::from(r);
    m_plan = {};
    m_vertices = {}; // sized by the first frame's slices (prepare)
    if (empty())
        return;
    auto upload = [&](const void* data, size_t bytes) {
        Buffer b = Buffer::create(dev, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, kHostVisible);
        std::memcpy(b.mapped(), data, bytes);
        return b;
    };
    m_rings = upload(r.rings.data(), r.rings.size() * sizeof(gpu::ClusterRing));
    // Per stretch, rewritten each frame from the plan.
    std::vector<glm::uvec4> zeros(m_stretches.size(), glm::uvec4(0));
    m_stretchBuffer = upload(zeros.data(), zeros.size() * sizeof(glm::uvec4));
    m_indirect = Buffer::create(
        dev, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
        kDeviceLocal);
}

bool ClusterSlicePass::prepare(Device& dev, const RenderSettings& s) {
    if (empty())
        return false;
    const VkDeviceSize maxBytes = dev.properties().limits.maxStorageBufferRange;
    const VkDeviceSize perSlot = 6 * sizeof(gpu::SliceVertex);
    float pixels = s.clusterSlicePixels;
    m_plan = planStretches(m_stretches, s, pixels);
    // HairRenderer::checkClusters has made sure the coarsest plan (the fewest
    // slices, no disks) fits, so this ends within it.
    bool disks = true;
    while (VkDeviceSize(m_plan.slots) * perSlot > maxBytes) {
        if (pixels >= 1e6f && !disks)
            break;
        if (pixels >= 1e6f)
            disks = false; // the fewest slices and still too many: drop the disks
        else
            pixels = pixels > 0.0f ? pixels * 1.5f : 1.0f;
        m_plan = planStretches(m_stretches, s, pixels, disks);
    }
    VKH_ASSERT_OP(VkDeviceSize(m_plan.slots) * perSlot, <=, maxBytes);
    std::memcpy(m_stretchBuffer.mapped(), m_plan.perStretch.data(),
                m_plan.perStretch.size() * sizeof(glm::uvec4));
    const VkDeviceSize need = std::max<VkDeviceSize>(perSlot, VkDeviceSize(m_plan.slots) * perSlot);
    if (m_vertices.get() && m_vertices.size() >= need)
        return false;
    dev.waitIdle();
    m_vertices = Buffer::create(
        dev, std::min(maxBytes, need + need / 4),
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, kDeviceLocal);
    return true;
}

void ClusterSlicePass::writeDescriptors(DescriptorWrites& w, const FrameInputs& in) const {
    if (empty())
        return;
    const auto sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w.buffer(m_set, VKH_CLUSTER_SLICE_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.frameUniforms);
    w.buffer(m_set, VKH_CLUSTER_SLICE_RINGS, sb, m_rings.get());
    w.buffer(m_set, VKH_CLUSTER_SLICE_STRETCHES, sb, m_stretchBuffer.get());
    w.buffer(m_set, VKH_CLUSTER_SLICE_VERTICES, sb, m_vertices.get());
    w.buffer(m_set, VKH_CLUSTER_SLICE_INDIRECT, sb, m_indirect.get());
}

void ClusterSlicePass::record(VkCommandBuffer cmd, const RenderSettings& s) const {
    if (empty())
        return;
    gpu::ClusterSlicePush pc{};
    const uint32_t spans = uint32_t(m_plan.perStretch.size());
    pc.counts = glm::uvec4(spans, m_plan.slots, s.reverseSliceOrder ? 1u : 0u, 0u);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m_pipe.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m_layout.get(), 0, 1, &m_set, 0,
                            nullptr);
    vkCmdPushConstants(cmd, m_layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
    vkCmdDispatch(cmd, std::max(1u, std::min(1024u, (spans + 63) / 64)), 1, 1);
}

std::vector<gpu::SliceVertex> ClusterSlicePass::readVertices(Device& dev) const {
    if (empty())
        return {};
    const VkDeviceSize bytes = m_vertices.size();
    Buffer staging = Buffer::create(dev, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, kHostVisible);
    VkCommandBuffer cmd = dev.beginCommands();
    VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, m_vertices.get(), staging.get(), 1, &region);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    dev.submitAndWait(cmd);
    std::vector<gpu::SliceVertex> out(bytes / sizeof(gpu::SliceVertex));
    std::memcpy(out.data(), staging.mapped(), out.size() * sizeof(gpu::SliceVertex));
    return out;
}

} // namespace vkh
