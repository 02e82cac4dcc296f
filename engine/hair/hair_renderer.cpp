#include "engine/hair/hair_renderer.h"

#include "common/check.h"
#include "common/progress.h"
#include "engine/hair/accumulate_pass.h"
#include "engine/hair/append_pass.h"
#include "engine/hair/bucket_plan.h"
#include "engine/hair/cluster_lod.h"
#include "engine/hair/frame_targets.h"
#include "engine/hair/hair_textures.h"
#include "engine/hair/mesh_pass.h"
#include "engine/hair/resolve_pass.h"
#include "engine/hair/slice_passes.h"
#include "engine/vk/gpu_timer.h"
#include "engine/vk/vk_check.h"
#include "shared/strand_points.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <future>

namespace vkh {

namespace {

// Pools with at least this many nodes a pixel skip the counting pre-pass on a
// frame size's first frame (the scenes here need up to ~5 a pixel at 512²,
// the 60 000-strand groom 2.8). A guess that overflows costs one append; the
// pre-pass costs most of one for explicit strands, whose vertices are what a
// CPU driver pays for, and counts the hair behind the head too (no depth
// test at its resolution), so it plans more buckets than the frame needs.
constexpr uint64_t kOptimisticNodesPerPixel = 8;

} // namespace

struct HairRenderer::Impl {
    Device& dev;
    MeshPass mesh;
    BoxSlicePass box;
    ClusterSlicePass clusters;
    AppendPass append;
    ResolvePass resolve;
    AccumulatePass accumulate;
    GpuTimer timer;
    UniqueQueryPool fragmentQuery; // fragment shader invocations of the append pass, if available

    VolumeAtlas atlas;
    ShadowTexture shadow;
    // The atlas: transparent outside (clusters tile along r in the shader);
    // light through hair: fully lit outside the grid.
    UniqueSampler volumeSampler, shadowSampler;

    Buffer frameUniforms, counters, nodes;
    Buffer shells; // short hair's shells and fins (static, engine/grooming/drape_shell.h)
    uint32_t shellVertices = 0;
    Buffer strands; // explicit strands' points (shared/strand_points.h)
    uint32_t strandPoints = 0;
    // The strand level of detail: where each rank's points start when the
    // points come sorted by rank (prepareScene's), else every entry the end;
    // the widest strand and the box of all, for the ranks a frame may keep.
    std::array<uint32_t, VKH_STRAND_RANKS + 1> strandRankStart{};
    float strandMaxWidth = 0.0f;
    glm::vec3 strandLo{0.0f}, strandHi{0.0f};
    uint64_t nodeBytes = 0;
    FrameTargets targets;
    // The previous size's: the viewer alternates between two sizes (moving
    // and still), and switching back then costs no allocation, no first touch
    // of fresh memory and no counting pass.
    FrameTargets spare;
    // Progressive refinement's running image (made at its first frame's size)
    // and whether the last frame was one of its samples (outputImage() is it).
    Image running;
    uint32_t runningWidth = 0, runningHeight = 0, runningSamples = 0;
    bool showRunning = false;
    bool descriptorsStale = true;

    void sceneChanged() {
        descriptorsStale = true;
        targets.lastNodes = spare.lastNodes = UINT64_MAX;
    }

    // The node pool and the targets for this frame's size; true if any changed.
    bool ensureTargets(const RenderSettings& s, uint64_t bytes) {
        bool changed = false;
        if (bytes != nodeBytes) {
            dev.waitIdle();
            nodes = Buffer::create(dev, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, kDeviceLocal);
            nodeBytes = bytes;
            changed = true;
        }
        if (s.width != targets.width || s.height != targets.height) {
            dev.waitIdle();
            std::swap(targets, spare);
            if (s.width != targets.width || s.height != targets.height)
                targets = FrameTargets::create(dev, s.width, s.height);
            changed = true;
        }
        return changed;
    }

    void writeDescriptors() {
        const FrameInputs in{
            frameUniforms.get(), nodes.get(),         counters.get(),      &targets,
            atlas.image.view(),  volumeSampler.get(), shadow.image.view(), shadowSampler.get()};
        DescriptorWrites w;
        mesh.writeDescriptors(w, in);
        box.writeDescriptors(w, in);
        clusters.writeDescriptors(w, in);
        append.writeDescriptors(w, in, box.vertices(),
                                clusters.empty() ? VK_NULL_HANDLE : clusters.vertices(),
                                shellVertices ? shells.get() : VK_NULL_HANDLE,
                                strandPoints ? strands.get() : VK_NULL_HANDLE);
        resolve.writeDescriptors(w, in);
        w.submit(dev.device());
        descriptorsStale = false;
    }

