#include "engine/scene/close_up_strands.h"

#include "engine/geometry/generalized_cylinder.h"
#include "engine/scene/strand_export.h"
#include "shared/strand_points.h"
#include "texelgen/recipe.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace vkh {

namespace {

// Points along a cluster where its cells are measured: enough to find a
// tip or root that comes near the eye.
constexpr int kSamples = 17;
// The close-ups' strands' own shuffle for the strand level of detail
// (packStrands), apart from every strands node's.
constexpr uint64_t kCloseUpRankStream = uint64_t(1) << 40;

} // namespace

int closeUpSamplesPerSpan(float cellPixels) {
    return std::clamp(int(std::ceil(cellPixels / 4.0f)), 1, StrandExportOptions{}.samplesPerSpan);
}

float clusterCellPixels(const PreparedScene& scene, size_t ci, const RenderSettings& settings) {
    const SceneCluster& c = scene.clusters[ci];
    const texelgen::FuzzyTexture& tex = scene.textures[scene.clusterTextures[ci]];
    const Camera& cam = settings.camera;
    const glm::dvec3 eye(cam.eye), forward(cam.forward());
    const double perUnit = cam.pixelsPerUnit(settings.height); // at depth 1
    const double across = double(std::max(1u, tex.nx)) * double(c.attributes.acrossTiles());
    const GeneralizedCylinder g(c.shape);
    double most = 0.0;
    for (int i = 0; i < kSamples; ++i) {
        const double u = double(i) / (kSamples - 1);
        const Frame f = g.frameAt(u);
        const double r = g.radiusAt(u);
        // The cluster's point nearest the eye at u: its contour reaches
        // r·max(1, aspect) off the axis.
        const double depth = glm::dot(f.origin - eye, forward) - r * std::max(1.0, c.shape.aspect);
        if (!(depth > 0.0))
            continue;
        // A cell across: the contour's mean width over the texture's.
        const double cell = 2.0 * r * std::sqrt(std::max(c.shape.aspect, 1e-6)) / across;
        most = std::max(most, cell * perUnit / depth);
    }
    return std::isfinite(most) ? float(most) : 0.0f;
}

CloseUpStats drawCloseUpsAsStrands(PreparedScene& scene, float cellPixels) {
    CloseUpStats st;
    const size_t n = scene.clusters.size();
    std::vector<bool> close(n, false);
    size_t chosen = 0;
    float largest = 0.0f; // of those chosen
    // Per texture: whether its provenance records a recipe (-1: not yet read).
    std::vector<int> hasRecipe(scene.textures.size(), -1);
    for (size_t ci = 0; ci < n; ++ci) {
        const float px = clusterCellPixels(scene, ci, scene.settings);
        st.largestCellPixels = std::max(st.largestCellPixels, px);
        if (!(cellPixels > 0.0f && px > cellPixels))
            continue;
        const uint32_t ti = scene.clusterTextures[ci];
        if (hasRecipe[ti] < 0)
            hasRecipe[ti] = texelgen::recipeFromProvenance(scene.textures[ti].provenance) ? 1 : 0;
        if (!hasRecipe[ti]) {
            ++st.keptNoRecipe;
            continue;
        }
        close[ci] = true;
        ++chosen;
        largest = std::max(largest, px);
    }
    if (chosen == 0)
        return st;
    StrandExportOptions eo;
    eo.samplesPerSpan = closeUpSamplesPerSpan(largest);
    eo.only = close;
    eo.maxPoints =
        kMaxStrandPoints > scene.strandPoints.size()
            ? std::min<uint64_t>(kMaxExportPoints, kMaxStrandPoints - scene.strandPoints.size())
            : 0;
    StrandExportStats es;
    auto model = exportSceneStrands(scene, eo, &es);
    if (!model) {
        // More points than a scene's strands may have (a tiny repeatLength,
        // a huge frame): the frame is still drawn, as volumes.
        st.keptTooMany = chosen;
        st.why = model.error().message;
        return st;
    }
    StrandsByRank byRank(VKH_STRAND_RANKS);
    packStrands(
        *model, glm::mat4(1.0f), 0.0f,
        [&](size_t s) { return scene.clusterMaterials[es.strandCluster[s]]; }, kCloseUpRankStream,
        byRank);
    appendStrandsByRank(scene.strandPoints, byRank);
    st.clusters = chosen;
    st.strands = model->strands();

    // The rest stay volumes.
    std::vector<SceneCluster> clusters;
    std::vector<uint32_t> textures, materials;
    for (size_t ci = 0; ci < n; ++ci) {
        if (close[ci])
            continue;
        clusters.push_back(std::move(scene.clusters[ci]));
        textures.push_back(scene.clusterTextures[ci]);
        materials.push_back(scene.clusterMaterials[ci]);
    }
    scene.clusters = std::move(clusters);
    scene.clusterTextures = std::move(textures);
    scene.clusterMaterials = std::move(materials);
    scene.rings = buildClusterRings(scene.clusters, scene.clusterMaterials, scene.clusterTextures,
                                    textureWidths(scene.textures));
    sceneBounds(scene, scene.settings.boundsMin, scene.settings.boundsMax);
    return st;
}

} // namespace vkh
