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
#include "engine/geometry/generalized_cylinder.h"
#include "engine/scene/cloth_drape.h"
#include "engine/scene/drape_shell.h"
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
    // Tiles the texture is advanced by at the root, so that neighbouring
    // clusters' waves and highlights do not line up (growth draws one per
    // cluster); unused with Tiling::kOnce.
    double textureOffset = 0.0;
    // How tiles follow each other along a cluster (VKH_TILING_*): mirrored
    // (default: no seams), repeated, or the texture once over the whole
    // cluster as in thesis eq. 5.9 (r = u; repeatLength unused).
    enum class Tiling { kOnce = 0, kRepeat = 1, kMirror = 2 } tiling = Tiling::kMirror;
    // Mirrored tiles of the texture across a cluster's wide axis (texture
    // +y, the binormal), so that a flattened cluster (aspect A) shows strands
    // of their own width rather than A times it: 1 (default) … 16.
    int tilesAcross = 1;
    // Density fades in over this fraction of a cluster's length from its
    // start, [0, kMaxRootFade] (clusterRootFade: unset, grown clusters fade
    // in over kGrownRootFade, placed ones start cut). A grown cluster starts
    // behind its root, on the scalp; cut, its first cross-section shows there
    // as a pale shard with straight edges.
    std::optional<double> rootFade;
};
constexpr double kMaxRootFade = 0.25;
constexpr double kGrownRootFade = 0.02;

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

struct SceneCluster {
    std::string node;   // owning node's name
    ClusterShape shape; // trajectory already in world space
    HairAttributes attributes;
    // Grown clusters: the point of the region the cluster grows from (its
    // trajectory starts just off it, clear of the surface); given ones: none.
    std::optional<glm::dvec3> root;
};

// The fraction of c's length its density fades in over (HairAttributes::rootFade).
inline double clusterRootFade(const SceneCluster& c) {
    return c.attributes.rootFade.value_or(c.root ? kGrownRootFade : 0.0);
}

struct SceneMesh {
    std::string node;
    std::string file;          // absolute path to .gltf/.glb; empty for a sphere
    float sphereRadius = 0.0f; // a procedural sphere at the node's origin instead of a file
    glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f}; // the sphere's colour
    glm::mat4 transform{1.0f};
};

// Clusters grown from a mesh region or a sphere (thesis §5.5), lying on the
// head (docs/scene-format.md, "grow"): roots spread over the region, paths
// that follow the surface at an offset while gravity holds them on it and
// fall free below, never entering the obstacle (the scene's meshes, or the sphere).
struct GrowTie {
    bool enabled = false;
    glm::vec3 point{0.0f}; // world point the clusters are gathered at
    double radius = 0.02;  // radius of the gathered bundle at the tie
    double at = 0.4;       // fraction of each cluster's length spent reaching the tie
    double spread = 1.5;   // the bundle's radius at the tips, as a multiple of `radius`
    bool braid = false;    // below the tie: three plaits twisting round each other
    double braidTurns = 3; // full crossings of each plait over the hanging length
};

struct GrowRule {
    std::string node;
    std::string mesh;     // node name of a mesh, or "" for a sphere
    std::string material; // glTF material (or primitive) name on that mesh, e.g. "scalp"
    glm::vec3 sphereCenter{0.0f};
    float sphereRadius = 0.0f;
    uint32_t count = 5;
    uint64_t seed = 1;
    double length = 0.3;
    double gravity = 0.5;   // 0: combed along the surface, no pull; 1: falls as soon as it can
    glm::vec3 comb{0.0f};   // world direction strands are combed towards (along the surface)
    double curl = 0.0;      // sideways wave amplitude, as a fraction of the length
    double curlWaves = 1.5; // waves over the length
    // Cross-section across the surface at root and tip; 0 = from the count, so
    // that the roots' footprints cover the region.
    double rootRadius = 0.0, tipRadius = 0.0;
    double tipScale = 0.6; // tip radius / root radius when the radius comes from the count
    double flatten = 1.0;  // width across the surface / thickness off it (≥ 1)
    double wrap = 1.0;     // 0..1: how far the wide axis bends to follow the head's curvature
    double lift = 0.15;    // how steeply a cluster leaves its root (0 along the surface, 1 at 45°)
    double gap = 0.002;    // clearance kept between a cluster's volume and the obstacle
    double backstep = 0.7; // the cluster starts this many root radii behind its root
    double clump = 0.0;    // 0..1: tips drawn towards their neighbours' mean
    // Parting plane (world): hair is combed away from it on both sides.
    bool parting = false;
    glm::vec3 partingPoint{0.0f}, partingNormal{1.0f, 0.0f, 0.0f};
    double partingWeight = 1.0; // strength of the push away from the parting
    bool partingRoots = false; // roots along the parting, evenly spaced, instead of over the region
    // Roots only where the region lies inside this world box (all when empty).
    bool within = false;
    glm::vec3 withinMin{0.0f}, withinMax{0.0f};
    GrowTie tie;
    glm::mat4 transform{1.0f};
    HairAttributes attributes;
    std::string where; // file:line:col of the rule, for errors found while growing
};

// Short hair by cloth drape (thesis ch. 4; docs/scene-format.md, "drape"): a
// grid dropped over a mesh, settled, and its cells that rest on the region
// extruded into shells of fuzzy texture.
struct DrapeRule {
    std::string where; // file:line:col of the rule, for errors
    std::string node;
    std::string mesh;     // node name of the mesh it falls on (every mesh is an obstacle)
    std::string material; // the hair region on it; "" for the whole mesh
    DrapeSettings drape;  // world units
    ShellSettings shell;
    HairAttributes attributes;
};

struct Scene {
    std::string file;
    uint32_t width = 512, height = 512;
    uint32_t antialias = 2; // samples a pixel along each axis (RenderSettings::supersample)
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
    Json::Value source; // the parsed document, for round trips
};

Result<Scene> loadScene(const std::string& path);
// Writes a scene back as a flat document (every cluster and mesh in world
// space on its own node, attributes spelled out, paths absolute). Parsing the
// result gives the same scene: the round trip the tests check.
Json::Value sceneToJson(const Scene& scene);
Result<Scene> parseScene(const std::string& text, const std::string& fileName);

} // namespace vkh
