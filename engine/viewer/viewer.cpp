// The window loop of `vkhair view`: input, panel, render on change, present.
// The parts are files of their own: window.h, swapchain.h, ui_layer.h,
// presenter.h (what reaches the screen), orbit_control.h (the camera),
// panel.h and scene_editor.h (what the panel edits).
#include "engine/viewer/viewer.h"

#include "common/atomic_file.h"
#include "engine/viewer/orbit_control.h"
#include "engine/viewer/panel.h"
#include "engine/viewer/presenter.h"
#include "engine/viewer/scene_editor.h"
#include "engine/viewer/window.h"

#include <GLFW/glfw3.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <imgui.h>
#include <optional>

namespace vkh {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// While moving, meshes may be this coarse (pixels of error at the reduced
// resolution); still frames use the full mesh, so they equal `vkhair render`.
constexpr float kMovingMeshLodPixels = 1.0f;
constexpr float kMovingSpanPixels = 1.0f; // RenderSettings::clusterSpanPixels while moving
// Moving until the camera has held still this long: long enough to bridge
// frames without input during a drag.
constexpr double kStillSeconds = 0.1;
// Frames render at 1/kMovingDivisor of the window while the camera moves.
constexpr uint32_t kMovingDivisor = 3;

std::filesystem::file_time_type mtime(const std::string& f) {
    std::error_code ec;
    return f.empty() ? std::filesystem::file_time_type{} : std::filesystem::last_write_time(f, ec);
}

// A key that went down since the last frame.
struct KeyEdge {
    int key;
    bool down = false;
    bool pressed(GLFWwindow* w) {
        const bool now = glfwGetKey(w, key) == GLFW_PRESS;
        const bool edge = now && !down;
        down = now;
        return edge;
    }
};

// What a frame rendered, if anything: a moving frame, or sample k of the
// still view's n² (progressive refinement).
struct Rendered {
    bool any = false;
    uint32_t sample = 0, samples = 1; // the still view's sample and how many it takes
    bool refined() const { return sample + 1 >= samples; }
};

// Rates of rendered frames (an unchanged view is only presented again), how
// long the first full-resolution sample takes after the camera stops, and
// how long until the view has all its samples.
struct FrameClock {
    Clock::time_point start = Clock::now();
    int frames = 0, movingFrames = 0, stillSamples = 0, stillViews = 0, stops = 0, refinedStops = 0;
    double movingSecs = 0, stillSecs = 0, firstSecs = 0, refinedSecs = 0, lastFrameSecs = 0;
    bool firstPending = false, refinePending = false;
    uint32_t samplesPerView = 1;
    void presented(const Rendered& r, bool moving, Clock::time_point frameStart,
                   Clock::time_point lastMove) {
        ++frames;
        if (moving) {
            firstPending = refinePending = true;
        } else if (firstPending) {
            firstPending = false;
            ++stops;
            firstSecs = std::max(firstSecs, secondsSince(lastMove));
        }
        if (!r.any)
            return;
        lastFrameSecs = secondsSince(frameStart);
        if (moving) {
            ++movingFrames, movingSecs += lastFrameSecs;
            return;
        }
        ++stillSamples, stillSecs += lastFrameSecs;
        stillViews += r.sample == 0;
        samplesPerView = r.samples;
        if (refinePending && r.refined()) {
            refinePending = false;
            ++refinedStops;
            refinedSecs = std::max(refinedSecs, secondsSince(lastMove));
        }
    }
    void report() const {
        // Rendered frames and their rates first: the loop's presentations of
        // an unchanged view cost nothing and say nothing of the renderer.
        std::fprintf(stderr,
                     "vkhair view: rendered %d frames (moving: %d frames at %.1f fps, a third of "
                     "the resolution; still: %d view(s) refined over %u sample(s) a pixel, %d "
                     "sample frames at %.1f fps), presented %d times in %.2f s (an unchanged "
                     "view is presented again, not rendered)\n",
                     movingFrames + stillSamples, movingFrames,
                     movingFrames / std::max(movingSecs, 1e-9), stillViews, samplesPerView,
                     stillSamples, stillSamples / std::max(stillSecs, 1e-9), frames,
                     secondsSince(start));
        if (stops > 0)
            std::fprintf(stderr,
                         "vkhair view: full resolution %.3f s after the camera stopped, all %u "
                         "samples %.3f s after (worst of %d stop(s))\n",
                         firstSecs, samplesPerView, refinedSecs, stops);
    }
};

class Viewer {
  public:
    Viewer(const ViewerConfig& cfg, Device& dev, HairRenderer& renderer, const Window& window,
           PreparedScene scene, std::optional<PreparedScene> other = std::nullopt)
        : m_cfg(cfg), m_dev(dev), m_renderer(renderer), m_window(window),
          m_orbit(window.get()), // before the panel, which chains to its scroll callback
          m_presenter(dev, window), m_settings(scene.settings),
          m_editor(renderer, std::move(scene)), m_home(m_settings.camera),
          m_watched(mtime(cfg.watchFile)), m_other(std::move(other)) {
        m_lastEye = m_settings.camera.eye, m_lastTarget = m_settings.camera.target;
        roomForEdits(m_settings);
        m_antialias = m_settings.supersample;
        m_stillSpanPixels = m_settings.clusterSpanPixels;
        m_stillMeshLodPixels = m_settings.meshLodPixels;
        if (!m_settings.materials.empty())
            m_settings.shading = m_settings.materials[0]; // the panel starts from the scene's hair
        if (!cfg.watchFile.empty())
            std::fprintf(stderr, "vkhair view: watching %s (it reloads when it changes)\n",
                         cfg.watchFile.c_str());
    }

