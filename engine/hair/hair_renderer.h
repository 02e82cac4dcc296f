#pragma once
// The hair renderer: a frame is the passes of thesis §6.1–6.2 on today's GPUs,
// in this order (one file each, this folder's README):
//   mesh     opaque meshes over the background, with depth   (mesh_pass.h)
//   slice    view-facing slices through the texture's box and the clusters
//                                                            (slice_passes.h)
//   count    optional pre-pass: nodes per tile, to plan buckets (append_pass.h)
//   append   fragments into per-pixel linked lists            (append_pass.h)
//   resolve  lists sorted, shaded and composited over the meshes (resolve_pass.h)
// Memory is bounded by the node pool: the frame is cut into screen buckets
// that fit (bucket_plan.h, thesis §7.4); a bucket that still overflows (the
// counter says so) is split and redone, until every fragment has fit.
//
//   auto r = HairRenderer::create(device);            // Result
//   (*r)->setScene(prepared);                         // or setVolumes/setClusters/...
//   FrameStats st;
//   RgbaImage img = (*r)->render(settings, VolumePlacement::standing(), &st);
#include "common/result.h"
#include "engine/frame/render_settings.h"
#include "engine/frame/rgba_image.h"
#include "engine/geometry/gltf_mesh.h"
#include "engine/hair/frame_stats.h"
#include "engine/light/shadow_volume.h"
#include "engine/scene/cluster_geometry.h"
#include "engine/scene/scene_setup.h"
#include "engine/vk/device.h"
#include "shared/gpu_types.h"
#include "texelgen/fuzzy_texture.h"

#include <memory>
#include <vector>

namespace vkh {

class HairRenderer {
  public:
    static Result<std::unique_ptr<HairRenderer>> create(Device& device);
    ~HairRenderer();

    // Everything a prepared scene draws: its textures, clusters, meshes and
    // light through hair (for its settings' lights).
    void setScene(const PreparedScene& scene);
    void setVolume(const texelgen::FuzzyTexture& tex);
    // Several fuzzy textures (at most VKH_MAX_HAIR_TEXTURES); clusters pick
    // theirs by index (ClusterRing::params.w), the bare box draws the first.
    void setVolumes(const std::vector<const texelgen::FuzzyTexture*>& textures);
    // Generalized-cylinder clusters to slice and draw (with the textures set
    // by setVolumes, tiled along each cluster). Empty: none.
    void setClusters(const ClusterRings& rings);
    // Short hair's shells and fins (engine/grooming/drape_shell.h), triangles,
    // drawn as they are every frame. Empty: none.
    void setShells(const std::vector<gpu::SliceVertex>& vertices);
    // Explicit strands' points (shared/strand_points.h: xyz, width, material,
    // end of strand), drawn as camera-facing ribbons of their width, at least
    // a pixel wide with coverage as opacity. At most one storage binding
    // (prepareScene refuses more). Empty: none.
    void setStrands(const std::vector<glm::uvec4>& points);
    // Opaque meshes (world space) drawn before the hair, which they hide and
    // which hair is composited over. Base-colour textures are `images` (at
    // most VKH_MAX_MESH_TEXTURES). Empty: none.
    void setMeshes(const std::vector<MeshPrimitive>& meshes,
                   const std::vector<MeshImage>& images = {});
    // The meshes last set, moved (the same primitives and vertex counts:
    // an animation's frame): their levels of detail are kept, not rebuilt.
    void moveMeshes(const std::vector<MeshPrimitive>& meshes);
    // Light through hair (engine/light/shadow_volume.h) for the lights it was
    // built for; nullptr: none. Applied in frames with RenderSettings::shadows.
    void setShadowVolume(const ShadowVolume* volume, const std::vector<Light>& lights = {});

    // Whether a frame of this size fits the device: every per-pixel target in
    // one allocation and, where a shader binds it whole, in one storage
    // binding. An Error says which target, how much, the device's limit and
    // the largest square frame that fits; render() assumes this passed.
    // `supersample`: the frame is rendered that many times wider and higher.
    Status checkFrameSize(uint32_t width, uint32_t height, uint32_t supersample = 1) const;

    // Whether these clusters' slices fit the device's slice-vertex binding at
    // the coarsest level of detail (the fewest slices, no end-on disks), which
    // a frame coarsens towards until it fits. An Error names the clusters, the need and the
    // limit; call it before setClusters/setScene.
    Status checkClusters(const ClusterRings& rings, const RenderSettings& s) const;
    // Whether these textures fit one atlas on this device (its largest 3D
    // image and allocation); call it before setVolumes/setScene.
    Status checkVolumes(const std::vector<const texelgen::FuzzyTexture*>& textures) const;
    // The largest node pool a frame uses (one storage binding); a larger
    // RenderSettings::nodePoolBytes is lowered to it.
    uint64_t maxNodePoolBytes() const;

    // readback = false leaves the frame on the GPU only (outputImage(), in
    // VK_IMAGE_LAYOUT_GENERAL) and returns an empty image: the viewer's path.
    // With s.supersample = n > 1 the frame is rendered at n× the size (the
    // statistics count its samples) and the returned image box-filtered down.
    RgbaImage render(const RenderSettings& s, const VolumePlacement& placement, FrameStats* stats,
                     bool readback = true);
    // Progressive refinement (the viewer's still view): sample k (0 ≤ k < n²,
    // n = s.supersample) of the frame render(s) gives, drawn as a one-sample
    // frame at that sample's place in each pixel (subPixelSample(n, k)) and
    // averaged into a running image of the output size; k = 0 starts it
    // again, and samples come in order (0, 1, …) at one size. After all n²
    // the running image is render(s)'s within float rounding. The statistics
    // are the sample's frame's; readback returns the running image.
    //
    //   for (uint32_t k = 0; k < n * n; ++k)
    //       renderer.renderProgressive(s, k, placement, &stats, false);  // present each
    RgbaImage renderProgressive(const RenderSettings& s, uint32_t sample,
                                const VolumePlacement& placement, FrameStats* stats,
                                bool readback = true);
    // The last frame: premultiplied linear RGBA32F, layout GENERAL, of
    // outputSize() (render(): the supersampled size, which a filtering blit
    // brings down; renderProgressive(): the running image, at the output size).
    VkImage outputImage() const;
    VkExtent2D outputSize() const;

    // Testing: the cluster slice vertices the last frame generated, in
    // stretch-major order as the compute pass wrote them.
    std::vector<gpu::SliceVertex> readClusterVertices();

  private:
    explicit HairRenderer(Device& d);
    RgbaImage renderSamples(const RenderSettings& s, const VolumePlacement& placement,
                            FrameStats* stats, bool readback, const SubPixel& sub = {});
    struct Impl;
    Device& m_dev;
    std::unique_ptr<Impl> m_impl;
};

} // namespace vkh
