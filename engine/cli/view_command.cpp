#include "engine/cli/view_command.h"

#include "engine/cli/cli_common.h"
#include "engine/viewer/viewer.h"

#include <CLI/CLI.hpp>

namespace vkh {

CLI::App* addViewCommand(CLI::App& app, RenderFlags& s) {
    CLI::App* view = app.add_subcommand(
        "view", "Show a scene or texture in a window: left drag orbits, right/middle drag pans, "
                "wheel dollies; F frames, S saves a screenshot, R reloads (scenes also reload "
                "when the file changes), C switches to the --compare scene and back");
    addRenderOptions(view, s);
    view->add_option("--frames", s.frames,
                     "Exit after this many frames presented (scripted runs), and once the view "
                     "has refined after the last camera move; the report counts the frames "
                     "rendered apart from those presented again unchanged")
        ->check(CLI::Range(0, 1000000));
    view->add_option("--resize-to", s.resizeTo,
                     "Scripted runs: resize the window to WxH half-way through --frames");
    view->add_option("--spin", s.spin, "Orbit the camera this many degrees each frame")
        ->check(CLI::Range(-90.0, 90.0));
    view->add_flag("--play", s.play,
                   "Start with the scene's motion playing (the panel's Motion section: play, "
                   "step, reset; Ctrl + drag turns the head)");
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
    return view;
}

int runView(const RenderFlags& s) {
    auto rs = toRenderSettings(s);
    if (!rs)
        return usage(rs.error().message, "view");
    if (auto ok = checkContentFlags(s); !ok)
        return usage(ok.error().message, "view");
    ViewerConfig cfg;
    // The camera moves: every cluster stays a volume (close_up_strands.h).
    RenderFlags volumes = s;
    volumes.clusterStrandPixels = 0.0f;
    cfg.load = [volumes, flags = *rs] { return loadContent(volumes, flags); };
    if (!s.compare.empty()) {
        RenderFlags other = volumes;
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
    cfg.play = s.play;
    cfg.sizeGiven = s.given.count("--size") > 0;
    if (!s.resizeTo.empty()) {
        auto size = parseSize("--resize-to", s.resizeTo);
        if (!size)
            return usage(size.error().message, "view");
        cfg.resizeWidth = size->first, cfg.resizeHeight = size->second;
    }
    return runViewer(cfg);
}

} // namespace vkh
