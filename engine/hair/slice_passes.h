#pragma once
// Slice passes (compute, thesis §6.1): view-facing slices as polygons with 3D
// texture coordinates, written to a vertex buffer with an indirect draw for
// the append pass.
//   BoxSlicePass      slices through the bare texture's box (slice.comp);
//   ClusterSlicePass  slices through each generalized-cylinder cluster
//                     (cluster_slice.comp), as many per cluster as its size
//                     on screen needs (cluster_lod.h).
//
//   auto clusters = ClusterSlicePass::create(device);
//   clusters->setClusters(device, rings);
//   bool resized = clusters->prepare(device, settings);   // plan; rewrite descriptors if true
//   clusters->record(cmd, settings);
#include "common/result.h"
#include "engine/hair/cluster_lod.h"
#include "engine/hair/frame_targets.h"
#include "engine/vk/pipeline.h"

namespace vkh {

class BoxSlicePass {
  public:
    static constexpr uint32_t kMaxSlices = 4096; // the vertex buffer's capacity
    static Result<BoxSlicePass> create(Device& dev);
    void writeDescriptors(DescriptorWrites& w, const FrameInputs& in) const;
    void record(VkCommandBuffer cmd) const;
    VkBuffer vertices() const { return m_vertices.get(); }
    VkBuffer indirect() const { return m_indirect.get(); }

  private:
    UniqueShaderModule m_cs;
    DescriptorLayout m_setLayout;
    UniquePipelineLayout m_layout;
    UniquePipeline m_pipe;
    VkDescriptorSet m_set = VK_NULL_HANDLE;
    Buffer m_vertices, m_indirect;
};

class ClusterSlicePass {
  public:
    static Result<ClusterSlicePass> create(Device& dev);
    // Empty rings: none. Waits for the GPU first.
    void setClusters(Device& dev, const ClusterRings& rings);
    bool empty() const { return m_stretches.size() == 0; }
    // Plans this frame's slices; past one storage binding's range the level
    // of detail coarsens until they fit (HairRenderer::checkClusters first
    // makes sure the coarsest does). True when the vertex buffer was
    // remade (descriptors that name it must be rewritten).
    bool prepare(Device& dev, const RenderSettings& s);
    uint32_t slices() const { return m_plan.slices; }
    uint32_t slots() const { return m_plan.slots; } // quads: two triangles each
    // Whether this frame's drawn slices stand for several (the append pass
    // then samples each several times).
    bool merged() const { return m_plan.merge > 1; }
    void writeDescriptors(DescriptorWrites& w, const FrameInputs& in) const;
    void record(VkCommandBuffer cmd, const RenderSettings& s) const;
    VkBuffer vertices() const { return m_vertices.get(); }
    VkBuffer indirect() const { return m_indirect.get(); }
    // Testing: the vertices the last frame wrote, stretch-major.
    std::vector<gpu::SliceVertex> readVertices(Device& dev) const;

  private:
    UniqueShaderModule m_cs;
    DescriptorLayout m_setLayout;
    UniquePipelineLayout m_layout;
    UniquePipeline m_pipe;
    VkDescriptorSet m_set = VK_NULL_HANDLE;
    ClusterStretches m_stretches;
    StretchPlan m_plan;
    Buffer m_rings, m_stretchBuffer, m_vertices, m_indirect;
};

} // namespace vkh
