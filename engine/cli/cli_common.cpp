#include "engine/cli/cli_common.h"

#include "common/atomic_file.h"
#include "engine/scene/scene_setup.h"
#include "engine/scene/strand_model_scene.h"

#include <chrono>
#include <future>
#include <iostream>

namespace vkh {

namespace {
// The process's start (static initialisation runs before main), for the
// time a render reports.
const auto kStart = std::chrono::steady_clock::now();
} // namespace

double processSeconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - kStart).count();
}

void printStartup(const StartupTimes& t, FILE* f) {
    std::fprintf(f,
                 "start-up: scene %.0f ms, device and pipelines %.0f ms (beside it), upload "
                 "%.0f ms (the light grid beside it)\n",
                 1e3 * t.load, 1e3 * t.device, 1e3 * t.upload);
}

void printStats(const FrameStats& st, const RenderSettings& r, FILE* f) {
    std::fprintf(f, "%s\n%s\n", describeCounts(st, r.width, r.height).c_str(),
                 describeTimes(st).c_str());
    if (st.regionPixels)
        std::fprintf(f, "%s\n", describeCoverage(st).c_str());
}

Result<Session> openSession(const RenderFlags& s, RenderSettings* settings) {
    // The device and the passes' pipelines need nothing from the scene, and
    // compiling the pipelines is a fifth of a fitted groom's start-up on
    // lavapipe: they are made beside the loading, which is CPU work too.
    struct Gpu {
        std::unique_ptr<Device> device;
        std::unique_ptr<HairRenderer> renderer; // destroyed before its device
    };
    using Clock = std::chrono::steady_clock;
    auto seconds = [](Clock::time_point from) {
        return std::chrono::duration<double>(Clock::now() - from).count();
    };
    StartupTimes times;
    const Clock::time_point start = Clock::now();
    auto opening = std::async(std::launch::async, [&]() -> Result<Gpu> {
        DeviceOptions o;
        o.validation = s.validate;
        o.select = s.device;
        auto dev = Device::create(o);
        if (!dev)
            return dev.error();
        auto r = HairRenderer::create(**dev);
        if (!r)
            return r.error();
        times.device = seconds(start);
        return Gpu{std::move(*dev), std::move(*r)};
    });
    // A scene's light grid is CPU work too (a quarter of a fitted groom's
    // start-up): built beside the rest of the device's opening and the
    // upload, and handed to the renderer last.
    const bool scene = !s.scene.empty();
    auto content = loadContent(s, *settings, !scene);
    times.load = seconds(start);
    std::future<ShadowVolume> light;
    if (scene && content)
        light = std::async(std::launch::async, [&c = *content] { return sceneLight(c); });
    auto gpu = opening.get();
    // The scene's errors first: they are the user's to fix, and the same
    // whether or not this machine has a device.
    if (!content)
        return content.error();
    if (!gpu)
        return gpu.error();
    *settings = content->settings;
    std::unique_ptr<Device>& dev = gpu->device;
    std::unique_ptr<HairRenderer>& r = gpu->renderer;
    Status fits = r->checkVolumes(texturePointers(content->textures));
    if (fits)
        fits = r->checkClusters(content->rings, *settings);
    if (!fits)
        return makeError(s.scene.empty() ? s.fzt : s.scene, ": ", fits.error().message);
    const Clock::time_point uploading = Clock::now();
    r->setScene(*content);
    if (light.valid()) {
        content->shadows = light.get();
        r->setShadowVolume(&content->shadows, content->settings.lights);
    }
    times.upload = seconds(uploading);
    if (!s.frameRange.empty()) {
        texelgen::FuzzyTexture first = content->textures[0];
        auto kept = std::make_shared<PreparedScene>(std::move(*content));
        return Session{std::move(dev), std::move(r), std::move(first), std::move(kept), times};
    }
    return Session{std::move(dev), std::move(r), std::move(content->textures[0]), nullptr, times};
}

int fail(const std::string& msg) {
    std::cerr << "vkhair: " << withoutTemporaryNames(msg) << "\n";
    return 1;
}

int usage(const std::string& msg, const char* command) {
    std::cerr << "vkhair: " << msg << " (see vkhair " << command << " --help)\n";
    return 2;
}

Status checkContentFlags(const RenderFlags& s) {
    if (s.fzt.empty() == s.scene.empty())
        return makeError("give a scene file (SCENE.json), a strand model (MODEL.hair, .data) or a "
                         "fuzzy texture (--fzt FILE.fzt), one of them");
    if (s.strandWidth > 0.0 && !isStrandModelPath(s.scene))
        return makeError("--strand-width is for strand models (.hair, .data); a scene gives "
                         "its strands' width on the 'strands' node");
    return {};
}

Status fitFrame(const HairRenderer& r, const RenderFlags& flags, RenderSettings& rs) {
    Status fits = r.checkFrameSize(rs.width, rs.height, rs.supersample);
    if (fits || flags.given.count("--antialias"))
        return fits;
    for (uint32_t n = rs.supersample; n-- > 1;)
        if (r.checkFrameSize(rs.width, rs.height, n)) {
            std::fprintf(stderr, "vkhair: warning: %s; rendering with --antialias %u instead\n",
                         fits.error().message.c_str(), n);
            rs.supersample = n;
            return {};
        }
    return fits;
}

} // namespace vkh
