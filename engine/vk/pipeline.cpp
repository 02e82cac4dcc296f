#include "engine/vk/pipeline.h"

#include "engine/vk/vk_check.h"
#include "shared/shared_types.h"

#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <map>

#ifndef VKHAIR_DEFAULT_SHADER_DIR
#define VKHAIR_DEFAULT_SHADER_DIR "shaders"
#endif

namespace vkh {

std::string shaderDirectory() {
    if (const char* env = std::getenv("VKHAIR_SHADER_DIR"))
        return env;
    return VKHAIR_DEFAULT_SHADER_DIR;
}

Result<UniqueShaderModule> loadShader(VkDevice dev, const std::string& name) {
    const std::string path = shaderDirectory() + "/" + name + ".spv";
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in)
        return makeError(path, ": cannot open the compiled shader (set VKHAIR_SHADER_DIR to the "
                               "build's shaders/ folder)");
    const std::streamoff bytes = in.tellg();
    constexpr uint32_t kSpirvMagic = 0x07230203u;
    if (bytes < 20 || bytes % 4 != 0)
        return makeError(path, ": not SPIR-V (", int64_t(bytes), " bytes)");
    std::vector<uint32_t> code(size_t(bytes) / 4);
    in.seekg(0);
    in.read(reinterpret_cast<char*>(code.data()), std::streamsize(bytes));
    if (!in || code[0] != kSpirvMagic)
        return makeError(path, ": byte 0: not SPIR-V (no magic number)");
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = code.size() * 4;
    ci.pCode = code.data();
    VkShaderModule m = VK_NULL_HANDLE;
    VK_CHECK(vkCreateShaderModule(dev, &ci, nullptr, &m));
    return UniqueShaderModule(dev, m);
}

DescriptorLayout DescriptorLayout::create(VkDevice dev, std::initializer_list<BindingDesc> bindings,
                                          uint32_t maxSets) {
    std::vector<VkDescriptorSetLayoutBinding> b;
    std::map<VkDescriptorType, uint32_t> perType;
    for (const BindingDesc& x : bindings) {
        b.push_back({x.binding, x.type, x.count, x.stages, nullptr});
        perType[x.type] += x.count * maxSets;
    }
    VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    ci.bindingCount = uint32_t(b.size());
    ci.pBindings = b.data();
    VkDescriptorSetLayout l = VK_NULL_HANDLE;
    VK_CHECK(vkCreateDescriptorSetLayout(dev, &ci, nullptr, &l));
    std::vector<VkDescriptorPoolSize> sizes;
    for (auto [type, n] : perType)
        sizes.push_back({type, n});
    VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pci.maxSets = maxSets;
    pci.poolSizeCount = uint32_t(sizes.size());
    pci.pPoolSizes = sizes.data();
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VK_CHECK(vkCreateDescriptorPool(dev, &pci, nullptr, &pool));
    DescriptorLayout out;
    out.m_dev = dev;
    out.m_layout = UniqueDescriptorSetLayout(dev, l);
    out.m_pool = UniqueDescriptorPool(dev, pool);
    return out;
}

VkDescriptorSet DescriptorLayout::allocate() {
    VkDescriptorSetLayout l = m_layout.get();
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = m_pool.get();
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &l;
    VkDescriptorSet set = VK_NULL_HANDLE;
    VK_CHECK(vkAllocateDescriptorSets(m_dev, &ai, &set));
    return set;
}

UniquePipelineLayout makePipelineLayout(VkDevice dev, VkDescriptorSetLayout set, uint32_t pushBytes,
                                        VkShaderStageFlags pushStages) {
    VkPushConstantRange pc{pushStages, 0, pushBytes};
    VkPipelineLayoutCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    ci.setLayoutCount = 1;
    ci.pSetLayouts = &set;
    ci.pushConstantRangeCount = pushBytes ? 1 : 0;
    ci.pPushConstantRanges = &pc;
    VkPipelineLayout l = VK_NULL_HANDLE;
    VK_CHECK(vkCreatePipelineLayout(dev, &ci, nullptr, &l));
    return UniquePipelineLayout(dev, l);
}

BoolSpecialization::BoolSpecialization(std::initializer_list<std::pair<uint32_t, bool>> values) {
    for (const auto& [id, v] : values) {
        m_entries.push_back({id, uint32_t(m_values.size() * sizeof(VkBool32)), sizeof(VkBool32)});
        m_values.push_back(v ? VK_TRUE : VK_FALSE);
    }
    m_info = {uint32_t(m_entries.size()), m_entries.data(), m_values.size() * sizeof(VkBool32),
              m_values.data()};
}

UniquePipeline makeCompute(VkDevice dev, VkPipelineLayout layout, VkShaderModule module,
                           const VkSpecializationInfo* spec) {
    VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
                nullptr,
                0,
                VK_SHADER_STAGE_COMPUTE_BIT,
                module,
                "main",
                spec};
    ci.layout = layout;
    VkPipeline p = VK_NULL_HANDLE;
    VK_CHECK(vkCreateComputePipelines(dev, VK_NULL_HANDLE, 1, &ci, nullptr, &p));
    return UniquePipeline(dev, p);
}

