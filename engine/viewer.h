#pragma once
// `vkhair view`: a GLFW window showing a scene or a bare fuzzy texture,
// rendered by the same HairRenderer as `vkhair render`, blitted to the
// swapchain. Orbit with the left mouse button, pan with the right or middle,
// dolly with the wheel; F frames the default view again, S saves a
// screenshot, R reloads; a scene file reloads by itself when it changes.
// Scripted runs (`--frames N --screenshot OUT.png`) render N frames, save the
// view exactly as `vkhair render` would and exit.
//
//   ViewerConfig c; c.load = [&] { return prepareSomething(); };
//   return runViewer(c);   // exit code; non-zero without a display
#include <functional>
#include <string>

#include "engine/hair_renderer.h"

namespace vkh {

struct ViewContent {
    texelgen::FuzzyTexture texture;
    ClusterRings rings;
    std::vector<MeshPrimitive> meshes;
    std::vector<MeshImage> meshImages;
    RenderSettings settings;
};

struct ViewerConfig {
    std::function<Result<ViewContent>()> load;
    std::string watchFile;  // reload when its modification time changes ("" = none)
    int frames = 0;         // > 0: exit after this many frames
    std::string screenshot; // written at the end of a scripted run, and on S
    bool validate = false;
    std::string device;
};

int runViewer(const ViewerConfig& config);

} // namespace vkh
