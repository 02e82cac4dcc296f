#pragma once
// `vkhair fit MODEL -o OUT.json`: a strand model (.hair, .data) turned into
// clusters and fuzzy textures (engine/fit/), written as a scene with its
// textures beside it (OUT.fit0.fzt, …). Everything is checked before the work
// starts (the model read, the output folder writable) and every file is
// written to a temporary name and renamed only when all are: a failure
// leaves nothing behind.
//
//   FitCommandOptions o;  CLI::App* fit = addFitCommand(app, o);
//   if (fit->parsed()) return runFit(o);
#include "engine/fit/hair_fit.h"

#include <string>

namespace CLI {
class App;
}

namespace vkh {

struct FitCommandOptions {
    std::string model, output, mesh, strandsScene;
    fit::HairFitOptions fit;
    double width = 0.0; // 0: the model's own thickness
    bool quiet = false;
};

CLI::App* addFitCommand(CLI::App& app, FitCommandOptions& options);
int runFit(const FitCommandOptions& options);

} // namespace vkh
