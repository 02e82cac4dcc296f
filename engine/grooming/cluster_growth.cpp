#include "engine/grooming/cluster_growth.h"

#include "common/parallel.h"
#include "common/progress.h"
#include "common/rng.h"
#include "engine/geometry/generalized_cylinder.h"
#include "engine/grooming/growth_roots.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <limits>
#include <numbers>
#include <optional>
#include <tuple>
#include <unordered_map>

namespace vkh {
namespace {

using namespace growth;
constexpr double kPi = std::numbers::pi;
constexpr int kSteps = 20;          // path points after the root (a tie adds its own)
constexpr int kContourSamples = 24; // contour angles checked for clearance
// A control segment is sampled twice as finely where its contour's edge
// sweeps more than this many times as far as its axis moves.
constexpr double kSweepRatio = 1.5;
const glm::dvec3 kDown(0.0, -1.0, 0.0);
// How fast a parting's push fades where the head faces the comb: gone where
// the normal is 30° past the top towards it (1 / sin 30°).
constexpr double kPartingFade = 2.0;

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
        // the surface turns to face sideways and down, and where it faces
        // the way the hair is combed (the crown and the back, for hair combed
        // back), so that it ends at the crown, as a parting does: pushed
        // apart down the back, the locks either side left the scalp bare
        // between them (fig7_10's crown, issue #27).
        glm::dvec3 pn = glm::normalize(glm::dvec3(rule.partingNormal));
        double side = glm::dot(p - glm::dvec3(rule.partingPoint), pn);
        double top = std::clamp(2.0 * glm::dot(n, -kDown), 0.0, 1.0);
        glm::dvec3 along = glm::dvec3(rule.comb) - glm::dot(glm::dvec3(rule.comb), pn) * pn;
        if (glm::length(along) > 1e-9)
            top *= std::clamp(1.0 - kPartingFade * glm::dot(n, glm::normalize(along)), 0.0, 1.0);
        c += (side >= 0.0 ? 1.0 : -1.0) * rule.partingWeight * top * pn;
    }
    if (rule.tie.enabled)
        c += 2.0 * safeNormalize(glm::dvec3(rule.tie.point) - p, glm::dvec3(0.0));
    return c;
}

