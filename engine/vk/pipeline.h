#pragma once
// Shader modules, descriptor-set layouts, pipeline layouts and pipelines: the
// few shapes the passes need, each in one call. Binding numbers come from
// shaders/shared/bindings.h, never literals.
//
//   auto cs = loadShader(dev, "resolve.comp");          // Result: names the file
//   if (!cs) return cs.error();
//   DescriptorLayout set = DescriptorLayout::create(dev, {
//       {VKH_RESOLVE_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}, ...});
//   UniquePipelineLayout layout = makePipelineLayout(dev, set.get(), sizeof(Push));
//   UniquePipeline pipe = makeCompute(dev, layout.get(), cs->get());
//   VkDescriptorSet ds = set.allocate();                 // from the layout's own pool
//   DescriptorWrites w;  w.buffer(ds, VKH_RESOLVE_FRAME, type, ubo);  w.submit(dev);
#include "common/result.h"
#include "engine/vk/vk_handles.h"

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>
#include <vulkan/vulkan.h>

namespace vkh {

// Directory with the compiled shaders: $VKHAIR_SHADER_DIR, else the build's.
std::string shaderDirectory();

// `name`.spv from shaderDirectory(); a missing or malformed file is an Error
// naming it.
Result<UniqueShaderModule> loadShader(VkDevice dev, const std::string& name);

struct BindingDesc {
    uint32_t binding;
    VkDescriptorType type;
    VkShaderStageFlags stages;
    uint32_t count = 1; // array size
};

// A set layout together with a pool sized for `maxSets` sets of it, so a pass
// owns its descriptors without a shared pool and its hand-kept counts.
class DescriptorLayout {
  public:
    DescriptorLayout() = default;
    static DescriptorLayout create(VkDevice dev, std::initializer_list<BindingDesc> bindings,
                                   uint32_t maxSets = 1);
    VkDescriptorSetLayout get() const { return m_layout.get(); }
    VkDescriptorSet allocate();

  private:
    VkDevice m_dev = VK_NULL_HANDLE;
    UniqueDescriptorSetLayout m_layout;
    UniqueDescriptorPool m_pool;
};

UniquePipelineLayout
makePipelineLayout(VkDevice dev, VkDescriptorSetLayout set, uint32_t pushBytes,
                   VkShaderStageFlags pushStages = VK_SHADER_STAGE_COMPUTE_BIT);

// Boolean specialization constants 0, 1, ... in order.
struct BoolSpecialization {
    // {constant id, value} pairs, the ids named in shaders/shared/bindings.h.
    BoolSpecialization(std::initializer_list<std::pair<uint32_t, bool>> values);
    const VkSpecializationInfo* info() const { return &m_info; }

  private:
    std::vector<VkBool32> m_values;
    std::vector<VkSpecializationMapEntry> m_entries;
    VkSpecializationInfo m_info{};
};

UniquePipeline makeCompute(VkDevice dev, VkPipelineLayout layout, VkShaderModule module,
                           const VkSpecializationInfo* spec = nullptr);

struct GraphicsDesc {
    VkShaderModule vert = VK_NULL_HANDLE, frag = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    const VkSpecializationInfo* fragSpec = nullptr;
    VkFormat colorFormat = VK_FORMAT_UNDEFINED; // none: storage-only output
    VkFormat depthFormat = VK_FORMAT_UNDEFINED;
    bool blendPremultiplied = false;
    bool depthWrite = false;
    bool depthTest = true;
    bool meshVertices = false; // vertex input: MeshVertex (two vec4 attributes), back faces culled
};

// A linear-filtering sampler without mipmaps.
UniqueSampler makeLinearSampler(VkDevice dev, VkSamplerAddressMode address,
                                VkBorderColor border = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK);

// Dynamic rendering, dynamic viewport and scissor, triangle lists.
UniquePipeline makeGraphics(VkDevice dev, const GraphicsDesc& d);

// Descriptor writes gathered, then submitted in one vkUpdateDescriptorSets.
// The infos are kept until submit().
class DescriptorWrites {
  public:
    void buffer(VkDescriptorSet set, uint32_t binding, VkDescriptorType type, VkBuffer buffer);
    void image(VkDescriptorSet set, uint32_t binding, VkDescriptorType type, VkImageView view,
               VkImageLayout layout, VkSampler sampler = VK_NULL_HANDLE);
    // An array binding: one sampled image per element.
    void images(VkDescriptorSet set, uint32_t binding, const std::vector<VkImageView>& views,
                VkSampler sampler);
    void submit(VkDevice dev);

  private:
    struct Pending {
        VkWriteDescriptorSet write;
        size_t info, count;
        bool isImage;
    };
    std::vector<Pending> m_pending;
    std::vector<VkDescriptorBufferInfo> m_buffers;
    std::vector<VkDescriptorImageInfo> m_images;
};

} // namespace vkh
