#include "engine/cli/drape_command.h"

#include "common/atomic_file.h"
#include "common/json_doc.h"
#include "engine/cli/cli_common.h"
#include "engine/scene/scene_setup.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <json/json.h>

namespace vkh {

CLI::App* addDrapeCommand(CLI::App& app, DrapeCommandOptions& o) {
    CLI::App* drape = app.add_subcommand(
        "drape", "Settle a scene's cloth drapes (short hair, thesis ch. 4) and report them; no "
                 "Vulkan needed");
    drape->add_option("scene", o.scene, "Scene file with a 'drape' rule")->required();
    drape->add_option("--dump", o.dump,
                      "Write the settled grids as JSON (particles row-major: x, y, z, touching)");
    drape->add_flag("-q,--quiet", o.quiet, "No progress on stderr (the report on stdout stays)");
    return drape;
}

int runDrape(const DrapeCommandOptions& o) {
    if (o.scene.empty())
        return usage("give a scene file with a 'drape' rule (docs/scene-format.md)", "drape");
    auto scene = loadScene(o.scene);
    if (!scene)
        return fail(scene.error().message);
    if (scene->drapes.empty())
        return fail(o.scene + ": the scene has no 'drape' rule");
    const auto t0 = std::chrono::steady_clock::now();
    auto ready = prepareScene(*scene, 0, !o.quiet);
    if (!ready)
        return fail(ready.error().message);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Json::Value out(Json::objectValue);
    out["format"] = "vkhair-drape";
    out["version"] = 1;
    Json::Value grids(Json::arrayValue);
    for (size_t k = 0; k < ready->drapes.size(); ++k) {
        const DrapeGrid& g = ready->drapes[k].grid;
        size_t touching = 0;
        for (uint8_t t : g.touching)
            touching += t;
        std::printf("drape %zu (node '%s'): %ux%u particles, %s after %u steps; %zu rest on the "
                    "head, %u cells kept as hair\n",
                    k, scene->drapes[k].node.c_str(), g.nx, g.nz,
                    g.settled ? "settled" : "stopped at the step limit", g.steps, touching,
                    ready->drapes[k].cells);
        Json::Value j(Json::objectValue);
        j["node"] = scene->drapes[k].node;
        j["nx"] = g.nx;
        j["nz"] = g.nz;
        j["steps"] = g.steps;
        j["settled"] = g.settled;
        j["restLength"] = g.restLength;
        j["cellsKept"] = ready->drapes[k].cells;
        Json::Value pts(Json::arrayValue);
        for (size_t p = 0; p < g.positions.size(); ++p) {
            Json::Value q(Json::arrayValue);
            for (int a = 0; a < 3; ++a)
                q.append(g.positions[p][a]);
            q.append(int(g.touching[p]));
            pts.append(q);
        }
        j["particles"] = pts; // row-major, j·nx + i: [x, y, z, touching]
        grids.append(j);
    }
    out["drapes"] = grids;
    std::printf("scene prepared in %.2f s (drapes, shells, textures)\n", secs);
    if (!o.dump.empty()) {
        const std::string text = jsonToPrettyString(out) + "\n";
        if (auto w = writeFileAtomic(o.dump,
                                     {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
            !w)
            return fail(w.error().message);
    }
    return 0;
}

} // namespace vkh
