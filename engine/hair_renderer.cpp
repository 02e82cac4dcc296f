#include "engine/hair_renderer.h"

#include "common/check.h"
#include "engine/gpu_types.h"
#include "engine/scene/mesh_lod.h"
#include "engine/vk_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <fstream>
#include <glm/gtc/packing.hpp>
#include <vector>

#ifndef VKHAIR_DEFAULT_SHADER_DIR
#define VKHAIR_DEFAULT_SHADER_DIR "shaders"
#endif

namespace vkh {

uint32_t clusterSlicePieces(const gpu::ClusterRing& a, const gpu::ClusterRing& b) {
    // Enough pieces that each one's sag (the whole sag / pieces²) is under a
    // quarter of the thickness, the size of the texture's own detail.
    const float wide = std::max(a.normal.w * a.binormal.w, b.normal.w * b.binormal.w);
    const float sag = 0.5f * std::max(std::fabs(a.shape.x), std::fabs(b.shape.x)) * wide * wide;
    const float thick = std::max(1e-6f, std::min(a.normal.w, b.normal.w));
    return std::clamp(uint32_t(std::ceil(std::sqrt(2.0f * sag / thick) - 1e-3f)), 1u, 8u);
}

std::string shaderDirectory() {
    if (const char* env = std::getenv("VKHAIR_SHADER_DIR"))
        return env;
    return VKHAIR_DEFAULT_SHADER_DIR;
}

namespace {

constexpr uint32_t kVertexCapacitySlices = 4096;
constexpr uint32_t kQueries = 8;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

UniqueShaderModule loadShader(VkDevice dev, const std::string& name) {
    std::string path = shaderDirectory() + "/" + name + ".spv";
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) {
        std::fprintf(stderr, "vkhair: cannot open compiled shader %s (set VKHAIR_SHADER_DIR)\n",
                     path.c_str());
        std::abort();
    }
    std::vector<uint32_t> code(size_t(in.tellg()) / 4);
    in.seekg(0);
    in.read(reinterpret_cast<char*>(code.data()), std::streamsize(code.size() * 4));
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = code.size() * 4;
    ci.pCode = code.data();
    VkShaderModule m = VK_NULL_HANDLE;
    VK_CHECK(vkCreateShaderModule(dev, &ci, nullptr, &m));
    return UniqueShaderModule(dev, m);
}

struct Binding {
    VkDescriptorType type;
    VkShaderStageFlags stages;
};

UniqueDescriptorSetLayout makeSetLayout(VkDevice dev, std::initializer_list<Binding> bindings) {
    std::vector<VkDescriptorSetLayoutBinding> b;
    uint32_t i = 0;
    for (const Binding& x : bindings)
        b.push_back({i++, x.type, 1, x.stages, nullptr});
    VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    ci.bindingCount = uint32_t(b.size());
    ci.pBindings = b.data();
    VkDescriptorSetLayout l = VK_NULL_HANDLE;
    VK_CHECK(vkCreateDescriptorSetLayout(dev, &ci, nullptr, &l));
    return UniqueDescriptorSetLayout(dev, l);
}

UniquePipelineLayout
makePipelineLayout(VkDevice dev, VkDescriptorSetLayout set, uint32_t pushBytes,
                   VkShaderStageFlags pushStages = VK_SHADER_STAGE_COMPUTE_BIT) {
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

UniquePipeline makeCompute(VkDevice dev, VkPipelineLayout layout, VkShaderModule module,
                           const VkSpecializationInfo* spec = nullptr) {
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

struct GraphicsDesc {
    VkShaderModule vert, frag;
    VkPipelineLayout layout;
    const VkSpecializationInfo* fragSpec = nullptr;
    VkFormat colorFormat = VK_FORMAT_UNDEFINED; // none: storage-only output
    VkFormat depthFormat = VK_FORMAT_UNDEFINED;
    bool blendPremultiplied = false;
    bool depthWrite = false;
    bool depthTest = true;
    bool meshVertices = false; // vertex input: MeshVertex (two vec4 attributes)
};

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

struct Rect {
    uint32_t x0, y0, x1, y1;
    uint64_t area() const { return uint64_t(x1 - x0) * (y1 - y0); }
};

void timestamp(VkCommandBuffer cmd, VkQueryPool pool, uint32_t q) {
    // A barrier first: lavapipe may otherwise land the stamp after the next dispatch.
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                  VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool, q);
}

} // namespace

// Cuts the frame into rectangles whose tile counts each stay within `budget`:
// strips of whole tile rows, and a row too full on its own is cut into runs of
// tiles. A single tile over budget becomes its own bucket (and is split
// further if it really overflows).
std::vector<Rect> planBuckets(const uint32_t* tiles, uint32_t tx, uint32_t ty, uint32_t width,
                              uint32_t height, uint64_t budget) {
    constexpr uint32_t T = VKH_COUNT_TILE;
    std::vector<Rect> out;
    uint64_t total = 0;
    for (uint32_t i = 0; i < tx * ty; ++i)
        total += tiles[i];
    if (total <= budget)
        return {{0, 0, width, height}};
    auto rowSum = [&](uint32_t y) {
        uint64_t sum = 0;
        for (uint32_t x = 0; x < tx; ++x)
            sum += tiles[y * tx + x];
        return sum;
    };
    uint32_t y = 0;
    while (y < ty) {
        uint64_t sum = rowSum(y);
        if (sum > budget) { // this row alone is too much: runs of tiles
            uint32_t x = 0;
            while (x < tx) {
                uint32_t x1 = x;
                uint64_t run = 0;
                while (x1 < tx && (x1 == x || run + tiles[y * tx + x1] <= budget))
                    run += tiles[y * tx + x1++];
                out.push_back(
                    {x * T, y * T, std::min(width, x1 * T), std::min(height, (y + 1) * T)});
                x = x1;
            }
            ++y;
            continue;
        }
        uint32_t y1 = y + 1;
        while (y1 < ty && sum + rowSum(y1) <= budget)
            sum += rowSum(y1++);
        out.push_back({0, y * T, width, std::min(height, y1 * T)});
        y = y1;
    }
    return out;
}

// Pools with at least this many nodes a pixel skip the counting pre-pass on a
// frame size's first frame.
constexpr uint64_t kOptimisticNodesPerPixel = 16;

struct HairRenderer::Impl {
    VkDevice dev;
    UniqueShaderModule sliceCs, clusterSliceCs, appendVs, appendFs, resolveCs, resolveSortCs,
        fillVs, fillFs, meshVs, meshFs;
    UniqueDescriptorSetLayout meshSetLayout;
    UniquePipelineLayout meshLayout;
    UniquePipeline meshPipe;
    VkDescriptorSet meshSet = VK_NULL_HANDLE;
    Buffer meshVertices, meshIndices;
    std::vector<Image> meshTextures; // slot 0: 1×1 white, so every array entry is written
    struct MeshDraw {
        MeshLodChain lods; // indices are offset into meshIndices already
        glm::vec4 color;
        uint32_t textureSlot; // 0: none
        bool hairRegion;      // marked for the coverage report
    };
    std::vector<MeshDraw> meshDraws;
    UniqueDescriptorSetLayout sliceSetLayout, clusterSliceSetLayout, appendSetLayout,
        resolveSetLayout, fillSetLayout;
    UniquePipelineLayout sliceLayout, clusterSliceLayout, appendLayout, resolveLayout, fillLayout;
    UniquePipeline slicePipe, clusterSlicePipe, appendPipe, appendCountingPipe, countPipe, fillPipe;
    UniquePipeline resolvePipe[2][2], resolveSortPipe[2][2]; // [point lights][shadows]
    Image shadowVolume;     // RGBA16F light through hair (ShadowVolume), 1³ white when none
    glm::mat4 worldToShadow{1.0f};
    bool hasShadowVolume = false;
    int shadowLight[2] = {-1, -1}; // the lights the volume's x and y channels shadow
    UniqueSampler shadowSampler;   // linear, white outside the grid
    VkDescriptorSet clusterSliceSet = VK_NULL_HANDLE, clusterAppendSet = VK_NULL_HANDLE;
    UniqueSampler meshSampler; // mesh textures: linear, repeating
    Buffer rings, stretches, clusterVertices, clusterIndirect;
    uint32_t stretchCount = 0;
    std::vector<uint32_t> stretchFirst;   // as given
    std::vector<glm::vec3> stretchMiddle; // for ordering far to near each frame
    std::vector<float> stretchRadius;     // widest contour radius, for the level of detail
    std::vector<uint32_t> stretchPieces;  // pieces across each slice (more where contours bend)
    std::vector<uint32_t> stretchCluster; // which cluster each stretch belongs to
    uint32_t clusterSlices = 0;           // slices the last frame's clusters were cut into
    uint32_t clusterSlots = 0;            // quads they make (a bent slice is several)
    std::vector<glm::uvec4> stretchPlan;  // per sorted stretch: ring, first slot, slices
    UniqueDescriptorPool pool;
    VkDescriptorSet sliceSet = VK_NULL_HANDLE, appendSet = VK_NULL_HANDLE,
                    resolveSet = VK_NULL_HANDLE, fillSet = VK_NULL_HANDLE;
    UniqueSampler sampler;
    UniqueQueryPool queries;
    UniqueQueryPool fragmentQuery; // fragment shader invocations of the append pass, if available
    Image density;                 // the baseline fill's texture
    // RGBA16F atlas of every fuzzy texture: tangent xyz, density w — what the
    // append pass samples; the bare box draws the first.
    Image volume;
    std::vector<glm::vec4> volumeSlots; // FrameUniforms::volumeSlot
    glm::vec4 volumeAtlas{0.0f};
    std::array<uint32_t, 3> res{0, 0, 0};
    Buffer ubo, vertices, indirect, counters, nodes, readback, tileCounts;
    uint32_t tilesX = 0, tilesY = 0;
    uint64_t lastNodes = UINT64_MAX; // node count of the last frame at this size, if any
    Buffer heads, unsorted, sortList;
    Image depth, output, fillTarget;
    uint32_t width = 0, height = 0;
    uint64_t nodeBytes = 0;
    Image under; // meshes over the background; resolve composites hair over it

