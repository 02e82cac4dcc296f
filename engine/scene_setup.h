#pragma once
// Turns a parsed scene into what the renderer draws: its fuzzy texture
// (loaded or baked from the inline recipe), the clusters (given and grown from
// mesh regions or spheres), their materials, contour rings and the render
// settings (image, camera, lights, background).
//
//   auto scene = loadScene(path);
//   auto ready = prepareScene(*scene);            // Result<PreparedScene>
//   renderer.setVolume(ready->texture);
//   renderer.setClusters(ready->rings);
//   RgbaImage img = renderer.render(ready->settings, VolumePlacement::standing(), &stats);
#include "engine/cluster_geometry.h"
#include "engine/gltf_mesh.h"
#include "engine/scene.h"
#include "texelgen/fuzzy_texture.h"

namespace vkh {

struct PreparedScene {
    texelgen::FuzzyTexture texture;
    std::vector<SceneCluster> clusters; // given and grown, in world space
    std::vector<MeshPrimitive> meshes;  // world space
    std::vector<MeshImage> meshImages;  // their base-colour textures
    ClusterRings rings;
    std::vector<uint32_t> clusterMaterials; // material index of each cluster
    RenderSettings settings;
};

Result<PreparedScene> prepareScene(const Scene& scene, int threads = 0);

} // namespace vkh
