#include "engine/grooming/growth_roots.h"

#include "common/budget.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <numbers>
#include <unordered_map>

namespace vkh {

namespace {
constexpr double kPi = std::numbers::pi;
}

namespace growth {

glm::dvec3 tangential(glm::dvec3 v, glm::dvec3 n) {
    return v - glm::dot(v, n) * n;
}

glm::dvec3 safeNormalize(glm::dvec3 v, glm::dvec3 fallback) {
    double l = glm::length(v);
    return l > 1e-12 ? v / l : fallback;
}

glm::dvec3 perpendicular(glm::dvec3 d) {
    glm::dvec3 a = std::fabs(d.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
    return glm::normalize(glm::cross(d, a));
}

// Poisson-disk roots from a seeded, area-weighted candidate pool: each
// candidate is taken if it is at least `d` from every root so far; when a
// pass over the pool leaves roots missing, d shrinks by 8% and the pool is
// scanned again. A hash grid of cell d keeps each test local.
std::vector<Root> poissonRoots(const std::vector<Root>& pool, uint32_t count, double area) {
    double d = std::sqrt(2.0 * area / (std::sqrt(3.0) * count));
    std::vector<Root> roots;
    std::vector<char> used(pool.size(), 0);
    // A candidate turned down for a root nearer than d is turned down again
    // in the later, smaller rounds while that root is nearer than their d:
    // no search needed.
    std::vector<double> blocked(pool.size(), std::numeric_limits<double>::infinity());
    while (roots.size() < count) {
        std::unordered_map<int64_t, std::vector<uint32_t>> grid;
        auto cell = [&](glm::dvec3 p, int dx, int dy, int dz) {
            // Clamped: as d shrinks toward a pool's coincident points, p / d
            // may pass what an int64_t holds (the hash only needs to agree
            // for neighbours).
            constexpr int64_t kFar = int64_t(1) << 40;
            auto at = [&](double x) { return clampedTo<int64_t>(std::floor(x / d), -kFar, kFar); };
            int64_t x = at(p.x) + dx, y = at(p.y) + dy, z = at(p.z) + dz;
            return (x * 73856093) ^ (y * 19349663) ^ (z * 83492791);
        };
        for (uint32_t i = 0; i < roots.size(); ++i)
            grid[cell(roots[i].position, 0, 0, 0)].push_back(i);
        for (size_t c = 0; c < pool.size() && roots.size() < count; ++c) {
            if (used[c] || blocked[c] < d)
                continue;
            const glm::dvec3 p = pool[c].position;
            bool ok = true;
            for (int dx = -1; dx <= 1 && ok; ++dx)
                for (int dy = -1; dy <= 1 && ok; ++dy)
                    for (int dz = -1; dz <= 1 && ok; ++dz) {
                        auto it = grid.find(cell(p, dx, dy, dz));
                        if (it == grid.end())
                            continue;
                        for (uint32_t r : it->second)
                            if (double gap = glm::length(roots[r].position - p); gap < d) {
                                ok = false, blocked[c] = gap;
                                break;
                            }
                    }
            if (!ok)
                continue;
            used[c] = 1;
            grid[cell(p, 0, 0, 0)].push_back(uint32_t(roots.size()));
            roots.push_back(pool[c]);
        }
        d *= 0.92;
    }
    return roots;
}

// Roots along the parting, as hair is laid by hand (thesis §5.5): the
// region's points within a band either side of the parting plane, ordered
// along it, taken at even spacing, alternately left and right of it.
// `length` gets the parting's length over the region.
Result<std::vector<Root>> partingRoots(const GrowRule& rule, const std::vector<Root>& pool,
                                       double& length) {
    const glm::dvec3 pn = glm::normalize(glm::dvec3(rule.partingNormal)), pp(rule.partingPoint);
    glm::dvec3 centre(0.0);
    for (const Root& r : pool)
        centre += r.position;
    centre /= double(pool.size());
    glm::dvec3 ax = perpendicular(pn), ay = glm::cross(pn, ax);
    // Order along the parting: by angle round the region's centre in the plane.
    std::vector<std::pair<double, Root>> side[2];
    double width = 0.004;
    while ((side[0].size() < 8 || side[1].size() < 8) && width < 0.1) {
        side[0].clear(), side[1].clear();
        for (const Root& r : pool) {
            double off = glm::dot(r.position - pp, pn);
            if (std::fabs(off) < width) {
                glm::dvec3 d = r.position - centre;
                side[off < 0.0].push_back({std::atan2(glm::dot(d, ay), glm::dot(d, ax)), r});
            }
        }
        width *= 2.0;
    }
    if (side[0].empty() || side[1].empty())
        return makeError(rule.where,
                         ": the parting plane does not cross the region (no roots along it)");
    std::vector<Root> roots;
    length = 0.0;
    for (auto& band : side) {
        std::sort(band.begin(), band.end(),
                  [](const auto& x, const auto& y) { return x.first < y.first; });
        // The band may wrap round ±π: start after its widest angular gap.
        size_t start = 0;
        double gap = -1.0;
        for (size_t i = 0; i < band.size(); ++i) {
            double next = i + 1 < band.size() ? band[i + 1].first : band[0].first + 2.0 * kPi;
            if (next - band[i].first > gap)
                gap = next - band[i].first, start = (i + 1) % band.size();
        }
        std::rotate(band.begin(), band.begin() + long(start), band.end());
        double l = 0.0;
        for (size_t i = 1; i < band.size(); ++i)
            l += glm::length(band[i].second.position - band[i - 1].second.position);
        length = std::max(length, l);
    }
    for (uint32_t k = 0; k < rule.count; ++k) {
        const auto& band = side[k % 2];
        const uint32_t onSide = (rule.count + 1 - k % 2) / 2, j = k / 2;
        roots.push_back(
            band[std::min(band.size() - 1, size_t((j + 0.5) / onSide * double(band.size())))]
                .second);
    }
    return roots;
}

// The distance within which 99% of the region's points have a root.
double coveringRadius(const std::vector<Root>& roots, const std::vector<Root>& probes) {
    std::vector<double> nearest;
    for (const Root& p : probes) {
        double best = 1e30;
        for (const Root& r : roots)
            best = std::min(best, glm::length(r.position - p.position));
        nearest.push_back(best);
    }
    std::sort(nearest.begin(), nearest.end());
    return nearest[std::min(nearest.size() - 1, size_t(0.99 * double(nearest.size())))];
}

// Candidate roots: enough for the Poisson pass at any count, and probes;
// `area` gets the part of the region inside `within`.
Result<std::vector<Root>> candidateRoots(const GrowRule& rule,
                                         const std::optional<RegionSampler>& sampler, Pcg32& rng,
                                         double& area) {
    auto sample = [&](Root& r) {
        double a = rng.uniform(), b = rng.uniform(), c = rng.uniform();
        if (sampler) {
            sampler->sample(a, b, c, r.position, r.normal);
        } else {
            double z = 2.0 * a - 1.0, phi = 2.0 * kPi * b,
                   s = std::sqrt(std::max(0.0, 1.0 - z * z));
            r.normal = glm::dvec3(s * std::cos(phi), z, s * std::sin(phi)); // y up
            r.position = glm::dvec3(rule.sphereCenter) + double(rule.sphereRadius) * r.normal;
        }
        if (!rule.within)
            return true;
        glm::dvec3 lo(rule.withinMin), hi(rule.withinMax);
        return glm::all(glm::greaterThanEqual(r.position, lo)) &&
               glm::all(glm::lessThanEqual(r.position, hi));
    };
    const double fullArea =
        sampler ? sampler->area() : 4.0 * kPi * double(rule.sphereRadius) * rule.sphereRadius;
    const size_t poolSize = std::max<size_t>(4096, 48 * size_t(rule.count));
    std::vector<Root> pool;
    size_t tries = 0;
    while (pool.size() < poolSize && tries < 50 * poolSize) {
        Root r;
        ++tries;
        if (sample(r))
            pool.push_back(r);
    }
    if (pool.size() < poolSize)
        return makeError(rule.where, ": too little of the region lies inside 'within' (",
                         pool.size(), " of ", tries, " samples)");
    area = fullArea * double(pool.size()) / double(tries);
    return pool;
}

} // namespace growth

RegionSampler::RegionSampler(const MeshPrimitive& region) : m_region(region) {
    double sum = 0.0;
    for (size_t t = 0; t + 2 < region.indices.size(); t += 3) {
        glm::dvec3 a(region.positions[region.indices[t]]);
        glm::dvec3 b(region.positions[region.indices[t + 1]]);
        glm::dvec3 c(region.positions[region.indices[t + 2]]);
        sum += 0.5 * glm::length(glm::cross(b - a, c - a));
        m_cdf.push_back(sum);
    }
}

void RegionSampler::sample(double r0, double r1, double r2, glm::dvec3& point,
                           glm::dvec3& normal) const {
    const MeshPrimitive& m = m_region;
    double x = r0 * m_cdf.back();
    size_t t = size_t(std::upper_bound(m_cdf.begin(), m_cdf.end(), x) - m_cdf.begin());
    t = std::min(t, m_cdf.size() - 1);
    double s1 = std::sqrt(r1);
    double a = 1.0 - s1, b = s1 * (1.0 - r2), c = s1 * r2; // uniform in the triangle
    uint32_t i0 = m.indices[3 * t], i1 = m.indices[3 * t + 1], i2 = m.indices[3 * t + 2];
    point = a * glm::dvec3(m.positions[i0]) + b * glm::dvec3(m.positions[i1]) +
            c * glm::dvec3(m.positions[i2]);
    glm::dvec3 n = a * glm::dvec3(m.normals[i0]) + b * glm::dvec3(m.normals[i1]) +
                   c * glm::dvec3(m.normals[i2]);
    normal = growth::safeNormalize(n, glm::dvec3(0, 1, 0));
}

} // namespace vkh