    // The frame-size-dependent targets of the size used before the current one.
    struct SizeTargets {
        uint32_t width = 0, height = 0;
        Buffer unsorted, heads, readback, tileCounts, sortList;
        Image depth, output, under;
        uint32_t tilesX = 0, tilesY = 0;
        uint64_t lastNodes = UINT64_MAX;
    } spare;
    void swapTargets(SizeTargets& t) {
        std::swap(width, t.width), std::swap(height, t.height);
        std::swap(unsorted, t.unsorted), std::swap(heads, t.heads);
        std::swap(readback, t.readback), std::swap(tileCounts, t.tileCounts);
        std::swap(sortList, t.sortList);
        std::swap(depth, t.depth), std::swap(output, t.output), std::swap(under, t.under);
        std::swap(tilesX, t.tilesX), std::swap(tilesY, t.tilesY);
        std::swap(lastNodes, t.lastNodes);
    }

    // Draws the slices through `pipe` (append or count) within `r`.
    // Clears `under` to the background and depth to far, and draws the meshes.
    void recordMeshes(VkCommandBuffer cmd, const RenderSettings& s, glm::vec4 background) {
        transitionImage(cmd, under.get(), VK_IMAGE_LAYOUT_UNDEFINED,
                        VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT,
                        VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                        VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
        VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        ca.imageView = under.view();
        ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        ca.clearValue.color = {{background.r, background.g, background.b, background.a}};
        VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        da.imageView = depth.view();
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
        if (!meshDraws.empty()) {
            VkViewport vp{0, 0, float(s.width), float(s.height), 0, 1};
            VkRect2D sc{{0, 0}, {s.width, s.height}};
            vkCmdSetViewport(cmd, 0, 1, &vp);
            vkCmdSetScissor(cmd, 0, 1, &sc);
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, meshPipe.get());
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, meshLayout.get(), 0, 1,
                                    &meshSet, 0, nullptr);
            vkCmdBindIndexBuffer(cmd, meshIndices.get(), 0, VK_INDEX_TYPE_UINT32);
            VkBuffer vbuf = meshVertices.get();
            VkDeviceSize zero = 0;
            vkCmdBindVertexBuffers(cmd, 0, 1, &vbuf, &zero);
            for (const MeshDraw& d : meshDraws) {
                gpu::MeshPush pc{d.color, glm::uvec4(d.textureSlot, d.hairRegion ? 1u : 0u, 0, 0)};
                vkCmdPushConstants(cmd, meshLayout.get(), VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                                   sizeof pc, &pc);
                const MeshLodLevel& lv =
                    d.lods.levels[selectMeshLod(d.lods, s.camera, s.height, s.meshLodPixels)];
                vkCmdDrawIndexed(cmd, lv.indexCount, 1, lv.firstIndex, 0, 0);
            }
        }
        vkCmdEndRendering(cmd);
        transitionImage(
            cmd, under.get(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
            VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
            VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT,
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                          VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
    }

    // `scale` > 1 draws at 1/scale of the resolution (the counting pre-pass).
    void recordAppend(VkCommandBuffer cmd, VkPipeline pipe, Rect r, const RenderSettings& s,
                      uint32_t scale = 1) {
        VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        da.imageView = depth.view();
        da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        // The mesh pass's depth: hair behind meshes fails the early test
        // (and the counting pass must leave it as it is).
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
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipe);
        if (s.drawVolumeBox) {
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, appendLayout.get(), 0, 1,
                                    &appendSet, 0, nullptr);
            vkCmdDrawIndirect(cmd, indirect.get(), 0, 1, 16);
        }
        if (stretchCount > 0) {
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, appendLayout.get(), 0, 1,
                                    &clusterAppendSet, 0, nullptr);
            vkCmdDrawIndirect(cmd, clusterIndirect.get(), 0, 1, 16);
        }
        vkCmdEndRendering(cmd);
    }

    // Orders the stretches far to near (near to far when testing), so that
    // most pixels' lists arrive sorted and resolve can take its fast path,
    // and gives each its slices and their slots (stretchPlan, clusterSlices).
    void planStretches(const RenderSettings& s, float slicePixels) {
        std::vector<uint32_t> order(stretchCount);
        std::vector<float> dist(stretchCount);
        for (uint32_t i = 0; i < stretchCount; ++i) {
            order[i] = i;
            dist[i] = glm::dot(stretchMiddle[i] - s.camera.eye, s.camera.forward());
        }
        std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
            return s.reverseSliceOrder ? dist[a] < dist[b] : dist[a] > dist[b];
        });
        double step = std::max(0.5, double(s.clusterSliceDegrees)) * 3.14159265358979 / 180.0;
        const uint32_t k = uint32_t(clusterSliceCount(step));
        // Level of detail: a stretch D pixels across gets ⌈D / pixels⌉
        // slices (4 at least, k at most), packed one after another.
        const double pixelsPerWorld =
            0.5 * s.height / std::tan(0.5 * glm::radians(double(s.camera.fovYDegrees)));
        // One count a cluster (its stretches' mean, rounded up), so that
        // neighbouring stretches' slices meet at their shared ring; the mean
        // rather than the largest, so a long cluster's far end does not pay
        // for its near one.
        const size_t clusters = stretchCluster.empty() ? 0 : stretchCluster.back() + 1;
        std::vector<uint32_t> clusterSum(clusters, 0), clusterStretches(clusters, 0);
        for (uint32_t i = 0; i < stretchCount; ++i) {
            uint32_t used = k;
            if (slicePixels > 0.0f && dist[i] > 1e-4f) {
                double px = 2.0 * stretchRadius[i] * pixelsPerWorld / dist[i];
                used = std::clamp(uint32_t(std::ceil(px / slicePixels)), std::min(4u, k), k);
            }
            clusterSum[stretchCluster[i]] += used;
            ++clusterStretches[stretchCluster[i]];
        }
        std::vector<uint32_t> clusterUsed(clusters, k);
        for (size_t c = 0; c < clusters; ++c)
            if (clusterStretches[c] > 0)
                clusterUsed[c] = (clusterSum[c] + clusterStretches[c] - 1) / clusterStretches[c];
        stretchPlan.assign(stretchCount, glm::uvec4(0));
        glm::uvec4* dst = stretchPlan.data();
        uint32_t slots = 0, slices = 0;
        for (uint32_t i = 0; i < stretchCount; ++i) {
            const uint32_t used = clusterUsed[stretchCluster[order[i]]];
            const uint32_t pieces = stretchPieces[order[i]];
            dst[i] = glm::uvec4(stretchFirst[order[i]], slots, used, pieces);
            slots += used * pieces;
            slices += used;
        }
        clusterSlots = slots;
        clusterSlices = slices;
    }
};

