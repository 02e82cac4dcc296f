#pragma once
// glTF 2.0 meshes (.gltf or .glb, through tinygltf) as flat triangle lists
// per primitive, with the file's own node transforms applied (default scene).
// Errors name the file and what is wrong.
//
//   auto mesh = loadGltf("scenes/assets/head/head.glb");
//   const MeshPrimitive* scalp = mesh->find("scalp");   // by material name
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <string>
#include <vector>

#include "common/result.h"

namespace vkh {

struct MeshPrimitive {
    std::string mesh;     // glTF mesh name
    std::string material; // glTF material name
    glm::vec4 baseColor{1.0f};
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals; // one per position (flat normals if the file has none)
    std::vector<uint32_t> indices;  // triangles
    size_t triangles() const { return indices.size() / 3; }
};

struct LoadedMesh {
    std::string file;
    std::vector<MeshPrimitive> primitives;
    const MeshPrimitive* find(const std::string& materialOrMesh) const;
    glm::vec3 boundsMin() const;
    glm::vec3 boundsMax() const;
};

Result<LoadedMesh> loadGltf(const std::string& path);

} // namespace vkh