    int run() {
        int exitCode = 0;
        while (!glfwWindowShouldClose(m_window.get())) {
            // Idle (nothing changed last frame) and not baking: sleep until an
            // event, or a tenth of a second for the file watch — 5 ms in
            // scripted runs, so that N frames also span some time.
            if (m_idle && !m_editor.baking())
                glfwWaitEventsTimeout(m_cfg.frames > 0 ? 0.005 : 0.1);
            else
                glfwPollEvents();
            m_presenter.ui().newFrame();
            m_sceneDirty |=
                drawPanel(m_settings, m_editor,
                          {m_stats, m_clock.lastFrameSecs, m_shown.sample + 1, m_shown.samples},
                          m_exactStats)
                    .sceneChanged;
            ImGui::Render();
            steer();
            const Clock::time_point frameStart = Clock::now();
            // Hair that moves: the motion plays, a Ctrl drag turns the head
            // (a third of a degree a pixel), the hair follows and settles.
            if (m_cfg.play && m_clock.frames == 0)
                m_editor.playing = true;
            const double since = std::chrono::duration<double>(frameStart - m_lastLoop).count();
            m_lastLoop = frameStart;
            if (m_editor.advanceMotion(since, m_headDrag * glm::vec2(0.33f, 0.33f)))
                m_sceneDirty = true;
            const bool moving = updateMotion(frameStart);
            const Rendered rendered = renderIfChanged(moving);
            if (rendered.any)
                m_shown = rendered;
            if (!m_presenter.present(m_renderer.outputImage(), m_renderer.outputSize(), moving))
                continue; // the swapchain was remade: render at the new size
            m_clock.presented(rendered, moving, frameStart, m_lastMove);
            m_idle = !rendered.any;
            if (m_cfg.resizeWidth > 0 && m_clock.frames == std::max(1, m_cfg.frames / 2))
                glfwSetWindowSize(m_window.get(), int(m_cfg.resizeWidth), int(m_cfg.resizeHeight));
            setTitle(moving);
            if (m_wantShot) {
                m_wantShot = false;
                screenshot(m_cfg.screenshot.empty() ? "vkhair-screenshot.png" : m_cfg.screenshot);
            }
            // A scripted run ends on a settled view: after its N frames, and
            // once the still view has followed the last move with all its
            // samples (frames on a virtual display can be so quick that N of
            // them pass within the 0.1 s the viewer waits before refining),
            // unless it spins for ever.
            const bool settled = (!moving && m_shown.refined() && !m_sceneDirty) ||
                                 (m_cfg.spinDegrees != 0.0f && m_cfg.spinFrames < 0) ||
                                 m_cfg.play; // a motion plays for ever
            if (m_cfg.frames > 0 && m_clock.frames >= m_cfg.frames && settled) {
                if (!m_cfg.screenshot.empty() && !screenshot(m_cfg.screenshot))
                    exitCode = 1;
                m_clock.report();
                break;
            }
        }
        m_dev.waitIdle();
        return exitCode;
    }

