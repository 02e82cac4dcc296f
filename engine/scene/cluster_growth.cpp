#include "engine/scene/cluster_growth.h"

#include "common/parallel.h"
#include "common/rng.h"
#include "engine/scene/generalized_cylinder.h"

#include <algorithm>
#include <atomic>
#include <functional>
#include <optional>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <numbers>
#include <unordered_map>

namespace vkh {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kSteps = 20;          // path points after the root (a tie adds its own)
constexpr int kContourSamples = 24; // contour angles checked for clearance
const glm::dvec3 kDown(0.0, -1.0, 0.0);

struct Root {
    glm::dvec3 position, normal;
};

glm::dvec3 tangential(glm::dvec3 v, glm::dvec3 n) { return v - glm::dot(v, n) * n; }

glm::dvec3 safeNormalize(glm::dvec3 v, glm::dvec3 fallback) {
    double l = glm::length(v);
    return l > 1e-12 ? v / l : fallback;
}

// Any unit vector perpendicular to d.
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
    while (roots.size() < count) {
        std::unordered_map<int64_t, std::vector<uint32_t>> grid;
        auto cell = [&](glm::dvec3 p, int dx, int dy, int dz) {
            int64_t x = int64_t(std::floor(p.x / d)) + dx, y = int64_t(std::floor(p.y / d)) + dy,
                    z = int64_t(std::floor(p.z / d)) + dz;
            return (x * 73856093) ^ (y * 19349663) ^ (z * 83492791);
        };
        for (uint32_t i = 0; i < roots.size(); ++i)
            grid[cell(roots[i].position, 0, 0, 0)].push_back(i);
        for (size_t c = 0; c < pool.size() && roots.size() < count; ++c) {
            if (used[c])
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
                            if (glm::length(roots[r].position - p) < d) {
                                ok = false;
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
        return makeError(rule.where, ": the parting plane does not cross the region (no roots along it)");
    std::vector<Root> roots;
    length = 0.0;
    for (auto& band : side) {
        std::sort(band.begin(), band.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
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
        roots.push_back(band[std::min(band.size() - 1, size_t((j + 0.5) / onSide * double(band.size())))].second);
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

struct PathContext {
    const GrowRule& rule;
    const Obstacle& obstacle;
    double rootWide; // root radius across the surface (for the back-step)
};

// Where the comb, the parting and the tie push a path at p, where the
// surface's normal is n (not yet made tangential).
glm::dvec3 combAt(const GrowRule& rule, glm::dvec3 p, glm::dvec3 n) {
    glm::dvec3 c(rule.comb);
    if (rule.parting) {
        // A parting runs over the top of the head: its push fades out where
        // the surface turns to face sideways and down (the back of the head).
        glm::dvec3 pn = glm::normalize(glm::dvec3(rule.partingNormal));
        double side = glm::dot(p - glm::dvec3(rule.partingPoint), pn);
        double top = std::clamp(2.0 * glm::dot(n, -kDown), 0.0, 1.0);
        c += (side >= 0.0 ? 1.0 : -1.0) * rule.partingWeight * top * pn;
    }
    if (rule.tie.enabled)
        c += 2.0 * safeNormalize(glm::dvec3(rule.tie.point) - p, glm::dvec3(0.0));
    return c;
}

// Marches a path from the root, lying on the offset surface while it is
// pushed into it. `thickness(f)` is the cross-section's half-thickness off
// the surface at fraction f. Stops after `steps` steps or, with a tie, when
// the tie is reached.
std::vector<glm::dvec3> marchPath(const PathContext& ctx, const Root& root, double stepLength,
                                  int steps, const std::function<double(double)>& thickness) {
    const GrowRule& rule = ctx.rule;
    std::vector<glm::dvec3> path;
    glm::dvec3 p = root.position + root.normal * (thickness(0.0) + rule.gap);
    path.push_back(p);
    glm::dvec3 comb0 = tangential(combAt(rule, p, root.normal) + rule.gravity * kDown, root.normal);
    glm::dvec3 dir = safeNormalize(safeNormalize(comb0, perpendicular(root.normal)) +
                                       rule.lift * root.normal,
                                   root.normal);
    // The cluster starts a little behind its root, so that its volume, not
    // just its end cap, covers the root's footprint on the scalp.
    if (rule.backstep > 0.0) {
        glm::dvec3 back = p - safeNormalize(tangential(dir, root.normal), dir) * rule.backstep * ctx.rootWide;
        SurfacePoint sb = ctx.obstacle.closest(back);
        if (sb.distance < thickness(0.0) + rule.gap)
            back = sb.point + sb.normal * (thickness(0.0) + rule.gap);
        path[0] = back;
        path.push_back(p);
    }
    for (int k = 1; k <= steps; ++k) {
        const double f = double(k) / steps;
        SurfacePoint s = ctx.obstacle.closest(p);
        glm::dvec3 comb = combAt(rule, p, s.normal);
        glm::dvec3 combT = tangential(comb, s.normal);
        glm::dvec3 want = safeNormalize(0.6 * dir + 0.8 * combT + rule.gravity * (0.4 + f) * kDown, dir);
        glm::dvec3 next = p + want * stepLength;
        const double offset = thickness(f) + rule.gap;
        for (int it = 0; it < 2; ++it) {
            SurfacePoint sn = ctx.obstacle.closest(next);
            if (sn.distance >= offset)
                break;
            next = sn.point + sn.normal * offset;
            next = p + safeNormalize(next - p, want) * stepLength;
        }
        SurfacePoint sn = ctx.obstacle.closest(next);
        if (sn.distance < offset)
            next = sn.point + sn.normal * offset;
        dir = safeNormalize(next - p, dir);
        p = next;
        path.push_back(p);
        if (rule.tie.enabled &&
            glm::length(p - glm::dvec3(rule.tie.point)) < rule.tie.radius + stepLength)
            break;
    }
    return path;
}

std::vector<double> arcFractions(const std::vector<glm::dvec3>& pts) {
    std::vector<double> a{0.0};
    for (size_t i = 1; i < pts.size(); ++i)
        a.push_back(a.back() + glm::length(pts[i] - pts[i - 1]));
    for (double& x : a)
        x = a.back() > 0.0 ? x / a.back() : 0.0;
    return a;
}

// Pushes control points out until every sampled point of the cluster's
// volume is at least 3/4 of `gap` from the obstacle.
void clearObstacle(ClusterShape& shape, const Obstacle& obstacle, double gap) {
    for (int iter = 0; iter < 16; ++iter) {
        GeneralizedCylinder g(shape); // the sampling the renderer uses: same frames
        std::vector<double> u = arcFractions(shape.trajectory);
        const size_t n = shape.trajectory.size();
        std::vector<glm::dvec3> push(n, glm::dvec3(0.0));
        bool moved = false;
        // Four samples a segment: at each control point and a quarter, half
        // and three quarters of the way to the next.
        constexpr size_t kPer = 4;
        for (size_t i = 0; i + kPer - 1 < kPer * n; ++i) {
            const size_t seg = i / kPer;
            const double w = double(i % kPer) / kPer;
            const double ui = w == 0.0 ? u[seg] : (1.0 - w) * u[seg] + w * u[seg + 1];
            const double wide = g.radiusAt(ui) * std::max(1.0, shape.aspect);
            Frame fr = g.frameAt(ui);
            SurfacePoint centre = obstacle.closest(fr.origin);
            double worst = centre.distance;
            glm::dvec3 worstNormal = centre.normal;
            // A contour point inside the obstacle is within its distance from
            // the centre (≤ 1.25·wide with the bend) of the surface, which
            // lies between them: a search within 1.3·wide + gap sees every
            // point that matters.
            if (centre.distance < 1.3 * wide + gap)
                for (int k = 0; k < kContourSamples; ++k) {
                    SurfacePoint s = obstacle.closestWithin(
                        g.surfacePoint(ui, 2.0 * kPi * k / kContourSamples), 1.3 * wide + gap);
                    if (s.distance < worst)
                        worst = s.distance, worstNormal = s.normal;
                }
            if (worst >= 0.75 * gap)
                continue;
            glm::dvec3 d = worstNormal * (1.25 * gap - worst);
            auto add = [&](size_t j) {
                if (glm::length(d) > glm::length(push[j]))
                    push[j] = d;
            };
            add(seg);
            if (w > 0.0)
                add(seg + 1);
            moved = true;
        }
        if (!moved)
            return;
        for (size_t j = 0; j < n; ++j)
            shape.trajectory[j] += push[j];
    }
}

} // namespace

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
    normal = safeNormalize(n, glm::dvec3(0, 1, 0));
}

MeshPrimitive transformed(const MeshPrimitive& p, const glm::mat4& m) {
    MeshPrimitive out = p;
    glm::mat3 nm = glm::inverseTranspose(glm::mat3(m));
    for (auto& v : out.positions)
        v = glm::vec3(m * glm::vec4(v, 1.0f));
    for (auto& n : out.normals)
        n = glm::normalize(nm * n);
    return out;
}

Result<std::vector<SceneCluster>> growClusters(const GrowRule& rule, const MeshPrimitive* region,
                                               const Obstacle& obstacle, int threads) {
    Pcg32 rng(rule.seed, 0x9a0u);
    std::optional<RegionSampler> sampler;
    if (region) {
        sampler.emplace(*region);
        if (!(sampler->area() > 0.0))
            return makeError(rule.where, ": the region '", rule.material, "' has no area to grow from");
    }
    auto sample = [&](Root& r) {
        double a = rng.uniform(), b = rng.uniform(), c = rng.uniform();
        if (sampler) {
            sampler->sample(a, b, c, r.position, r.normal);
        } else {
            double z = 2.0 * a - 1.0, phi = 2.0 * kPi * b, s = std::sqrt(std::max(0.0, 1.0 - z * z));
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
    // Candidate pool: enough for the Poisson pass at any count, and probes.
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
    const double area = fullArea * double(pool.size()) / double(tries);
    std::vector<Root> roots;
    double partingLength = 0.0;
    if (rule.partingRoots) {
        auto along = partingRoots(rule, pool, partingLength);
        if (!along)
            return along.error();
        roots = std::move(*along);
    } else {
        roots = poissonRoots(pool, rule.count, area);
    }
    std::vector<Root> probes(pool.begin(), pool.begin() + std::min<size_t>(pool.size(), 3000));

    const double flatten = std::max(1.0, rule.flatten);
    double rootWide = rule.rootRadius, tipWide = rule.tipRadius;
    if (rootWide <= 0.0) {
        // Along a parting, each side's clusters share its length, overlapping
        // a little; over the region, the roots' covering radius.
        const double perSide = std::ceil(rule.count / 2.0);
        rootWide = rule.partingRoots ? 0.6 * partingLength / perSide : coveringRadius(roots, probes);
        tipWide = rootWide * rule.tipScale;
    }
    std::vector<double> phases(roots.size());
    for (double& ph : phases)
        ph = rng.uniform(0.0, 2.0 * kPi);

    const PathContext ctx{rule, obstacle, rootWide};
    const double step = rule.length / kSteps;
    const size_t n = roots.size();
    std::vector<SceneCluster> out(n);
    // Bundle radius each cluster gets at a tie: the tie's disk shared by all.
    const double tiedWide = rule.tie.radius / std::sqrt(double(n)) * 1.3;

    std::atomic<size_t> next{0};
    runOnThreads(threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency())), [&] {
        for (size_t i; (i = next++) < n;) {
            const Root& r = roots[i];
            SceneCluster& c = out[i];
            c.node = rule.node;
            c.attributes = rule.attributes;
            c.shape.tension = 0.0;
            c.shape.aspect = flatten;
            c.shape.startNormal = r.normal;
            c.root = r.position;
            std::vector<glm::dvec3> path;
            if (!rule.tie.enabled) {
                auto thick = [&](double f) { return (rootWide + (tipWide - rootWide) * f) / flatten; };
                path = marchPath(ctx, r, step, kSteps, thick);
                c.shape.rootRadius = rootWide / flatten;
                c.shape.tipRadius = tipWide / flatten;
                // Sideways waves along the surface and below, growing towards the tip.
                for (size_t k = 1; k < path.size(); ++k) {
                    double f = double(k) / double(path.size() - 1);
                    glm::dvec3 d = safeNormalize(path[k] - path[k - 1], kDown);
                    glm::dvec3 side = safeNormalize(glm::cross(d, obstacle.closest(path[k]).normal),
                                                    perpendicular(d));
                    path[k] += side * (rule.curl * rule.length *
                                       std::sin(phases[i] + 2.0 * kPi * rule.curlWaves * f) * f);
                }
            } else {
                // Combed to the tie, then hanging below it as a bundle or plaits.
                auto thick = [&](double f) {
                    return (rootWide + (tiedWide - rootWide) * std::min(1.0, f)) / flatten;
                };
                path = marchPath(ctx, r, step, 4 * kSteps, thick);
                const glm::dvec3 tie(rule.tie.point);
                const size_t preTie = path.size();
                // The tail leaves the tie along the comb and bends down
                // under its weight: axis(t) = tie + tail·(back·0.35·(1 − (1 − t)²) + down·t).
                glm::dvec3 back = safeNormalize(tangential(glm::dvec3(rule.comb), kDown), glm::dvec3(0.0));
                glm::dvec3 axisDir = safeNormalize(0.35 * back + kDown, kDown);
                glm::dvec3 ax = perpendicular(axisDir), ay = glm::cross(axisDir, ax);
                const double tail = rule.length * (1.0 - rule.tie.at);
                const int tailSteps = kSteps;
                // The cluster's place in the bundle: golden-angle spiral by index.
                const double ga = kPi * (3.0 - std::sqrt(5.0)) * double(i);
                const double rr = std::sqrt((double(i) + 0.5) / double(n));
                for (int k = 0; k <= tailSteps; ++k) {
                    double t = double(k) / tailSteps;
                    double spread = rule.tie.radius * (1.0 + (rule.tie.spread - 1.0) * t);
                    glm::dvec3 o;
                    if (!rule.tie.braid) {
                        o = spread * rr * (std::cos(ga) * ax + std::sin(ga) * ay);
                    } else {
                        double g = 2.0 * kPi * double(i % 3) / 3.0;
                        double phi = 2.0 * kPi * rule.tie.braidTurns * t + g;
                        o = rule.tie.radius * (std::sin(phi) * ax + 0.5 * std::sin(2.0 * phi) * ay) +
                            0.4 * spread * rr * (std::cos(ga) * ax + std::sin(ga) * ay);
                    }
                    path.push_back(tie + tail * (back * (0.35 * (1.0 - (1.0 - t) * (1.0 - t))) + kDown * t) + o);
                }
                // Thin at the tie, widening to the spread at the tips.
                std::vector<double> u = arcFractions(path);
                double ut = u[preTie];
                c.shape.radiusProfile = {{0.0, rootWide / flatten},
                                         {ut, tiedWide / flatten},
                                         {1.0, tiedWide * rule.tie.spread / flatten}};
                c.shape.rootRadius = rootWide / flatten;
                c.shape.tipRadius = tiedWide * rule.tie.spread / flatten;
            }
            // Wrap: the wide axis bends with the head across the cluster,
            // measured at the root from the surface's drop at ±wide along it
            // (a sphere of radius R drops wide²/2R there), and eased by the
            // centre's offset from the surface.
            if (rule.wrap > 0.0 && flatten > 1.0 && path.size() > 1) {
                glm::dvec3 d = safeNormalize(path[1] - path[0], perpendicular(r.normal));
                glm::dvec3 side = safeNormalize(glm::cross(d, r.normal), perpendicular(r.normal));
                double drop = 0.0;
                for (double sgn : {-1.0, 1.0}) {
                    SurfacePoint s = obstacle.closest(r.position + sgn * rootWide * side);
                    drop += -glm::dot(s.point - r.position, r.normal) * 0.5;
                }
                double kappa = std::max(0.0, 2.0 * drop / (rootWide * rootWide));
                double offset = rootWide / flatten + rule.gap;
                c.shape.bend = std::min(rule.wrap * kappa / (1.0 + kappa * offset), 1.5 / rootWide);
            }
            c.shape.trajectory = std::move(path);
        }
    });

    // Clumping: each path drawn towards the mean of its three nearest
    // neighbours (by root), more towards the tip.
    if (rule.clump > 0.0 && n > 1 && !rule.tie.enabled) {
        std::vector<std::vector<glm::dvec3>> orig(n);
        for (size_t i = 0; i < n; ++i)
            orig[i] = out[i].shape.trajectory;
        for (size_t i = 0; i < n; ++i) {
            std::vector<std::pair<double, size_t>> near;
            for (size_t j = 0; j < n; ++j)
                if (j != i)
                    near.push_back({glm::length(roots[j].position - roots[i].position), j});
            std::partial_sort(near.begin(), near.begin() + std::min<size_t>(3, near.size()), near.end());
            size_t k = std::min<size_t>(3, near.size());
            auto& path = out[i].shape.trajectory;
            for (size_t p = 1; p < path.size(); ++p) {
                glm::dvec3 mean(0.0);
                size_t m = 0;
                for (size_t q = 0; q < k; ++q)
                    if (p < orig[near[q].second].size())
                        mean += orig[near[q].second][p], ++m;
                if (!m)
                    continue;
                double f = double(p) / double(path.size() - 1);
                path[p] += rule.clump * f * f * (mean / double(m) - path[p]);
            }
        }
    }

    next = 0;
    runOnThreads(threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency())), [&] {
        for (size_t i; (i = next++) < n;)
            clearObstacle(out[i].shape, obstacle, rule.gap);
    });
    return out;
}

} // namespace vkh