Result<std::unique_ptr<HairRenderer>> HairRenderer::create(Device& device) {
    std::unique_ptr<HairRenderer> r(new HairRenderer(device));
    r->m_impl = std::make_unique<Impl>();
    Impl& m = *r->m_impl;
    VkDevice dev = m.dev = device.device();
    m.sliceCs = loadShader(dev, "slice.comp");
    m.clusterSliceCs = loadShader(dev, "cluster_slice.comp");
    m.appendVs = loadShader(dev, "hair_append.vert");
    m.appendFs = loadShader(dev, "hair_append.frag");
    m.resolveCs = loadShader(dev, "resolve.comp");
    m.resolveSortCs = loadShader(dev, "resolve_sort.comp");
    m.meshVs = loadShader(dev, "mesh.vert");
    m.meshFs = loadShader(dev, "mesh.frag");
    m.fillVs = loadShader(dev, "baseline_fill.vert");
    m.fillFs = loadShader(dev, "baseline_fill.frag");

    const auto cs = VK_SHADER_STAGE_COMPUTE_BIT, fs = VK_SHADER_STAGE_FRAGMENT_BIT;
    const auto ub = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
               si = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
               ci = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    // Tight per-pipeline layouts, every binding written (lavapipe crashes on an
    // unwritten sampler binding visible to compute).
    m.sliceSetLayout = makeSetLayout(dev, {{ub, cs}, {sb, cs}, {sb, cs}});
    m.clusterSliceSetLayout =
        makeSetLayout(dev, {{ub, cs}, {sb, cs}, {sb, cs}, {sb, cs}, {sb, cs}});
    m.appendSetLayout = makeSetLayout(dev, {{ub, VK_SHADER_STAGE_VERTEX_BIT | fs},
                                            {ci, fs},
                                            {sb, fs},
                                            {sb, fs},
                                            {sb, fs},
                                            {sb, VK_SHADER_STAGE_VERTEX_BIT},
                                            {sb, fs},
                                            {sb, fs}});
    m.resolveSetLayout = makeSetLayout(dev, {{ub, cs},
                                             {sb, cs},
                                             {sb, cs},
                                             {sb, cs},
                                             {si, cs},
                                             {sb, cs},
                                             {si, cs},
                                             {sb, cs},
                                             {ci, cs}}); // 8: the shadow volume
    {
        // Binding 2 is an array of base-colour textures.
        VkDescriptorSetLayoutBinding b[4] = {
            {0, ub, 1, VK_SHADER_STAGE_VERTEX_BIT | fs, nullptr},
            {1, sb, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr}, // unused since vertex input
            {2, ci, VKH_MAX_MESH_TEXTURES, fs, nullptr},
            {3, ci, 1, fs, nullptr}}; // the shadow volume
        VkDescriptorSetLayoutCreateInfo lci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
        lci.bindingCount = 4;
        lci.pBindings = b;
        VkDescriptorSetLayout l = VK_NULL_HANDLE;
        VK_CHECK(vkCreateDescriptorSetLayout(dev, &lci, nullptr, &l));
        m.meshSetLayout = UniqueDescriptorSetLayout(dev, l);
    }
    m.fillSetLayout = makeSetLayout(dev, {{ci, fs}});
    m.sliceLayout = makePipelineLayout(dev, m.sliceSetLayout.get(), 0);
    m.clusterSliceLayout =
        makePipelineLayout(dev, m.clusterSliceSetLayout.get(), sizeof(gpu::ClusterSlicePush));
    m.appendLayout = makePipelineLayout(dev, m.appendSetLayout.get(), 0);
    m.resolveLayout = makePipelineLayout(dev, m.resolveSetLayout.get(), sizeof(gpu::BucketRect));
    m.fillLayout = makePipelineLayout(dev, m.fillSetLayout.get(), 0);
    // The mesh colour and texture slot are fragment push constants.
    m.meshLayout = makePipelineLayout(dev, m.meshSetLayout.get(), sizeof(gpu::MeshPush),
                                      VK_SHADER_STAGE_FRAGMENT_BIT);

    m.slicePipe = makeCompute(dev, m.sliceLayout.get(), m.sliceCs.get());
    m.clusterSlicePipe = makeCompute(dev, m.clusterSliceLayout.get(), m.clusterSliceCs.get());
    // Resolve without and with point lights: CPU drivers run both sides of
    // a branch, so code for lights the frame does not have is not free.
    // The same for shadows (one more texture fetch and a position per node).
    for (int point = 0; point < 2; ++point)
        for (int shadows = 0; shadows < 2; ++shadows) {
            VkBool32 values[2] = {point ? VK_TRUE : VK_FALSE, shadows ? VK_TRUE : VK_FALSE};
            VkSpecializationMapEntry entries[2] = {{0, 0, sizeof(VkBool32)},
                                                   {1, sizeof(VkBool32), sizeof(VkBool32)}};
            VkSpecializationInfo spec{2, entries, sizeof values, values};
            m.resolvePipe[point][shadows] =
                makeCompute(dev, m.resolveLayout.get(), m.resolveCs.get(), &spec);
            m.resolveSortPipe[point][shadows] =
                makeCompute(dev, m.resolveLayout.get(), m.resolveSortCs.get(), &spec);
        }
    VkBool32 specValues[3] = {device.subgroupFragmentBallot() && device.isLavapipe() ? VK_TRUE
                                                                                     : VK_FALSE,
                              VK_FALSE, VK_TRUE};
    VkSpecializationMapEntry entries[3] = {{0, 0, sizeof(VkBool32)},
                                           {1, sizeof(VkBool32), sizeof(VkBool32)},
                                           {2, 2 * sizeof(VkBool32), sizeof(VkBool32)}};
    VkSpecializationInfo spec{3, entries, sizeof specValues, specValues};
    GraphicsDesc gd{m.appendVs.get(),
                    m.appendFs.get(),
                    m.appendLayout.get(),
                    &spec,
                    VK_FORMAT_UNDEFINED,
                    kDepthFormat,
                    false};
    // Counting fragments in the shader is exact but costs an atomic each; with
    // pipeline statistics, frames that do not ask for full statistics skip it.
    m.appendCountingPipe = makeGraphics(dev, gd);
    if (device.pipelineStatistics()) {
        specValues[2] = VK_FALSE;
        m.appendPipe = makeGraphics(dev, gd);
        specValues[2] = VK_TRUE;
    }
    specValues[1] = VK_TRUE;
    // The count runs at a quarter of the resolution, where the mesh depth
    // does not line up: it counts without depth tests (an overestimate, so
    // buckets err on the safe side) and leaves the depth image untouched.
    gd.depthTest = false;
    m.countPipe = makeGraphics(dev, gd);
    GraphicsDesc fd{m.fillVs.get(),
                    m.fillFs.get(),
                    m.fillLayout.get(),
                    nullptr,
                    VK_FORMAT_R8G8B8A8_UNORM,
                    VK_FORMAT_UNDEFINED,
                    true};
    m.fillPipe = makeGraphics(dev, fd);
    GraphicsDesc md{
        m.meshVs.get(), m.meshFs.get(), m.meshLayout.get(), nullptr, VK_FORMAT_R16G16B16A16_SFLOAT,
        kDepthFormat,   false};
    md.depthWrite = true;
    md.meshVertices = true;
    m.meshPipe = makeGraphics(dev, md);

    VkDescriptorPoolSize sizes[4] = {{ub, 8}, {sb, 36}, {si, 8}, {ci, 10 + VKH_MAX_MESH_TEXTURES}};
    VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pci.maxSets = 7;
    pci.poolSizeCount = 4;
    pci.pPoolSizes = sizes;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VK_CHECK(vkCreateDescriptorPool(dev, &pci, nullptr, &pool));
    m.pool = UniqueDescriptorPool(dev, pool);
    VkDescriptorSetLayout layouts[7] = {m.sliceSetLayout.get(),        m.appendSetLayout.get(),
                                        m.resolveSetLayout.get(),      m.fillSetLayout.get(),
                                        m.clusterSliceSetLayout.get(), m.appendSetLayout.get(),
                                        m.meshSetLayout.get()};
    VkDescriptorSet sets[7];
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool;
    ai.descriptorSetCount = 7;
    ai.pSetLayouts = layouts;
    VK_CHECK(vkAllocateDescriptorSets(dev, &ai, sets));
    m.sliceSet = sets[0], m.appendSet = sets[1], m.resolveSet = sets[2], m.fillSet = sets[3];
    m.clusterSliceSet = sets[4], m.clusterAppendSet = sets[5], m.meshSet = sets[6];

    VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    sci.magFilter = sci.minFilter = VK_FILTER_LINEAR;
    sci.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    sci.addressModeU = sci.addressModeV = sci.addressModeW =
        VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    sci.borderColor = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
    VkSampler smp = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSampler(dev, &sci, nullptr, &smp));
    m.sampler = UniqueSampler(dev, smp);
    // (Clusters use the same sampler: the append shader tiles r itself.)
    sci.addressModeU = sci.addressModeV = sci.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    VK_CHECK(vkCreateSampler(dev, &sci, nullptr, &smp));
    m.meshSampler = UniqueSampler(dev, smp);
    // Light through hair: fully lit outside the grid; a white voxel until a
    // volume is given, so the binding is always written.
    sci.addressModeU = sci.addressModeV = sci.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    sci.borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
    VK_CHECK(vkCreateSampler(dev, &sci, nullptr, &smp));
    m.shadowSampler = UniqueSampler(dev, smp);
    r->setShadowVolume(nullptr);

    VkQueryPoolCreateInfo qci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qci.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qci.queryCount = kQueries;
    VkQueryPool qp = VK_NULL_HANDLE;
    VK_CHECK(vkCreateQueryPool(dev, &qci, nullptr, &qp));
    m.queries = UniqueQueryPool(dev, qp);
    if (device.pipelineStatistics()) {
        VkQueryPoolCreateInfo sqi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        sqi.queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS;
        sqi.queryCount = 1;
        sqi.pipelineStatistics = VK_QUERY_PIPELINE_STATISTIC_FRAGMENT_SHADER_INVOCATIONS_BIT;
        VkQueryPool sp = VK_NULL_HANDLE;
        VK_CHECK(vkCreateQueryPool(dev, &sqi, nullptr, &sp));
        m.fragmentQuery = UniqueQueryPool(dev, sp);
    }

    m.ubo = Buffer::create(device, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                           kHostVisible);
    m.vertices = Buffer::create(
        device, VkDeviceSize(kVertexCapacitySlices) * VKH_SLICE_VERTICES * sizeof(gpu::SliceVertex),
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, kDeviceLocal);
    m.indirect = Buffer::create(
        device, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
        kDeviceLocal);
    m.counters =
        Buffer::create(device, VKH_COUNTER_COUNT * 4,
                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                           VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                       kHostVisible);
    return r;
}

