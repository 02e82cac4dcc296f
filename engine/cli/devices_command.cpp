#include "engine/cli/devices_command.h"

#include "engine/cli/cli_common.h"
#include "engine/vk/device.h"

#include <CLI/CLI.hpp>
#include <cstdio>

namespace vkh {

CLI::App* addDevicesCommand(CLI::App& app) {
    return app.add_subcommand("devices", "List the Vulkan devices");
}

int runDevices() {
    auto l = Device::list();
    if (!l)
        return fail(l.error().message);
    for (const auto& d : *l)
        std::printf("%u: %s\n", d.index, d.name.c_str());
    return 0;
}

} // namespace vkh
