#pragma once
// Hair root placement on the base square [0,1]² by Poisson-disk sampling
// (thesis §3.3.1.1): no two roots closer than the minimum distance d.
//
// Two modes:
//  * kDarts — the thesis's dart throwing: uniform darts, each rejected if it
//    falls within d of an accepted root. Stop rule: a fixed budget of darts
//    (default 1330, independent of d). That budget reproduces Fig. 3.5: about
//    707 roots at d = 0.02 (where the pattern is far from saturated) and about
//    125–132 at d = 0.07 (where it is nearly saturated). See docs/texelgen.md.
//  * kMaximal — maximal coverage: Bridson's active-list sampler (30 candidates
//    in the annulus [d, 2d]) followed by a sweep that throws 30 darts into
//    every empty acceleration cell, so no visible hole is left.
//
//   auto roots = poissonDisk({0.02, PoissonMode::kDarts, 1330}, seed);
#include <cstdint>
#include <glm/vec2.hpp>
#include <vector>

namespace vkh::texelgen {

enum class PoissonMode { kDarts, kMaximal };

struct PoissonSettings {
    double minDistance = 0.02;
    PoissonMode mode = PoissonMode::kDarts;
    uint32_t darts = 1330;
};

std::vector<glm::dvec2> poissonDisk(const PoissonSettings& s, uint64_t seed);

} // namespace vkh::texelgen
