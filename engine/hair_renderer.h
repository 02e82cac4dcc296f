#pragma once
// The hair passes of thesis §6.1–6.2 on today's GPUs:
//   slice   (compute) view-facing slices through the fuzzy texture's box, with
//           3D texture coordinates, into a vertex buffer + indirect draw args;
//   append  (raster)  density is opacity; empty samples leave first; the rest
//           are shaded (Kajiya–Kay) and appended to per-pixel linked lists
//           (atomic counter, r32ui head image, one node pool);
//   resolve (compute) each list sorted by depth (stable tie-break on colour)
//           and blended front to back over the background.
// Memory is bounded by the node pool. A counting pre-pass (skipped when the
// last frame at this size fitted easily) counts the nodes each 32×32 tile
// will get, and the frame is cut into screen buckets that fit (thesis §7.4).
// Should a bucket still need more nodes than the pool holds (the counter says
// so), it is split and redone, until every fragment has fit.
//
//   auto r = HairRenderer::create(device);
//   (*r)->setVolume(texture);
//   FrameStats st;
//   RgbaImage img = (*r)->render(settings, VolumePlacement::standing(), &st);
#include "common/result.h"
#include "engine/scene/cluster_geometry.h"
#include "engine/device.h"
#include "engine/scene/gltf_mesh.h"
#include "engine/gpu_resources.h"
#include "engine/scene/render_settings.h"
#include "engine/scene/rgba_image.h"
#include "engine/scene/shadow_volume.h"
#include "texelgen/fuzzy_texture.h"

#include <array>
#include <memory>
#include <string>

namespace vkh {

struct FrameStats {
    uint32_t slices = 0;
    // Rasterized by the append pass (all buckets), counted exactly — only in
    // frames with RenderSettings::fullListStats where pipeline statistics
    // exist (counting costs an atomic a fragment), otherwise 0.
    uint64_t fragments = 0;
    // The same from a pipeline-statistics query, free but approximate: it may
    // include helper invocations (lavapipe's does, ~10% more). 0 if unsupported.
    uint64_t fragmentInvocations = 0;
    uint64_t nodes = 0; // appended to lists (all buckets)
    uint32_t longestList = 0;
    uint64_t tailNodes = 0;    // nodes past the exact-sort limit
    uint64_t sortedPixels = 0; // pixels whose lists arrived out of order and were sorted
    uint32_t buckets = 0;      // 1 when everything fit at once
    // Coverage report: pixels where a mesh region hair grows from is the
    // nearest mesh, and those of them under hair of opacity < 0.5.
    uint64_t regionPixels = 0, regionBarePixels = 0;
    double bareFraction() const { return regionPixels ? double(regionBarePixels) / double(regionPixels) : 0.0; }
    uint32_t overflowedPasses = 0;
    uint64_t nodeCapacity = 0;
    double meshMs = 0, sliceMs = 0, countMs = 0, appendMs = 0, resolveMs = 0; // GPU timestamps
    double gpuMs = 0;  // mesh + slice + count + append + resolve
    double wallMs = 0; // host time for the whole frame, readback included
};

class HairRenderer {
  public:
    static Result<std::unique_ptr<HairRenderer>> create(Device& device);
    ~HairRenderer();

    void setVolume(const texelgen::FuzzyTexture& tex);
    // Several fuzzy textures (at most VKH_MAX_HAIR_TEXTURES); clusters pick
    // theirs by index (ClusterRing::params.w), the bare box draws the first.
    void setVolumes(const std::vector<const texelgen::FuzzyTexture*>& textures);
    // Generalized-cylinder clusters to slice and draw (with the textures set
    // by setVolumes, tiled along each cluster). Empty: none.
    void setClusters(const ClusterRings& rings);
    // Opaque meshes (world space) drawn before the hair, which they hide and
    // which hair is composited over. Empty: none.
    // Base-colour textures are `images` (at most VKH_MAX_MESH_TEXTURES).
    void setMeshes(const std::vector<MeshPrimitive>& meshes,
                   const std::vector<MeshImage>& images = {});
    // Light through hair (engine/scene/shadow_volume.h) for the lights it was
    // built for; nullptr: none. Applied in frames with RenderSettings::shadows.
    void setShadowVolume(const ShadowVolume* volume, const std::vector<Light>& lights = {});
    // readback = false leaves the frame on the GPU only (outputImage(), in
    // VK_IMAGE_LAYOUT_GENERAL) and returns an empty image: the viewer's path.
    RgbaImage render(const RenderSettings& s, const VolumePlacement& placement, FrameStats* stats,
                     bool readback = true);
    // The last frame: premultiplied linear RGBA32F, layout GENERAL.
    VkImage outputImage() const;

    // Benchmark baseline: fills about `fragments` textured, alpha-blended
    // fragments as full-screen passes at width×height (after a render at that
    // size); returns the GPU time and the exact number filled.
    // Testing: the cluster slice vertices the last frame generated, in
    // stretch-major order as the compute pass wrote them.
    std::vector<gpu::SliceVertex> readClusterVertices();

    struct BaselineFill {
        double ms;
        uint64_t fragments;
    };
    BaselineFill baselineFill(uint32_t width, uint32_t height, uint64_t fragments);

  private:
    explicit HairRenderer(Device& d);
    struct Impl;
    Device& m_dev;
    std::unique_ptr<Impl> m_impl;
};

// How many pieces each slice of the stretch between rings a and b is cut into
// across, so that a bent contour's slices follow the bend (1 unbent).
uint32_t clusterSlicePieces(const gpu::ClusterRing& a, const gpu::ClusterRing& b);

// Directory with the compiled shaders: $VKHAIR_SHADER_DIR, else the build's.
std::string shaderDirectory();

} // namespace vkh
