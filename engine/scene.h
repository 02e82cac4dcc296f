#pragma once
// Scene files (docs/scene-format.md): a node hierarchy with transforms and
// attributes nested the way RenderMan's AttributeBegin/TransformBegin nest
// them (thesis §5.5, §6.1), holding glTF meshes, hair clusters and cluster
// growth rules, plus camera, lights, image size and background. Parsing
// flattens the hierarchy: every cluster and mesh comes out with its world
// transform and resolved attributes. Errors name file:line:column and the
// field; paths resolve relative to the scene file and must exist.
//
//   auto scene = loadScene("scenes/fig7_6.json");
//   if (!scene) { report(scene.error()); }
//   for (const SceneCluster& c : scene->clusters) ...
#include "common/result.h"
#include "engine/generalized_cylinder.h"
#include "engine/render_settings.h"
#include "texelgen/recipe.h"

#include <glm/mat4x4.hpp>
#include <json/value.h>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vkh {

// Inherited down the hierarchy; a node overrides what it names.
struct HairAttributes {
    Shading shading;
    std::string texture;        // name in Scene::textures
    double repeatLength = 0.25; // world length of one texture tile along a cluster
    // How tiles follow each other along a cluster (VKH_TILING_*): mirrored
    // (default: no seams), repeated, or the texture once over the whole
    // cluster as in thesis eq. 5.9 (r = u; repeatLength unused).
    enum class Tiling { kOnce = 0, kRepeat = 1, kMirror = 2 } tiling = Tiling::kMirror;
};

struct TextureSource {
    std::string file;                           // a .fzt, absolute after parsing
    std::optional<texelgen::BakeRecipe> recipe; // or baked from this inline recipe
};

struct SceneCluster {
    std::string node;   // owning node's name
    ClusterShape shape; // trajectory already in world space
    HairAttributes attributes;
};

struct SceneMesh {
    std::string node;
    std::string file;          // absolute path to .gltf/.glb; empty for a sphere
    float sphereRadius = 0.0f; // a procedural sphere at the node's origin instead of a file
    glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f}; // the sphere's colour
    glm::mat4 transform{1.0f};
};

// Clusters grown from a mesh region or a sphere (thesis §5.5).
struct GrowRule {
    std::string node;
    std::string mesh;     // node name of a mesh, or "" for a sphere
    std::string material; // glTF material (or primitive) name on that mesh, e.g. "scalp"
    glm::vec3 sphereCenter{0.0f};
    float sphereRadius = 0.0f;
    uint32_t count = 5;
    uint64_t seed = 1;
    double length = 0.3;
    double gravity = 0.5; // 0: straight along the normal; 1: hangs down
    glm::vec3 comb{0.0f}; // world direction strands are combed towards
    double curl = 0.0;    // sideways wave amplitude, as a fraction of the length
    double rootRadius = 0.02, tipRadius = 0.01;
    glm::mat4 transform{1.0f};
    HairAttributes attributes;
};

struct Scene {
    std::string file;
    uint32_t width = 512, height = 512;
    glm::vec4 background{0.0f};
    Camera camera;
    std::vector<Light> lights;
    std::map<std::string, TextureSource> textures;
    std::vector<SceneCluster> clusters;
    std::vector<SceneMesh> meshes;
    std::vector<GrowRule> growth;
    Json::Value source; // the parsed document, for round trips
};

Result<Scene> loadScene(const std::string& path);
// Writes a scene back as a flat document (every cluster and mesh in world
// space on its own node, attributes spelled out, paths absolute). Parsing the
// result gives the same scene: the round trip the tests check.
Json::Value sceneToJson(const Scene& scene);
Result<Scene> parseScene(const std::string& text, const std::string& fileName);

} // namespace vkh