// Marches a path from the root, lying on the offset surface while it is
// pushed into it. `thickness(f)` is the cross-section's half-thickness off
// the surface at fraction f. Stops after `steps` steps or, with a tie, when
// the tie is reached. `surface`, where given, receives the closest surface
// point of each path point.
std::vector<glm::dvec3> marchPath(const PathContext& ctx, const Root& root, double stepLength,
                                  int steps, const std::function<double(double)>& thickness,
                                  std::vector<SurfacePoint>* surface = nullptr) {
    const GrowRule& rule = ctx.rule;
    const Obstacle& obstacle = ctx.obstacle;
    std::vector<glm::dvec3> path;
    std::vector<SurfacePoint> at; // at[i]: the closest surface point to path[i]
    glm::dvec3 p = root.position + root.normal * (thickness(0.0) + rule.gap);
    path.push_back(p);
    at.push_back(obstacle.closest(p));
    glm::dvec3 comb0 = tangential(combAt(rule, p, root.normal) + rule.gravity * kDown, root.normal);
    glm::dvec3 dir = safeNormalize(
        safeNormalize(comb0, perpendicular(root.normal)) + rule.lift * root.normal, root.normal);
    // Each search below starts from a bound on its answer (a point set at a
    // known distance from a surface point, or a step from a measured one):
    // the same answers, found faster.
    auto setOff = [&](const SurfacePoint& s, double offset) {
        glm::dvec3 q = s.point + s.normal * offset;
        return std::pair{q, obstacle.closestNear(q, offset)};
    };
    // The cluster starts a little behind its root, so that its volume, not
    // just its end cap, covers the root's footprint on the scalp.
    if (rule.backstep > 0.0) {
        glm::dvec3 back =
            p - safeNormalize(tangential(dir, root.normal), dir) * rule.backstep * ctx.rootWide;
        SurfacePoint sb = obstacle.closestNear(back, glm::length(back - at[0].point));
        if (sb.distance < thickness(0.0) + rule.gap)
            std::tie(back, sb) = setOff(sb, thickness(0.0) + rule.gap);
        path.insert(path.begin(), back);
        at.insert(at.begin(), sb);
    }
    for (int k = 1; k <= steps; ++k) {
        const double f = double(k) / steps;
        const SurfacePoint s = at.back();
        glm::dvec3 comb = combAt(rule, p, s.normal);
        glm::dvec3 combT = tangential(comb, s.normal);
        glm::dvec3 want =
            safeNormalize(0.6 * dir + 0.8 * combT + rule.gravity * (0.4 + f) * kDown, dir);
        glm::dvec3 next = p + want * stepLength;
        const double offset = thickness(f) + rule.gap;
        // The last surface point found is no farther than the closest.
        SurfacePoint sn = obstacle.closestNear(next, glm::length(next - s.point));
        for (int it = 0; it < 2 && sn.distance < offset; ++it) {
            next = sn.point + sn.normal * offset;
            next = p + safeNormalize(next - p, want) * stepLength;
            sn = obstacle.closestNear(next, glm::length(next - sn.point));
        }
        if (sn.distance < offset)
            std::tie(next, sn) = setOff(sn, offset);
        dir = safeNormalize(next - p, dir);
        p = next;
        path.push_back(p);
        at.push_back(sn);
        if (rule.tie.enabled &&
            glm::length(p - glm::dvec3(rule.tie.point)) < rule.tie.radius + stepLength)
            break;
    }
    if (surface)
        *surface = std::move(at);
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
        // Four samples a control segment (at its control point and a
        // quarter, half and three quarters of the way to the next), eight
        // where the contour's edge sweeps more than kSweepRatio times as far
        // as the axis moves (the frame turns or the width changes fast). With
        // four everywhere, a flattened cluster 3 cm wide turning over the
        // shoulder dipped 3.7 mm into it between samples
        // (ClusterGrowth.NothingEntersTheHeadForAnyStyleOrSeed, once the
        // parting's push ended at the crown); eight everywhere cost
        // 200-cluster growth 94 → 146 ms (tests/benchmarks/growth_bench).
        std::vector<Frame> at(n);
        std::vector<double> wide(n);
        for (size_t j = 0; j < n; ++j)
            at[j] = g.frameAt(u[j]), wide[j] = g.radiusAt(u[j]) * shape.aspect;
        std::vector<std::pair<size_t, double>> samples; // {segment, fraction of the way}
        for (size_t seg = 0; seg < n; ++seg) {
            size_t per = 1;
            if (seg + 1 < n) {
                const Frame &f0 = at[seg], &f1 = at[seg + 1];
                const double chord = glm::length(f1.origin - f0.origin);
                const double turn = std::max(glm::length(f1.normal - f0.normal),
                                             glm::length(f1.binormal - f0.binormal));
                const double sweep = chord + std::max(wide[seg], wide[seg + 1]) * turn +
                                     std::fabs(wide[seg + 1] - wide[seg]);
                per = sweep > kSweepRatio * chord ? 8 : 4;
            }
            for (size_t k = 0; k < per; ++k)
                samples.push_back({seg, double(k) / double(per)});
        }
        // Each search starts from a bound on its answer: the distance to the
        // last surface point found.
        glm::dvec3 lastOrigin(0.0), lastPoint(0.0);
        double lastCentre = std::numeric_limits<double>::infinity();
        for (const auto& [seg, w] : samples) {
            const double ui = w == 0.0 ? u[seg] : (1.0 - w) * u[seg] + w * u[seg + 1];
            Frame fr = w == 0.0 ? at[seg] : g.frameAt(ui);
            const double R = g.radiusAt(ui), W = R * shape.aspect;
            const double rho = 1.001 * std::hypot(R + 0.5 * std::fabs(shape.bend) * W * W, W);
            // Far from the surface (most of a falling cluster), the last
            // centre measured shows this one clear too, by the argument for
            // contour points below.
            const double way = glm::length(fr.origin - lastOrigin);
            if (std::isfinite(lastCentre) && lastCentre > 0.0 &&
                lastCentre - way - rho >= 0.75 * gap &&
                !obstacle.openBoundaryWithin(lastOrigin, lastCentre + 2.0 * way))
                continue;
            SurfacePoint centre =
                std::isfinite(lastCentre)
                    ? obstacle.closestNear(fr.origin, glm::length(fr.origin - lastPoint))
                    : obstacle.closest(fr.origin);
            lastOrigin = fr.origin, lastCentre = centre.distance, lastPoint = centre.point;
            double worst = centre.distance;
            glm::dvec3 worstNormal = centre.normal;
            // Contour points (x − bend·y²/2, y) with |x| ≤ R, |y| ≤ W lie
            // within rho of the centre, so each is at least centre.distance −
            // rho from the surface, and none can be closer than ¾ gap (the
            // only ones that push) unless that bound is (skipping the rest
            // took 200-cluster growth from 323 to 264 ms, the same clusters).
            // A contour point inside the obstacle is within its distance from
            // the centre of the surface, which lies between them: a search
            // within 1.3·wide + gap sees every point that matters. (Searching
            // only within rho − centre.distance, which that argument allows,
            // halved the time again but left a cluster 2 mm inside the head in
            // ClusterGrowth.NothingEntersTheHead: where the pseudo-normal sign
            // does not follow the surface — open edges count as outside —
            // a point can be "inside" with no surface between it and the
            // centre.)
            if (centre.distance - rho < 0.75 * gap) {
                const double reach = 1.3 * R * std::max(1.0, shape.aspect) + gap;
                // Most contour points are well clear (nine in ten for 200
                // clusters on the head), and the last one measured bounds the
                // next: outside at distance D, a point t away is outside at
                // D − t or more, as long as no surface lies between them
                // (D − t > 0 says none does) and the sign follows the surface
                // there — true unless some point of the ring could be closest
                // to an open boundary, where the sign flips in mid-air. Such
                // points are skipped: they cannot push, so the clusters are
                // the same. (With the searches bounded, one frame a ring and
                // the centres skipped alike, 200-cluster growth went from 245
                // to 95 ms, every scene's image the same to the byte.)
                const bool signFollows =
                    !obstacle.openBoundaryWithin(fr.origin, std::fabs(centre.distance) + 2.0 * rho);
                // The ring is walked both ways from the point that stands
                // farthest out (most along the centre's normal), so that each
                // chain starts from its largest distance.
                std::array<glm::dvec3, kContourSamples> ring;
                int top = 0;
                for (int k = 0; k < kContourSamples; ++k) {
                    ring[size_t(k)] = g.surfacePoint(fr, ui, 2.0 * kPi * k / kContourSamples);
                    if (glm::dot(ring[size_t(k)] - ring[size_t(top)], centre.normal) > 0.0)
                        top = k;
                }
                glm::dvec3 known = centre.point; // on the surface: the last one found
                glm::dvec3 boundAt = fr.origin;  // a lower bound on the distance there
                double lower = signFollows ? centre.distance : -1.0;
                glm::dvec3 topAt(0.0);
                double topLower = -1.0;
                for (int j = 0; j < kContourSamples; ++j) {
                    // top, top + 1, …, top + 12, then top − 1, …, top − 11
                    const int half = kContourSamples / 2;
                    const int k =
                        (j <= half ? top + j : top + half - j + kContourSamples) % kContourSamples;
                    if (j == half + 1) // the second way starts from the top again
                        boundAt = topAt, lower = topLower;
                    const glm::dvec3 q = ring[size_t(k)];
                    const double fromBound = glm::length(q - boundAt);
                    if (lower - fromBound >= 0.75 * gap) {
                        lower -= fromBound, boundAt = q;
                    } else {
                        // Within reach, the search needs to go no farther
                        // than a surface point already found.
                        const double bound = glm::length(q - known);
                        SurfacePoint s = bound < reach ? obstacle.closestNear(q, bound)
                                                       : obstacle.closestWithin(q, reach);
                        if (s.distance < reach) // else s.point is q itself
                            known = s.point;
                        // "Nothing within reach" says nothing of the sign: no bound.
                        boundAt = q, lower = signFollows && s.distance < reach ? s.distance : -1.0;
                        if (s.distance < worst)
                            worst = s.distance, worstNormal = s.normal;
                    }
                    if (j == 0)
                        topAt = boundAt, topLower = lower;
                }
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

MeshPrimitive transformed(const MeshPrimitive& p, const glm::mat4& m) {
    MeshPrimitive out = p;
    glm::mat3 nm = glm::inverseTranspose(glm::mat3(m));
    for (auto& v : out.positions)
        v = glm::vec3(m * glm::vec4(v, 1.0f));
    for (auto& n : out.normals)
        n = glm::normalize(nm * n);
    return out;
}

namespace {

// What every cluster of one rule shares while it grows.
struct Growth {
    const GrowRule& rule;
    const Obstacle& obstacle;
    const PathContext& ctx;
    double flatten, rootWide, tipWide, step;
    size_t count;
    double tiedWide; // bundle radius each cluster gets at a tie: the tie's disk shared by all
};

// Free hair: along the surface, then falling, with sideways waves along the
// surface and below, growing towards the tip.
std::vector<glm::dvec3> loosePath(const Growth& g, const Root& r, double phase,
                                  ClusterShape& shape) {
    auto thick = [&](double f) { return (g.rootWide + (g.tipWide - g.rootWide) * f) / g.flatten; };
    std::vector<SurfacePoint> surface;
    std::vector<glm::dvec3> path = marchPath(g.ctx, r, g.step, kSteps, thick, &surface);
    shape.rootRadius = g.rootWide / g.flatten;
    shape.tipRadius = g.tipWide / g.flatten;
    for (size_t k = 1; k < path.size(); ++k) {
        double f = double(k) / double(path.size() - 1);
        glm::dvec3 d = safeNormalize(path[k] - path[k - 1], kDown);
        glm::dvec3 side = safeNormalize(glm::cross(d, surface[k].normal), perpendicular(d));
        path[k] += side * (g.rule.curl * g.rule.length *
                           std::sin(phase + 2.0 * kPi * g.rule.curlWaves * f) * f);
    }
    return path;
}

// Gathered hair: combed to the tie, then hanging below it as a bundle or plaits.
std::vector<glm::dvec3> tiedPath(const Growth& g, const Root& r, size_t i, ClusterShape& shape) {
    const GrowRule& rule = g.rule;
    auto thick = [&](double f) {
        return (g.rootWide + (g.tiedWide - g.rootWide) * std::min(1.0, f)) / g.flatten;
    };
    std::vector<glm::dvec3> path = marchPath(g.ctx, r, g.step, 4 * kSteps, thick);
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
    const double rr = std::sqrt((double(i) + 0.5) / double(g.count));
    for (int k = 0; k <= tailSteps; ++k) {
        double t = double(k) / tailSteps;
        double spread = rule.tie.radius * (1.0 + (rule.tie.spread - 1.0) * t);
        glm::dvec3 o;
        if (!rule.tie.braid) {
            o = spread * rr * (std::cos(ga) * ax + std::sin(ga) * ay);
        } else {
            double gi = 2.0 * kPi * double(i % 3) / 3.0;
            double phi = 2.0 * kPi * rule.tie.braidTurns * t + gi;
            o = rule.tie.radius * (std::sin(phi) * ax + 0.5 * std::sin(2.0 * phi) * ay) +
                0.4 * spread * rr * (std::cos(ga) * ax + std::sin(ga) * ay);
        }
        path.push_back(tie + tail * (back * (0.35 * (1.0 - (1.0 - t) * (1.0 - t))) + kDown * t) +
                       o);
    }
    // Thin at the tie, widening to the spread at the tips.
    std::vector<double> u = arcFractions(path);
    double ut = u[preTie];
    shape.radiusProfile = {{0.0, g.rootWide / g.flatten},
                           {ut, g.tiedWide / g.flatten},
                           {1.0, g.tiedWide * rule.tie.spread / g.flatten}};
    shape.rootRadius = g.rootWide / g.flatten;
    shape.tipRadius = g.tiedWide * rule.tie.spread / g.flatten;
    return path;
}

// Wrap: the wide axis bends with the head across the cluster, measured at
// the root from the surface's drop at ±wide along it (a sphere of radius R
// drops wide²/2R there), and eased by the centre's offset from the surface.
double wrapBend(const Growth& g, const Root& r, const std::vector<glm::dvec3>& path) {
    glm::dvec3 d = safeNormalize(path[1] - path[0], perpendicular(r.normal));
    glm::dvec3 side = safeNormalize(glm::cross(d, r.normal), perpendicular(r.normal));
    double drop = 0.0;
    for (double sgn : {-1.0, 1.0}) {
        SurfacePoint s = g.obstacle.closest(r.position + sgn * g.rootWide * side);
        drop += -glm::dot(s.point - r.position, r.normal) * 0.5;
    }
    double kappa = std::max(0.0, 2.0 * drop / (g.rootWide * g.rootWide));
    double offset = g.rootWide / g.flatten + g.rule.gap;
    return std::min(g.rule.wrap * kappa / (1.0 + kappa * offset), 1.5 / g.rootWide);
}

// Clumping: each path drawn towards the mean of its three nearest
// neighbours (by root), more towards the tip.
void clumpPaths(std::vector<SceneCluster>& out, const std::vector<Root>& roots, double clump) {
    const size_t n = out.size();
    std::vector<std::vector<glm::dvec3>> orig(n);
    for (size_t i = 0; i < n; ++i)
        orig[i] = out[i].shape.trajectory;
    for (size_t i = 0; i < n; ++i) {
        std::vector<std::pair<double, size_t>> near;
        for (size_t j = 0; j < n; ++j)
            if (j != i)
                near.push_back({glm::length(roots[j].position - roots[i].position), j});
        std::partial_sort(near.begin(), near.begin() + std::min<size_t>(3, near.size()),
                          near.end());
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
            path[p] += clump * f * f * (mean / double(m) - path[p]);
        }
    }
}

int threadCount(int threads) {
    return threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

} // namespace

Result<std::vector<SceneCluster>> growClusters(const GrowRule& rule, const MeshPrimitive* region,
                                               const Obstacle& obstacle, int threads,
                                               bool progress) {
    Pcg32 rng(rule.seed, 0x9a0u);
    std::optional<RegionSampler> sampler;
    if (region) {
        sampler.emplace(*region);
        if (!(sampler->area() > 0.0))
            return makeError(rule.where, ": the region '", rule.material,
                             "' has no area to grow from");
    }
    double area = 0.0;
    auto pool = candidateRoots(rule, sampler, rng, area);
    if (!pool)
        return pool.error();
    std::vector<Root> roots;
    double partingLength = 0.0;
    if (rule.partingRoots) {
        auto along = partingRoots(rule, *pool, partingLength);
        if (!along)
            return along.error();
        roots = std::move(*along);
    } else {
        roots = poissonRoots(*pool, rule.count, area);
    }
    std::vector<Root> probes(pool->begin(), pool->begin() + std::min<size_t>(pool->size(), 3000));

    const double flatten = std::max(1.0, rule.flatten);
    double rootWide = rule.rootRadius, tipWide = rule.tipRadius;
    if (rootWide <= 0.0) {
        // Along a parting, each side's clusters share its length, overlapping
        // a little; over the region, the roots' covering radius.
        const double perSide = std::ceil(rule.count / 2.0);
        rootWide =
            rule.partingRoots ? 0.6 * partingLength / perSide : coveringRadius(roots, probes);
        tipWide = rootWide * rule.tipScale;
    }
    std::vector<double> phases(roots.size());
    for (double& ph : phases)
        ph = rng.uniform(0.0, 2.0 * kPi);
    // Each cluster starts its texture at a random point of the two-tile
    // mirror period: with one phase for all, every cluster's waves (and so
    // their highlights) sat at the same distance from the scalp, a regular
    // grid of patches across the head.
    std::vector<double> offsets(roots.size());
    for (double& o : offsets)
        o = rng.uniform(0.0, 2.0);

    const PathContext ctx{rule, obstacle, rootWide};
    const size_t n = roots.size();
    const Growth g{rule,
                   obstacle,
                   ctx,
                   flatten,
                   rootWide,
                   tipWide,
                   rule.length / kSteps,
                   n,
                   rule.tie.radius / std::sqrt(double(n)) * 1.3};
    std::vector<SceneCluster> out(n);
    std::atomic<size_t> next{0};
    // Paths, then clearance: about the same work each.
    Progress shown("vkhair: growing '" + rule.node + "'", 2 * n, progress);
    runOnThreads(threadCount(threads), [&] {
        for (size_t i; (i = next++) < n; shown.advance()) {
            const Root& r = roots[i];
            SceneCluster& c = out[i];
            c.node = rule.node;
            c.attributes = rule.attributes;
            c.attributes.textureOffset += offsets[i];
            c.shape.tension = 0.0;
            c.shape.aspect = flatten;
            c.shape.startNormal = r.normal;
            c.root = r.position;
            std::vector<glm::dvec3> path =
                rule.tie.enabled ? tiedPath(g, r, i, c.shape) : loosePath(g, r, phases[i], c.shape);
            if (rule.wrap > 0.0 && flatten > 1.0 && path.size() > 1)
                c.shape.bend = wrapBend(g, r, path);
            c.shape.trajectory = std::move(path);
        }
    });
    if (rule.clump > 0.0 && n > 1 && !rule.tie.enabled)
        clumpPaths(out, roots, rule.clump);
    next = 0;
    runOnThreads(threadCount(threads), [&] {
        for (size_t i; (i = next++) < n; shown.advance())
            clearObstacle(out[i].shape, obstacle, rule.gap);
    });
    return out;
}

} // namespace vkh
