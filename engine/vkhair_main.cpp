// vkhair: renders fuzzy-texture hair with Vulkan. Parses flags into Settings,
// calls the engine, returns an exit code.
//   vkhair render --fzt curly.fzt -o curly.png --size 512x512
//   vkhair bench  --fzt curly.fzt --size 256x256
#include "common/json_doc.h"
#include "engine/bench/baseline_fill.h"
#include "engine/vk/device.h"
#include "engine/hair/hair_renderer.h"
#include "engine/scene/scene_setup.h"
#include "engine/viewer/viewer.h"
#include "texelgen/fzt_file.h"
#include "engine/reference/cpu_reference.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <iostream>
#include <json/json.h>
#include <set>
#include <sstream>

using namespace vkh;

namespace {

struct Settings {
    std::string scene;
    std::string fzt;
    std::set<std::string> given; // flags given on the command line (they override a scene)
    std::string output;
    std::string size = "512x512";
    float azimuth = 30.0f, elevation = 20.0f, distance = 2.2f;
    std::string eye, target = "0,0,0", up = "0,1,0";
    float fov = 40.0f;
    std::vector<std::string> lights;
    std::string hairColor;
    float ambient = -1, kd = -1, ks = -1, exponent = -1, densityScale = -1;
    std::string hairModel;
    float lobeShift = -7.0f, lobeWidth = 8.0f, transmission = 0.5f;
    float sliceSpacing = 1.0f;
    float alphaCutoff = 1.0f / 1024.0f;
    float meshLodPixels = 0.0f;
    double nodePoolMiB = 64;
    std::string background = "transparent";
    bool stats = false, json = false, validate = false;
    std::string device;
    int repeat = 5;
    int frames = 0;
    float spin = 0.0f;
    int spinFrames = -1;
    std::string resizeTo;
    std::string screenshot;
    float sliceDegrees = 5.0f;
    float slicePixels = 4.0f;
    std::string shadows = "on";
    uint32_t shadowResolution = 64;
    std::string reference; // "", "slices" or "fine"
};

Result<std::vector<float>> parseFloats(const std::string& flag, const std::string& s, size_t n) {
    std::vector<float> v;
    std::stringstream ss(s);
    std::string part;
    while (std::getline(ss, part, ',')) {
        char* end = nullptr;
        float f = std::strtof(part.c_str(), &end);
        if (part.empty() || *end != '\0' || !std::isfinite(f))
            return makeError(flag, ": '", s, "' is not a list of ", n, " numbers");
        v.push_back(f);
    }
    if (v.size() != n)
        return makeError(flag, ": expected ", n, " comma-separated numbers, got '", s, "'");
    return v;
}

Result<glm::vec3> vec3Flag(const std::string& flag, const std::string& s) {
    auto v = parseFloats(flag, s, 3);
    if (!v)
        return v.error();
    return glm::vec3((*v)[0], (*v)[1], (*v)[2]);
}

Result<RenderSettings> toRenderSettings(const Settings& s) {
    RenderSettings r;
    unsigned w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(s.size.c_str(), "%ux%u%c", &w, &h, &tail) != 2 || w < 1 || h < 1 || w > 16384 ||
        h > 16384)
        return makeError("--size: expected WxH with each in 1..16384, got '", s.size, "'");
    r.width = w, r.height = h;
    auto target = vec3Flag("--target", s.target);
    if (!target)
        return target.error();
    if (!(s.distance > 0.0f))
        return makeError("--distance: must be > 0, got ", s.distance);
    if (!(s.fov > 1.0f && s.fov < 179.0f))
        return makeError("--fov: must be in (1, 179) degrees, got ", s.fov);
    r.camera = Camera::orbit(*target, s.azimuth, s.elevation, s.distance);
    if (!s.eye.empty()) {
        auto eye = vec3Flag("--eye", s.eye);
        if (!eye)
            return eye.error();
        r.camera.eye = *eye;
    }
    auto up = vec3Flag("--up", s.up);
    if (!up)
        return up.error();
    r.camera.up = *up;
    r.camera.fovYDegrees = s.fov;
    if (glm::length(r.camera.target - r.camera.eye) < 1e-6f)
        return makeError("--eye: the eye must differ from the target");
    if (!s.lights.empty()) {
        r.lights.clear();
        for (std::string spec : s.lights) {
            // kind:x,y,z[:r,g,b][:noshadow]
            const std::string noShadow = ":noshadow";
            const bool unshadowed = spec.size() > noShadow.size() &&
                                    spec.compare(spec.size() - noShadow.size(), noShadow.size(), noShadow) == 0;
            if (unshadowed)
                spec.resize(spec.size() - noShadow.size());
            auto c1 = spec.find(':');
            std::string kind = spec.substr(0, c1);
            if (c1 == std::string::npos || (kind != "dir" && kind != "point"))
                return makeError(
                    "--light: expected dir:X,Y,Z[:R,G,B] or point:X,Y,Z[:R,G,B], got '", spec, "'");
            auto c2 = spec.find(':', c1 + 1);
            auto vec = vec3Flag("--light", spec.substr(c1 + 1, c2 - c1 - 1));
            if (!vec)
                return vec.error();
            Light l;
            l.point = kind == "point";
            l.vector = *vec;
            l.shadow = !unshadowed;
            if (!l.point && glm::length(l.vector) < 1e-6f)
                return makeError("--light: a direction cannot be zero");
            if (c2 != std::string::npos) {
                auto col = vec3Flag("--light", spec.substr(c2 + 1));
                if (!col)
                    return col.error();
                l.color = *col;
            }
            r.lights.push_back(l);
        }
        if (r.lights.size() > VKH_MAX_LIGHTS)
            return makeError("--light: at most ", VKH_MAX_LIGHTS, " lights");
    }
    if (!s.hairColor.empty()) {
        auto c = vec3Flag("--hair-color", s.hairColor);
        if (!c)
            return c.error();
        r.shading.hairColor = *c;
    }
    if (s.ambient >= 0)
        r.shading.ambient = s.ambient;
    if (s.kd >= 0)
        r.shading.kd = s.kd;
    if (s.ks >= 0)
        r.shading.ks = s.ks;
    if (s.exponent >= 0)
        r.shading.exponent = s.exponent;
    if (s.densityScale >= 0)
        r.shading.densityScale = s.densityScale;
    if (!s.hairModel.empty())
        r.shading.model = s.hairModel == "lobes" ? Shading::Model::kLobes : Shading::Model::kKajiyaKay;
    r.shading.lobeShiftDegrees = s.lobeShift;
    r.shading.lobeWidthDegrees = s.lobeWidth;
    r.shading.transmission = s.transmission;
    r.sliceSpacing = s.sliceSpacing;
    r.clusterSliceDegrees = s.sliceDegrees;
    r.clusterSlicePixels = s.slicePixels;
    r.shadows = s.shadows == "on";
    r.shadowResolution = s.shadowResolution;
    r.alphaCutoff = s.alphaCutoff;
    r.meshLodPixels = s.meshLodPixels;
    r.nodePoolBytes = uint64_t(s.nodePoolMiB * 1024.0 * 1024.0);
    if (s.background == "transparent") {
        r.background = glm::vec4(0.0f);
    } else {
        auto bg = parseFloats("--background", s.background, 4);
        if (!bg)
            return bg.error();
        r.background = glm::vec4((*bg)[0], (*bg)[1], (*bg)[2], (*bg)[3]);
    }
    return r;
}

