#pragma once
// Which way is up in a file written for another tool. vkhair's scenes are in
// glTF's axes (+Y up, the face towards +Z); Blender is +Z up with the front
// looking along +Y, so the face must turn towards −Y. `kZ` is a rotation of
// +90° about X, (x, y, z) → (x, −z, y) — what Blender's own glTF importer
// applies. Lengths and handedness are kept.
//
//   const glm::dmat4 toFile = worldToFileAxes(UpAxis::kZ);
//   transformPoints(model, toFile);                     // .hair, .data, pbrt
//   writeDensityVdb(path, v, nx, ny, nz, origin, voxel, toFile);
#include "interchange/strand_files.h"

#include <glm/mat4x4.hpp>
#include <optional>
#include <string>

namespace vkh {

enum class UpAxis { kY, kZ };

// "y" or "z"; nullopt otherwise.
std::optional<UpAxis> parseUpAxis(const std::string& name);
glm::dmat4 worldToFileAxes(UpAxis up);
// Every point of the model mapped by m (a rotation: thickness is kept).
void transformPoints(StrandModel& model, const glm::dmat4& m);

} // namespace vkh
