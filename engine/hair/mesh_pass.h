#pragma once
// Mesh pass (thesis §6.1.2): the scene's opaque glTF meshes, lit, into the
// `under` image over the background, with depth that the append pass tests
// hair against. Pixels where a hair-growing region is the nearest mesh get
// alpha VKH_REGION_ALPHA, for the coverage report.
//
//   auto mesh = MeshPass::create(device);             // Result
//   mesh->setMeshes(device, primitives, images);      // waits for the GPU first
//   mesh->writeDescriptors(writes, inputs);           // when inputs change
//   mesh->record(cmd, targets, settings, background); // under: GENERAL after
#include "common/result.h"
#include "engine/frame/render_settings.h"
#include "engine/geometry/gltf_mesh.h"
#include "engine/geometry/mesh_lod.h"
#include "engine/hair/frame_targets.h"
#include "engine/vk/pipeline.h"

#include <glm/vec4.hpp>
#include <vector>

namespace vkh {

// buildMeshLods for each primitive, in order.
std::vector<MeshLodChain> meshLods(const std::vector<MeshPrimitive>& meshes);

class MeshPass {
  public:
    static Result<MeshPass> create(Device& dev);
    void setMeshes(Device& dev, const std::vector<MeshPrimitive>& meshes,
                   const std::vector<MeshImage>& images);
    // The same with each primitive's levels of detail already built
    // (meshLods(meshes), perhaps on another thread: it is CPU work alone).
    void setMeshes(Device& dev, const std::vector<MeshPrimitive>& meshes,
                   const std::vector<MeshImage>& images, std::vector<MeshLodChain> lods);
    // The meshes last set, moved (the same primitives, vertex for vertex,
    // with new positions and normals: an animation's frame): the vertices
    // rewritten in place, the levels of detail kept, their spheres remade.
    void moveMeshes(Device& dev, const std::vector<MeshPrimitive>& meshes);
    void writeDescriptors(DescriptorWrites& w, const FrameInputs& in) const;
    // Clears under to `background` and depth to far, then draws the meshes
    // at the level of detail the settings allow.
    void record(VkCommandBuffer cmd, const FrameTargets& t, const RenderSettings& s,
                glm::vec4 background) const;

  private:
    struct Draw {
        MeshLodChain lods; // indices are offset into m_indices already
        glm::vec4 color;
        uint32_t textureSlot; // 0: none
        bool hairRegion;      // marked for the coverage report
        uint32_t primitive;   // which of the meshes set
    };
    std::vector<uint32_t> m_vertexCounts; // per primitive set (moveMeshes checks them)
    UniqueShaderModule m_vs, m_fs;
    DescriptorLayout m_setLayout;
    UniquePipelineLayout m_layout;
    UniquePipeline m_pipe;
    VkDescriptorSet m_set = VK_NULL_HANDLE;
    UniqueSampler m_sampler; // base colours: linear, repeating
    Buffer m_vertices, m_indices;
    std::vector<Image> m_textures; // slot 0: 1×1 white, so every array entry is written
    std::vector<Draw> m_draws;
};

} // namespace vkh
