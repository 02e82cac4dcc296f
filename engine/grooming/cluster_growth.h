#pragma once
// Global cluster placement (thesis §5.5, where clusters were laid on the head
// by hand in 3ds Max): grows a scene's `grow` rule into generalized-cylinder
// clusters rooted on a mesh region (a glTF material such as the head's
// `scalp`) or on a sphere, lying on the head.
//
// 1. Roots: area-weighted Poisson-disk placement over the region (dart
//    throwing from a seeded candidate pool, the disk radius starting at the
//    hexagonal spacing for the count and shrinking until every root fits).
//    With no radius given, the cross-section radius is the covering radius
//    of the roots (99th percentile of a region point's distance to its
//    nearest root), so the roots' footprints tile the region.
// 2. Paths: from each root, combed along the surface (the rule's comb
//    direction, away from a parting plane, towards a tie point) and pulled by
//    gravity. While the path would enter the offset surface (thickness +
//    gap) it is projected back onto it, so it lies on the head; where the
//    head curves away below, it falls free. Sideways waves (curl) and
//    clumping towards neighbours are added after.
// 3. Clearance: the cylinder's contour is sampled at every control point and
//    between them; points of the volume closer to the obstacle than the gap
//    push the path out, until none is.
// 4. Tie (ponytail) and braid: paths are combed to a tie point; below it all
//    clusters hang as one bundle (spread in a disk) or as three plaits
//    crossing each other.
// Cross-sections are ellipses flattened against the head (`flatten`: wide
// across the surface, thin off it; the root frame's normal is the head's).
// Reproducible from the rule's seed.
//
//   MeshDistance head = ...;                                    // the obstacle
//   auto c = growClusters(rule, &scalpInWorld, *head);          // Result<vector>
#include "common/result.h"
#include "engine/geometry/gltf_mesh.h"
#include "engine/geometry/mesh_distance.h"
#include "engine/grooming/groom.h"

#include <vector>

namespace vkh {

// `region` in world space (nullptr: the rule's sphere); `obstacle` is what
// the hair must stay out of (the scene's meshes, or the sphere).
Result<std::vector<SceneCluster>> growClusters(const GrowRule& rule, const MeshPrimitive* region,
                                               const Obstacle& obstacle, int threads = 0,
                                               bool progress = false);

// Area-weighted points on a region (for roots and for coverage checks).
class RegionSampler {
  public:
    explicit RegionSampler(const MeshPrimitive& region);
    double area() const { return m_cdf.empty() ? 0.0 : m_cdf.back(); }
    // A uniformly distributed point and its interpolated unit normal.
    void sample(double r0, double r1, double r2, glm::dvec3& point, glm::dvec3& normal) const;

  private:
    const MeshPrimitive& m_region;
    std::vector<double> m_cdf;
};

// A mesh primitive moved into world space by a scene transform.
MeshPrimitive transformed(const MeshPrimitive& p, const glm::mat4& m);

} // namespace vkh
