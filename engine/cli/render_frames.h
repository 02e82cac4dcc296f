#pragma once
// `vkhair render … --frames A:B`: an animation's frames (render_frames.cpp).
//
//   if (!flags.frameRange.empty()) return runRenderFrames(flags, settings);
#include "common/result.h"
#include "engine/cli/render_flags.h"

namespace vkh {

// `pattern` with its one %d or %0Nd replaced by `frame` (an error naming
// the flag where it has none, or more than one).
Result<std::string> framePath(const std::string& pattern, int frame);
int runRenderFrames(const RenderFlags& flags, RenderSettings settings);

} // namespace vkh
