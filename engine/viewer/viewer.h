#pragma once
// `vkhair view`: a GLFW window showing a scene or a bare fuzzy texture,
// rendered by the same HairRenderer as `vkhair render`, blitted to the
// swapchain, with a Dear ImGui panel: statistics (frame rate, per-pass GPU
// times, fragments, longest list, buckets), the first light, Kajiya–Kay
// parameters and hair colour, slicing, cluster radius and tension, and the
// fuzzy texture's recipe, re-baked on a background thread and swapped in
// when done. Orbit with the left mouse button, pan with the right or middle,
// dolly with the wheel; F frames the default view again, S saves a
// screenshot, R reloads; a scene file reloads by itself when it changes.
// With a second scene (`--compare`: a fit's strands beside its clusters) C
// switches between the two under the same camera and panel.
// Hair moves: a scene's motion plays from the panel's Motion section (play,
// step, reset; --play starts it), and Ctrl + left drag turns and nods the
// head of any scene with clusters on a mesh; the clusters are simulated as
// they follow (engine/scene/scene_animation.h) and settle when it stops.
// While the camera moves, frames render at a third of the resolution (scaled
// up on the blit) and the full-resolution frame follows once it has been still for
// 0.1 s (kStillSeconds in viewer.cpp), as viewports do. Scripted runs (`--frames N --screenshot
// OUT.png`) render N frames, save the view exactly as `vkhair render` would and exit;
// `--spin DEG` orbits the camera each frame, to measure moving frame rates.
//
//   ViewerConfig c; c.load = [&] { return prepareSomething(); };
//   return runViewer(c);   // exit code; non-zero without a display
#include "engine/hair/hair_renderer.h"
#include "engine/scene/scene.h"

#include <functional>
#include <string>
#include <utility>

namespace vkh {

struct ViewerConfig {
    std::function<Result<PreparedScene>()> load; // its settings and shadows made
    std::string watchFile;  // reload when its modification time changes ("" = none)
    int frames = 0;         // > 0: exit after this many frames
    std::string screenshot; // written at the end of a scripted run, and on S
    bool validate = false;
    std::string device;
    float spinDegrees = 0.0f; // orbit this much each frame (scripted motion, for measuring)
    int spinFrames = -1;      // spin only for the first this many frames (−1: all)
    uint32_t resizeWidth = 0, resizeHeight = 0; // scripted: resize the window half-way through
    // --size given: the window is that size. Otherwise the scene's image
    // size, scaled (up or down, keeping its shape) to fit kViewerWindowFit.
    bool sizeGiven = false;
    // A second scene shown instead of the first while C is toggled on
    // (empty: none), and its name for the title.
    std::function<Result<PreparedScene>()> loadCompare;
    std::string compareName;
    int switchAtFrame = -1; // scripted: press C once this frame has been presented
    bool play = false;      // start with the scene's motion playing (--play)
};

// The box a window the scene sizes is scaled to fit (and the display's work
// area, where smaller): a 256² scene opens at 720², a 1920×1080 one at 960×540.
constexpr uint32_t kViewerWindowFitWidth = 960, kViewerWindowFitHeight = 720;
// The window for an image of w × h: itself when given, else scaled to fit
// fitW × fitH, keeping its aspect (each side at least 64).
std::pair<uint32_t, uint32_t> viewerWindowSize(uint32_t w, uint32_t h, bool given, uint32_t fitW,
                                               uint32_t fitH);

int runViewer(const ViewerConfig& config);

} // namespace vkh