  private:
    // The panel's edits (radius up to 3×, tension, drapes) may take the hair
    // past the bounds the scene was loaded with: the clipping planes hold a
    // box twice as wide about the same centre, at a cost in depth precision
    // far below what the frame resolves.
    static void roomForEdits(RenderSettings& s) {
        if (!(s.boundsMin.x <= s.boundsMax.x))
            return;
        const glm::vec3 c = 0.5f * (s.boundsMin + s.boundsMax), h = s.boundsMax - c;
        s.boundsMin = c - 2.0f * h, s.boundsMax = c + 2.0f * h;
    }

    // Camera (mouse, scripted spin), keys (F home, S screenshot, R reload)
    // and the watched file.
    void steer() {
        Camera& c = m_settings.camera;
        m_headDrag = glm::vec2(0.0f);
        m_orbit.update(c, ImGui::GetIO().WantCaptureMouse,
                       m_editor.hasMotion() ? &m_headDrag : nullptr);
        // Scripted spin: the first frame shows the view as loaded, as for a user.
        if (m_cfg.spinDegrees != 0.0f && m_clock.frames >= 1 &&
            (m_cfg.spinFrames < 0 || m_clock.frames <= m_cfg.spinFrames))
            OrbitControl::spin(c, m_cfg.spinDegrees);
        GLFWwindow* w = m_window.get();
        const bool shot = m_keyS.pressed(w), reload = m_keyR.pressed(w);
        if (m_keyF.pressed(w))
            m_settings.camera = m_home;
        m_wantShot = m_wantShot || shot;
        const bool scripted = m_cfg.switchAtFrame >= 0 && m_clock.frames == m_cfg.switchAtFrame &&
                              !m_switchedScripted;
        if ((m_keyC.pressed(w) || scripted) && m_other) {
            m_switchedScripted = m_switchedScripted || scripted;
            m_other = m_editor.exchange(std::move(*m_other));
            adopt();
            m_showingOther = !m_showingOther;
            std::fprintf(stderr, "vkhair view: showing %s\n",
                         m_showingOther            ? m_cfg.compareName.c_str()
                         : m_cfg.watchFile.empty() ? "the scene"
                                                   : m_cfg.watchFile.c_str());
        }
        bool changed = reload;
        if (!m_cfg.watchFile.empty() && mtime(m_cfg.watchFile) != m_watched) {
            m_watched = mtime(m_cfg.watchFile);
            changed = true;
        }
        if (changed)
            reloadScene();
    }

    void reloadScene() {
        auto again = m_cfg.load();
        if (!again) {
            std::fprintf(stderr, "vkhair: %s (keeping the last good scene)\n",
                         again.error().message.c_str());
            return;
        }
        Status fits = m_renderer.checkVolumes(texturePointers(again->textures));
        if (fits)
            fits = m_renderer.checkClusters(again->rings, again->settings);
        if (!fits) {
            std::fprintf(stderr, "vkhair: %s (keeping the last good scene)\n",
                         fits.error().message.c_str());
            return;
        }
        std::fprintf(stderr, "vkhair view: reloaded %s\n",
                     m_cfg.watchFile.empty() ? "the scene" : m_cfg.watchFile.c_str());
        if (m_showingOther) { // the compared scene stays on screen; C shows the new one
            m_other = std::move(*again);
            return;
        }
        m_editor.reload(std::move(*again));
        adopt();
    }

    // The settings of the scene the editor now shows, under the same camera.
    void adopt() {
        const Camera keep = m_settings.camera;
        m_settings = m_editor.scene().settings;
        m_settings.camera = keep;
        roomForEdits(m_settings);
        m_antialias = m_settings.supersample;
        m_stillSpanPixels = m_settings.clusterSpanPixels;
        m_stillMeshLodPixels = m_settings.meshLodPixels;
        if (!m_settings.materials.empty())
            m_settings.shading = m_settings.materials[0]; // the panel shows the scene's hair
        m_sceneDirty = true;
    }

