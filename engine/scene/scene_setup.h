#pragma once
// Turns a parsed scene into what the renderer draws: the fuzzy textures its
// clusters use (loaded, or baked from inline recipes), the clusters (given and grown from
// mesh regions or spheres), their materials, contour rings and the render
// settings (image, camera, lights, background).
//
//   auto scene = loadScene(path);
//   auto ready = prepareScene(*scene);            // Result<PreparedScene>
//   renderer.setVolumes(texturePointers(ready->textures));
//   renderer.setClusters(ready->rings);
//   RgbaImage img = renderer.render(ready->settings, VolumePlacement::standing(), &stats);
#include "engine/geometry/gltf_mesh.h"
#include "engine/geometry/mesh_distance.h"
#include "engine/light/shadow_volume.h"
#include "engine/scene/cluster_geometry.h"
#include "engine/scene/scene.h"
#include "interchange/strand_files.h"
#include "texelgen/fuzzy_texture.h"

#include <functional>

namespace vkh {

// A drape rule made ready (Scene::drapes): the rule (world units), the
// primitive of PreparedScene::meshes it keeps hair on, its texture and
// material; and, once settled (redrapeScene), its grid and the cells of it
// kept as hair.
struct PreparedDrape {
    DrapeRule rule;
    size_t region = 0;
    std::shared_ptr<const MeshDistance> regionDistance; // to that primitive alone
    uint32_t texture = 0, material = 0;
    DrapeGrid grid;
    uint32_t cells = 0;
};

// A drape's kept cell as light through hair sees it: a short upright
// cluster, its texture and material, and the σ scale that makes its optical
// depth up the cell the shells' (nz texture cells over the height).
struct ShellProxy {
    SceneCluster cluster;
    uint32_t texture = 0, material = 0;
    float sigma = 1.0f;
};

struct PreparedScene {
    // In order of first use by a cluster; clusterTextures[i] indexes it.
    std::vector<texelgen::FuzzyTexture> textures;
    std::vector<std::string> textureNames;
    std::vector<uint32_t> clusterTextures;
    std::vector<SceneCluster> clusters; // given and grown, in world space
    std::vector<MeshPrimitive> meshes;  // world space
    std::vector<MeshImage> meshImages;  // their base-colour textures
    ClusterRings rings;
    std::vector<uint32_t> clusterMaterials; // material index of each cluster
    // (clusters, clusterTextures and clusterMaterials stay three arrays on
    // purpose: buildClusterRings and buildShadowVolume take them so, and the
    // viewer's editor rebuilds the rings from edited clusters with the same
    // indices. Drapes and shell proxies are a struct each, below.)
    // Short hair (Scene::drapes), and all their shells and fins
    // (drape_shell.h) and proxies; redrapeScene remakes what a settled drape
    // makes (grids, shells, proxies).
    std::vector<PreparedDrape> drapes;
    std::vector<gpu::SliceVertex> shellVertices;
    std::vector<ShellProxy> shellProxies;
    std::vector<uint32_t> strandMaterials; // per Scene::strands entry
    // Explicit strands' points for HairRenderer::setStrands
    // (shared/strand_points.h), world space.
    std::vector<glm::uvec4> strandPoints;
    RenderSettings settings;
    // The signed distance to all of `meshes` (growth, drapes and light
    // through hair keep out of them), built once at set-up and shared by
    // copies of the scene; null without meshes.
    std::shared_ptr<const MeshDistance> meshDistance;
    // Light through hair for settings.lights, when asked for (sceneShadowVolume;
    // empty: none).
    ShadowVolume shadows;
    // The scene's moving node (Scene::motion), if any, and its meshes' range
    // of `meshes` (scene_animation.h makes its frames).
    std::optional<NodeMotion> motion;
    std::pair<size_t, size_t> movingMeshes{0, 0};
};

// Settles every drape rule of `scene` again (after its rules were edited,
// e.g. by the viewer's panel) and remakes the shells; the meshes' distance
// is the scene's, so this costs the simulation and the shells only.
Status redrapeScene(PreparedScene& scene, bool progress = false);

// Light through hair for this scene under `lights` (shadow_volume.h): its
// clusters and drapes, their textures and materials (`materials`, when
// given, instead of the scene's: the viewer's edited shading), its meshes as
// obstacles (PreparedScene::meshDistance, or `blockers` instead when given:
// an animation's meshes where they have moved to).
ShadowVolume sceneShadowVolume(const PreparedScene& scene, const std::vector<Light>& lights,
                               const ShadowOptions& options = {},
                               const std::vector<Shading>* materials = nullptr,
                               const Obstacle* blockers = nullptr);
// What HairRenderer::setVolumes and buildClusterRings take of a texture list.
std::vector<const texelgen::FuzzyTexture*>
texturePointers(const std::vector<texelgen::FuzzyTexture>& textures);
std::vector<uint32_t> textureWidths(const std::vector<texelgen::FuzzyTexture>& textures);

// The world box of everything `scene` draws: its clusters' contours, meshes,
// strands and shells (empty, lo > hi, when it draws nothing). prepareScene
// puts it in the settings, for the camera's near and far planes.
void sceneBounds(const PreparedScene& scene, glm::vec3& lo, glm::vec3& hi);

// Explicit strands for the GPU, one list of packed points a rank of the
// strand level of detail (VKH_STRAND_RANKS of them; shared/strand_points.h).
using StrandsByRank = std::vector<std::vector<glm::uvec4>>;
// Packs `m`'s strands, moved by `transform` (widths scaled with it, or all
// `width` when > 0), each with material materialOf(strand) and a rank from
// a shuffle seeded by `stream`, into `byRank`.
void packStrands(const StrandModel& m, const glm::mat4& transform, float width,
                 const std::function<uint32_t(size_t)>& materialOf, uint64_t stream,
                 StrandsByRank& byRank);
// Adds `byRank` to `points` (PreparedScene::strandPoints, sorted by rank),
// keeping them sorted by rank; empties `byRank`'s lists.
void appendStrandsByRank(std::vector<glm::uvec4>& points, StrandsByRank& byRank);

// progress: progress lines on stderr for inline bakes, growth and drapes
// that take more than a second (common/progress.h).
Result<PreparedScene> prepareScene(const Scene& scene, int threads = 0, bool progress = false);

} // namespace vkh
