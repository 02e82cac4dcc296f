#pragma once
// Where a grow rule's clusters take root (internal to engine/scene: the
// first step of cluster_growth.cpp): a seeded, area-weighted candidate pool
// over the region (or a sphere), thinned to Poisson-disk roots whose
// footprints tile it, or laid along a parting; and the radius that covers the
// region from them.
//
//   double area; auto pool = growth::candidateRoots(rule, sampler, rng, area);
//   auto roots = growth::poissonRoots(*pool, rule.count, area);
#include "common/result.h"
#include "common/rng.h"
#include "engine/grooming/cluster_growth.h"

#include <glm/vec3.hpp>
#include <optional>
#include <vector>

namespace vkh::growth {

struct Root {
    glm::dvec3 position, normal;
};

glm::dvec3 tangential(glm::dvec3 v, glm::dvec3 n);
glm::dvec3 safeNormalize(glm::dvec3 v, glm::dvec3 fallback);
// Any unit vector perpendicular to d.
glm::dvec3 perpendicular(glm::dvec3 d);

// `area` gets the part of the region inside the rule's `within` box.
Result<std::vector<Root>> candidateRoots(const GrowRule& rule,
                                         const std::optional<RegionSampler>& sampler, Pcg32& rng,
                                         double& area);
std::vector<Root> poissonRoots(const std::vector<Root>& pool, uint32_t count, double area);
// `length` gets the parting's length over the region.
Result<std::vector<Root>> partingRoots(const GrowRule& rule, const std::vector<Root>& pool,
                                       double& length);
double coveringRadius(const std::vector<Root>& roots, const std::vector<Root>& probes);

} // namespace vkh::growth
