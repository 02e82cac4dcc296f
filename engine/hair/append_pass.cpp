#include "engine/hair/append_pass.h"

#include "shared/bindings.h"
#include "shared/shared_types.h"

#include <algorithm>

namespace vkh {

Result<AppendPass> AppendPass::create(Device& device) {
    VkDevice dev = device.device();
    AppendPass p;
    auto vs = loadShader(dev, "hair_append.vert");
    if (!vs)
        return vs.error();
    auto fs = loadShader(dev, "hair_append.frag");
    if (!fs)
        return fs.error();
    auto svs = loadShader(dev, "strand_append.vert");
    if (!svs)
        return svs.error();
    p.m_vs = std::move(*vs), p.m_fs = std::move(*fs), p.m_strandVs = std::move(*svs);
    const auto v = VK_SHADER_STAGE_VERTEX_BIT, f = VK_SHADER_STAGE_FRAGMENT_BIT;
    const auto sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    p.m_setLayout =
        DescriptorLayout::create(dev,
                                 {{VKH_APPEND_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, v | f},
                                  {VKH_APPEND_VOLUME, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, f},
                                  {VKH_APPEND_HEADS, sb, f},
                                  {VKH_APPEND_NODES, sb, f},
                                  {VKH_APPEND_COUNTERS, sb, f},
                                  {VKH_APPEND_VERTICES, sb, v},
                                  {VKH_APPEND_TILE_COUNTS, sb, f},
                                  {VKH_APPEND_UNSORTED, sb, f}},
                                 4);
    p.m_boxSet = p.m_setLayout.allocate();
    p.m_clusterSet = p.m_setLayout.allocate();
    p.m_shellSet = p.m_setLayout.allocate();
    p.m_strandSet = p.m_setLayout.allocate();
    p.m_layout = makePipelineLayout(dev, p.m_setLayout.get(), 0);
    const bool ballot = device.subgroupFragmentBallot() && device.isLavapipe();
    GraphicsDesc gd;
    gd.frag = p.m_fs.get(), gd.layout = p.m_layout.get();
    gd.depthFormat = kDepthFormat;
    // Counting fragments in the shader is exact but costs an atomic each; with
    // pipeline statistics, frames that do not ask for full statistics skip it.
    for (int variant = 0; variant < kVariants; ++variant) {
        const bool strands = variant == kStrands, merged = variant == kMergedSlices;
        auto spec = [&](bool countOnly, bool countFragments) {
            return BoolSpecialization{{VKH_APPEND_SPEC_SUBGROUP_ATOMICS, ballot},
                                      {VKH_APPEND_SPEC_COUNT_ONLY, countOnly},
                                      {VKH_APPEND_SPEC_COUNT_FRAGMENTS, countFragments},
                                      {VKH_APPEND_SPEC_STRANDS, strands},
                                      {VKH_APPEND_SPEC_MERGED, merged}};
        };
        Pipes& pipes = p.m_pipes[variant];
        gd.vert = strands ? p.m_strandVs.get() : p.m_vs.get();
        gd.depthTest = true;
        const BoolSpecialization counting = spec(false, true);
        gd.fragSpec = counting.info();
        pipes.appendCounting = makeGraphics(dev, gd);
        if (device.pipelineStatistics()) {
            const BoolSpecialization plain = spec(false, false);
            gd.fragSpec = plain.info();
            pipes.append = makeGraphics(dev, gd);
        }
        // The count runs at a quarter of the resolution, where the mesh depth
        // does not line up: it counts without depth tests (an overestimate, so
        // buckets err on the safe side) and leaves the depth image untouched.
        const BoolSpecialization count = spec(true, true);
        gd.fragSpec = count.info();
        gd.depthTest = false;
        pipes.count = makeGraphics(dev, gd);
    }
    return p;
}

VkPipeline AppendPass::Pipes::of(Mode mode) const {
    return mode == Mode::kCount            ? count.get()
           : mode == Mode::kAppendCounting ? appendCounting.get()
                                           : append.get();
}

void AppendPass::writeDescriptors(DescriptorWrites& w, const FrameInputs& in, VkBuffer boxVertices,
                                  VkBuffer clusterVertices, VkBuffer shellVertices,
                                  VkBuffer strandPoints) const {
    // The box, the clusters and the shells share the layout; they differ in
    // the vertices.
    auto write = [&](VkDescriptorSet set, VkBuffer vertices) {
        const auto sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        w.buffer(set, VKH_APPEND_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.frameUniforms);
        w.image(set, VKH_APPEND_VOLUME, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, in.volume,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, in.volumeSampler);
        w.buffer(set, VKH_APPEND_HEADS, sb, in.targets->heads.get());
        w.buffer(set, VKH_APPEND_NODES, sb, in.nodes);
        w.buffer(set, VKH_APPEND_COUNTERS, sb, in.counters);
        w.buffer(set, VKH_APPEND_VERTICES, sb, vertices);
        w.buffer(set, VKH_APPEND_TILE_COUNTS, sb, in.targets->tileCounts.get());
        w.buffer(set, VKH_APPEND_UNSORTED, sb, in.targets->unsorted.get());
    };
    write(m_boxSet, boxVertices);
    if (clusterVertices != VK_NULL_HANDLE)
        write(m_clusterSet, clusterVertices);
    if (shellVertices != VK_NULL_HANDLE)
        write(m_shellSet, shellVertices);
    if (strandPoints != VK_NULL_HANDLE)
        write(m_strandSet, strandPoints);
}

void AppendPass::record(VkCommandBuffer cmd, Mode mode, PixelRect r, const RenderSettings& s,
                        const FrameTargets& t, Draws draws) const {
    const uint32_t scale = mode == Mode::kCount ? VKH_COUNT_SCALE : 1;
    VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    da.imageView = t.depth.view();
    da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    // The mesh pass's depth: hair behind meshes fails the early test (and
    // the counting pass must leave it as it is).
    da.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    da.storeOp = scale == 1 ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_NONE;
    da.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {s.width, s.height}};
    ri.layerCount = 1;
    ri.pDepthAttachment = &da;
    vkCmdBeginRendering(cmd, &ri);
    VkViewport vp{0, 0, float(s.width) / float(scale), float(s.height) / float(scale), 0, 1};
    VkRect2D sc{{int32_t(r.x0 / scale), int32_t(r.y0 / scale)},
                {std::max(1u, (r.x1 - r.x0) / scale), std::max(1u, (r.y1 - r.y0) / scale)}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &sc);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_pipes[kSlices].of(mode));
    if (draws.boxIndirect != VK_NULL_HANDLE) {
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_layout.get(), 0, 1,
                                &m_boxSet, 0, nullptr);
        vkCmdDrawIndirect(cmd, draws.boxIndirect, 0, 1, 16);
    }
    if (draws.clusterIndirect != VK_NULL_HANDLE) {
        if (draws.mergedClusters)
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS,
                              m_pipes[kMergedSlices].of(mode));
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_layout.get(), 0, 1,
                                &m_clusterSet, 0, nullptr);
        vkCmdDrawIndirect(cmd, draws.clusterIndirect, 0, 1, 16);
        if (draws.mergedClusters)
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_pipes[kSlices].of(mode));
    }
    if (draws.shellVertices > 0) {
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_layout.get(), 0, 1,
                                &m_shellSet, 0, nullptr);
        vkCmdDraw(cmd, draws.shellVertices, 1, 0, 0);
    }
    if (draws.strandPoints > 1) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_pipes[kStrands].of(mode));
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_layout.get(), 0, 1,
                                &m_strandSet, 0, nullptr);
        vkCmdDraw(cmd, 6 * (draws.strandPoints - 1), 1, 0, 0); // a ribbon a segment
    }
    vkCmdEndRendering(cmd);
}

} // namespace vkh
