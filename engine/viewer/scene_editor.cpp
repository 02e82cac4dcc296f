#include "engine/viewer/scene_editor.h"

#include "texelgen/baker.h"

#include <glm/gtc/matrix_transform.hpp>

namespace vkh {

SceneEditor::SceneEditor(HairRenderer& renderer, PreparedScene scene)
    : m_renderer(renderer), m_scene(std::move(scene)) {
    m_renderer.setScene(m_scene);
    startOver();
}

SceneEditor::~SceneEditor() {
    if (m_bake.valid())
        m_bake.wait();
}

void SceneEditor::reload(PreparedScene scene) {
    if (m_bake.valid())
        (void)m_bake.get(); // as in exchange: the old scene's bake is dropped
    m_anim.reset();
    m_scene = std::move(scene);
    m_renderer.setScene(m_scene);
    startOver();
}

PreparedScene SceneEditor::exchange(PreparedScene scene) {
    if (m_bake.valid())
        (void)m_bake.get(); // a bake for the old scene's texture must not land in the new one
    m_anim.reset();
    std::swap(m_scene, scene);
    m_renderer.setScene(m_scene);
    startOver();
    return scene;
}

void SceneEditor::startOver() {
    m_editTexture = 0;
    recipe = texelgen::recipeFromProvenance(m_scene.textures[0].provenance);
    radiusScale = 1.0f;
    clusterTension = m_scene.clusters.empty() ? 0.0f : float(m_scene.clusters[0].shape.tension);
    m_shadowLights = m_scene.settings.lights;
    m_haveShadows = !m_scene.shadows.empty();
    // A still scene with hair on a mesh can move too: every mesh is the
    // head, turning about the bottom centre of their bounds (the neck).
    if (!m_scene.motion && !m_scene.clusters.empty() && !m_scene.meshes.empty()) {
        glm::dvec3 lo(1e300), hi(-1e300);
        for (const MeshPrimitive& m : m_scene.meshes)
            for (const glm::vec3& p : m.positions)
                lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
        NodeMotion still;
        still.node = "(all meshes)";
        still.pivot = {0.5 * (lo.x + hi.x), lo.y, 0.5 * (lo.z + hi.z)};
        still.keys = {MotionKey{}};
        m_scene.motion = still;
        m_scene.movingMeshes = {0, m_scene.meshes.size()};
    }
    m_anim.reset();
    m_motionTime = m_scene.motion ? m_scene.motion->start() : 0.0;
    m_turn = glm::dvec2(0.0);
    playing = false;
    m_hairMoving = m_shadowsStale = false;
}

glm::dmat4 SceneEditor::headPose() const {
    const NodeMotion& m = *m_scene.motion;
    const glm::dmat4 keyed = m.at(m_motionTime);
    const glm::dvec3 p = glm::dvec3(keyed * glm::dvec4(m.pivot, 1.0));
    return glm::translate(glm::dmat4(1.0), p) *
           glm::rotate(glm::dmat4(1.0), glm::radians(m_turn.x), glm::dvec3(0, 1, 0)) *
           glm::rotate(glm::dmat4(1.0), glm::radians(m_turn.y), glm::dvec3(1, 0, 0)) *
           glm::translate(glm::dmat4(1.0), -p) * keyed;
}

bool SceneEditor::advanceMotion(double seconds, glm::vec2 turn, int steps) {
    if (!m_scene.motion)
        return false;
    const bool dragged = turn != glm::vec2(0.0f);
    if (!playing && !dragged && steps == 0 && !m_hairMoving) {
        // Settled: light through the hair where it now lies.
        return refreshShadows();
    }
    if (!m_anim) {
        auto a = SceneAnimation::create(m_scene);
        if (!a)
            return false;
        m_anim = std::move(*a);
    }
    const NodeMotion& m = *m_scene.motion;
    const double dt = m_anim->stepSeconds();
    const bool stepped = steps > 0; // the panel's step: the keys move on too
    if (!stepped)                   // wall time, at most a tenth of a second a frame
        steps = std::max(1, int(std::lround(std::min(seconds, 0.1) / dt)));
    if (playing || stepped) {
        m_motionTime += steps * dt;
        // Held still for a second after the last key, then round again.
        if (m_motionTime > m.end() + 1.0) {
            m_motionTime = m.start();
            m_anim->restart();
        }
    }
    m_turn.x += turn.x;
    m_turn.y = glm::clamp(m_turn.y + double(turn.y), -60.0, 60.0);
    // Light through hair every fourth frame while the hair moves (0.13 s
    // for fig7_9 here), so that its shadows stay with it.
    const bool shadows = ++m_movingFrames % kShadowEvery == 0;
    const PreparedScene& f = m_anim->follow(headPose(), steps, shadows);
    m_renderer.setClusters(f.rings);
    m_renderer.moveMeshes(f.meshes);
    m_renderer.setShells(f.shellVertices);
    if (shadows)
        m_renderer.setShadowVolume(&f.shadows, f.settings.lights);
    m_hairMoving = m_anim->dynamics().topSpeed() > 0.005; // m/s: settling still
    m_shadowsStale = !shadows;
    return true;
}

bool SceneEditor::refreshShadows() {
    if (!m_anim || !m_shadowsStale)
        return false;
    const PreparedScene& f = m_anim->follow(headPose(), 0, true);
    m_renderer.setShadowVolume(&f.shadows, f.settings.lights);
    m_shadowsStale = false;
    return true;
}

void SceneEditor::resetMotion() {
    if (!m_scene.motion)
        return;
    m_motionTime = m_scene.motion->start();
    m_turn = glm::dvec2(0.0);
    playing = false;
    m_hairMoving = m_shadowsStale = false;
    m_anim.reset();
    m_renderer.setScene(m_scene);
}

void SceneEditor::rebuildClusters() {
    if (m_scene.clusters.empty())
        return;
    std::vector<SceneCluster> edited = m_scene.clusters;
    for (auto& c : edited) {
        c.shape.rootRadius *= radiusScale;
        c.shape.tipRadius *= radiusScale;
        for (auto& k : c.shape.radiusProfile)
            k.y *= radiusScale;
        c.shape.tension = clusterTension;
    }
    m_renderer.setClusters(buildClusterRings(edited, m_scene.clusterMaterials,
                                             m_scene.clusterTextures,
                                             textureWidths(m_scene.textures)));
}

bool SceneEditor::redrape() {
    PreparedScene next = m_scene; // the old hair stays if the new drape fails
    if (auto ok = redrapeScene(next); !ok) {
        drapeError = ok.error().message;
        return false;
    }
    drapeError.clear();
    m_scene.drapes = std::move(next.drapes);
    m_scene.shellVertices = std::move(next.shellVertices);
    m_scene.shellProxies = std::move(next.shellProxies);
    m_renderer.setShells(m_scene.shellVertices);
    m_haveShadows = false; // light through the new hair, on the next still frame
    return true;
}

std::string SceneEditor::textureName(int i) const {
    return size_t(i) < m_scene.textureNames.size() ? m_scene.textureNames[size_t(i)]
                                                   : "texture " + std::to_string(i);
}

void SceneEditor::selectTexture(int i) {
    m_editTexture = i;
    recipe = texelgen::recipeFromProvenance(m_scene.textures[size_t(i)].provenance);
}

void SceneEditor::startBake() {
    if (!recipe || m_bake.valid())
        return;
    m_bakeStart = std::chrono::steady_clock::now();
    m_fraction->store(0.0f);
    m_bakingTexture = m_editTexture;
    m_bake = std::async(std::launch::async, [r = *recipe, f = m_fraction] {
        texelgen::BakeOptions bo;
        bo.threads = 1; // leave the other core to the renderer
        bo.fraction = f.get();
        return texelgen::bakeRecipe(r, bo).texture;
    });
}

double SceneEditor::bakeSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_bakeStart).count();
}

bool SceneEditor::pollBake() {
    if (!m_bake.valid() || m_bake.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
        return false;
    m_scene.textures[size_t(m_bakingTexture)] = m_bake.get();
    m_renderer.setVolumes(texturePointers(m_scene.textures));
    rebuildClusters();
    return true;
}

bool SceneEditor::updateShadows(const RenderSettings& s, bool now) {
    if (!s.shadows || (m_scene.clusters.empty() && m_scene.shellProxies.empty()) || !now ||
        (m_haveShadows && s.lights == m_shadowLights))
        return false;
    ShadowOptions opts;
    opts.resolution = s.shadowResolution;
    ShadowVolume v = sceneShadowVolume(m_scene, s.lights, opts, &s.materials);
    m_renderer.setShadowVolume(&v, s.lights);
    m_shadowLights = s.lights;
    m_haveShadows = true;
    return true;
}

} // namespace vkh