void printStats(const FrameStats& st, const RenderSettings& r, FILE* f) {
    std::fprintf(f, "%s\n%s\n", describeCounts(st, r.width, r.height).c_str(),
                 describeTimes(st).c_str());
    if (st.regionPixels)
        std::fprintf(f, "%s\n", describeCoverage(st).c_str());
}

struct Session {
    std::unique_ptr<Device> device;
    std::unique_ptr<HairRenderer> renderer;
    texelgen::FuzzyTexture firstTexture; // the benchmark's fill baseline samples it
};

// Scene values first, then whatever the command line names explicitly.
Result<RenderSettings> sceneSettings(const Settings& s, RenderSettings scene) {
    auto flags = toRenderSettings(s);
    if (!flags)
        return flags.error();
    RenderSettings r = scene;
    auto given = [&](const char* f) { return s.given.count(f) > 0; };
    if (given("--size"))
        r.width = flags->width, r.height = flags->height;
    // Orbit flags move the scene's own camera: what is not given is kept.
    if (given("--azimuth") || given("--elevation") || given("--distance") || given("--target")) {
        glm::vec3 off = scene.camera.eye - scene.camera.target;
        float dist = glm::length(off);
        glm::vec3 target = given("--target") ? flags->camera.target : scene.camera.target;
        float az = given("--azimuth") ? s.azimuth : glm::degrees(std::atan2(off.x, off.z));
        float el = given("--elevation")
                       ? s.elevation
                       : glm::degrees(std::asin(glm::clamp(off.y / dist, -1.0f, 1.0f)));
        Camera c = Camera::orbit(target, az, el, given("--distance") ? s.distance : dist);
        r.camera.eye = c.eye, r.camera.target = c.target;
    }
    if (given("--eye"))
        r.camera.eye = flags->camera.eye;
    if (given("--up"))
        r.camera.up = flags->camera.up;
    if (given("--fov"))
        r.camera.fovYDegrees = flags->camera.fovYDegrees;
    if (given("--light"))
        r.lights = flags->lights;
    if (given("--background"))
        r.background = flags->background;
    r.sliceSpacing = flags->sliceSpacing;
    r.alphaCutoff = flags->alphaCutoff;
    r.meshLodPixels = flags->meshLodPixels;
    r.nodePoolBytes = flags->nodePoolBytes;
    if (given("--slice-degrees"))
        r.clusterSliceDegrees = flags->clusterSliceDegrees;
    r.clusterSlicePixels = flags->clusterSlicePixels;
    if (given("--shadows"))
        r.shadows = flags->shadows;
    if (given("--shadow-resolution"))
        r.shadowResolution = flags->shadowResolution;
    // Shading flags override every hair material of the scene (each field on
    // its own; what is not given keeps the scene's value).
    for (Shading* m : [&] {
             std::vector<Shading*> all{&r.shading};
             for (Shading& x : r.materials)
                 all.push_back(&x);
             return all;
         }()) {
        if (given("--hair-color"))
            m->hairColor = flags->shading.hairColor;
        if (given("--ambient"))
            m->ambient = flags->shading.ambient;
        if (given("--kd"))
            m->kd = flags->shading.kd;
        if (given("--ks"))
            m->ks = flags->shading.ks;
        if (given("--exponent"))
            m->exponent = flags->shading.exponent;
        if (given("--density-scale"))
            m->densityScale = flags->shading.densityScale;
        if (given("--hair-model"))
            m->model = flags->shading.model;
        if (given("--lobe-shift"))
            m->lobeShiftDegrees = flags->shading.lobeShiftDegrees;
        if (given("--lobe-width"))
            m->lobeWidthDegrees = flags->shading.lobeWidthDegrees;
        if (given("--transmission"))
            m->transmission = flags->shading.transmission;
    }
    return r;
}

