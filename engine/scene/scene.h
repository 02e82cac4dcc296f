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
#include "engine/frame/render_settings.h"
#include "engine/grooming/groom.h"
#include "engine/motion/keyframes.h"
#include "texelgen/recipe.h"

#include <glm/mat4x4.hpp>
#include <json/value.h>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vkh {

// The most cells a recipe inside a scene may bake (256³): bounded so that a
// few bytes of scene cannot take gigabytes; fzt-bake bakes up to 512³.
constexpr uint64_t kMaxInlineRecipeCells = uint64_t(256) * 256 * 256;

// Explicit strands (a .hair or .data file) drawn as they are, shaded with
// the node's hair attributes (their texture is unused).
struct SceneStrands {
    std::string node;
    std::string file; // absolute after parsing
    glm::mat4 transform{1.0f};
    HairAttributes attributes;
    double width = 0.0; // world width of every strand; 0: the file's thickness (.hair)
};
// Points a scene's strands may have in all: one storage binding of 16 bytes
// a point within Vulkan's least guaranteed range (2²⁷ bytes).
constexpr uint64_t kMaxStrandPoints = (uint64_t(1) << 27) / 16;

struct TextureSource {
    std::string file;                           // a .fzt, absolute after parsing
    std::optional<texelgen::BakeRecipe> recipe; // or baked from this inline recipe
};

// The largest magnitude of any [x, y, z] a scene writes (positions, colours,
// directions, scales) or of a matrix entry, and of a cluster's control point
// once its node transforms are applied: beyond them float geometry
// overflows (squared lengths pass 3.4e38).
constexpr double kMaxSceneCoordinate = 1e6;
constexpr double kMaxWorldCoordinate = 1e9;

// The most [u, radius] pairs a cluster's `profile` may hold.
constexpr size_t kMaxRadiusProfile = 64;

struct SceneMesh {
    std::string node;
    std::string file;          // absolute path to .gltf/.glb; empty for a sphere
    float sphereRadius = 0.0f; // a procedural sphere at the node's origin instead of a file
    glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f}; // the sphere's colour
    glm::mat4 transform{1.0f};
};

struct Scene {
    std::string file;
    uint32_t width = 512, height = 512;
    uint32_t antialias = 2; // samples a pixel along each axis (RenderSettings::supersample)
    // image.clusterStrandPixels: the scene's own bound for drawing close
    // clusters as strands (close_up_strands.h); below 0: the renderer's.
    double clusterStrandPixels = -1.0;
    glm::vec4 background{0.0f};
    Camera camera;
    std::vector<Light> lights;
    bool shadows = true;            // light through hair (shadow_volume.h)
    uint32_t shadowResolution = 64; // voxels along the shadow grid's longest side
    std::map<std::string, TextureSource> textures;
    std::vector<SceneCluster> clusters;
    std::vector<SceneMesh> meshes;
    std::vector<GrowRule> growth;
    std::vector<DrapeRule> drapes;
    std::vector<SceneStrands> strands;
    // The one mesh node that moves, if any: its hair is simulated
    // (engine/scene/scene_animation.h).
    std::optional<NodeMotion> motion;
    Json::Value source; // the parsed document, for round trips
};

Result<Scene> loadScene(const std::string& path);
// Writes a scene back as a flat document (every cluster and mesh in world
// space on its own node, attributes spelled out, paths absolute). Parsing the
// result gives the same scene: the round trip the tests check.
Json::Value sceneToJson(const Scene& scene);
Result<Scene> parseScene(const std::string& text, const std::string& fileName);

} // namespace vkh
