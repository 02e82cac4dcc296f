#pragma once
// A quick look at a bake without the renderer: one PNG with two panels side by
// side — left, the density composited front to back along `axis` (nearer
// hair brighter; curls show as waves); right,
// the slice through the middle of that axis, coloured by |tangent| and
// brightened by density. Panels are scaled up (nearest) to at least 256 px.
//
//   VKH_TRY(writePreview("x.png", texture, 1 /* project along y */));
#include "common/result.h"
#include "texelgen/fuzzy_texture.h"

#include <string>

namespace vkh::texelgen {

Status writePreview(const std::string& path, const FuzzyTexture& t, int axis);

} // namespace vkh::texelgen