    gpu::FrameUniforms uniforms(const RenderSettings& s, const VolumePlacement& placement,
                                uint32_t capacity, bool shadowsOn, const SubPixel& sub) const {
        RenderSettings clamped = s;
        clamped.maxSlices = std::min(s.maxSlices, BoxSlicePass::kMaxSlices);
        gpu::FrameUniforms u =
            makeFrameUniforms(clamped, placement, atlas.firstResolution, capacity, sub);
        for (size_t i = 0; i < atlas.slots.size(); ++i)
            u.volumeSlot[i] = atlas.slots[i], u.volumeOrigin[i] = atlas.origins[i];
        u.volumeAtlas = atlas.inverseSize;
        u.worldToShadow = shadow.worldToGrid;
        if (shadowsOn)
            u.flags.x |= VKH_FRAME_SHADOWS;
        u.shadowLights = glm::ivec4(shadow.lights[0], shadow.lights[1], -1, -1);
        return u;
    }

    AppendPass::Draws draws(const RenderSettings& s) const {
        return {s.drawVolumeBox ? box.indirect() : VK_NULL_HANDLE,
                clusters.empty() ? VK_NULL_HANDLE : clusters.indirect(), shellVertices,
                strandPointsDrawn(s), !clusters.empty() && clusters.merged()};
    }

    // The strands' points a frame draws: with the level of detail, only the
    // ranks that the widest strand at the nearest depth of their box could
    // keep (strand_append.vert decides segment by segment among them).
    uint32_t strandPointsDrawn(const RenderSettings& s) const {
        if (s.strandLodPixels <= 0.0f || strandPoints == 0)
            return strandPoints;
        const Camera c = frameCamera(s);
        const float nearest = c.depthRange(strandLo, strandHi).x;
        if (!(nearest > 0.0f))
            return strandPoints; // the eye among the strands: any may be wide
        const float tanHalf = std::tan(glm::radians(c.fovYDegrees) * 0.5f);
        const float pixelsPerWorld = float(s.height) / (2.0f * nearest * tanHalf);
        // A width across the eye ray off the view's axis projects up to
        // 1/cos² of its angle wider than on it: the corner of the field.
        const float corner2 = 1.0f + tanHalf * tanHalf *
                                         (1.0f + float(s.width) * float(s.width) /
                                                     (float(s.height) * float(s.height)));
        const float kept = corner2 * strandMaxWidth * pixelsPerWorld / s.strandLodPixels;
        const uint32_t ranks = uint32_t(
            std::clamp(std::ceil(double(kept) * VKH_STRAND_RANKS), 1.0, double(VKH_STRAND_RANKS)));
        return strandRankStart[ranks];
    }

    // Mesh, slice and (if countFirst) the counting pre-pass: one submission.
    void drawGeometry(const RenderSettings& s, glm::vec4 background, bool countFirst) {
        VkCommandBuffer cmd = dev.beginCommands();
        timer.begin(cmd);
        mesh.record(cmd, targets, s, background);
        timer.stamp(cmd, "mesh");
        box.record(cmd);
        clusters.record(cmd, s);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT,
                      VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
        timer.stamp(cmd, "slice");
        if (countFirst) {
            vkCmdFillBuffer(cmd, targets.tileCounts.get(), 0, VK_WHOLE_SIZE, 0);
            vkCmdFillBuffer(cmd, counters.get(), 0, VK_WHOLE_SIZE, 0);
            memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                          VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                          VK_ACCESS_2_SHADER_STORAGE_READ_BIT |
                              VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
            append.record(cmd, AppendPass::Mode::kCount, {0, 0, s.width, s.height}, s, targets,
                          draws(s));
            memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                          VK_ACCESS_2_HOST_READ_BIT);
        }
        timer.stamp(cmd, "count");
        dev.submitAndWait(cmd);
        timer.collect();
    }

