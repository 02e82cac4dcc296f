#pragma once
// `vkhair bench`: the hair passes timed (best of --repeat frames, after one
// untimed frame that takes exact statistics) beside a textured alpha-fill
// baseline on the same device; figures on stdout, or JSON.
//
//   RenderFlags f;  CLI::App* bench = addBenchCommand(app, f);
//   if (bench->parsed()) return runBench(f);
#include "engine/cli/render_flags.h"

namespace CLI {
class App;
}

namespace vkh {

CLI::App* addBenchCommand(CLI::App& app, RenderFlags& flags);
int runBench(const RenderFlags& flags);

} // namespace vkh
