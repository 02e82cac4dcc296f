// vkhair: renders fuzzy-texture hair with Vulkan. One command a file in
// engine/cli/ (its options and run()); main() registers them and dispatches.
//   vkhair render scenes/fig7_9.json -o head.png --size 512x512
//   vkhair bench  --fzt curly.fzt --size 256x256
#include "common/cli_value_names.h"
#include "common/spelling.h"
#include "common/tool_main.h"
#include "engine/cli/bench_command.h"
#include "engine/cli/devices_command.h"
#include "engine/cli/drape_command.h"
#include "engine/cli/export_command.h"
#include "engine/cli/fit_command.h"
#include "engine/cli/render_command.h"
#include "engine/cli/render_flags.h"
#include "engine/cli/view_command.h"
#include "engine/vk/device.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace vkh;

namespace {

// After CLI11's "The following argument was not expected: --sise", a line
// naming the nearest flag of the command given ("did you mean --size?").
void suggestFlags(const CLI::App& app, const CLI::ParseError& e) {
    const std::string what = e.what();
    const size_t colon = what.find("not expected: ");
    if (colon == std::string::npos)
        return;
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands())
        for (const CLI::Option* opt : sub->get_options())
            for (const std::string& n : opt->get_lnames())
                names.push_back(n);
    std::istringstream words(what.substr(colon + 14));
    for (std::string w; words >> w;)
        if (w.size() > 2 && w.rfind("--", 0) == 0) {
            const std::string name = w.substr(2, w.find('=') - 2);
            if (const std::string guess = nearestName(name, names); !guess.empty())
                std::fprintf(stderr, "vkhair: %s: did you mean --%s?\n", w.c_str(), guess.c_str());
        }
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"vkhair: render hair made of 3D fuzzy textures with Vulkan.\n"
                 "Exit status: 0 success, 1 bad input or failed work, 2 bad usage.",
                 "vkhair"};
    app.formatter(std::make_shared<ValueNames>());
    app.set_version_flag("--version", [] {
        std::string v = "vkhair " VKHAIR_VERSION;
        if (auto l = Device::list(); l && !l->empty())
            for (const auto& d : *l)
                v += "\nVulkan device " + std::to_string(d.index) + ": " + d.name;
        else
            v += "\nno Vulkan device";
        return v;
    });
    app.require_subcommand(1);
    // render, bench and view share their flags (engine/cli/render_flags.h).
    RenderFlags flags;
    CLI::App* render = addRenderCommand(app, flags);
    CLI::App* bench = addBenchCommand(app, flags);
    CLI::App* view = addViewCommand(app, flags);
    DrapeCommandOptions drapeOptions;
    CLI::App* drape = addDrapeCommand(app, drapeOptions);
    ExportCommandOptions exportOptions;
    CLI::App* exp = addExportCommand(app, exportOptions);
    FitCommandOptions fitOptions;
    CLI::App* fit = addFitCommand(app, fitOptions);
    CLI::App* devices = addDevicesCommand(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e) == 0 ? 0 : 2; // --help, --version: 0; bad usage: 2
        suggestFlags(app, e);
        return code;
    }
    for (CLI::App* sub : {render, bench, view})
        for (const CLI::Option* opt : sub->get_options())
            if (opt->count() > 0)
                flags.given.insert(opt->get_name());
    // Each command's work; what it throws is reported, never an abort.
    constexpr const char* kLessFrame =
        "lower --size or --antialias, or the scene's grow counts and texture resolutions";
    if (render->parsed())
        return runTool("vkhair render", kLessFrame, [&] { return runRender(flags); });
    if (bench->parsed())
        return runTool("vkhair bench", kLessFrame, [&] { return runBench(flags); });
    if (view->parsed())
        return runTool("vkhair view", kLessFrame, [&] { return runView(flags); });
    if (drape->parsed())
        return runTool("vkhair drape", "lower the drape's 'grid'",
                       [&] { return runDrape(drapeOptions); });
    if (exp->parsed())
        return runTool("vkhair export", "export fewer clusters, or give them a larger repeatLength",
                       [&] { return runExport(exportOptions); });
    if (fit->parsed())
        return runTool("vkhair fit", "fit a model with fewer strands or points",
                       [&] { return runFit(fitOptions); });
    if (devices->parsed())
        return runTool("vkhair devices", "close other programs", [] { return runDevices(); });
    return 0;
}