    // Append and resolve within one bucket; returns the nodes it needed
    // (more than `capacity`: its image is incomplete and it must be split).
    uint64_t drawBucket(const RenderSettings& s, PixelRect r, bool shadowsOn, FrameStats& st) {
        VkCommandBuffer cmd = dev.beginCommands();
        timer.begin(cmd);
        vkCmdFillBuffer(cmd, counters.get(), 0, VK_WHOLE_SIZE, 0);
        vkCmdFillBuffer(cmd, targets.heads.get(), 0, VK_WHOLE_SIZE, VKH_LIST_END);
        vkCmdFillBuffer(cmd, targets.unsorted.get(), 0, VK_WHOLE_SIZE, 0);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
                          VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        timer.stamp(cmd, "clear");
        const bool query = fragmentQuery && s.fragmentQuery;
        if (query) {
            vkCmdResetQueryPool(cmd, fragmentQuery.get(), 0, 1);
            vkCmdBeginQuery(cmd, fragmentQuery.get(), 0, 0);
        }
        const bool exactFragments = s.fullListStats || !append.hasUncountedPipeline();
        append.record(
            cmd, exactFragments ? AppendPass::Mode::kAppendCounting : AppendPass::Mode::kAppend, r,
            s, targets, draws(s));
        if (query)
            vkCmdEndQuery(cmd, fragmentQuery.get(), 0);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        timer.stamp(cmd, "append");
        const bool pointLights =
            std::any_of(s.lights.begin(), s.lights.end(), [](const Light& l) { return l.point; });
        resolve.record(cmd, r, pointLights, shadowsOn, counters.get());
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_HOST_BIT | VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                      VK_ACCESS_2_HOST_READ_BIT | VK_ACCESS_2_MEMORY_READ_BIT);
        timer.stamp(cmd, "resolve");
        dev.submitAndWait(cmd);
        timer.collect();