HairRenderer::HairRenderer(Device& d) : m_dev(d) {
}
HairRenderer::~HairRenderer() {
    m_dev.waitIdle();
}

namespace {
// The textures stacked in height in one RGBA16F atlas (tangent xyz, density
// w), a texel of zeros around each; `slots` gets each one's place
// (FrameUniforms::volumeSlot). Smaller textures sit in the low corner with
// zeros beyond, which is the sampler's transparent border for them too.
Image uploadAtlas(Device& dev, const std::vector<const texelgen::FuzzyTexture*>& textures,
                  std::vector<glm::vec4>& slots, glm::vec4& inverseSize) {
    uint32_t nx = 0, ny = 0, nz = 0;
    for (const texelgen::FuzzyTexture* t : textures)
        nx = std::max(nx, t->nx), ny = std::max(ny, t->ny), nz += t->nz + 2;
    // snorm8 tangents decode exactly as the sampler would (k / 127); halves
    // keep them to 11 bits, below anything shading shows.
    std::vector<uint16_t> packed(size_t(nx) * ny * nz * 4, 0);
    slots.clear();
    uint32_t z0 = 0;
    for (const texelgen::FuzzyTexture* t : textures) {
        for (uint32_t z = 0; z < t->nz; ++z)
            for (uint32_t y = 0; y < t->ny; ++y)
                for (uint32_t x = 0; x < t->nx; ++x) {
                    size_t src = (size_t(z) * t->ny + y) * t->nx + x;
                    size_t dst = ((size_t(z0 + 1 + z) * ny + y) * nx + x) * 4;
                    // The tangent scaled by its coherence (w): filtered, its
                    // length still says how parallel the hair is there.
                    const float coherence = std::max(0.0f, float(t->tangent[src][3]) / 127.0f);
                    for (int c = 0; c < 3; ++c)
                        packed[dst + size_t(c)] = glm::packHalf1x16(
                            coherence * std::max(-1.0f, float(t->tangent[src][size_t(c)]) / 127.0f));
                    packed[dst + 3] = t->density[src];
                }
        slots.push_back({float(t->nx) / float(nx), float(t->ny) / float(ny),
                         float(z0 + 1) / float(nz), float(t->nz) / float(nz)});
        z0 += t->nz + 2;
    }
    inverseSize = glm::vec4(1.0f / float(nx), 1.0f / float(ny), 1.0f / float(nz), 0.0f);
    Image atlas = Image::create(dev, VK_IMAGE_TYPE_3D, {nx, ny, nz}, VK_FORMAT_R16G16B16A16_SFLOAT,
                                VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    uploadImage(dev, atlas, packed.data(), packed.size() * 2);
    return atlas;
}
} // namespace

void HairRenderer::setVolume(const texelgen::FuzzyTexture& tex) {
    setVolumes({&tex});
}

void HairRenderer::setVolumes(const std::vector<const texelgen::FuzzyTexture*>& textures) {
    Impl& m = *m_impl;
    VKH_ASSERT(!textures.empty());
    VKH_ASSERT_LE(textures.size(), size_t(VKH_MAX_HAIR_TEXTURES));
    m_dev.waitIdle();
    const VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    const texelgen::FuzzyTexture& first = *textures[0];
    m.density = Image::create(m_dev, VK_IMAGE_TYPE_3D, {first.nx, first.ny, first.nz},
                              VK_FORMAT_R16_SFLOAT, usage);
    uploadImage(m_dev, m.density, first.density.data(), first.density.size() * 2);
    m.volume = uploadAtlas(m_dev, textures, m.volumeSlots, m.volumeAtlas);
    m.res = {first.nx, first.ny, first.nz};
    m.width = 0; // descriptors are rewritten on the next frame
}

void HairRenderer::setClusters(const ClusterRings& r) {
    Impl& m = *m_impl;
    m_dev.waitIdle();
    m.stretchCount = uint32_t(r.stretchFirstRing.size());
    m.width = 0; // descriptors are rewritten on the next frame
    if (m.stretchCount == 0)
        return;
    auto upload = [&](const void* data, size_t bytes) {
        Buffer b = Buffer::create(m_dev, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, kHostVisible);
        std::memcpy(b.mapped(), data, bytes);
        return b;
    };
    m.rings = upload(r.rings.data(), r.rings.size() * sizeof(gpu::ClusterRing));
    m.stretchFirst = r.stretchFirstRing;
    m.stretchMiddle.clear();
    m.stretchRadius.clear();
    m.stretchPieces.clear();
    m.stretchCluster.clear();
    for (uint32_t first : r.stretchFirstRing) {
        // A cluster's stretches are consecutive and share their rings.
        const bool continues = !m.stretchCluster.empty() && first == m.stretchFirst[m.stretchCluster.size() - 1] + 1;
        m.stretchCluster.push_back(m.stretchCluster.empty() ? 0 : m.stretchCluster.back() + (continues ? 0 : 1));
        const gpu::ClusterRing &a = r.rings[first], &b = r.rings[first + 1];
        m.stretchMiddle.push_back(0.5f * (glm::vec3(a.origin) + glm::vec3(b.origin)));
        const float wide = std::max(a.normal.w * a.binormal.w, b.normal.w * b.binormal.w);
        m.stretchRadius.push_back(std::max(wide, std::max(a.normal.w, b.normal.w)));
        m.stretchPieces.push_back(clusterSlicePieces(a, b));
    }
    // Per stretch, rewritten each frame: first ring, first slice slot, slices.
    std::vector<glm::uvec4> stretches(m.stretchCount, glm::uvec4(0));
    m.stretches = upload(stretches.data(), stretches.size() * sizeof(glm::uvec4));
    m.clusterVertices = {}; // sized by the first frame's slices (render)
    m.clusterIndirect = Buffer::create(
        m_dev, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
        kDeviceLocal);
    m.width = 0; // descriptors are rewritten on the next frame
}

void HairRenderer::setMeshes(const std::vector<MeshPrimitive>& meshes,
                             const std::vector<MeshImage>& images) {
    Impl& m = *m_impl;
    m_dev.waitIdle();
    std::vector<gpu::MeshVertex> verts;
    std::vector<uint32_t> indices;
    m.meshDraws.clear();
    m.width = 0;
    m.meshTextures.clear();
    auto addTexture = [&](uint32_t w, uint32_t h, const uint8_t* rgba) {
        Image im = Image::create(m_dev, VK_IMAGE_TYPE_2D, {w, h, 1}, VK_FORMAT_R8G8B8A8_SRGB,
                                 VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
        uploadImage(m_dev, im, rgba, size_t(w) * h * 4);
        m.meshTextures.push_back(std::move(im));
    };
    const uint8_t white[4] = {255, 255, 255, 255};
    addTexture(1, 1, white);
    std::vector<uint32_t> slotOf(images.size(), 0);
    for (size_t i = 0; i < images.size(); ++i)
        if (images[i].width > 0 && m.meshTextures.size() < VKH_MAX_MESH_TEXTURES) {
            addTexture(images[i].width, images[i].height, images[i].rgba.data());
            slotOf[i] = uint32_t(m.meshTextures.size() - 1);
        }
    for (const MeshPrimitive& p : meshes) {
        uint32_t base = uint32_t(verts.size());
        bool textured = p.baseColorImage >= 0 && size_t(p.baseColorImage) < images.size() &&
                        slotOf[size_t(p.baseColorImage)] > 0 && p.uvs.size() == p.positions.size();
        for (size_t i = 0; i < p.positions.size(); ++i) {
            glm::vec2 uv = textured ? p.uvs[i] : glm::vec2(0.0f);
            verts.push_back({glm::vec4(p.positions[i], uv.x), glm::vec4(p.normals[i], uv.y)});
        }
        Impl::MeshDraw d{buildMeshLods(p.positions, p.indices), p.baseColor,
                         textured ? slotOf[size_t(p.baseColorImage)] : 0u, p.hairRegion};
        if (d.lods.levels.empty())
            continue;
        for (MeshLodLevel& lv : d.lods.levels)
            lv.firstIndex += uint32_t(indices.size());
        for (uint32_t idx : d.lods.indices)
            indices.push_back(base + idx);
        d.lods.indices.clear();
        m.meshDraws.push_back(std::move(d));
    }
    if (verts.empty())
        return;
    m.meshVertices = Buffer::create(
        m_dev, verts.size() * sizeof(gpu::MeshVertex),
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, kHostVisible);
    std::memcpy(m.meshVertices.mapped(), verts.data(), verts.size() * sizeof(gpu::MeshVertex));
    m.meshIndices =
        Buffer::create(m_dev, indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, kHostVisible);
    std::memcpy(m.meshIndices.mapped(), indices.data(), indices.size() * 4);
    m.width = 0; // descriptors are rewritten on the next frame
}

void HairRenderer::setShadowVolume(const ShadowVolume* v, const std::vector<Light>& lights) {
    Impl& m = *m_impl;
    m_dev.waitIdle();
    m.hasShadowVolume = v && !v->empty();
    std::vector<uint16_t> texels;
    VkExtent3D ext{1, 1, 1};
    if (m.hasShadowVolume) {
        ext = {v->nx, v->ny, v->nz};
        texels.reserve(v->light.size() * 4);
        for (const glm::vec4& t : v->light)
            for (int c = 0; c < 4; ++c)
                texels.push_back(texelgen::floatToHalf(t[c]));
        m.worldToShadow = v->worldToGrid();
        std::array<int, 2> ch = shadowedLights(lights);
        m.shadowLight[0] = ch[0], m.shadowLight[1] = ch[1];
    } else {
        texels.assign(4, texelgen::floatToHalf(1.0f));
    }
    m.shadowVolume = Image::create(m_dev, VK_IMAGE_TYPE_3D, ext, VK_FORMAT_R16G16B16A16_SFLOAT,
                                   VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    uploadImage(m_dev, m.shadowVolume, texels.data(), texels.size() * 2);
    m.width = 0; // descriptors are rewritten on the next frame
}

VkImage HairRenderer::outputImage() const {
    return m_impl->output.get();
}

RgbaImage HairRenderer::render(const RenderSettings& s, const VolumePlacement& placement,
                               FrameStats* statsOut, bool readback) {
    auto wall0 = std::chrono::steady_clock::now();
    Impl& m = *m_impl;
    VKH_ASSERT(m.res[0] > 0);
    VkDevice dev = m.dev;
    const uint64_t nodeBytes = std::min<uint64_t>(
        std::max<uint64_t>(s.nodePoolBytes, 1u << 16),
        std::min<uint64_t>(m_dev.properties().limits.maxStorageBufferRange, 1ull << 31));
    const uint32_t capacity = uint32_t(nodeBytes / gpu::kNodeBytes);

    if (m.stretchCount > 0) {
        // The cluster slices this frame needs decide the vertex buffer's
        // size; past one storage binding's range, the level of detail
        // coarsens until they fit.
        const VkDeviceSize maxBytes = m_dev.properties().limits.maxStorageBufferRange;
        const VkDeviceSize perSlice = 6 * sizeof(gpu::SliceVertex);
        float pixels = s.clusterSlicePixels;
        m.planStretches(s, pixels);
        while (VkDeviceSize(m.clusterSlots) * perSlice > maxBytes) {
            pixels = pixels > 0.0f ? pixels * 1.5f : 1.0f;
            m.planStretches(s, pixels);
        }
        const VkDeviceSize need = std::max<VkDeviceSize>(perSlice, VkDeviceSize(m.clusterSlots) * perSlice);
        if (!m.clusterVertices.get() || m.clusterVertices.size() < need) {
            m_dev.waitIdle();
            m.clusterVertices = Buffer::create(
                m_dev, std::min(maxBytes, need + need / 4),
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, kDeviceLocal);
            m.width = 0; // descriptors are rewritten below
        }
    }
    if (s.width != m.width || s.height != m.height || nodeBytes != m.nodeBytes) {
        m_dev.waitIdle();
        VkExtent3D ext{s.width, s.height, 1};
        // The viewer alternates between two sizes (moving and still): the
        // other size's targets are kept, so switching back costs no
        // allocation, no first-touch of fresh memory and no counting pass.
        bool reuse = m.spare.width == s.width && m.spare.height == s.height && m.width != 0;
        if (m.width != 0)
            m.swapTargets(m.spare);
        if (nodeBytes != m.nodeBytes)
            m.nodes =
                Buffer::create(m_dev, nodeBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, kDeviceLocal);
        if (reuse) {
            m.width = s.width, m.height = s.height, m.nodeBytes = nodeBytes;
        } else {
            m.unsorted = Buffer::create(m_dev, VkDeviceSize(s.width) * s.height * 4,
                                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                            VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                        kDeviceLocal);
            m.sortList = Buffer::create(m_dev, VkDeviceSize(s.width) * s.height * 4,
                                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, kDeviceLocal);
            m.heads = Buffer::create(m_dev, VkDeviceSize(s.width) * s.height * 8,
                                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                         VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                     kDeviceLocal);
            m.depth = Image::create(m_dev, VK_IMAGE_TYPE_2D, ext, kDepthFormat,
                                    VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                    VK_IMAGE_ASPECT_DEPTH_BIT);
            m.output = Image::create(m_dev, VK_IMAGE_TYPE_2D, ext, VK_FORMAT_R32G32B32A32_SFLOAT,
                                     VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
            m.under =
                Image::create(m_dev, VK_IMAGE_TYPE_2D, ext, VK_FORMAT_R16G16B16A16_SFLOAT,
                              VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
            m.readback = Buffer::create(m_dev, VkDeviceSize(s.width) * s.height * 16,
                                        VK_BUFFER_USAGE_TRANSFER_DST_BIT, kHostVisible);
            m.tilesX = (s.width + VKH_COUNT_TILE - 1) / VKH_COUNT_TILE;
            m.tilesY = (s.height + VKH_COUNT_TILE - 1) / VKH_COUNT_TILE;
            m.tileCounts = Buffer::create(m_dev, VkDeviceSize(m.tilesX) * m.tilesY * 4,
                                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                              VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                          kHostVisible);
            m.width = s.width, m.height = s.height, m.nodeBytes = nodeBytes;
            m.lastNodes = UINT64_MAX;
            VkCommandBuffer cmd = m_dev.beginCommands();
            transitionImage(cmd, m.output.get(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                            VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                            VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
            transitionImage(cmd, m.depth.get(), VK_IMAGE_LAYOUT_UNDEFINED,
                            VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                            VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT,
                            VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                            VK_IMAGE_ASPECT_DEPTH_BIT);
            m_dev.submitAndWait(cmd);
        }

        VkDescriptorBufferInfo uboI{m.ubo.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorBufferInfo vtxI{m.vertices.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorBufferInfo indI{m.indirect.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorBufferInfo nodeI{m.nodes.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorBufferInfo cntI{m.counters.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorImageInfo denI{m.sampler.get(), m.density.view(),
                                   VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkDescriptorImageInfo volI{m.sampler.get(), m.volume.view(),
                                   VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkDescriptorBufferInfo headI{m.heads.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorBufferInfo tileI{m.tileCounts.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorBufferInfo unsI{m.unsorted.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorBufferInfo sortI{m.sortList.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorImageInfo outI{VK_NULL_HANDLE, m.output.view(), VK_IMAGE_LAYOUT_GENERAL};
        VkDescriptorImageInfo underI{VK_NULL_HANDLE, m.under.view(), VK_IMAGE_LAYOUT_GENERAL};
        std::vector<VkWriteDescriptorSet> w;
        auto buf = [&](VkDescriptorSet set, uint32_t b, VkDescriptorType t,
                       const VkDescriptorBufferInfo* i) {
            VkWriteDescriptorSet x{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
            x.dstSet = set, x.dstBinding = b, x.descriptorCount = 1, x.descriptorType = t;
            x.pBufferInfo = i;
            w.push_back(x);
        };
        auto img = [&](VkDescriptorSet set, uint32_t b, VkDescriptorType t,
                       const VkDescriptorImageInfo* i) {
            VkWriteDescriptorSet x{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
            x.dstSet = set, x.dstBinding = b, x.descriptorCount = 1, x.descriptorType = t;
            x.pImageInfo = i;
            w.push_back(x);
        };
        const auto ub = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                   si = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                   ci = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        buf(m.sliceSet, 0, ub, &uboI);
        buf(m.sliceSet, 1, sb, &vtxI);
        buf(m.sliceSet, 2, sb, &indI);
        // The box and the clusters share the append layout; they differ in
        // the sampler (clusters repeat along r) and the vertex buffer.
        auto appendWrites = [&](VkDescriptorSet set, const VkDescriptorImageInfo* vol,
                                const VkDescriptorBufferInfo* vtx) {
            buf(set, 0, ub, &uboI);
            img(set, 1, ci, vol);
            buf(set, 2, sb, &headI);
            buf(set, 3, sb, &nodeI);
            buf(set, 4, sb, &cntI);
            buf(set, 5, sb, vtx);
            buf(set, 6, sb, &tileI);
            buf(set, 7, sb, &unsI);
        };
        appendWrites(m.appendSet, &volI, &vtxI);
        buf(m.resolveSet, 0, ub, &uboI);
        buf(m.resolveSet, 1, sb, &headI);
        buf(m.resolveSet, 2, sb, &nodeI);
        buf(m.resolveSet, 3, sb, &cntI);
        img(m.resolveSet, 4, si, &outI);
        buf(m.resolveSet, 5, sb, &unsI);
        img(m.resolveSet, 6, si, &underI);
        buf(m.resolveSet, 7, sb, &sortI);
        VkDescriptorImageInfo shadowI{m.shadowSampler.get(), m.shadowVolume.view(),
                                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        img(m.resolveSet, 8, ci, &shadowI);
        img(m.meshSet, 3, ci, &shadowI);
        buf(m.meshSet, 0, ub, &uboI);
        VkDescriptorBufferInfo mvI{m.meshVertices.get(), 0, VK_WHOLE_SIZE};
        std::vector<VkDescriptorImageInfo> texI;
        if (!m.meshDraws.empty()) {
            buf(m.meshSet, 1, sb, &mvI);
            for (uint32_t i = 0; i < VKH_MAX_MESH_TEXTURES; ++i) {
                const Image& im = m.meshTextures[i < m.meshTextures.size() ? i : 0];
                texI.push_back(
                    {m.meshSampler.get(), im.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
            }
            VkWriteDescriptorSet x{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
            x.dstSet = m.meshSet, x.dstBinding = 2, x.descriptorCount = VKH_MAX_MESH_TEXTURES;
            x.descriptorType = ci;
            x.pImageInfo = texI.data();
            w.push_back(x);
        }
        img(m.fillSet, 0, ci, &denI);
        VkDescriptorBufferInfo ringI{m.rings.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorBufferInfo strI{m.stretches.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorBufferInfo cvI{m.clusterVertices.get(), 0, VK_WHOLE_SIZE};
        VkDescriptorBufferInfo ciI{m.clusterIndirect.get(), 0, VK_WHOLE_SIZE};
        if (m.stretchCount > 0) {
            buf(m.clusterSliceSet, 0, ub, &uboI);
            buf(m.clusterSliceSet, 1, sb, &ringI);
            buf(m.clusterSliceSet, 2, sb, &strI);
            buf(m.clusterSliceSet, 3, sb, &cvI);
            buf(m.clusterSliceSet, 4, sb, &ciI);
            appendWrites(m.clusterAppendSet, &volI, &cvI);
        }
        vkUpdateDescriptorSets(dev, uint32_t(w.size()), w.data(), 0, nullptr);
    }

    RenderSettings clamped = s;
    clamped.maxSlices = std::min(s.maxSlices, kVertexCapacitySlices);
    gpu::FrameUniforms u = makeFrameUniforms(clamped, placement, m.res, capacity);
    for (size_t i = 0; i < m.volumeSlots.size(); ++i)
        u.volumeSlot[i] = m.volumeSlots[i];
    u.volumeAtlas = m.volumeAtlas;
    const bool shadowsOn = s.shadows && m.hasShadowVolume;
    u.worldToShadow = m.worldToShadow;
    u.shadow = glm::vec4(shadowsOn ? 1.0f : 0.0f, float(m.shadowLight[0]), float(m.shadowLight[1]), 1.0f);
    std::memcpy(m.ubo.mapped(), &u, sizeof u);

    FrameStats st;
    st.nodeCapacity = capacity;
    st.slices = s.drawVolumeBox
                    ? uint32_t(std::clamp(std::ceil((u.boxMinD.y - u.boxMinD.x) / u.forward.w),
                                          0.0f, float(clamped.maxSlices)))
                    : 0;
    const double tick = m_dev.timestampPeriodNs() * 1e-6;
    // Slices once per frame; then, unless the last frame at this size fitted
    // easily, a counting pre-pass that tells how many nodes each 32×32 tile
    // will get, so buckets can be planned before anything is appended. With
    // no frame at this size yet, a pool of 16 or more nodes a pixel is tried
    // without counting (the scenes here need up to ~5 a pixel at 512²): a
    // frame that overflows is still split and redrawn, only later.
    const uint64_t pixels = uint64_t(s.width) * s.height;
    const bool countFirst =
        s.planBuckets && (m.lastNodes == UINT64_MAX ? capacity < kOptimisticNodesPerPixel * pixels
                                                    : m.lastNodes > capacity / 2);
    {
        VkCommandBuffer cmd = m_dev.beginCommands();
        vkCmdResetQueryPool(cmd, m.queries.get(), 0, kQueries);
        timestamp(cmd, m.queries.get(), 5);
        m.recordMeshes(cmd, s, u.background);
        timestamp(cmd, m.queries.get(), 0);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.slicePipe.get());
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.sliceLayout.get(), 0, 1,
                                &m.sliceSet, 0, nullptr);
        vkCmdDispatch(cmd, 8, 1, 1);
        if (m.stretchCount > 0) {
            const uint32_t slots = m.clusterSlots;
            st.slices += m.clusterSlices;
            std::memcpy(m.stretches.mapped(), m.stretchPlan.data(),
                        m.stretchPlan.size() * sizeof(glm::uvec4));
            gpu::ClusterSlicePush pc{};
            pc.counts = glm::uvec4(m.stretchCount, slots, s.reverseSliceOrder ? 1u : 0u, 0u);
            pc.step = glm::vec4(0.0f);
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.clusterSlicePipe.get());
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.clusterSliceLayout.get(),
                                    0, 1, &m.clusterSliceSet, 0, nullptr);
            vkCmdPushConstants(cmd, m.clusterSliceLayout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0,
                               sizeof pc, &pc);
            uint32_t groups = std::min(1024u, (m.stretchCount + 63) / 64);
            vkCmdDispatch(cmd, groups, 1, 1);
        }
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT,
                      VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
        timestamp(cmd, m.queries.get(), 1);
        if (countFirst) {
            vkCmdFillBuffer(cmd, m.tileCounts.get(), 0, VK_WHOLE_SIZE, 0);
            vkCmdFillBuffer(cmd, m.counters.get(), 0, VK_WHOLE_SIZE, 0);
            memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                          VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                          VK_ACCESS_2_SHADER_STORAGE_READ_BIT |
                              VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
            m.recordAppend(cmd, m.countPipe.get(), {0, 0, s.width, s.height}, s, VKH_COUNT_SCALE);
            memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                          VK_ACCESS_2_HOST_READ_BIT);
        }
        timestamp(cmd, m.queries.get(), 2);
        m_dev.submitAndWait(cmd);
        uint64_t q[6] = {0, 0, 0, 0, 0, 0};
        VK_CHECK(vkGetQueryPoolResults(dev, m.queries.get(), 0, 3, 3 * sizeof(uint64_t), q,
                                       sizeof(uint64_t),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        VK_CHECK(vkGetQueryPoolResults(dev, m.queries.get(), 5, 1, sizeof(uint64_t), q + 5,
                                       sizeof(uint64_t),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        st.meshMs = double(q[0] - q[5]) * tick;
        st.sliceMs = double(q[1] - q[0]) * tick;
        st.countMs = double(q[2] - q[1]) * tick;
    }
    std::deque<Rect> todo;
    if (countFirst) {
        const uint32_t* tiles = static_cast<const uint32_t*>(m.tileCounts.mapped());
        for (const Rect& r :
             planBuckets(tiles, m.tilesX, m.tilesY, s.width, s.height, uint64_t(capacity) * 9 / 10))
            todo.push_back(r);
    } else {
        todo.push_back({0, 0, s.width, s.height});
    }
    while (!todo.empty()) {
        Rect r = todo.front();
        todo.pop_front();
        VkCommandBuffer cmd = m_dev.beginCommands();
        vkCmdResetQueryPool(cmd, m.queries.get(), 0, kQueries);
        vkCmdFillBuffer(cmd, m.counters.get(), 0, VK_WHOLE_SIZE, 0);
        vkCmdFillBuffer(cmd, m.heads.get(), 0, VK_WHOLE_SIZE, VKH_LIST_END);
        vkCmdFillBuffer(cmd, m.unsorted.get(), 0, VK_WHOLE_SIZE, 0);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
                          VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        timestamp(cmd, m.queries.get(), 2);

        const bool query = m.fragmentQuery && s.fragmentQuery;
        if (query) {
            vkCmdResetQueryPool(cmd, m.fragmentQuery.get(), 0, 1);
            vkCmdBeginQuery(cmd, m.fragmentQuery.get(), 0, 0);
        }
        const bool exactFragments = s.fullListStats || !m.fragmentQuery;
        m.recordAppend(cmd, exactFragments ? m.appendCountingPipe.get() : m.appendPipe.get(), r, s);
        if (query)
            vkCmdEndQuery(cmd, m.fragmentQuery.get(), 0);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        timestamp(cmd, m.queries.get(), 3);

        const bool pointLights =
            std::any_of(s.lights.begin(), s.lights.end(), [](const Light& l) { return l.point; });
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.resolvePipe[pointLights][shadowsOn].get());
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.resolveLayout.get(), 0, 1,
                                &m.resolveSet, 0, nullptr);
        gpu::BucketRect br{glm::uvec4(r.x0, r.y0, r.x1, r.y1)};
        vkCmdPushConstants(cmd, m.resolveLayout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof br,
                           &br);
        vkCmdDispatch(cmd, (r.x1 - r.x0 + 7) / 8, (r.y1 - r.y0 + 7) / 8, 1);
        // Then the pixels it queued for sorting, as many groups as it asked for.
        memoryBarrier(
            cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
            VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
            VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT |
                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE,
                          m.resolveSortPipe[pointLights][shadowsOn].get());
        vkCmdDispatchIndirect(cmd, m.counters.get(), VKH_COUNTER_SORT_DISPATCH * 4);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_HOST_BIT | VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                      VK_ACCESS_2_HOST_READ_BIT | VK_ACCESS_2_MEMORY_READ_BIT);
        timestamp(cmd, m.queries.get(), 4);
        m_dev.submitAndWait(cmd);

        uint64_t q[5] = {0, 0, 0, 0, 0};
        VK_CHECK(vkGetQueryPoolResults(dev, m.queries.get(), 2, 3, sizeof(uint64_t) * 3, q + 2,
                                       sizeof(uint64_t),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        st.appendMs += double(q[3] - q[2]) * tick;
        st.resolveMs += double(q[4] - q[3]) * tick;

        const uint32_t* c = static_cast<const uint32_t*>(m.counters.mapped());
        uint64_t needed = c[VKH_COUNTER_NODES];
        if (needed > capacity && r.area() > 1) {
            // Overflow: this region's image is incomplete. Split it so each
            // part should fit (with headroom), and redo them.
            ++st.overflowedPasses;
            uint64_t parts = std::max<uint64_t>(2, (needed * 5 / 4 + capacity - 1) / capacity);
            uint32_t w = r.x1 - r.x0, h = r.y1 - r.y0;
            uint32_t gx = std::max(1u, uint32_t(std::lround(std::sqrt(double(parts) * w / h))));
            gx = std::min(gx, w);
            uint32_t gy = std::min(h, uint32_t((parts + gx - 1) / gx));
            if (gx * gy < 2)
                gx = std::min(w, 2u), gy = gx >= 2 ? 1 : std::min(h, 2u);
            for (uint32_t j = 0; j < gy; ++j)
                for (uint32_t i = 0; i < gx; ++i)
                    todo.push_back({r.x0 + w * i / gx, r.y0 + h * j / gy, r.x0 + w * (i + 1) / gx,
                                    r.y0 + h * (j + 1) / gy});
            continue;
        }
        ++st.buckets;
        if (query) {
            uint64_t invocations = 0;
            VK_CHECK(vkGetQueryPoolResults(dev, m.fragmentQuery.get(), 0, 1, sizeof invocations,
                                           &invocations, sizeof invocations,
                                           VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
            st.fragmentInvocations += invocations;
        }
        if (exactFragments)
            st.fragments += c[VKH_COUNTER_FRAGMENTS];
        st.nodes += std::min<uint64_t>(needed, capacity);
        st.longestList = std::max(st.longestList, c[VKH_COUNTER_MAX_LIST]);
        st.tailNodes += c[VKH_COUNTER_TAIL];
        st.sortedPixels += c[VKH_COUNTER_UNSORTED];
        st.regionPixels += c[VKH_COUNTER_REGION_PIXELS];
        st.regionBarePixels += c[VKH_COUNTER_REGION_BARE];
    }

    if (!readback) {
        st.gpuMs = st.meshMs + st.sliceMs + st.countMs + st.appendMs + st.resolveMs;
        m.lastNodes = st.nodes;
        st.wallMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0)
                .count();
        if (statsOut)
            *statsOut = st;
        return {};
    }
    VkCommandBuffer cmd = m_dev.beginCommands();
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {s.width, s.height, 1};
    transitionImage(cmd, m.output.get(), VK_IMAGE_LAYOUT_GENERAL,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT);
    vkCmdCopyImageToBuffer(cmd, m.output.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           m.readback.get(), 1, &region);
    transitionImage(cmd, m.output.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    m_dev.submitAndWait(cmd);
    RgbaImage img(s.width, s.height);
    std::memcpy(img.pixels.data(), m.readback.mapped(), img.pixels.size() * 16);
    st.gpuMs = st.meshMs + st.sliceMs + st.countMs + st.appendMs + st.resolveMs;
    m.lastNodes = st.nodes;
    st.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count();
    if (statsOut)
        *statsOut = st;
    return img;
}

std::vector<gpu::SliceVertex> HairRenderer::readClusterVertices() {
    Impl& m = *m_impl;
    if (m.stretchCount == 0)
        return {};
    const VkDeviceSize bytes = m.clusterVertices.size();
    Buffer staging = Buffer::create(m_dev, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, kHostVisible);
    VkCommandBuffer cmd = m_dev.beginCommands();
    VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, m.clusterVertices.get(), staging.get(), 1, &region);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    m_dev.submitAndWait(cmd);
    std::vector<gpu::SliceVertex> out(bytes / sizeof(gpu::SliceVertex));
    std::memcpy(out.data(), staging.mapped(), out.size() * sizeof(gpu::SliceVertex));
    return out;
}

HairRenderer::BaselineFill HairRenderer::baselineFill(uint32_t width, uint32_t height,
                                                      uint64_t fragments) {
    Impl& m = *m_impl;
    VKH_ASSERT(m.res[0] > 0 && m.width == width && m.height == height);
    if (!m.fillTarget.get() || m.fillTarget.extent().width != width ||
        m.fillTarget.extent().height != height)
        m.fillTarget = Image::create(m_dev, VK_IMAGE_TYPE_2D, {width, height, 1},
                                     VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
    const uint64_t perQuad = uint64_t(width) * height;
    const uint32_t quads = uint32_t(std::max<uint64_t>(1, (fragments + perQuad / 2) / perQuad));
    VkCommandBuffer cmd = m_dev.beginCommands();
    vkCmdResetQueryPool(cmd, m.queries.get(), 0, kQueries);
    transitionImage(cmd, m.fillTarget.get(), VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    timestamp(cmd, m.queries.get(), 0);
    VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    ca.imageView = m.fillTarget.view();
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
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.fillPipe.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.fillLayout.get(), 0, 1,
                            &m.fillSet, 0, nullptr);
    vkCmdDraw(cmd, 3, quads, 0, 0); // one covering triangle per "quad"
    vkCmdEndRendering(cmd);
    timestamp(cmd, m.queries.get(), 1);
    m_dev.submitAndWait(cmd);
    uint64_t q[2];
    VK_CHECK(vkGetQueryPoolResults(m.dev, m.queries.get(), 0, 2, sizeof q, q, sizeof(uint64_t),
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    return {double(q[1] - q[0]) * m_dev.timestampPeriodNs() * 1e-6, perQuad * quads};
}

} // namespace vkh
