#include "engine/cli/bench_command.h"

#include "common/json_doc.h"
#include "engine/bench/baseline_fill.h"
#include "engine/cli/cli_common.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <json/json.h>

namespace vkh {

CLI::App* addBenchCommand(CLI::App& app, RenderFlags& s) {
    CLI::App* bench = app.add_subcommand(
        "bench", "Time the hair passes and a textured alpha-fill baseline on the same device");
    addRenderOptions(bench, s);
    bench->add_option("--repeat", s.repeat, "Frames to time (the best is reported)")
        ->capture_default_str();
    return bench;
}

int runBench(const RenderFlags& s) {
    auto rs = toRenderSettings(s);
    if (!rs)
        return usage(rs.error().message, "bench");
    if (auto ok = checkContentFlags(s); !ok)
        return usage(ok.error().message, "bench");
    auto session = openSession(s, &*rs);
    if (!session)
        return fail(session.error().message);
    if (auto fits = fitFrame(*session->renderer, s, *rs); !fits)
        return fail(fits.error().message);
    FrameStats best;
    best.gpuMs = 1e30;
    double wallBest = 1e30;
    // One untimed frame takes exact statistics (whole lists walked, fragments
    // counted in the shader); the timed frames of the same view do not.
    FrameStats full;
    session->renderer->render(*rs, VolumePlacement::standing(), &full);
    rs->fullListStats = false;
    rs->fragmentQuery = false;
    for (int i = 0; i < std::max(1, s.repeat); ++i) {
        FrameStats st;
        session->renderer->render(*rs, VolumePlacement::standing(), &st);
        if (st.gpuMs < best.gpuMs)
            best = st;
        wallBest = std::min(wallBest, st.wallMs);
    }
    best.wallMs = wallBest;
    best.longestList = full.longestList;
    best.fragments = full.fragments;
    auto fill = BaselineFill::create(*session->device, session->firstTexture);
    if (!fill)
        return fail(fill.error().message);
    double baseMs = 1e30;
    uint64_t baseFrags = 0;
    for (int i = 0; i < std::max(1, s.repeat); ++i) {
        auto b = (*fill)->run(rs->width, rs->height, best.fragments);
        baseMs = std::min(baseMs, b.ms);
        baseFrags = b.fragments;
    }
    double hairRate = double(best.fragments) / (best.gpuMs * 1e-3);
    double baseRate = double(baseFrags) / (baseMs * 1e-3);
    Json::Value j = statsJson(best, rs->width, rs->height);
    j["device"] = session->device->name();
    j["hairFragmentsPerSecond"] = hairRate;
    j["baselineFragments"] = Json::UInt64(baseFrags);
    j["baselineMs"] = baseMs;
    j["baselineFragmentsPerSecond"] = baseRate;
    j["rateRatio"] = hairRate / baseRate;
    if (s.json) {
        std::cout << jsonToPrettyString(j) << "\n";
    } else {
        std::printf("device: %s (best of %d)\n", session->device->name().c_str(), s.repeat);
        printStats(best, *rs, stdout);
        std::printf("hair frame: %.1f M fragments/s; baseline textured alpha fill: %.1f M "
                    "fragments/s (%llu in %.2f ms); ratio %.2f\n",
                    hairRate * 1e-6, baseRate * 1e-6, (unsigned long long)baseFrags, baseMs,
                    hairRate / baseRate);
        std::printf("node pool: %.1f bytes per pixel (%llu nodes of %zu bytes)\n",
                    double(best.nodeCapacity) * double(gpu::kNodeBytes) /
                        (double(rs->width) * rs->height),
                    (unsigned long long)best.nodeCapacity, gpu::kNodeBytes);
    }
    return 0;
}

} // namespace vkh