// What to draw: a scene (its settings merged with the flags) or a bare texture.
Result<PreparedScene> loadContent(const Settings& s, const RenderSettings& flags) {
    if (s.fzt.empty() == s.scene.empty())
        return makeError("give a scene file (SCENE.json) or a fuzzy texture (--fzt FILE.fzt), "
                         "one of the two (see --help)");
    if (!s.scene.empty()) {
        auto scene = loadScene(s.scene);
        if (!scene)
            return scene.error();
        auto ready = prepareScene(*scene);
        if (!ready)
            return ready.error();
        auto merged = sceneSettings(s, ready->settings);
        if (!merged)
            return merged.error();
        ready->settings = *merged;
        if (ready->settings.shadows) {
            ShadowOptions o;
            o.resolution = ready->settings.shadowResolution;
            ready->shadows = sceneShadowVolume(*ready, ready->settings.lights, o);
        }
        return std::move(*ready);
    }
    PreparedScene c;
    auto tex = texelgen::readFzt(s.fzt);
    if (!tex)
        return tex.error();
    c.textures.push_back(std::move(*tex));
    c.settings = flags;
    if (c.settings.shadows) {
        ShadowOptions o;
        o.resolution = c.settings.shadowResolution;
        c.shadows = buildTextureShadowVolume(c.textures[0], VolumePlacement::standing().texToWorld,
                                             c.settings.shading.densityScale, c.settings.lights, o);
    }
    return c;
}