    // Frame size and mesh detail for this frame: reduced while the camera moves.
    bool updateMotion(Clock::time_point now) {
        const Camera& c = m_settings.camera;
        // Moving hair renders as a moving camera does: a third of the size.
        if (c.eye != m_lastEye || c.target != m_lastTarget ||
            (m_editor.playing || m_editor.hairMoving()))
            m_lastMove = now;
        m_lastEye = c.eye, m_lastTarget = c.target;
        const bool moving = std::chrono::duration<double>(now - m_lastMove).count() < kStillSeconds;
        const uint32_t div = moving ? kMovingDivisor : 1u;
        m_settings.width = std::max(1u, m_presenter.extent().width / div);
        m_settings.height = std::max(1u, m_presenter.extent().height / div);
        m_settings.meshLodPixels = moving ? kMovingMeshLodPixels : m_stillMeshLodPixels;
        m_settings.clusterSpanPixels = moving ? kMovingSpanPixels : m_stillSpanPixels;
        // Still views are antialiased as `vkhair render` would, all n × n
        // samples, but one at a time (progressive refinement): the first
        // full-resolution image comes as soon as a one-sample frame, and
        // each frame after adds a sample. Moving frames take one sample a pixel.
        m_settings.supersample = moving ? 1u : m_antialias;
        m_settings.fullListStats = m_exactStats;
        return moving;
    }

    // Frames are rendered only when something changed (settings, or what the
    // renderer holds) or the still view has samples to add; otherwise the
    // last image is presented again.
    Rendered renderIfChanged(bool moving) {
        if (m_editor.updateShadows(m_settings, !ImGui::IsAnyItemActive()))
            m_sceneDirty = true;
        const bool changed = m_sceneDirty || !m_lastRendered || !(m_settings == *m_lastRendered);
        m_sceneDirty = false;
        m_lastRendered = m_settings;
        if (moving) {
            if (changed)
                m_renderer.render(m_settings, VolumePlacement::standing(), &m_stats, false);
            m_nextSample = 0;
            return {changed, 0, 1};
        }
        const uint32_t samples = m_settings.supersample * m_settings.supersample;
        if (changed)
            m_nextSample = 0;
        else if (m_nextSample >= samples)
            return {}; // refined: nothing to add
        const uint32_t k = m_nextSample++;
        m_renderer.renderProgressive(m_settings, k, VolumePlacement::standing(), &m_stats, false);
        return {true, k, samples};
    }

    void setTitle(bool moving) {
        char title[320];
        std::snprintf(title, sizeof title,
                      "vkhair view%s — %.1f fps, GPU %.1f ms (append %.1f, resolve %.1f), %s",
                      moving              ? " (moving: 1/3 resolution)"
                      : m_shown.refined() ? ""
                                          : " (refining)",
                      m_clock.lastFrameSecs > 0.0 ? 1.0 / m_clock.lastFrameSecs : 0.0,
                      m_stats.gpuMs, m_stats.appendMs, m_stats.resolveMs,
                      describeBrief(m_stats, m_exactStats).c_str());
        glfwSetWindowTitle(m_window.get(), title);
    }

    // The image `vkhair render` writes for this view: its mesh detail, full size.
    bool screenshot(const std::string& path) {
        RenderSettings shot = m_settings;
        shot.width = m_presenter.extent().width, shot.height = m_presenter.extent().height;
        shot.meshLodPixels = m_stillMeshLodPixels;
        shot.supersample = m_antialias;
        if (m_editor.refreshShadows()) // moving hair's light through hair, brought up to date
            m_sceneDirty = true;
        RgbaImage img = m_renderer.render(shot, VolumePlacement::standing(), nullptr, true);
        if (auto w = writeImage(path, img); !w) {
            std::fprintf(stderr, "vkhair: %s\n", withoutTemporaryNames(w.error().message).c_str());
            return false;
        }
        std::fprintf(stderr, "vkhair view: wrote %s\n", path.c_str());
        return true;
    }

    const ViewerConfig& m_cfg;
    float m_stillSpanPixels = 0.0f;    // the flags' clusterSpanPixels, for still frames
    float m_stillMeshLodPixels = 0.0f; // the flags' meshLodPixels, for still frames and shots
    uint32_t m_antialias = 1;  // the scene's (or the flags') samples a pixel, for still frames
    uint32_t m_nextSample = 0; // the still view's next sample (progressive refinement)
    Rendered m_shown;          // what the image on screen is
    Device& m_dev;
    HairRenderer& m_renderer;
    const Window& m_window;
    OrbitControl m_orbit;
    Presenter m_presenter;
    RenderSettings m_settings;
    SceneEditor m_editor;
    glm::vec2 m_headDrag{0.0f};
    Clock::time_point m_lastLoop = Clock::now();
    const Camera m_home;
    std::filesystem::file_time_type m_watched;
    KeyEdge m_keyS{GLFW_KEY_S}, m_keyR{GLFW_KEY_R}, m_keyF{GLFW_KEY_F}, m_keyC{GLFW_KEY_C};
    // --compare: the scene not shown (the compared one, or the first while
    // the compared one is), and whether the compared one is shown.
    std::optional<PreparedScene> m_other;
    bool m_showingOther = false, m_switchedScripted = false;
    bool m_wantShot = false, m_sceneDirty = true, m_idle = false, m_exactStats = false;
    std::optional<RenderSettings> m_lastRendered;
    FrameStats m_stats;
    FrameClock m_clock;
    glm::vec3 m_lastEye{0.0f}, m_lastTarget{0.0f};
    Clock::time_point m_lastMove = Clock::now() - std::chrono::seconds(1);
};

} // namespace

