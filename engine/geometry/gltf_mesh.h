#pragma once
// glTF 2.0 meshes (.gltf or .glb, through tinygltf) as flat triangle lists
// per primitive, with the file's own node transforms applied (default scene).
// Errors name the file and what is wrong.
//
//   auto mesh = loadGltf("scenes/assets/head/head.glb");
//   const MeshPrimitive* scalp = mesh->find("scalp");   // by material name
#include "common/result.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <string>
#include <vector>

namespace vkh {

// A base-colour texture, decoded to 8-bit RGBA (sRGB-encoded, as glTF says).
struct MeshImage {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba;
};

struct MeshPrimitive {
    std::string mesh;     // glTF mesh name
    std::string material; // glTF material name
    glm::vec4 baseColor{1.0f};
    int baseColorImage = -1;    // index into LoadedMesh::images, or −1
    std::vector<glm::vec2> uvs; // TEXCOORD_0, one per position when textured
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals; // one per position (flat normals if the file has none)
    std::vector<uint32_t> indices;  // triangles
    bool hairRegion = false;        // hair grows from it: the coverage report's region
    size_t triangles() const { return indices.size() / 3; }
};

// A glTF animation as the motion of the whole file: the channels of its
// root-most animated node (translation and rotation, LINEAR or STEP; its
// scale and other nodes' channels are not read). motionAt(t) is that
// node's world motion from its rest pose (world ← rest): its translation
// and rotation at t (held outside the keys, linear and spherical between
// them), under its parent, times the inverse of its rest pose.
struct MeshAnimation {
    std::string name;          // the file's, or "animation N"
    std::vector<double> times; // every key of both channels, increasing
    std::vector<double> translateTimes, rotateTimes;
    std::vector<glm::dvec3> translate; // keys (empty: the rest translation throughout)
    std::vector<glm::dquat> rotate;    // keys, each the nearer of ±q to the one before
    bool translateStep = false, rotateStep = false;
    glm::dvec3 restTranslate{0.0}, scale{1.0};
    glm::dquat restRotate{1.0, 0.0, 0.0, 0.0};
    glm::dmat4 parent{1.0}, restInverse{1.0};
    glm::dmat4 motionAt(double t) const;
};
// Bounds on what a file's animation may hold.
constexpr double kMaxAnimationSeconds = 3600.0;
constexpr size_t kMaxAnimationKeys = 1u << 20;

struct LoadedMesh {
    std::string file;
    std::vector<MeshPrimitive> primitives;
    std::vector<MeshImage> images;
    std::vector<MeshAnimation> animations;
    const MeshPrimitive* find(const std::string& materialOrMesh) const;
    glm::vec3 boundsMin() const;
    glm::vec3 boundsMax() const;
};

Result<LoadedMesh> loadGltf(const std::string& path);
// A .glb held in memory (`name` for messages); it may not refer to other files.
Result<LoadedMesh> parseGlb(const uint8_t* data, size_t size, const std::string& name);

} // namespace vkh
