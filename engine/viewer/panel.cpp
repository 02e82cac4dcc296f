#include "engine/viewer/panel.h"

#include <algorithm>
#include <imgui.h>
#include <string>

namespace vkh {

namespace {

void statistics(const PanelStats& p, bool& exactStats) {
    const FrameStats& st = p.frame;
    // The view renders on change, so the rate that matters is that of a
    // rendered frame, not of the loop.
    ImGui::Text("%.1f fps (last frame %.0f ms), GPU %.1f ms",
                p.lastFrameSecs > 0.0 ? 1.0 / p.lastFrameSecs : 0.0, p.lastFrameSecs * 1e3,
                st.gpuMs);
    // Progressive refinement: how far the still view has got.
    if (p.samplesWanted > 1) {
        const std::string label = std::to_string(p.samples) + " of " +
                                  std::to_string(p.samplesWanted) + " samples a pixel";
        ImGui::ProgressBar(float(p.samples) / float(p.samplesWanted), ImVec2(-1.0f, 0.0f),
                           label.c_str());
    }
    // Wrapped: the panel is at most 40% of the window wide, and a line cut
    // at its edge ("append 914.0  re") says nothing.
    ImGui::TextWrapped("mesh %.1f  slice %.2f  count %.1f  append %.1f  resolve %.1f ms", st.meshMs,
                       st.sliceMs, st.countMs, st.appendMs, st.resolveMs);
    ImGui::TextWrapped("%s", describeBrief(st, exactStats).c_str());
    ImGui::Checkbox("exact statistics (slower)", &exactStats);
}

void light(RenderSettings& s) {
    if (ImGui::CollapsingHeader("Light", ImGuiTreeNodeFlags_DefaultOpen) && !s.lights.empty()) {
        ImGui::SliderFloat3("direction", &s.lights[0].vector.x, -1.0f, 1.0f);
        // Linear 0–1, as scenes and flags write colours (ImGui's default is 0–255).
        ImGui::ColorEdit3("colour", &s.lights[0].color.x,
                          ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR);
        ImGui::SliderFloat("specular (its highlights' share)", &s.lights[0].specular, 0.0f, 1.0f);
        ImGui::Checkbox("shadows (light through hair)", &s.shadows);
    }
}

void shading(RenderSettings& s) {
    if (!ImGui::CollapsingHeader("Hair shading", ImGuiTreeNodeFlags_DefaultOpen))
        return;
    Shading& sh = s.shading;
    bool changed = ImGui::ColorEdit3("hair colour", &sh.hairColor.x, ImGuiColorEditFlags_Float);
    changed |= ImGui::SliderFloat("ambient", &sh.ambient, 0.0f, 1.0f);
    changed |= ImGui::SliderFloat("Kd", &sh.kd, 0.0f, 2.0f);
    changed |= ImGui::SliderFloat("Ks", &sh.ks, 0.0f, 2.0f);
    changed |= ImGui::SliderFloat("exponent p", &sh.exponent, 1.0f, 200.0f);
    changed |= ImGui::SliderFloat("density scale", &sh.densityScale, 0.05f, 8.0f);
    int model = int(sh.model);
    if (ImGui::Combo("model", &model, "Kajiya-Kay\0lobes (R, TRT, TT)\0")) {
        sh.model = Shading::Model(model);
        changed = true;
    }
    if (sh.model == Shading::Model::kLobes) {
        changed |= ImGui::SliderFloat("lobe shift (deg)", &sh.lobeShiftDegrees, -20.0f, 20.0f);
        changed |= ImGui::SliderFloat("lobe width (deg)", &sh.lobeWidthDegrees, 1.0f, 30.0f);
        changed |= ImGui::SliderFloat("transmission", &sh.transmission, 0.0f, 3.0f);
    }
    if (changed)
        for (auto& m : s.materials)
            m = sh; // the panel edits all hair at once
}

bool clusters(SceneEditor& ed) {
    if (!ed.hasClusters() || !ImGui::CollapsingHeader("Clusters"))
        return false;
    bool changed = ImGui::SliderFloat("radius scale", &ed.radiusScale, 0.3f, 3.0f);
    changed |= ImGui::SliderFloat("tension", &ed.clusterTension, -1.0f, 1.0f);
    if (changed)
        ed.rebuildClusters();
    return changed;
}

// Hair that moves: play, step, reset, and where the motion is.
bool motion(SceneEditor& ed) {
    if (!ed.hasMotion() || !ImGui::CollapsingHeader("Motion", ImGuiTreeNodeFlags_DefaultOpen))
        return false;
    bool changed = false;
    ImGui::Checkbox("play", &ed.playing);
    ImGui::SameLine();
    if (ImGui::Button("step"))
        changed |= ed.advanceMotion(0.0, glm::vec2(0.0f), 1);
    ImGui::SameLine();
    if (ImGui::Button("reset")) {
        ed.resetMotion();
        changed = true;
    }
    if (ed.motionEnd() > 0.0)
        ImGui::Text("t = %.2f s of %.2f s%s", ed.motionTime(), ed.motionEnd(),
                    ed.hairMoving() ? ", hair moving" : "");
    else
        ImGui::Text("%s", ed.hairMoving() ? "hair moving" : "at rest");
    ImGui::TextWrapped("Ctrl + drag turns and nods the head; the hair follows.");
    return changed;
}

// Short hair: each drape's grid, height and friction, and a re-run.
bool drapes(SceneEditor& ed) {
    if (!ed.hasDrapes() || !ImGui::CollapsingHeader("Short hair (drape)"))
        return false;
    std::vector<PreparedDrape>& drapes = ed.drapes();
    for (size_t k = 0; k < drapes.size(); ++k) {
        ImGui::PushID(int(k));
        DrapeRule& r = drapes[k].rule;
        int grid = int(r.drape.nx);
        float height = float(r.shell.height * 100.0), jitter = float(r.shell.heightJitter),
              friction = float(r.drape.friction);
        if (ImGui::SliderInt("grid", &grid, 4, 128))
            r.drape.nx = r.drape.nz = uint32_t(grid);
        if (ImGui::SliderFloat("height", &height, 0.2f, 10.0f, "%.1f cm"))
            r.shell.height = height / 100.0;
        if (ImGui::SliderFloat("height jitter", &jitter, 0.0f, 1.0f))
            r.shell.heightJitter = jitter;
        if (ImGui::SliderFloat("friction", &friction, 0.0f, 1.0f))
            r.drape.friction = friction;
        const PreparedDrape& d = drapes[k];
        ImGui::Text("%s after %u steps; %u cells of hair",
                    d.grid.settled ? "settled" : "step limit", d.grid.steps, d.cells);
        ImGui::PopID();
    }
    bool changed = false;
    if (ImGui::Button("Re-run drape"))
        changed = ed.redrape();
    if (!ed.drapeError.empty())
        ImGui::TextWrapped("%s", ed.drapeError.c_str());
    return changed;
}

void texture(SceneEditor& ed) {
    if (!(ed.recipe || ed.textureCount() > 1) || !ImGui::CollapsingHeader("Fuzzy texture"))
        return;
    if (ed.textureCount() > 1) {
        if (ImGui::BeginCombo("texture", ed.textureName(ed.editTexture()).c_str())) {
            for (int i = 0; i < int(ed.textureCount()); ++i)
                if (ImGui::Selectable(ed.textureName(i).c_str(), i == ed.editTexture()) &&
                    i != ed.editTexture())
                    ed.selectTexture(i);
            ImGui::EndCombo();
        }
        if (!ed.recipe)
            ImGui::TextUnformatted("(read from a file without a recipe: nothing to edit)");
    }
    if (!ed.recipe)
        return;
    texelgen::BakeRecipe& recipe = *ed.recipe;
    texelgen::SeedStrand& seed = recipe.seeds[0];
    float amp = float(seed.amplitude), freq = float(seed.frequency), ten = float(seed.tension);
    int count = int(recipe.clusters), res = int(recipe.resolution[0]);
    bool edit = false;
    if (!seed.preset.empty()) {
        edit |= ImGui::SliderFloat("curl amplitude", &amp, 0.0f, 0.3f);
        edit |= ImGui::SliderFloat("curl frequency", &freq, 0.0f, 8.0f);
    }
    edit |= ImGui::SliderFloat("strand tension", &ten, -1.0f, 1.0f);
    edit |= ImGui::SliderInt("clusters", &count, 0, 32);
    edit |= ImGui::SliderInt("resolution", &res, 16, 128);
    if (edit) {
        seed.amplitude = amp, seed.frequency = freq, seed.tension = ten;
        if (!seed.preset.empty())
            (void)texelgen::resolvePreset(seed);
        recipe.clusters = uint32_t(count);
        recipe.resolution = {uint32_t(res), uint32_t(res), uint32_t(res)};
    }
    if (ed.baking()) {
        ImGui::ProgressBar(ed.bakeFraction(), ImVec2(-1.0f, 0.0f));
        ImGui::Text("baking in the background: %.0f%%, %.1f s", 100.0 * ed.bakeFraction(),
                    ed.bakeSeconds());
    } else if (ImGui::Button("Re-bake")) {
        ed.startBake();
    }
}

} // namespace

PanelResult drawPanel(RenderSettings& settings, SceneEditor& editor, const PanelStats& stats,
                      bool& exactStats) {
    PanelResult r;
    // Docked to the left edge, at most 40% of the window wide and scrolling
    // within its height, so the image stays visible; collapsed to its title
    // bar at first in windows under 1200 pixels wide (the hair is framed in
    // the middle, and an open panel of a 960-wide window covered a third of
    // it), a click opens it.
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    const float wide = std::max(160.0f, 0.4f * display.x);
    ImGui::SetNextWindowPos(ImVec2(4, 4), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowCollapsed(display.x < 1200.0f || display.y < 600.0f,
                                  ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(std::min(wide, 380.0f), 0.0f), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSizeConstraints(ImVec2(160, 0), ImVec2(wide, display.y - 8));
    ImGui::SetNextWindowBgAlpha(0.8f);
    // The title bar says how far the still view has refined, so that it
    // shows with the panel collapsed too ("###": the window's identity stays
    // the same while its title changes).
    const std::string title = stats.samples < stats.samplesWanted
                                  ? "vkhair panel (refining: " + std::to_string(stats.samples) +
                                        " of " + std::to_string(stats.samplesWanted) +
                                        " samples)###vkhair panel"
                                  : std::string("vkhair panel###vkhair panel");
    ImGui::Begin(title.c_str(), nullptr, ImGuiWindowFlags_None);
    statistics(stats, exactStats);
    light(settings);
    shading(settings);
    if (ImGui::CollapsingHeader("Slicing")) {
        ImGui::SliderFloat("cluster slice angle", &settings.clusterSliceDegrees, 1.0f, 15.0f,
                           "%.1f deg");
        ImGui::SliderFloat("box slice spacing", &settings.sliceSpacing, 0.25f, 4.0f, "%.2f cells");
    }
    r.sceneChanged |= motion(editor);
    r.sceneChanged |= clusters(editor);
    r.sceneChanged |= drapes(editor);
    texture(editor);
    // A finished bake swaps in between frames.
    r.sceneChanged |= editor.pollBake();
    ImGui::End();
    return r;
}

} // namespace vkh