Result<Session> open(const Settings& s, RenderSettings* settings) {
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
    (*r)->setScene(*content);
    return Session{std::move(*dev), std::move(*r), std::move(content->textures[0])};
}

int fail(const std::string& msg) {
    std::cerr << "vkhair: " << msg << "\n";
    return 1;
}

int runRender(const Settings& s) {
    if (s.output.empty())
        return fail("give an output image with -o OUT.png or OUT.exr");
    auto rs = toRenderSettings(s);
    if (!rs)
        return fail(rs.error().message);
    if (!s.reference.empty() && !s.scene.empty())
        return fail("--reference renders bare .fzt textures only");
    if (!s.reference.empty()) {
        // The CPU reference renderer instead of the GPU (no device needed).
        auto tex = texelgen::readFzt(s.fzt);
        if (!tex)
            return fail(tex.error().message);
        ShadowVolume shadows;
        if (rs->shadows) {
            ShadowOptions o;
            o.resolution = rs->shadowResolution;
            shadows = buildTextureShadowVolume(*tex, VolumePlacement::standing().texToWorld,
                                               rs->shading.densityScale, rs->lights, o);
        }
        RgbaImage img = renderReference(*tex, *rs, VolumePlacement::standing(),
                                        s.reference == "fine" ? ReferenceSampling::kFineSteps
                                                              : ReferenceSampling::kSlicePlanes,
                                        0.25f, 0, &shadows);
        if (auto w = writeImage(s.output, img); !w)
            return fail(w.error().message);
        return 0;
    }
    auto session = open(s, &*rs);
    if (!session)
        return fail(session.error().message);
    FrameStats st;
    RgbaImage img = session->renderer->render(*rs, VolumePlacement::standing(), &st);
    if (auto w = writeImage(s.output, img); !w)
        return fail(w.error().message);
    if (s.json)
        std::cout << jsonToPrettyString(statsJson(st, rs->width, rs->height)) << "\n";
    else if (s.stats)
        printStats(st, *rs, stdout);
    if (s.validate && session->device->validationMessages() > 0)
        return fail(std::to_string(session->device->validationMessages()) + " validation messages");
    return 0;
}

int runView(const Settings& s) {
    auto rs = toRenderSettings(s);
    if (!rs)
        return fail(rs.error().message);
    ViewerConfig cfg;
    cfg.load = [s, flags = *rs] { return loadContent(s, flags); };
    cfg.watchFile = s.scene;
    cfg.frames = s.frames;
    cfg.screenshot = s.screenshot;
    cfg.validate = s.validate;
    cfg.device = s.device;
    cfg.spinDegrees = s.spin;
    cfg.spinFrames = s.spinFrames;
    if (!s.resizeTo.empty()) {
        unsigned w = 0, h = 0;
        char tail = 0;
        if (std::sscanf(s.resizeTo.c_str(), "%ux%u%c", &w, &h, &tail) != 2 || w < 1 || h < 1 ||
            w > 16384 || h > 16384)
            return fail("--resize-to: expected WxH, got '" + s.resizeTo + "'");
        cfg.resizeWidth = w, cfg.resizeHeight = h;
    }
    return runViewer(cfg);
}

