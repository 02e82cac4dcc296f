#pragma once
// `vkhair devices`: the Vulkan devices this machine offers, one a line
// (`INDEX: NAME`), as `--device` takes them.
//
//   CLI::App* devices = addDevicesCommand(app);
//   if (devices->parsed()) return runDevices();
namespace CLI {
class App;
}

namespace vkh {

CLI::App* addDevicesCommand(CLI::App& app);
int runDevices();

} // namespace vkh
