#pragma once
// `vkhair render`: one image of a scene, strand model or bare texture (PNG or
// EXR), headless, on the GPU or with the CPU reference (--reference).
//
//   RenderFlags f;  CLI::App* render = addRenderCommand(app, f);
//   if (render->parsed()) return runRender(f);
#include "engine/cli/render_flags.h"

namespace CLI {
class App;
}

namespace vkh {

CLI::App* addRenderCommand(CLI::App& app, RenderFlags& flags);
int runRender(const RenderFlags& flags);

} // namespace vkh