std::pair<uint32_t, uint32_t> viewerWindowSize(uint32_t w, uint32_t h, bool given, uint32_t fitW,
                                               uint32_t fitH) {
    if (given || w == 0 || h == 0)
        return {w, h};
    const double k = std::min(double(fitW) / w, double(fitH) / h);
    return {std::max(64u, uint32_t(std::lround(w * k))),
            std::max(64u, uint32_t(std::lround(h * k)))};
}

int runViewer(const ViewerConfig& cfg) {
    auto glfw = GlfwSession::open();
    if (!glfw) {
        std::fprintf(stderr, "%s\n", glfw.error().message.c_str());
        return 1;
    }
    auto content = cfg.load();
    if (!content) {
        std::fprintf(stderr, "vkhair: %s\n", content.error().message.c_str());
        return 1;
    }
    DeviceOptions o;
    o.validation = cfg.validate;
    o.select = cfg.device;
    o.swapchain = true;
    o.instanceExtensions = GlfwSession::instanceExtensions();
    auto dev = Device::create(o);
    if (!dev) {
        std::fprintf(stderr, "vkhair: %s\n", dev.error().message.c_str());
        return 1;
    }
    auto renderer = HairRenderer::create(**dev);
    if (!renderer) {
        std::fprintf(stderr, "vkhair: %s\n", renderer.error().message.c_str());
        return 1;
    }
    Status fits = (*renderer)->checkVolumes(texturePointers(content->textures));
    if (fits)
        fits = (*renderer)->checkClusters(content->rings, content->settings);
    if (!fits) {
        std::fprintf(stderr, "vkhair: %s\n", fits.error().message.c_str());
        return 1;
    }
    std::optional<PreparedScene> other;
    if (cfg.loadCompare) {
        auto more = cfg.loadCompare();
        if (!more) {
            std::fprintf(stderr, "vkhair: %s\n", more.error().message.c_str());
            return 1;
        }
        fits = (*renderer)->checkVolumes(texturePointers(more->textures));
        if (fits)
            fits = (*renderer)->checkClusters(more->rings, more->settings);
        if (!fits) {
            std::fprintf(stderr, "vkhair: %s: %s\n", cfg.compareName.c_str(),
                         fits.error().message.c_str());
            return 1;
        }
        other = std::move(*more);
    }
    uint32_t fitW = kViewerWindowFitWidth, fitH = kViewerWindowFitHeight;
    if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) {
        int x = 0, y = 0, w = 0, h = 0;
        glfwGetMonitorWorkarea(monitor, &x, &y, &w, &h);
        if (w > 0 && h > 0) // leave room for the window's frame
            fitW = std::min(fitW, uint32_t(0.9 * w)), fitH = std::min(fitH, uint32_t(0.9 * h));
    }
    const auto [winW, winH] = viewerWindowSize(content->settings.width, content->settings.height,
                                               cfg.sizeGiven, fitW, fitH);
    if (!cfg.sizeGiven && (winW != content->settings.width || winH != content->settings.height))
        std::fprintf(stderr,
                     "vkhair view: a %ux%u window (the scene's %ux%u scaled to fit; "
                     "--size WxH sets it)\n",
                     winW, winH, content->settings.width, content->settings.height);
    auto window = Window::create(**dev, winW, winH, "vkhair view");
    if (!window) {
        std::fprintf(stderr, "%s\n", window.error().message.c_str());
        return 1;
    }
    int code = 0;
    {
        Viewer v(cfg, **dev, **renderer, **window, std::move(*content), std::move(other));
        code = v.run();
    }
    window->reset();
    renderer->reset();
    if (cfg.validate && (*dev)->validationMessages() > 0) {
        std::fprintf(stderr, "vkhair view: %u validation messages\n", (*dev)->validationMessages());
        return 1;
    }
    return code;
}

} // namespace vkh
