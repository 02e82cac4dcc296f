#pragma once
// Global cluster placement (thesis §5.5): grows a scene's `grow` rule into
// generalized-cylinder clusters rooted on a mesh region (a glTF material such
// as the head's `scalp`) or on a sphere. Roots are spread by best-candidate
// sampling (each root the farthest of 32 area-weighted candidates from those
// placed), so a handful of clusters covers the region evenly. Each trajectory
// leaves its root along the surface normal, bends towards the ground with
// `gravity` and towards `comb`, and waves sideways by `curl`. Reproducible
// from the rule's seed.
//
//   std::vector<SceneCluster> c = growClusters(rule, &scalpInWorld);   // or nullptr for a sphere
#include "engine/gltf_mesh.h"
#include "engine/scene.h"

#include <vector>

namespace vkh {

// `region` must already be in world space (nullptr: grow from the rule's sphere).
std::vector<SceneCluster> growClusters(const GrowRule& rule, const MeshPrimitive* region);

// A mesh primitive moved into world space by a scene transform.
MeshPrimitive transformed(const MeshPrimitive& p, const glm::mat4& m);

} // namespace vkh
