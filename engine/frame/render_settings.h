#pragma once
// Everything that decides a hair image besides the volume itself, with the
// defaults `vkhair render` uses. Shared by the GPU renderer and the CPU
// reference, so both see the same frame.
//
//   RenderSettings s;  s.width = 256;  s.height = 256;
//   s.camera = Camera::orbit({0, 0, 0}, 30, 20, 2.2f);
//   gpu::FrameUniforms u = makeFrameUniforms(s, volumePlacement, {64, 64, 64});
#include "engine/frame/camera.h"
#include "shared/gpu_types.h"

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

namespace vkh {

struct Light {
    bool point = false;                 // false: directional
    glm::vec3 vector{0.5f, 0.8f, 0.6f}; // direction to the light, or its position
    glm::vec3 color{1.0f, 1.0f, 1.0f};
    bool shadow = true; // a directional light: shadowed by hair and meshes (the first two)
    // What its highlights are scaled by, 0 … 1 (Blender's light Specular):
    // a fill or rim light can light the hair without drawing a highlight.
    float specular = 1.0f;
    bool operator==(const Light&) const = default;
};

struct Shading {
    glm::vec3 hairColor{0.55f, 0.36f, 0.2f}; // linear albedo
    float ambient = 0.12f;
    // hairColor is the albedo: a strand across a unit white light, seen from
    // the light, unshadowed, returns ambient + Kd = 1 times it (the defaults
    // add to 1), so a lock under a white key light averages to its colour.
    float kd = 0.88f;          // Kajiya–Kay diffuse, eq. 6.1
    float ks = 0.3f;           // Kajiya–Kay specular, eq. 6.2 (the thesis's k_a)
    float exponent = 40.0f;    // Phong exponent p
    float densityScale = 1.0f; // optical depth per unit density per cell crossed
    // The hair model: Kajiya–Kay (thesis eq. 6.1–6.2), or separate R, TRT and
    // TT lobes (shaders/shared/kajiya_kay.h, hairResponse) where Ks is the R
    // strength, the TRT lobe 0.6·Ks tinted by the albedo.
    enum class Model { kKajiyaKay = 0, kLobes = 1 } model = Model::kKajiyaKay;
    float lobeShiftDegrees =
        -7.0f; // α: the R lobe's lean towards the root (its band on a lock: tipwards)
    float lobeWidthDegrees = 8.0f; // β: its longitudinal width
    float transmission = 0.5f;     // TT strength (light from behind the hair)
    bool operator==(const Shading&) const = default;
};

struct RenderSettings {
    uint32_t width = 512, height = 512;
    // Antialiasing: the frame is rendered at this many samples a pixel along
    // each axis (width·n × height·n) and box-filtered down (HairRenderer).
    // Level-of-detail thresholds stay in output pixels. 1: one sample a pixel.
    uint32_t supersample = 1;
    Camera camera = Camera::orbit({0.0f, 0.0f, 0.0f}, 30.0f, 20.0f, 2.2f);
    // The world box of everything the frame draws (prepareScene fills it):
    // the camera's near and far planes hold it (Camera::clippedTo, frameCamera).
    // Empty (lo > hi): the camera's own planes.
    glm::vec3 boundsMin{1.0f}, boundsMax{-1.0f};
    std::vector<Light> lights{Light{}, Light{false, {-0.6f, 0.3f, -0.7f}, {0.35f, 0.38f, 0.45f}}};
    Shading shading;                // material 0
    std::vector<Shading> materials; // materials 1 … (clusters refer to them by index)
    glm::vec4 background{0.0f, 0.0f, 0.0f, 0.0f}; // straight (not premultiplied) linear RGBA
    float sliceSpacing = 1.0f; // slices per cell crossed along the view, inverted: 1 = one per cell
    float alphaCutoff = 1.0f / 1024.0f; // samples fainter than this are dropped
    uint32_t maxSlices = 4096;
    uint64_t nodePoolBytes = 128ull << 20; // per-pixel list node pool (16 bytes a node)
    bool drawVolumeBox = true;             // the bare texture's unit cube (scenes draw clusters)
    float clusterSliceDegrees = 5.0f;      // contour angle between cluster slices (thesis: 4–5°)
    // Level of detail: a stretch whose contour is D pixels across on screen
    // gets at most ⌈D / clusterSlicePixels⌉ slices (at least 4), thicker so
    // the opacity is the same; 0 = always the full angle step (the thesis).
    float clusterSlicePixels = 4.0f;
    // Level of detail along a cluster: consecutive stretches are sliced as one
    // span where the contours it skips lie within this many pixels of the
    // span's (engine/hair/cluster_lod.h); 0 = every stretch on its own. Only
    // with clusterSlicePixels > 0. Off by default: at a quarter pixel it cut
    // fig7_9's triangles by 12% at 256² but moved the curly clusters of fig7_7
    // outside their golden's tolerance; the viewer's moving frames use it.
    float clusterSpanPixels = 0.0f;
    // Merged slices: each drawn cluster slice stands for this many consecutive
    // ones (1 … VKH_MAX_SLICE_MERGE), sampled along the eye ray in the
    // fragment stage and appended as one node; 1 = one node a slice. Only with
    // clusterSlicePixels > 0 (the thesis's slicing draws every slice).
    uint32_t clusterSliceMerge = 4;
    // Light through hair: used when the renderer holds a shadow volume
    // (HairRenderer::setShadowVolume) and this is on.
    bool shadows = true;
    uint32_t shadowResolution = 64; // voxels along the shadow grid's longest side
    bool reverseSliceOrder = false; // testing: draw slices near to far (lists arrive unsorted)
    bool planBuckets = true; // counting pre-pass when needed; false: discover overflow by trying
    // Exact statistics (costs time): walk whole lists for the longest, and
    // count fragments in the shader (FrameStats::fragments).
    bool fullListStats = true;
    // Otherwise, approximate fragment counts from a pipeline-statistics query
    // (FrameStats::fragmentInvocations); off for timing, where it costs ~10%
    // of the append pass on lavapipe.
    bool fragmentQuery = true;
    // Meshes may be drawn at a coarser level of detail whose error is at most
    // this many pixels (engine/geometry/mesh_lod.h); 0: always the full mesh.
    float meshLodPixels = 0.0f;
    // Explicit strands thinner than this many pixels are drawn as a random,
    // seeded subset (each strand's rank, shared/strand_points.h), widened so
    // that the expected coverage of every pixel is the full strands'
    // (stochastic simplification, strand_append.vert); 0: every strand.
    // `vkhair render` uses 0.5; the library's callers get every strand.
    float strandLodPixels = 0.0f;
    // A progress line on stderr (on a terminal) for frames over a second,
    // counting the pixels of finished buckets.
    bool progress = false;
    bool operator==(const RenderSettings&) const = default; // (the viewer renders on change)
};

// Where the fuzzy texture's unit cube sits in the world. The default stands
// it up centred on the origin: texture x → world x, texture z (the hair's
// growth direction) → world +Y, texture y → world −Z.
struct VolumePlacement {
    glm::mat4 texToWorld;
    static VolumePlacement standing(float size = 1.0f);
};

// Where a frame samples its pixels: one sample of a grid of grid × grid a
// pixel, at `offset` pixels from the pixel's centre (x right, y down the
// image). The default is the centre, one sample a pixel. Pixel-sized
// minimums (a strand's drawn width) are then 1/grid of a pixel, so that
// the grid's frames, averaged, are the frame rendered grid× wider and
// higher and box-filtered down (HairRenderer::renderProgressive).
struct SubPixel {
    glm::vec2 offset{0.0f};
    uint32_t grid = 1;
};
// Sample k (0 ≤ k < n²) of an n × n grid, in the order progressive
// refinement takes them: each prefix spread over the pixel (the four
// quadrants before any second sample in one), every cell once.
SubPixel subPixelSample(uint32_t n, uint32_t k);

// The camera the frame is drawn with: s.camera with its near and far planes
// fitted to s's bounds (unless the camera fixes them).
Camera frameCamera(const RenderSettings& s);

// The per-frame constants of the hair passes: view, shading, and the slicing
// geometry (spacing from the texture's resolution along the view, the box's
// extent along the view), for the frame's samples at `sub`.
gpu::FrameUniforms makeFrameUniforms(const RenderSettings& s, const VolumePlacement& v,
                                     std::array<uint32_t, 3> resolution, uint32_t nodeCapacity,
                                     const SubPixel& sub = {});

} // namespace vkh