UniqueSampler makeLinearSampler(VkDevice dev, VkSamplerAddressMode address, VkBorderColor border) {
    VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    sci.magFilter = sci.minFilter = VK_FILTER_LINEAR;
    sci.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    sci.addressModeU = sci.addressModeV = sci.addressModeW = address;
    sci.borderColor = border;
    VkSampler smp = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSampler(dev, &sci, nullptr, &smp));
    return UniqueSampler(dev, smp);
}

UniquePipeline makeGraphics(VkDevice dev, const GraphicsDesc& d) {
    VkPipelineShaderStageCreateInfo stages[2] = {
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,
         VK_SHADER_STAGE_VERTEX_BIT, d.vert, "main", nullptr},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,
         VK_SHADER_STAGE_FRAGMENT_BIT, d.frag, "main", d.fragSpec}};
    VkPipelineVertexInputStateCreateInfo vi{
        VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkVertexInputBindingDescription vb{0, sizeof(gpu::MeshVertex), VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription va[2] = {
        {0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(gpu::MeshVertex, position)},
        {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(gpu::MeshVertex, normal)}};
    if (d.meshVertices) {
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &vb;
        vi.vertexAttributeDescriptionCount = 2;
        vi.pVertexAttributeDescriptions = va;
    }
    VkPipelineInputAssemblyStateCreateInfo ia{
        VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    // Meshes: glTF triangles are counter-clockwise; culling their backs halves
    // what lavapipe sets up (the head's crop edge then shows no inside).
    rs.cullMode = d.meshVertices ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
    rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{
        VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{
        VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = d.depthFormat != VK_FORMAT_UNDEFINED && d.depthTest;
    ds.depthWriteEnable = d.depthWrite ? VK_TRUE : VK_FALSE;
    ds.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    VkPipelineColorBlendAttachmentState att{};
    att.colorWriteMask = 0xf;
    if (d.blendPremultiplied) {
        att.blendEnable = VK_TRUE;
        att.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
        att.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
        att.colorBlendOp = VK_BLEND_OP_ADD;
        att.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
        att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
        att.alphaBlendOp = VK_BLEND_OP_ADD;
    }
    VkPipelineColorBlendStateCreateInfo cb{
        VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = d.colorFormat != VK_FORMAT_UNDEFINED ? 1 : 0;
    cb.pAttachments = &att;
    VkDynamicState dyn[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dy.dynamicStateCount = 2;
    dy.pDynamicStates = dyn;
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.colorAttachmentCount = d.colorFormat != VK_FORMAT_UNDEFINED ? 1 : 0;
    ri.pColorAttachmentFormats = &d.colorFormat;
    ri.depthAttachmentFormat = d.depthFormat;
    VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    ci.pNext = &ri;
    ci.stageCount = 2;
    ci.pStages = stages;
    ci.pVertexInputState = &vi;
    ci.pInputAssemblyState = &ia;
    ci.pViewportState = &vp;
    ci.pRasterizationState = &rs;
    ci.pMultisampleState = &ms;
    ci.pDepthStencilState = &ds;
    ci.pColorBlendState = &cb;
    ci.pDynamicState = &dy;
    ci.layout = d.layout;
    VkPipeline p = VK_NULL_HANDLE;
    VK_CHECK(vkCreateGraphicsPipelines(dev, VK_NULL_HANDLE, 1, &ci, nullptr, &p));
    return UniquePipeline(dev, p);
}

void DescriptorWrites::buffer(VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                              VkBuffer buffer) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set, w.dstBinding = binding, w.descriptorCount = 1, w.descriptorType = type;
    m_pending.push_back({w, m_buffers.size(), 1, false});
    m_buffers.push_back({buffer, 0, VK_WHOLE_SIZE});
}

void DescriptorWrites::image(VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                             VkImageView view, VkImageLayout layout, VkSampler sampler) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set, w.dstBinding = binding, w.descriptorCount = 1, w.descriptorType = type;
    m_pending.push_back({w, m_images.size(), 1, true});
    m_images.push_back({sampler, view, layout});
}

void DescriptorWrites::images(VkDescriptorSet set, uint32_t binding,
                              const std::vector<VkImageView>& views, VkSampler sampler) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set, w.dstBinding = binding, w.descriptorCount = uint32_t(views.size());
    w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    m_pending.push_back({w, m_images.size(), views.size(), true});
    for (VkImageView v : views)
        m_images.push_back({sampler, v, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
}

void DescriptorWrites::submit(VkDevice dev) {
    // Pointers are taken only now: the vectors no longer grow.
    std::vector<VkWriteDescriptorSet> w;
    for (Pending& p : m_pending) {
        if (p.isImage)
            p.write.pImageInfo = &m_images[p.info];
        else
            p.write.pBufferInfo = &m_buffers[p.info];
        w.push_back(p.write);
    }
    if (!w.empty())
        vkUpdateDescriptorSets(dev, uint32_t(w.size()), w.data(), 0, nullptr);
    m_pending.clear(), m_buffers.clear(), m_images.clear();
}

} // namespace vkh
