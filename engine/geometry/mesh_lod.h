#pragma once
// Levels of detail for a triangle mesh (meshoptimizer's edge-collapse
// simplifier), and the choice of level for a view by its error in pixels —
// what viewports do while the camera moves. Level 0 is the full mesh, its
// triangles reordered for the vertex cache (same triangles, same image up to
// depth ties); each further level has about half the triangles of the one
// before and knows its geometric error in world units.
//
//   MeshLodChain lods = buildMeshLods(prim.positions, prim.indices);
//   size_t level = selectMeshLod(lods, settings.camera, settings.height, 1.0f);
//   draw(lods.indices, lods.levels[level].firstIndex, lods.levels[level].indexCount);
#include "engine/frame/camera.h"

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

namespace vkh {

struct MeshLodLevel {
    uint32_t firstIndex = 0, indexCount = 0; // into MeshLodChain::indices
    float error = 0.0f; // bound on the distance to the full mesh, world units; 0 for level 0
};

struct MeshLodChain {
    std::vector<uint32_t> indices; // every level, one after another
    std::vector<MeshLodLevel> levels;
    glm::vec3 center{0.0f}; // bounding sphere of the vertices
    float radius = 0.0f;
};

// The sphere a chain's levels are chosen by: the box's centre and the
// farthest vertex from it (a mesh moved rigidly keeps its levels and takes
// a new sphere).
void boundingSphere(const std::vector<glm::vec3>& positions, glm::vec3& center, float& radius);

// Stops when a level would keep more than 80% of its predecessor's triangles
// (the simplifier is stuck on borders) or has under kMinTriangles.
MeshLodChain buildMeshLods(const std::vector<glm::vec3>& positions,
                           const std::vector<uint32_t>& indices);

// The coarsest level whose error, seen from the camera at the nearest point of
// the bounding sphere, is at most maxPixels on an image `imageHeight` pixels
// tall. maxPixels ≤ 0 always gives level 0.
size_t selectMeshLod(const MeshLodChain& lods, const Camera& camera, uint32_t imageHeight,
                     float maxPixels);

} // namespace vkh
