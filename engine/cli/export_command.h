#pragma once
// `vkhair export SCENE --hair/--data/--pbrt/--pbrt-scene/--vdb OUT`: the
// scene's hair out as explicit strands (.hair, .data, pbrt-v4 curves, or a
// whole pbrt-v4 scene with the camera, lights and meshes) and as an OpenVDB
// density.
// Every output goes to a temporary file first and is renamed only when all
// are written. No Vulkan.
//
//   ExportCommandOptions o;  CLI::App* exp = addExportCommand(app, o);
//   if (exp->parsed()) return runExport(o);
#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace vkh {

struct ExportCommandOptions {
    std::string scene;
    std::string hair, data, pbrt, pbrtScene, vdb;
    uint32_t vdbResolution = 128;
    std::string up = "y"; // the files' up axis (interchange/file_axes.h)
    bool quiet = false;
};

CLI::App* addExportCommand(CLI::App& app, ExportCommandOptions& options);
int runExport(const ExportCommandOptions& options);

} // namespace vkh
