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
#include "engine/scene/render_settings.h"
#include "engine/scene/rgba_image.h"
#include "engine/scene/shadow_volume.h"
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
// |a - b| scaled up for viewing.
RgbaImage diffImage(const RgbaImage& a, const RgbaImage& b, float gain = 8.0f);

} // namespace vkh
