// vkhair: renders fuzzy-texture hair with Vulkan. Parses flags into Settings,
// calls the engine, returns an exit code.
//   vkhair render --fzt curly.fzt -o curly.png --size 512x512
//   vkhair bench  --fzt curly.fzt --size 256x256
#include "common/atomic_file.h"
#include "common/json_doc.h"
#include "engine/bench/baseline_fill.h"
#include "engine/cli/fit_command.h"
#include "engine/cli/render_flags.h"
#include "engine/hair/hair_renderer.h"
#include "engine/reference/cpu_reference.h"
#include "engine/scene/scene_setup.h"
#include "engine/scene/strand_export.h"
#include "engine/scene/strand_model_scene.h"
#include "engine/viewer/viewer.h"
#include "engine/vk/device.h"
#include "interchange/vdb_export.h"
#include "texelgen/fzt_file.h"

#include <CLI/CLI.hpp>
#include <chrono>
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

// The process's start, for the time a render reports.
const auto kStart = std::chrono::steady_clock::now();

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

Result<Session> open(const RenderFlags& s, RenderSettings* settings) {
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
    return Session{std::move(*dev), std::move(*r), std::move(content->textures[0])};
}

int fail(const std::string& msg) {
    std::cerr << "vkhair: " << withoutTemporaryNames(msg) << "\n";
    return 1;
}

// Bad usage — a flag's value that does not parse, flags that cannot go
// together, nothing asked for: exit 2 (README), as CLI11's own errors do.
int usage(const std::string& msg, const char* command) {
    std::cerr << "vkhair: " << msg << " (see vkhair " << command << " --help)\n";
    return 2;
}

// What to draw, named once: a scene or strand model, or --fzt; the flags
// that only apply to one of them.
Status checkContentFlags(const RenderFlags& s) {
    if (s.fzt.empty() == s.scene.empty())
        return makeError("give a scene file (SCENE.json), a strand model (MODEL.hair, .data) or a "
                         "fuzzy texture (--fzt FILE.fzt), one of them");
    if (s.strandWidth > 0.0 && !isStrandModelPath(s.scene))
        return makeError("--strand-width is for strand models (.hair, .data); a scene gives "
                         "its strands' width on the 'strands' node");
    return {};
}

// Whether the frame fits the device. A default antialiasing level that does
// not fit is lowered, with a warning; one the user asked for is an error.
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

int runRender(const RenderFlags& s) {
    if (s.output.empty())
        return usage("give an output image with -o OUT.png or OUT.exr", "render");
    auto rs = toRenderSettings(s);
    if (!rs)
        return usage(rs.error().message, "render");
    if (auto ok = checkContentFlags(s); !ok)
        return usage(ok.error().message, "render");
    if (!s.reference.empty() && !s.scene.empty())
        return usage("--reference renders bare .fzt textures only", "render");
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
    if (auto fits = fitFrame(*session->renderer, s, *rs); !fits)
        return fail(fits.error().message);
    if (rs->nodePoolBytes > session->renderer->maxNodePoolBytes())
        std::fprintf(stderr,
                     "vkhair: warning: --node-pool-mib %g is more than %s binds at once; using "
                     "%llu MiB (frames that need more are split into buckets)\n",
                     s.nodePoolMiB, session->device->name().c_str(),
                     (unsigned long long)(session->renderer->maxNodePoolBytes() >> 20));
    FrameStats st;
    rs->progress = !s.quiet;
    RgbaImage img = session->renderer->render(*rs, VolumePlacement::standing(), &st);
    if (auto w = writeImage(s.output, img); !w)
        return fail(w.error().message);
    if (st.tailNodes > 0)
        std::fprintf(stderr,
                     "vkhair: note: %llu hair fragments lay more than %u deep in their pixel and "
                     "were blended in approximate order (docs/rendering.md, \"Resolve pass\"); "
                     "if faint square patches show, draw fewer layers: explicit strands "
                     "--strand-lod-pixels 1, clusters a larger --cluster-slice-pixels\n",
                     (unsigned long long)st.tailNodes, unsigned(VKH_EXACT_SORT_NODES));
    if (!s.quiet)
        std::fprintf(
            stderr, "vkhair: wrote %s (%ux%u) in %.1f s\n", s.output.c_str(), rs->width, rs->height,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - kStart).count());
    if (s.json)
        std::cout << jsonToPrettyString(statsJson(st, rs->width, rs->height)) << "\n";
    else if (s.stats)
        printStats(st, *rs, stdout);
    if (s.validate && session->device->validationMessages() > 0)
        return fail(std::to_string(session->device->validationMessages()) + " validation messages");
    return 0;
}

