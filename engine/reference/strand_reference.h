#pragma once
// CPU reference for explicit strands' opacity: each segment's ribbon in
// screen space by the definition the GPU path follows (its projected width,
// drawn at least a pixel wide, the width's share of that as opacity), every
// pixel centre inside a ribbon given that opacity, and a pixel's opacities
// composited as 1 − Π(1 − α), which no order changes. It shares no code with
// strand_append.vert or the lists, so it checks the ribbons, the coverage and
// the compositing of strand nodes; shading is the clusters' (already checked).
//
//   RgbaImage ref = renderStrandOpacity(scene.strandPoints, settings); // alpha only
#include "engine/frame/render_settings.h"
#include "engine/frame/rgba_image.h"

#include <glm/vec4.hpp>
#include <vector>

namespace vkh {

// Points as HairRenderer::setStrands takes them (shared/strand_points.h).
// Returns an image whose alpha is the strands' opacity (rgb 0).
RgbaImage renderStrandOpacity(const std::vector<glm::uvec4>& points, const RenderSettings& s);

} // namespace vkh
