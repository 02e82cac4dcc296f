#pragma once
// What the viewer's panel edits beyond the render settings, and how edits
// reach the renderer: cluster radius and tension (rings rebuilt), a fuzzy
// texture's recipe (re-baked on a background thread, swapped in when done),
// light through hair (rebuilt on the CPU when the lights change), and hair
// that moves: the scene's motion played live, or the head turned by a drag,
// the clusters simulated as they follow (engine/scene/scene_animation.h).
//
//   SceneEditor ed(renderer, std::move(prepared));      // uploads it
//   ed.radiusScale = 1.5f; ed.rebuildClusters();
//   if (ed.pollBake()) redraw();                         // each frame
#include "engine/hair/hair_renderer.h"
#include "engine/scene/scene_animation.h"
#include "texelgen/recipe.h"

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <optional>
#include <string>

namespace vkh {

class SceneEditor {
  public:
    SceneEditor(HairRenderer& renderer, PreparedScene scene);
    ~SceneEditor(); // waits for a bake in flight
    // A reloaded scene: every edit starts again from it.
    void reload(PreparedScene scene);
    // Shows `scene` instead (its textures, clusters, meshes and shadows to
    // the renderer) and gives back the one it showed: the viewer's C switch.
    PreparedScene exchange(PreparedScene scene);
    const PreparedScene& scene() const { return m_scene; }
    bool hasClusters() const { return !m_scene.clusters.empty(); }

    // Short hair: the drape rules the panel edits (world units), and a re-run
    // of every drape with them (synchronous: a 64×64 drape takes ~0.3 s).
    bool hasDrapes() const { return !m_scene.drapes.empty(); }
    std::vector<PreparedDrape>& drapes() { return m_scene.drapes; }
    // The error of the last re-run, if it failed (the old hair stays).
    std::string drapeError;
    bool redrape();

    float radiusScale = 1.0f, clusterTension = 0.0f;
    void rebuildClusters();

    // Fuzzy textures: the one the panel edits and its recipe (none for a
    // file baked without one).
    size_t textureCount() const { return m_scene.textures.size(); }
    std::string textureName(int i) const;
    int editTexture() const { return m_editTexture; }
    void selectTexture(int i);
    std::optional<texelgen::BakeRecipe> recipe;
    void startBake();
    bool baking() const { return m_bake.valid(); }
    float bakeFraction() const { return m_fraction->load(); }
    double bakeSeconds() const;
    // A finished bake swapped in: true (the view must be redrawn).
    bool pollBake();

    // Light through hair for `s.lights` if they changed since it was built
    // (and `now`: not while a slider is held); true if rebuilt.
    bool updateShadows(const RenderSettings& s, bool now);

    // Hair that moves: a scene with a motion, or any with clusters on a
    // mesh (the head, turned by Ctrl + drag about the bottom of the
    // meshes' bounds). While the hair moves, frames keep the light through
    // hair they had; it is rebuilt once the hair has settled.
    bool hasMotion() const { return m_scene.motion.has_value(); }
    bool playing = false; // the scene's keys run in real time (looping)
    double motionTime() const { return m_motionTime; }
    double motionEnd() const { return m_scene.motion ? m_scene.motion->end() : 0.0; }
    // `seconds` of wall time on (`steps` > 0: that many simulation steps
    // instead, the panel's step), the head turned further by `turn`
    // (degrees: x a turn about the vertical, y a nod); true if the view
    // changed.
    bool advanceMotion(double seconds, glm::vec2 turn, int steps = 0);
    void resetMotion(); // back to rest, the drag undone, paused
    // Light through hair for the hair where it is now, if the last frames
    // kept an older one; true if rebuilt (a screenshot's).
    bool refreshShadows();
    bool hairMoving() const { return m_hairMoving; }

  private:
    void startOver();
    glm::dmat4 headPose() const;
    HairRenderer& m_renderer;
    PreparedScene m_scene;
    std::vector<Light> m_shadowLights; // what the shadows were built for
    bool m_haveShadows = false;
    int m_editTexture = 0, m_bakingTexture = 0;
    std::future<texelgen::FuzzyTexture> m_bake;
    std::chrono::steady_clock::time_point m_bakeStart;
    // Shared with the bake thread, which is waited for before this goes.
    std::shared_ptr<std::atomic<float>> m_fraction = std::make_shared<std::atomic<float>>(0.0f);
    // Hair that moves: made on the first advance, from m_scene (so dropped
    // before m_scene changes).
    std::unique_ptr<SceneAnimation> m_anim;
    double m_motionTime = 0.0;
    glm::dvec2 m_turn{0.0}; // the drag's turn and nod, degrees
    bool m_hairMoving = false, m_shadowsStale = false;
    static constexpr int kShadowEvery = 4;
    int m_movingFrames = 0;
};

} // namespace vkh
