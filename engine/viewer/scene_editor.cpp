#include "engine/viewer/scene_editor.h"

#include "texelgen/baker.h"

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
    m_scene = std::move(scene);
    m_renderer.setScene(m_scene);
    startOver();
}

PreparedScene SceneEditor::exchange(PreparedScene scene) {
    if (m_bake.valid())
        (void)m_bake.get(); // a bake for the old scene's texture must not land in the new one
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
