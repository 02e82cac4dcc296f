#pragma once
// CPU reference renderer for fuzzy textures: the 1989 texel method — march
// each pixel's ray through the volume, sample density and tangent with
// trilinear filtering, shade with the same Kajiya–Kay code, composite front
// to back. It shares no code with the GPU path beyond the frame constants
// (makeFrameUniforms) and the shading formula, so it checks slicing,
// rasterization, list building, sorting and blending independently.
//
// Sampling: kSlicePlanes samples each ray exactly where it meets the GPU's
// slice planes (the same depths), for a tight comparison; kFineSteps marches
// at `stepCells` spacing, to see what the slicing itself costs.
//
//   RgbaImage ref = renderReference(texture, settings, VolumePlacement::standing());
#include "engine/frame/render_settings.h"
#include "engine/frame/rgba_image.h"
#include "engine/light/shadow_volume.h"
#include "texelgen/fuzzy_texture.h"

namespace vkh {

enum class ReferenceSampling { kSlicePlanes, kFineSteps };

// `shadows`: light through hair (shadow_volume.h) applied as the GPU does,
// when given and RenderSettings::shadows is on.
RgbaImage renderReference(const texelgen::FuzzyTexture& tex, const RenderSettings& s,
                          const VolumePlacement& placement,
                          ReferenceSampling sampling = ReferenceSampling::kSlicePlanes,
                          float stepCells = 0.25f, int threads = 0,
                          const ShadowVolume* shadows = nullptr);

// Image differences, for golden and reference tests.
struct ImageDiff {
    double rmse = 0.0;         // over all channels, in [0, 1] units
    double maxError = 0.0;     // largest channel difference
    double failFraction = 0.0; // pixels with any channel off by more than the threshold
};
ImageDiff compareImages(const RgbaImage& a, const RgbaImage& b, double threshold);
// How alike two renders of the same hair are (vkhair fit's measure,
// docs/fitting.md): the alpha silhouettes' intersection over union (alpha >
// `alphaThreshold`, each mask dilated by `dilate` pixels before the
// intersection is taken, so a one-pixel shift is no loss), and the RMS of RGB
// (as stored: linear premultiplied for EXR) over the pixels either image
// covers. Sizes must match (else iou 0, rms 1).
struct Likeness {
    double iou = 0.0;
    double rms = 1.0;
    size_t coveredA = 0, coveredB = 0, union_ = 0;
};
Likeness compareLikeness(const RgbaImage& a, const RgbaImage& b, double alphaThreshold = 0.1,
                         int dilate = 1);
// How alike two renders of the same hair are where the hair is (issue #27's
// measure): RMS of RGB over the pixels where either image differs from
// `bare`, the same view rendered without hair, by more than `threshold` in
// some channel — the hair and the shadows it casts — so that background and
// face do not dilute it. `pixels` is how many that region holds. Sizes must
// match (else rms 1).
struct RegionRms {
    double rms = 1.0;
    double bias[3] = {0, 0, 0}; // mean a - b of each of R, G, B over the region
    size_t pixels = 0;
};
RegionRms compareOverHair(const RgbaImage& a, const RgbaImage& b, const RgbaImage& bare,
                          double threshold = 0.004);
// |a - b| scaled up for viewing.
RgbaImage diffImage(const RgbaImage& a, const RgbaImage& b, float gain = 8.0f);

} // namespace vkh