int runBench(const Settings& s) {
    auto rs = toRenderSettings(s);
    if (!rs)
        return fail(rs.error().message);
    auto session = open(s, &*rs);
    if (!session)
        return fail(session.error().message);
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

void addCommon(CLI::App* c, Settings& s) {
    c->add_option("scene", s.scene, "Scene file (.json, docs/scene-format.md)");
    c->add_option("--fzt", s.fzt, "Render a bare fuzzy texture (.fzt) standing on the origin");
    c->add_option("--shadows", s.shadows,
                  "Light through hair: self-shadowing, hair shadowing meshes and meshes hair, "
                  "and ambient occlusion, from a density grid (scene files only; overrides a "
                  "scene's \"shadows\")")
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
    c->add_option("--shadow-resolution", s.shadowResolution,
                  "Voxels along the shadow grid's longest side (memory: n³ × 8 bytes at most)")
        ->check(CLI::Range(8u, 256u))
        ->capture_default_str();
    c->add_option("--cluster-slice-pixels", s.slicePixels,
                  "Cluster level of detail: at most one slice per this many pixels of a "
                  "cluster's width on screen (0 = every --slice-degrees step, as the thesis)")
        ->check(CLI::Range(0.0, 64.0))
        ->capture_default_str();
    c->add_option("--slice-degrees", s.sliceDegrees,
                  "Contour angle between cluster slices, degrees (default 5)")
        ->check(CLI::Range(0.5, 45.0));
    c->add_option("--size", s.size, "Image size WxH")->capture_default_str();
    c->add_option("--azimuth", s.azimuth, "Camera orbit: degrees about +Y from +Z")
        ->capture_default_str();
    c->add_option("--elevation", s.elevation, "Camera orbit: degrees above the ground plane")
        ->capture_default_str();
    c->add_option("--distance", s.distance, "Camera orbit: distance from the target")
        ->capture_default_str();
    c->add_option("--target", s.target, "Camera target X,Y,Z")->capture_default_str();
    c->add_option("--eye", s.eye, "Camera position X,Y,Z (overrides the orbit)");
    c->add_option("--up", s.up, "Camera up vector X,Y,Z")->capture_default_str();
    c->add_option("--fov", s.fov, "Vertical field of view, degrees")->capture_default_str();
    c->add_option("--light", s.lights,
                  "A light, repeatable, up to 4: dir:X,Y,Z[:R,G,B][:noshadow] (direction to the light; "
                  "the first two shadowed ones are shadowed by hair and meshes) or "
                  "point:X,Y,Z[:R,G,B]; replaces the default key and fill lights");
    c->add_option("--hair-color", s.hairColor, "Hair albedo R,G,B, linear (default 0.55,0.36,0.2; given, it overrides every hair material of a scene, as the other shading flags do)");
    c->add_option("--ambient", s.ambient, "Ambient term (default 0.12)");
    c->add_option("--kd", s.kd, "Kajiya-Kay diffuse coefficient Kd (default 0.88: with the ambient 0.12 a lit strand returns its albedo)");
    c->add_option("--ks", s.ks, "Kajiya-Kay specular coefficient (default 0.3)");
    c->add_option("--exponent", s.exponent, "Kajiya-Kay Phong exponent p (default 40)");
    c->add_option("--hair-model", s.hairModel,
                  "Hair shading: kajiya-kay (thesis eq. 6.1-6.2) or lobes (R, TRT, TT after "
                  "Marschner et al.; default kajiya-kay, a scene's \"model\" otherwise)")
        ->check(CLI::IsMember({"kajiya-kay", "lobes"}));
    c->add_option("--lobe-shift", s.lobeShift, "Lobes: R highlight shift towards the root, degrees")
        ->check(CLI::Range(-45.0, 45.0))
        ->capture_default_str();
    c->add_option("--lobe-width", s.lobeWidth, "Lobes: R highlight width, degrees")
        ->check(CLI::Range(0.5, 60.0))
        ->capture_default_str();
    c->add_option("--transmission", s.transmission, "Lobes: TT strength (light from behind)")
        ->check(CLI::Range(0.0, 10.0))
        ->capture_default_str();
    c->add_option("--density-scale", s.densityScale,
                  "Optical depth per unit density per cell crossed (default 1)");
    c->add_option("--slice-spacing", s.sliceSpacing,
                  "Slice spacing in cells crossed along the view (1 = one slice per cell)")
        ->check(CLI::Range(0.05, 16.0))
        ->capture_default_str();
    c->add_option("--alpha-cutoff", s.alphaCutoff, "Samples fainter than this are dropped")
        ->check(CLI::Range(0.0, 0.5));
    c->add_option("--mesh-lod-pixels", s.meshLodPixels,
                  "Draw meshes at the coarsest level of detail whose error is at most this many "
                  "pixels (0: always the full mesh)")
        ->check(CLI::Range(0.0, 64.0))
        ->capture_default_str();
    c->add_option("--node-pool-mib", s.nodePoolMiB,
                  "Per-pixel list node pool, MiB; frames that need more are rendered in buckets")
        ->check(CLI::Range(0.0625, 2048.0))
        ->capture_default_str();
    c->add_option("--background", s.background, "R,G,B,A (linear, straight) or 'transparent'")
        ->capture_default_str();
    c->add_flag("--validate", s.validate, "Enable the Vulkan validation layer");
    c->add_option("--device", s.device,
                  "Vulkan device: index or part of its name (default: $VKHAIR_DEVICE, then the "
                  "first discrete GPU)");
    c->add_flag("--json", s.json, "Print statistics as JSON");
}

} // namespace

