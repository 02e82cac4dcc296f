#pragma once
// `vkhair view`: a scene, strand model or texture in a window (the viewer,
// engine/viewer/), optionally with a second one to switch to (--compare), and
// scripted runs for the tests (--frames, --screenshot, --spin).
//
//   RenderFlags f;  CLI::App* view = addViewCommand(app, f);
//   if (view->parsed()) return runView(f);
#include "engine/cli/render_flags.h"

namespace CLI {
class App;
}

namespace vkh {

CLI::App* addViewCommand(CLI::App& app, RenderFlags& flags);
int runView(const RenderFlags& flags);

} // namespace vkh
