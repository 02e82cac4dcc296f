#pragma once
// A whole pbrt-v4 scene of a vkhair scene (vkhair export --pbrt-scene): the
// camera, film, lights, every mesh as a binary PLY beside it and the hair as
// curves in a second file it Includes, so that pbrt renders the view
// `vkhair render SCENE` draws.
//
//   head.pbrt          the scene: Scale -1 1 1 (pbrt's camera space is
//                      left-handed; the flip keeps the image unmirrored),
//                      LookAt, Camera "perspective", Sampler, Integrator,
//                      Film, WorldBegin, lights, the meshes, Include
//   head-hair.pbrt     writePbrtCurves (strand_export.h)
//   head-mesh-N.ply    mesh N, world space, positions, normals, triangles
//
// Conventions chosen so the two renders match where they can:
//   - fov: vkhair's is vertical; pbrt's spans the shorter image side, so a
//     portrait frame gets the horizontal angle;
//   - a directional light of colour c is a "distant" light of L = c with
//     scale π: vkhair's diffuse term is albedo · c · cos θ, pbrt's albedo / π ·
//     L · cos θ; a point light is a "point" light of I = c (vkhair's has no
//     falloff, pbrt's falls with the square of the distance: said in the
//     file);
//   - the ambient term is a uniform "infinite" light of L = ambient;
//   - meshes are "diffuse" at their base colour (a base-colour image is not
//     written; the file says so); the background is not lit (pbrt's is black).
// Everything goes through `worldToFile` (interchange/file_axes.h), so
// --up z rotates camera, lights, meshes and hair together.
//
//   std::vector<AtomicOutput> outs;
//   VKH_TRY(writePbrtScene("head.pbrt", prepared, strands, glm::dmat4(1.0), outs));
//   for (auto& o : outs) VKH_TRY(o.commit());
#include "common/atomic_file.h"
#include "common/result.h"
#include "engine/scene/scene_setup.h"
#include "interchange/strand_files.h"

#include <glm/mat4x4.hpp>
#include <string>
#include <vector>

namespace vkh {

// Writes the scene and its companions to temporary files, appended to `outs`
// (committed by the caller, with its other outputs). `path` must end ".pbrt".
Status writePbrtScene(const std::string& path, const PreparedScene& scene, const StrandModel& hair,
                      const glm::dmat4& worldToFile, std::vector<AtomicOutput>& outs);

// The names of the companions, beside `path`: "head-hair.pbrt",
// "head-mesh-0.ply" for "dir/head.pbrt".
std::string pbrtHairPath(const std::string& path);
std::string pbrtMeshPath(const std::string& path, size_t mesh);

} // namespace vkh
