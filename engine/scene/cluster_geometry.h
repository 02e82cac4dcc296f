#pragma once
// Scene clusters to the GPU's contour rings (shared_types.h ClusterRing):
// each cluster sampled at evenly spaced contours along its length, frames
// twisted by the cluster's twist, texture r running with arc length over the
// repeat length. Consecutive rings of one cluster form a stretch.
//
//   ClusterRings r = buildClusterRings(clusters, materialOf, 64);
//   renderer.setClusters(r);
#include "engine/scene/scene.h"
#include "shared/gpu_types.h"

#include <vector>

namespace vkh {

struct ClusterRings {
    std::vector<gpu::ClusterRing> rings;
    std::vector<uint32_t> stretchFirstRing; // ring index of each stretch's first contour
};

// materials[i] is the material index of clusters[i], textures[i] the index
// of its fuzzy texture, whose resolution across (nx) is widths[textures[i]].
ClusterRings buildClusterRings(const std::vector<SceneCluster>& clusters,
                               const std::vector<uint32_t>& materials,
                               const std::vector<uint32_t>& textures,
                               const std::vector<uint32_t>& widths);
// Every cluster with texture 0, textureWidth across.
ClusterRings buildClusterRings(const std::vector<SceneCluster>& clusters,
                               const std::vector<uint32_t>& materials, uint32_t textureWidth);

} // namespace vkh