        const uint32_t* c = static_cast<const uint32_t*>(counters.mapped());
        const uint64_t needed = c[VKH_COUNTER_NODES];
        if (needed > st.nodeCapacity && r.area() > 1)
            return needed; // redone in parts: nothing of it counts
        ++st.buckets;
        if (query) {
            uint64_t invocations = 0;
            VK_CHECK(vkGetQueryPoolResults(dev.device(), fragmentQuery.get(), 0, 1,
                                           sizeof invocations, &invocations, sizeof invocations,
                                           VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
            st.fragmentInvocations += invocations;
        }
        if (exactFragments)
            st.fragments += c[VKH_COUNTER_FRAGMENTS];
        st.nodes += std::min<uint64_t>(needed, st.nodeCapacity);
        st.longestList = std::max(st.longestList, c[VKH_COUNTER_MAX_LIST]);
        st.walkedNodes += c[VKH_COUNTER_RESOLVED];
        st.tailNodes += c[VKH_COUNTER_TAIL];
        st.sortedPixels += c[VKH_COUNTER_UNSORTED];
        st.regionPixels += c[VKH_COUNTER_REGION_PIXELS];
        st.regionBarePixels += c[VKH_COUNTER_REGION_BARE];
        st.hairPixels += c[VKH_COUNTER_HAIR_PIXELS];
        return needed;
    }

    // The running image averaged over one more sample: the frame just
    // resolved, sample k of its grid.
    void accumulateSample(uint32_t k) {
        if (running.get() == VK_NULL_HANDLE || runningWidth != targets.width ||
            runningHeight != targets.height) {
            VKH_ASSERT_EQ(k, 0u); // a new size starts with its first sample
            dev.waitIdle();
            running = Image::create(dev, VK_IMAGE_TYPE_2D, {targets.width, targets.height, 1},
                                    kOutputFormat,
                                    VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
            runningWidth = targets.width, runningHeight = targets.height;
            VkCommandBuffer cmd = dev.beginCommands();
            transitionImage(cmd, running.get(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                            VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                            VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
            dev.submitAndWait(cmd);
        }
        VKH_ASSERT_LE(k, runningSamples); // in order: k = 0 restarts, else the next
        // The views change when the targets swap sizes: written each sample
        // (nothing is in flight between frames).
        DescriptorWrites w;
        accumulate.writeDescriptors(w, targets.output.view(), running.view());
        w.submit(dev.device());
        VkCommandBuffer cmd = dev.beginCommands();
        accumulate.record(cmd, targets.width, targets.height, k);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                      VK_ACCESS_2_MEMORY_READ_BIT);
        dev.submitAndWait(cmd);
        runningSamples = k + 1;
    }

    RgbaImage readOutput(bool fromRunning = false) {
        VkCommandBuffer cmd = dev.beginCommands();
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {targets.width, targets.height, 1};
        VkImage out = fromRunning ? running.get() : targets.output.get();
        transitionImage(cmd, out, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                        VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                        VK_ACCESS_2_TRANSFER_READ_BIT);
        vkCmdCopyImageToBuffer(cmd, out, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               targets.readback.get(), 1, &region);
        transitionImage(cmd, out, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                        VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                        VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
        dev.submitAndWait(cmd);
        RgbaImage img(targets.width, targets.height);
        std::memcpy(img.pixels.data(), targets.readback.mapped(), img.pixels.size() * 16);
        return img;
    }
};

Result<std::unique_ptr<HairRenderer>> HairRenderer::create(Device& device) {
    auto mesh = MeshPass::create(device);
    if (!mesh)
        return mesh.error();
    auto box = BoxSlicePass::create(device);
    if (!box)
        return box.error();
    auto clusters = ClusterSlicePass::create(device);
    if (!clusters)
        return clusters.error();
    auto append = AppendPass::create(device);
    if (!append)
        return append.error();
    auto resolve = ResolvePass::create(device);
    if (!resolve)
        return resolve.error();
    std::unique_ptr<HairRenderer> r(new HairRenderer(device));
    VkDevice dev = device.device();
    auto accumulate = AccumulatePass::create(device);
    if (!accumulate)
        return accumulate.error();
    r->m_impl.reset(new Impl{device, std::move(*mesh), std::move(*box), std::move(*clusters),
                             std::move(*append), std::move(*resolve), std::move(*accumulate),
                             GpuTimer(device)});
    Impl& m = *r->m_impl;
    if (device.pipelineStatistics()) {
        VkQueryPoolCreateInfo sqi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        sqi.queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS;
        sqi.queryCount = 1;
        sqi.pipelineStatistics = VK_QUERY_PIPELINE_STATISTIC_FRAGMENT_SHADER_INVOCATIONS_BIT;
        VkQueryPool sp = VK_NULL_HANDLE;
        VK_CHECK(vkCreateQueryPool(dev, &sqi, nullptr, &sp));
        m.fragmentQuery = UniqueQueryPool(dev, sp);
    }
    m.volumeSampler = makeLinearSampler(dev, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER);
    m.shadowSampler = makeLinearSampler(dev, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER,
                                        VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE);
    r->setShadowVolume(nullptr);
    m.frameUniforms = Buffer::create(device, sizeof(gpu::FrameUniforms),
                                     VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, kHostVisible);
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

void HairRenderer::setScene(const PreparedScene& scene) {
    // The meshes' levels of detail are CPU work alone (meshoptimizer), about
    // as long as packing the atlas: they are simplified beside it.
    auto lods = std::async(std::launch::async, [&scene] { return meshLods(scene.meshes); });
    setVolumes(texturePointers(scene.textures));
    setClusters(scene.rings);
    setShells(scene.shellVertices);
    setStrands(scene.strandPoints);
    m_impl->mesh.setMeshes(m_dev, scene.meshes, scene.meshImages, lods.get());
    m_impl->sceneChanged();
    setShadowVolume(&scene.shadows, scene.settings.lights);
}

void HairRenderer::setVolume(const texelgen::FuzzyTexture& tex) {
    setVolumes({&tex});
}

void HairRenderer::setVolumes(const std::vector<const texelgen::FuzzyTexture*>& textures) {
    VKH_ASSERT(!textures.empty());
    VKH_ASSERT_LE(textures.size(), size_t(VKH_MAX_HAIR_TEXTURES));
    m_dev.waitIdle();
    m_impl->atlas = uploadVolumeAtlas(m_dev, textures);
    m_impl->sceneChanged();
}

void HairRenderer::setClusters(const ClusterRings& rings) {
    m_impl->clusters.setClusters(m_dev, rings);
    m_impl->sceneChanged();
}

void HairRenderer::setShells(const std::vector<gpu::SliceVertex>& vertices) {
    m_dev.waitIdle();
    Impl& m = *m_impl;
    m.shellVertices = uint32_t(vertices.size());
    m.shells = {};
    if (!vertices.empty()) {
        const size_t bytes = vertices.size() * sizeof(gpu::SliceVertex);
        m.shells = Buffer::create(m_dev, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, kHostVisible);
        std::memcpy(m.shells.mapped(), vertices.data(), bytes);
    }
    m.sceneChanged();
}

void HairRenderer::setStrands(const std::vector<glm::uvec4>& points) {
    m_dev.waitIdle();
    Impl& m = *m_impl;
    const size_t bytes = points.size() * sizeof(glm::uvec4);
    VKH_ASSERT_LE(uint64_t(bytes), uint64_t(m_dev.properties().limits.maxStorageBufferRange));
    m.strandPoints = uint32_t(points.size());
    m.strandRankStart.fill(m.strandPoints);
    m.strandMaxWidth = 0.0f;
    m.strandLo = glm::vec3(INFINITY), m.strandHi = glm::vec3(-INFINITY);
    bool sorted = true;
    uint32_t rank = 0;
    m.strandRankStart[0] = 0;
    for (uint32_t i = 0; i < m.strandPoints; ++i) {
        const glm::vec3 p = gpu::strandPointPosition(points[i]);
        m.strandLo = glm::min(m.strandLo, p), m.strandHi = glm::max(m.strandHi, p);
        m.strandMaxWidth = std::max(m.strandMaxWidth, gpu::strandPointWidth(points[i]));
        const uint32_t r = gpu::strandPointRank(points[i]);
        sorted = sorted && r >= rank;
        for (; rank < r; ++rank)
            m.strandRankStart[rank + 1] = i;
    }
    if (!sorted) // every rank drawn; the shader still keeps each segment by its rank
        m.strandRankStart.fill(m.strandPoints);
    m.strandRankStart[0] = 0;
    m.strands = {};
    if (!points.empty()) {
        m.strands = Buffer::create(m_dev, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, kHostVisible);
        std::memcpy(m.strands.mapped(), points.data(), bytes);
    }
    m.sceneChanged();
}

void HairRenderer::setMeshes(const std::vector<MeshPrimitive>& meshes,
                             const std::vector<MeshImage>& images) {
    m_impl->mesh.setMeshes(m_dev, meshes, images);
    m_impl->sceneChanged();
}

void HairRenderer::moveMeshes(const std::vector<MeshPrimitive>& meshes) {
    m_impl->mesh.moveMeshes(m_dev, meshes);
    m_impl->sceneChanged();
}

void HairRenderer::setShadowVolume(const ShadowVolume* v, const std::vector<Light>& lights) {
    m_dev.waitIdle();
    m_impl->shadow = uploadShadowTexture(m_dev, v, lights);
    m_impl->sceneChanged();
}

Status HairRenderer::checkFrameSize(uint32_t outWidth, uint32_t outHeight,
                                    uint32_t supersample) const {
    const uint64_t w64 = uint64_t(outWidth) * supersample, h64 = uint64_t(outHeight) * supersample;
    const std::string asked =
        supersample > 1 ? " at --antialias " + std::to_string(supersample) : std::string();
    if (w64 > UINT32_MAX || h64 > UINT32_MAX)
        return makeError("--size ", outWidth, "x", outHeight, asked, ": too large");
    const uint32_t width = uint32_t(w64), height = uint32_t(h64);
    const std::string rendered = supersample > 1 ? " (rendered at " + std::to_string(width) + "x" +
                                                       std::to_string(height) + ")"
                                                 : std::string();
    const VkPhysicalDeviceLimits& lim = m_dev.properties().limits;
    if (width > lim.maxImageDimension2D || height > lim.maxImageDimension2D)
        return makeError("--size ", outWidth, "x", outHeight, asked, rendered, ": ", m_dev.name(),
                         " makes images of at most ", lim.maxImageDimension2D, " pixels a side");
    const uint64_t pixels = uint64_t(width) * height;
    // The largest per-pixel targets (frame_targets.cpp): the RGBA32F output
    // and its read-back copy in one allocation each, the 64-bit list heads
    // bound whole as one storage buffer.
    struct Need {
        const char* what;
        uint64_t bytesPerPixel, limit;
    };
    const Need needs[] = {{"the RGBA32F frame", 16, m_dev.maxAllocation()},
                          {"its read-back copy", 16, m_dev.maxAllocation()},
                          {"the per-pixel list heads (one storage binding)", 8,
                           std::min<uint64_t>(lim.maxStorageBufferRange, m_dev.maxAllocation())}};
    uint64_t maxPixels = UINT64_MAX; // the most any target allows
    for (const Need& n : needs)
        maxPixels = std::min(maxPixels, n.limit / n.bytesPerPixel);
    const auto mib = [](uint64_t bytes) {
        char b[32];
        std::snprintf(b, sizeof b, "%.2f MiB", double(bytes) / double(1u << 20));
        return std::string(b);
    };
    for (const Need& n : needs)
        if (pixels * n.bytesPerPixel > n.limit) {
            const uint32_t side = uint32_t(std::sqrt(double(maxPixels)));
            return makeError("--size ", outWidth, "x", outHeight, asked, rendered, ": ", n.what,
                             " would need ", mib(pixels * n.bytesPerPixel), ", more than ",
                             m_dev.name(), " allows (", mib(n.limit), "); at most ", maxPixels,
                             " pixels fit, e.g. ", side, "x", side,
                             supersample > 1 ? " (" + std::to_string(side / supersample) + "x" +
                                                   std::to_string(side / supersample) + asked + ")"
                                             : std::string());
        }
    return {};
}

uint64_t HairRenderer::maxNodePoolBytes() const {
    // The pool is one storage binding (and node indices are 31-bit).
    return std::min<uint64_t>(m_dev.properties().limits.maxStorageBufferRange, 1ull << 31);
}

Status
HairRenderer::checkVolumes(const std::vector<const texelgen::FuzzyTexture*>& textures) const {
    if (textures.size() > VKH_MAX_HAIR_TEXTURES)
        return makeError("the hair uses ", textures.size(),
                         " fuzzy textures; a frame holds at most ", VKH_MAX_HAIR_TEXTURES);
    auto l = planVolumeAtlas(textures, m_dev.properties().limits.maxImageDimension3D,
                             m_dev.maxAllocation());
    if (!l)
        return makeError(l.error().message, " (", m_dev.name(), ")");
    return {};
}

Status HairRenderer::checkClusters(const ClusterRings& rings, const RenderSettings& s) const {
    const ClusterStretches st = ClusterStretches::from(rings);
    const uint64_t need = coarsestSlots(st, s) * 6 * sizeof(gpu::SliceVertex);
    const uint64_t limit =
        std::min<uint64_t>(m_dev.properties().limits.maxStorageBufferRange, m_dev.maxAllocation());
    if (need <= limit)
        return {};
    const size_t clusters = st.cluster.empty() ? 0 : st.cluster.back() + 1;
    return makeError(clusters, " clusters (", st.size(), " stretches between contours) need ",
                     (need + (1u << 20) - 1) >> 20,
                     " MiB of slice vertices even at the coarsest "
                     "level of detail, more than ",
                     m_dev.name(), " binds at once (", limit >> 20,
                     " MiB): use fewer clusters (a grow rule's count) or fewer "
                     "contours (shorter or straighter clusters)");
}

VkImage HairRenderer::outputImage() const {
    return m_impl->showRunning ? m_impl->running.get() : m_impl->targets.output.get();
}

VkExtent2D HairRenderer::outputSize() const {
    return {m_impl->targets.width, m_impl->targets.height};
}

std::vector<gpu::SliceVertex> HairRenderer::readClusterVertices() {
    return m_impl->clusters.readVertices(m_dev);
}

RgbaImage HairRenderer::render(const RenderSettings& s, const VolumePlacement& placement,
                               FrameStats* statsOut, bool readback) {
    const uint32_t n = std::max(1u, s.supersample);
    if (n == 1)
        return renderSamples(s, placement, statsOut, readback);
    // Supersampling: every pass runs at n× the size; the level-of-detail
    // thresholds are in output pixels, so they scale too, and the slices
    // (hence the look) are those of the one-sample frame.
    RenderSettings big = s;
    big.width *= n, big.height *= n;
    big.supersample = 1;
    big.clusterSlicePixels *= float(n);
    big.clusterSpanPixels *= float(n);
    big.meshLodPixels *= float(n);
    big.strandLodPixels *= float(n);
    RgbaImage img = renderSamples(big, placement, statsOut, readback);
    if (statsOut)
        statsOut->supersample = n;
    return readback ? boxDownsample(img, n) : img;
}

RgbaImage HairRenderer::renderProgressive(const RenderSettings& s, uint32_t sample,
                                          const VolumePlacement& placement, FrameStats* statsOut,
                                          bool readback) {
    const uint32_t n = std::max(1u, s.supersample);
    VKH_ASSERT_LT(sample, n * n);
    // One sample a pixel at the sample's place; the level-of-detail
    // thresholds stay in output pixels, as render() keeps them, so every
    // sample draws the slices of the supersampled frame.
    RenderSettings one = s;
    one.supersample = 1;
    renderSamples(one, placement, statsOut, false, subPixelSample(n, sample));
    m_impl->accumulateSample(sample);
    m_impl->showRunning = true;
    return readback ? m_impl->readOutput(true) : RgbaImage{};
}

RgbaImage HairRenderer::renderSamples(const RenderSettings& s, const VolumePlacement& placement,
                                      FrameStats* statsOut, bool readback, const SubPixel& sub) {
    const auto wall0 = std::chrono::steady_clock::now();
    Impl& m = *m_impl;
    m.showRunning = false;
    VKH_ASSERT(m.atlas.firstResolution[0] > 0); // setVolumes first
    const uint64_t nodeBytes =
        std::min<uint64_t>(std::max<uint64_t>(s.nodePoolBytes, 1u << 16), maxNodePoolBytes());
    FrameStats st;
    st.nodeCapacity = nodeBytes / gpu::kNodeBytes;

    // Resources for this frame: cluster slices planned, targets sized.
    bool rewrite = m.clusters.prepare(m_dev, s);
    rewrite |= m.ensureTargets(s, nodeBytes);
    if (rewrite || m.descriptorsStale)
        m.writeDescriptors();
    const bool shadowsOn = s.shadows && m.shadow.present;
    const gpu::FrameUniforms u =
        m.uniforms(s, placement, uint32_t(st.nodeCapacity), shadowsOn, sub);
    std::memcpy(m.frameUniforms.mapped(), &u, sizeof u);
    st.slices = m.clusters.slices();
    st.sliceTriangles = 2ull * m.clusters.slots();
    if (s.drawVolumeBox)
        st.slices +=
            uint32_t(std::clamp(std::ceil((u.boxRange.y - u.boxRange.x) / u.forward.w), 0.0f,
                                float(std::min(s.maxSlices, BoxSlicePass::kMaxSlices))));

    // Mesh, slice, and — unless the last frame at this size fitted easily (in
    // three quarters of the pool: a view that moved a little still fits, and
    // one that does not is split and redrawn) — the counting pre-pass that tells how many nodes
    // each tile will get, so that buckets are planned before anything is appended. With no frame at
    // this size yet, a large pool is tried without counting: a frame that
    // overflows is still split and redrawn, only later.
    const uint64_t pixels = uint64_t(s.width) * s.height;
    const uint64_t lastNodes = m.targets.lastNodes;
    const bool countFirst =
        s.planBuckets &&
        (lastNodes == UINT64_MAX ? st.nodeCapacity < kOptimisticNodesPerPixel * pixels
                                 : lastNodes > st.nodeCapacity / 4 * 3);
    m.timer.clear();
    m.drawGeometry(s, u.background, countFirst);

    // Append and resolve, bucket by bucket.
    std::deque<PixelRect> todo;
    if (countFirst)
        for (const PixelRect& r : planBuckets(
                 static_cast<const uint32_t*>(m.targets.tileCounts.mapped()), m.targets.tilesX,
                 m.targets.tilesY, s.width, s.height, st.nodeCapacity * 9 / 10))
            todo.push_back(r);
    else
        todo.push_back({0, 0, s.width, s.height});
    Progress shown("vkhair: rendering", pixels, s.progress);
    while (!todo.empty()) {
        const PixelRect r = todo.front();
        todo.pop_front();
        const uint64_t needed = m.drawBucket(s, r, shadowsOn, st);
        if (needed > st.nodeCapacity && r.area() > 1) {
            ++st.overflowedPasses;
            for (const PixelRect& part : splitOverflow(r, needed, st.nodeCapacity))
                todo.push_back(part);
        } else {
            shown.advance(r.area());
        }
    }
    shown.finish();

    st.meshMs = m.timer.ms("mesh");
    st.sliceMs = m.timer.ms("slice");
    st.countMs = m.timer.ms("count");
    st.appendMs = m.timer.ms("append");
    st.resolveMs = m.timer.ms("resolve");
    st.gpuMs = st.meshMs + st.sliceMs + st.countMs + st.appendMs + st.resolveMs;
    m.targets.lastNodes = st.nodes;
    RgbaImage img = readback ? m.readOutput() : RgbaImage{};
    st.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count();
    if (statsOut)
        *statsOut = st;
    return img;
}

} // namespace vkh
