#pragma once
// The viewer's panel (Dear ImGui): statistics, the first light, hair shading
// (every hair material at once), slicing, cluster radius and tension, and the
// fuzzy texture's recipe with a background re-bake.
//
//   ui.newFrame();
//   PanelResult p = drawPanel(settings, editor, {stats, lastFrameSecs, 3, 4}, exactStats);
//   if (p.sceneChanged) redraw();
#include "engine/frame/render_settings.h"
#include "engine/hair/frame_stats.h"
#include "engine/viewer/scene_editor.h"

namespace vkh {

struct PanelStats {
    const FrameStats& frame;
    double lastFrameSecs; // the last rendered frame, render to present
    // Progressive refinement: samples a pixel the image shows, of how many
    // the still view takes (1 of 1 while moving).
    uint32_t samples = 1, samplesWanted = 1;
};

struct PanelResult {
    bool sceneChanged = false; // what the renderer holds changed (clusters, textures)
};

PanelResult drawPanel(RenderSettings& settings, SceneEditor& editor, const PanelStats& stats,
                      bool& exactStats);

} // namespace vkh
