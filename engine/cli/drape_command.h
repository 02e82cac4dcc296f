#pragma once
// `vkhair drape SCENE [--dump FILE]`: each drape rule's settled grid (short
// hair, thesis ch. 4) summarised, and written as JSON for inspection. No
// Vulkan.
//
//   DrapeCommandOptions o;  CLI::App* drape = addDrapeCommand(app, o);
//   if (drape->parsed()) return runDrape(o);
#include <string>

namespace CLI {
class App;
}

namespace vkh {

struct DrapeCommandOptions {
    std::string scene, dump;
    bool quiet = false;
};

CLI::App* addDrapeCommand(CLI::App& app, DrapeCommandOptions& options);
int runDrape(const DrapeCommandOptions& options);

} // namespace vkh