int main(int argc, char** argv) {
    Settings s;
    CLI::App app{"vkhair: render hair made of 3D fuzzy textures with Vulkan.\n"
                 "Exit status: 0 success, 1 bad input or failed work, 2 bad usage.",
                 "vkhair"};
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
    CLI::App* render = app.add_subcommand("render", "Render an image (PNG or EXR), headless");
    addCommon(render, s);
    render
        ->add_option("-o,--output", s.output,
                     "Output image (.png: sRGB straight alpha; .exr: "
                     "linear premultiplied)")
        ->required();
    render->add_flag("--stats", s.stats, "Print fragments, nodes, lists, buckets and pass times");
    render
        ->add_option("--reference", s.reference,
                     "Render on the CPU with the reference ray marcher instead: 'slices' samples "
                     "at the GPU's slice planes, 'fine' every quarter cell")
        ->check(CLI::IsMember({"slices", "fine"}));
    CLI::App* bench = app.add_subcommand(
        "bench", "Time the hair passes and a textured alpha-fill baseline on the same device");
    addCommon(bench, s);
    bench->add_option("--repeat", s.repeat, "Frames to time (the best is reported)")
        ->capture_default_str();
    CLI::App* view = app.add_subcommand(
        "view", "Show a scene or texture in a window: left drag orbits, right/middle drag pans, "
                "wheel dollies; F frames, S saves a screenshot, R reloads (scenes also reload "
                "when the file changes)");
    addCommon(view, s);
    view->add_option("--frames", s.frames, "Exit after this many frames (scripted runs)")
        ->check(CLI::Range(0, 1000000));
    view->add_option("--resize-to", s.resizeTo,
                     "Scripted runs: resize the window to WxH half-way through --frames");
    view->add_option("--spin", s.spin, "Orbit the camera this many degrees each frame")
        ->check(CLI::Range(-90.0, 90.0));
    view->add_option("--spin-frames", s.spinFrames,
                     "Spin only during the first N frames, then hold still (measures how soon "
                     "the full-resolution image follows)")
        ->check(CLI::Range(0, 1000000));
    view->add_option("--screenshot", s.screenshot,
                     "PNG written on S, and at the end of a --frames run (the same image "
                     "`vkhair render` writes for that view)");
    CLI::App* devices = app.add_subcommand("devices", "List the Vulkan devices");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2; // --help, --version: 0; bad usage: 2
    }
    for (CLI::App* sub : {render, bench, view})
        for (const CLI::Option* opt : sub->get_options())
            if (opt->count() > 0)
                s.given.insert(opt->get_name());
    if (render->parsed())
        return runRender(s);
    if (bench->parsed())
        return runBench(s);
    if (view->parsed())
        return runView(s);
    if (devices->parsed()) {
        auto l = Device::list();
        if (!l)
            return fail(l.error().message);
        for (const auto& d : *l)
            std::printf("%u: %s\n", d.index, d.name.c_str());
        return 0;
    }
    return 0;
}
