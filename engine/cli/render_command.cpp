#include "engine/cli/render_command.h"

#include "common/json_doc.h"
#include "engine/cli/cli_common.h"
#include "engine/cli/render_frames.h"
#include "engine/light/shadow_volume.h"
#include "engine/reference/cpu_reference.h"
#include "texelgen/fzt_file.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

namespace vkh {

CLI::App* addRenderCommand(CLI::App& app, RenderFlags& s) {
    CLI::App* render = app.add_subcommand("render", "Render an image (PNG or EXR), headless");
    addRenderOptions(render, s);
    render
        ->add_option("-o,--output", s.output,
                     "Output image (.png: sRGB straight alpha; .exr: "
                     "linear premultiplied)")
        ->required();
    render->add_flag("--stats", s.stats,
                     "Print fragments, nodes, lists, buckets, pass times and where start-up went");
    render
        ->add_option("--reference", s.reference,
                     "Render on the CPU with the reference ray marcher instead: 'slices' samples "
                     "at the GPU's slice planes, 'fine' every quarter cell")
        ->check(CLI::IsMember({"slices", "fine"}));
    render->add_option("--frames", s.frameRange,
                       "Render frames A:B (from 0 at the motion's first key), one frame A, or "
                       "'all' of a scene's motion, into -o with a %04d for the frame number (one "
                       "frame: any -o); the hair is simulated from frame 0, so any range gives "
                       "the same frames. Without --frames a moving scene renders as its file "
                       "places it, before any motion");
    render->add_flag("--turntable", s.turntable,
                     "With --frames: the camera orbits once round its target over the frames "
                     "(any scene, moving or still)");
    return render;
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
    if (!s.frameRange.empty())
        return runRenderFrames(s, *rs);
    if (s.turntable)
        return usage("--turntable orbits the camera over frames: give them with --frames A:B",
                     "render");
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
    auto session = openSession(s, &*rs);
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
        std::fprintf(stderr, "vkhair: wrote %s (%ux%u) in %.1f s\n", s.output.c_str(), rs->width,
                     rs->height, processSeconds());
    if (s.json)
        std::cout << jsonToPrettyString(statsJson(st, rs->width, rs->height)) << "\n";
    else if (s.stats) {
        printStats(st, *rs, stdout);
        printStartup(session->startup, stdout);
    }
    if (s.validate && session->device->validationMessages() > 0)
        return fail(std::to_string(session->device->validationMessages()) + " validation messages");
    return 0;
}

} // namespace vkh