int runView(const RenderFlags& s) {
    auto rs = toRenderSettings(s);
    if (!rs)
        return usage(rs.error().message, "view");
    if (auto ok = checkContentFlags(s); !ok)
        return usage(ok.error().message, "view");
    ViewerConfig cfg;
    cfg.load = [s, flags = *rs] { return loadContent(s, flags); };
    if (!s.compare.empty()) {
        RenderFlags other = s;
        other.scene = s.compare;
        other.fzt.clear();
        cfg.loadCompare = [other, flags = *rs] { return loadContent(other, flags); };
        cfg.compareName = s.compare;
        cfg.switchAtFrame = s.switchAtFrame;
    }
    cfg.watchFile = s.scene;
    cfg.frames = s.frames;
    cfg.screenshot = s.screenshot;
    cfg.validate = s.validate;
    cfg.device = s.device;
    cfg.spinDegrees = s.spin;
    cfg.spinFrames = s.spinFrames;
    if (!s.resizeTo.empty()) {
        auto size = parseSize("--resize-to", s.resizeTo);
        if (!size)
            return usage(size.error().message, "view");
        cfg.resizeWidth = size->first, cfg.resizeHeight = size->second;
    }
    return runViewer(cfg);
}

int runBench(const RenderFlags& s) {
    auto rs = toRenderSettings(s);
    if (!rs)
        return usage(rs.error().message, "bench");
    if (auto ok = checkContentFlags(s); !ok)
        return usage(ok.error().message, "bench");
    auto session = open(s, &*rs);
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

// `vkhair drape`: each drape rule's settled grid, summarised, and written as
// JSON for inspection with --dump.
int runDrape(const RenderFlags& s, const std::string& dump) {
    if (s.scene.empty())
        return usage("give a scene file with a 'drape' rule (docs/scene-format.md)", "drape");
    auto scene = loadScene(s.scene);
    if (!scene)
        return fail(scene.error().message);
    if (scene->drapes.empty())
        return fail(s.scene + ": the scene has no 'drape' rule");
    const auto t0 = std::chrono::steady_clock::now();
    auto ready = prepareScene(*scene, 0, !s.quiet);
    if (!ready)
        return fail(ready.error().message);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Json::Value out(Json::objectValue);
    out["format"] = "vkhair-drape";
    out["version"] = 1;
    Json::Value grids(Json::arrayValue);
    for (size_t k = 0; k < ready->drapes.size(); ++k) {
        const DrapeGrid& g = ready->drapes[k];
        size_t touching = 0;
        for (uint8_t t : g.touching)
            touching += t;
        std::printf("drape %zu (node '%s'): %ux%u particles, %s after %u steps; %zu rest on the "
                    "head, %u cells kept as hair\n",
                    k, scene->drapes[k].node.c_str(), g.nx, g.nz,
                    g.settled ? "settled" : "stopped at the step limit", g.steps, touching,
                    ready->drapeCells[k]);
        Json::Value j(Json::objectValue);
        j["node"] = scene->drapes[k].node;
        j["nx"] = g.nx;
        j["nz"] = g.nz;
        j["steps"] = g.steps;
        j["settled"] = g.settled;
        j["restLength"] = g.restLength;
        j["cellsKept"] = ready->drapeCells[k];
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
    if (!dump.empty()) {
        const std::string text = jsonToPrettyString(out) + "\n";
        if (auto w =
                writeFileAtomic(dump, {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
            !w)
            return fail(w.error().message);
    }
    return 0;
}

struct ExportSettings {
    std::string hair, data, pbrt, vdb;
    uint32_t vdbResolution = 128;
};

// `vkhair export`: the scene's hair out as explicit strands (.hair, .data,
// pbrt-v4 curves) and as an OpenVDB density. Every output goes to a
// temporary file first and is renamed only when all are written.
int runExport(const RenderFlags& s, const ExportSettings& e) {
    if (e.hair.empty() && e.data.empty() && e.pbrt.empty() && e.vdb.empty())
        return usage("nothing to do: give --hair OUT.hair, --data OUT.data, --pbrt OUT.pbrt or "
                     "--vdb OUT.vdb",
                     "export");
    auto scene = loadScene(s.scene);
    if (!scene)
        return fail(scene.error().message);
    auto ready = prepareScene(*scene, 0, !s.quiet);
    if (!ready)
        return fail(ready.error().message);
    std::vector<AtomicOutput> outs;
    if (!e.hair.empty() || !e.data.empty() || !e.pbrt.empty()) {
        StrandExportStats st;
        auto m = exportSceneStrands(*ready, {}, &st);
        if (!m)
            return fail(s.scene + ": " + m.error().message);
        if (!e.hair.empty()) {
            outs.emplace_back(e.hair);
            if (auto w = writeCyHair(outs.back().tempPath(), *m); !w)
                return fail(w.error().message);
        }
        if (!e.data.empty()) {
            outs.emplace_back(e.data);
            if (auto w = writeHairSalon(outs.back().tempPath(), *m); !w)
                return fail(w.error().message);
        }
        if (!e.pbrt.empty()) {
            outs.emplace_back(e.pbrt);
            if (auto w = writePbrtCurves(outs.back().tempPath(), *m); !w)
                return fail(w.error().message);
        }
        if (!s.quiet)
            std::fprintf(stderr,
                         "vkhair export: %zu strands, %zu points from %zu clusters (%zu texture "
                         "tiles, %zu strands a texture)\n",
                         m->strands(), m->points.size(), st.clusters, st.tiles, st.textureStrands);
    }
    if (!e.vdb.empty()) {
        ShadowOptions o;
        o.resolution = e.vdbResolution;
        const ShadowVolume v = sceneShadowVolume(*ready, ready->settings.lights, o);
        if (v.empty())
            return fail(s.scene + ": the scene has no hair volume to export");
        outs.emplace_back(e.vdb);
        if (auto w = writeDensityVdb(outs.back().tempPath(), v.sigma, v.nx, v.ny, v.nz, v.origin,
                                     v.voxel);
            !w)
            return fail(w.error().message);
        if (!s.quiet)
            std::fprintf(stderr, "vkhair export: density %ux%ux%u voxels of %.4g\n", v.nx, v.ny,
                         v.nz, v.voxel);
    }
    for (auto& o : outs)
        if (auto c = o.commit(); !c)
            return fail(c.error().message);
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    RenderFlags s;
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
    addRenderOptions(render, s);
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
    addRenderOptions(bench, s);
    bench->add_option("--repeat", s.repeat, "Frames to time (the best is reported)")
        ->capture_default_str();
    CLI::App* view = app.add_subcommand(
        "view", "Show a scene or texture in a window: left drag orbits, right/middle drag pans, "
                "wheel dollies; F frames, S saves a screenshot, R reloads (scenes also reload "
                "when the file changes), C switches to the --compare scene and back");
    addRenderOptions(view, s);
    view->add_option("--frames", s.frames,
                     "Exit after this many frames (scripted runs), and once the view has "
                     "refined after the last camera move")
        ->check(CLI::Range(0, 1000000));
    view->add_option("--resize-to", s.resizeTo,
                     "Scripted runs: resize the window to WxH half-way through --frames");
    view->add_option("--spin", s.spin, "Orbit the camera this many degrees each frame")
        ->check(CLI::Range(-90.0, 90.0));
    view->add_option("--spin-frames", s.spinFrames,
                     "Spin only during the first N frames, then hold still (measures how soon "
                     "the full-resolution image follows)")
        ->check(CLI::Range(0, 1000000));
    view->add_option("--compare", s.compare,
                     "A second scene or strand model to compare with: C switches between the "
                     "two under the same camera (vkhair fit's scene and its --strands-scene)");
    view->add_option("--switch-at-frame", s.switchAtFrame,
                     "Scripted runs with --compare: switch once, after this many frames")
        ->check(CLI::Range(0, 1000000));
    view->add_option("--screenshot", s.screenshot,
                     "PNG written on S, and at the end of a --frames run (the same image "
                     "`vkhair render` writes for that view)");
    CLI::App* drape = app.add_subcommand(
        "drape", "Settle a scene's cloth drapes (short hair, thesis ch. 4) and report them; no "
                 "Vulkan needed");
    std::string dumpFile;
    drape->add_option("scene", s.scene, "Scene file with a 'drape' rule")->required();
    drape->add_option("--dump", dumpFile,
                      "Write the settled grids as JSON (particles row-major: x, y, z, touching)");
    CLI::App* exp = app.add_subcommand(
        "export", "Write a scene's hair as explicit strands (.hair, .data, pbrt-v4 curves) and as "
                  "an OpenVDB density; no Vulkan needed");
    ExportSettings ex;
    exp->add_option("scene", s.scene, "Scene file (.json)")->required();
    exp->add_option("--hair", ex.hair, "Strands as cyHair .hair (points, thickness, colour)");
    exp->add_option("--data", ex.data, "Strands as USC-HairSalon .data (points only)");
    exp->add_option("--pbrt", ex.pbrt,
                    "Strands as pbrt-v4 Shape \"curve\" (Bézier segments through every point, hair "
                    "material), to Include");
    exp->add_option("--vdb", ex.vdb,
                    "Hair extinction as an OpenVDB float grid 'density', world space (Blender: "
                    "a Volume object)");
    exp->add_option("--vdb-resolution", ex.vdbResolution, "Voxels along the density's longest side")
        ->check(CLI::Range(8u, 512u))
        ->capture_default_str();
    exp->add_flag("-q,--quiet", s.quiet, "No progress or summary on stderr");
    FitCommandOptions fitOptions;
    CLI::App* fit = addFitCommand(app, fitOptions);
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
    if (drape->parsed())
        return runDrape(s, dumpFile);
    if (exp->parsed())
        return runExport(s, ex);
    if (fit->parsed())
        return runFit(fitOptions);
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
