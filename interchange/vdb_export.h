#pragma once
// Volumes out as OpenVDB (Blender, Houdini): a fuzzy texture's density as a
// float grid named "density" and its tangents as a vec3s grid "tangent"
// (unit vectors, where there is hair), or a scene's hair extinction as
// "density" in world space. Empty cells are left out (the grids are sparse);
// the grid transform puts voxel (i, j, k)'s centre where the texture's cell
// centre is: ((i + ½)/nx, (j + ½)/ny, (k + ½)/nz) mapped by `cubeToWorld`.
//
//   VKH_TRY(writeTextureVdb("lock.vdb", texture, glm::dmat4(1.0)));
//   auto grids = readVdbDensity("lock.vdb");     // Result<VdbDensity>, for tests
#include "common/result.h"
#include "texelgen/fuzzy_texture.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace vkh {

Status writeTextureVdb(const std::string& path, const texelgen::FuzzyTexture& t,
                       const glm::dmat4& cubeToWorld);
// A dense world grid (values per voxel, x fastest): nx × ny × nz voxels of
// `voxel` size whose corner is at `origin`, written with its transform
// mapped by `worldToFile` (interchange/file_axes.h: another tool's up axis).
Status writeDensityVdb(const std::string& path, const std::vector<float>& values, uint32_t nx,
                       uint32_t ny, uint32_t nz, glm::dvec3 origin, double voxel,
                       const glm::dmat4& worldToFile = glm::dmat4(1.0));

// Reading back (tests): the "density" grid's active voxels and the world
// position of their centres, and the "tangent" grid's value at each (zero
// when there is none).
struct VdbVoxel {
    glm::ivec3 index;
    glm::dvec3 world;
    float density = 0.0f;
    glm::vec3 tangent{0.0f};
};
Result<std::vector<VdbVoxel>> readVdbVoxels(const std::string& path);

} // namespace vkh
