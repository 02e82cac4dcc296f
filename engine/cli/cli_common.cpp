#include "engine/cli/cli_common.h"

#include "common/atomic_file.h"
#include "engine/scene/scene_setup.h"
#include "engine/scene/strand_model_scene.h"

#include <chrono>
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

void printStats(const FrameStats& st, const RenderSettings& r, FILE* f) {
    std::fprintf(f, "%s\n%s\n", describeCounts(st, r.width, r.height).c_str(),
                 describeTimes(st).c_str());
    if (st.regionPixels)
        std::fprintf(f, "%s\n", describeCoverage(st).c_str());
}

Result<Session> openSession(const RenderFlags& s, RenderSettings* settings) {
    auto content = loadContent(s, *settings);
    if (!content)
        return content.error();
    *settings = content->settings;
    DeviceOptions o;
    o.validation = s.validate;
    o.select = s.device;
    auto dev = Device::create(o);
    if (!dev)
        return dev.error();
    auto r = HairRenderer::create(**dev);
    if (!r)
        return r.error();
    Status fits = (*r)->checkVolumes(texturePointers(content->textures));
    if (fits)
        fits = (*r)->checkClusters(content->rings, *settings);
    if (!fits)
        return makeError(s.scene.empty() ? s.fzt : s.scene, ": ", fits.error().message);
    (*r)->setScene(*content);
    if (!s.frameRange.empty()) {
        texelgen::FuzzyTexture first = content->textures[0];
        auto kept = std::make_shared<PreparedScene>(std::move(*content));
        return Session{std::move(*dev), std::move(*r), std::move(first), std::move(kept)};
    }
    return Session{std::move(*dev), std::move(*r), std::move(content->textures[0]), nullptr};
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
