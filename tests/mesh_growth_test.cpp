#include "common/rng.h"
#include "engine/geometry/generalized_cylinder.h"
#include "engine/geometry/gltf_mesh.h"
#include "engine/geometry/mesh_distance.h"
#include "engine/grooming/cluster_growth.h"

#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <map>

using namespace vkh;

namespace {
std::string headPath() {
    return std::string(VKHAIR_SOURCE_DIR) + "/scenes/assets/head/head.glb";
}

// Distance from p to triangle (a, b, c).
double pointTriangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
    double d = glm::dot(p - a, n);
    glm::dvec3 q = p - d * n;
    auto inside = [&](glm::dvec3 x, glm::dvec3 y) {
        return glm::dot(glm::cross(y - x, q - x), n) >= -1e-9;
    };
    if (inside(a, b) && inside(b, c) && inside(c, a))
        return std::fabs(d);
    auto seg = [&](glm::dvec3 x, glm::dvec3 y) {
        double t = glm::clamp(glm::dot(p - x, y - x) / glm::dot(y - x, y - x), 0.0, 1.0);
        return glm::length(p - (x + t * (y - x)));
    };
    return std::min({seg(a, b), seg(b, c), seg(c, a)});
}
} // namespace

TEST(Gltf, LoadsTheHeadWithItsScalp) {
    auto m = loadGltf(headPath());
    ASSERT_TRUE(m) << m.error().message;
    const MeshPrimitive* scalp = m->find("scalp");
    const MeshPrimitive* skin = m->find("skin");
    ASSERT_NE(scalp, nullptr);
    ASSERT_NE(skin, nullptr);
    // Figures from the asset's README.
    EXPECT_EQ(scalp->triangles(), 1992u);
    EXPECT_EQ(skin->triangles(), 50928u);
    glm::vec3 lo = m->boundsMin(), hi = m->boundsMax();
    EXPECT_NEAR(lo.x, -0.187f, 0.002f);
    EXPECT_NEAR(hi.y, 0.848f, 0.002f);
    EXPECT_NEAR(hi.z, 0.168f, 0.002f);
    EXPECT_EQ(scalp->normals.size(), scalp->positions.size());
    EXPECT_NEAR(scalp->baseColor.r, 0.55f, 0.01f);
}

TEST(Gltf, BadFilesGiveClearErrors) {
    auto missing = loadGltf("/nonexistent/head.glb");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("no such file"), std::string::npos);
    std::string junk = std::string(VKHAIR_SOURCE_DIR) + "/tests/data/bad_syntax.json";
    auto bad = loadGltf(junk);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("not a readable glTF"), std::string::npos);
}

namespace {
// A unit cube [-h, h]^3 as 12 triangles, outward winding.
MeshPrimitive cube(double h) {
    MeshPrimitive m;
    for (int i = 0; i < 8; ++i)
        m.positions.push_back(
            glm::vec3(float(i & 1 ? h : -h), float(i & 2 ? h : -h), float(i & 4 ? h : -h)));
    for (const glm::vec3& v : m.positions)
        m.normals.push_back(glm::normalize(v)); // outward, as a file would say
    m.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    return m;
}
// A UV sphere of `rings` × 2·rings quads.
MeshPrimitive sphereMesh(double r, int rings) {
    MeshPrimitive p;
    const int segs = 2 * rings;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segs; ++j) {
            double th = 3.14159265358979 * i / rings, ph = 6.28318530717959 * j / segs;
            glm::dvec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
            p.positions.push_back(glm::vec3(r * n));
            p.normals.push_back(glm::vec3(n));
        }
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segs; ++j) {
            uint32_t a = uint32_t(i * (segs + 1) + j), b = a + uint32_t(segs + 1);
            p.indices.insert(p.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    return p;
}
double boxSdf(glm::dvec3 p, double h) {
    glm::dvec3 q = glm::abs(p) - glm::dvec3(h);
    return glm::length(glm::max(q, glm::dvec3(0.0))) +
           std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
}
} // namespace

TEST(MeshDistance, MatchesAnAnalyticBoxExactly) {
    auto d = MeshDistance::build({cube(0.5)});
    ASSERT_TRUE(d) << d.error().message;
    Pcg32 rng(7, 1);
    for (int i = 0; i < 2000; ++i) {
        glm::dvec3 p(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
        SurfacePoint s = (*d)->closest(p);
        ASSERT_NEAR(s.distance, boxSdf(p, 0.5), 1e-6) << p.x << " " << p.y << " " << p.z;
        EXPECT_NEAR(glm::length(s.normal), 1.0, 1e-9);
    }
}

TEST(MeshDistance, MatchesAnAnalyticSphereToItsTessellation) {
    // 64 rings: chords sag at most r(1 − cos(π/128)) ≈ 1.5e-4 r.
    auto d = MeshDistance::build({sphereMesh(0.5, 64)});
    ASSERT_TRUE(d);
    SphereObstacle exact(glm::dvec3(0.0), 0.5);
    Pcg32 rng(8, 1);
    for (int i = 0; i < 2000; ++i) {
        glm::dvec3 p(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        SurfacePoint a = (*d)->closest(p), b = exact.closest(p);
        // Quads' diagonals sag by r·(1 − cos(√2·π/128)) ≈ 3.0e-4 at r = 0.5.
        ASSERT_NEAR(a.distance, b.distance, 3.1e-4);
        if (std::fabs(b.distance) > 0.01) {
            EXPECT_GT(glm::dot(a.normal, b.normal), 0.999);
        }
    }
}

TEST(MeshDistance, MatchesBruteForceOverTheHead) {
    auto m = loadGltf(headPath());
    ASSERT_TRUE(m);
    auto d = MeshDistance::build(m->primitives);
    ASSERT_TRUE(d);
    const MeshPrimitive* skin = m->find("skin");
    Pcg32 rng(9, 1);
    glm::dvec3 lo(m->boundsMin()), hi(m->boundsMax());
    for (int i = 0; i < 60; ++i) {
        glm::dvec3 p(rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z));
        double best = 1e9;
        for (const MeshPrimitive& prim : m->primitives)
            for (size_t t = 0; t + 2 < prim.indices.size(); t += 3)
                best =
                    std::min(best, pointTriangle(p, glm::dvec3(prim.positions[prim.indices[t]]),
                                                 glm::dvec3(prim.positions[prim.indices[t + 1]]),
                                                 glm::dvec3(prim.positions[prim.indices[t + 2]])));
        ASSERT_NEAR(std::fabs((*d)->closest(p).distance), best, 1e-6);
    }
    // Sign: 3 mm along and against the surface normal of random skin points.
    RegionSampler sampler(*skin);
    int wrong = 0;
    for (int i = 0; i < 500; ++i) {
        glm::dvec3 p, n;
        sampler.sample(rng.uniform(), rng.uniform(), rng.uniform(), p, n);
        if (p.z > 0.09 && p.y < 0.78)
            continue; // the face: eyelids, eye sockets and lips fold into each other
        wrong += (*d)->closest(p + 0.003 * n).distance <= 0.0;
        wrong += (*d)->closest(p - 0.003 * n).distance >= 0.0;
    }
    // Ears are under 6 mm thick in places.
    EXPECT_LE(wrong, 4) << "of up to 1000 signs";
}

TEST(MeshDistance, ABoundedSearchAgreesWithinItsReach) {
    auto d = MeshDistance::build({sphereMesh(0.5, 32)});
    ASSERT_TRUE(d);
    Pcg32 rng(10, 1);
    for (int i = 0; i < 500; ++i) {
        glm::dvec3 p(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        SurfacePoint full = (*d)->closest(p), near = (*d)->closestWithin(p, 0.1);
        if (std::fabs(full.distance) <= 0.1) {
            EXPECT_NEAR(near.distance, full.distance, 1e-9);
        } else {
            EXPECT_EQ(near.distance, 0.1); // farther than the reach, inside or out
        }
    }
}

TEST(MeshDistance, ASearchFromABoundGivesTheSameAnswer) {
    // closestNear must equal closest bit for bit (growth's clusters depend on
    // it), for bounds from tight to loose, near and far from the head.
    const auto m = loadGltf(headPath());
    ASSERT_TRUE(m);
    auto d = MeshDistance::build(m->primitives);
    ASSERT_TRUE(d);
    Pcg32 rng(11, 1);
    glm::dvec3 lo(m->boundsMin()), hi(m->boundsMax());
    for (int i = 0; i < 300; ++i) {
        glm::dvec3 p(rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z));
        const SurfacePoint full = (*d)->closest(p);
        for (double slack : {0.0, 1e-4, 0.01, 1.0}) {
            const SurfacePoint near = (*d)->closestNear(p, std::fabs(full.distance) + slack);
            ASSERT_EQ(near.distance, full.distance) << i << " slack " << slack;
            ASSERT_EQ(near.point, full.point) << i;
            ASSERT_EQ(near.normal, full.normal) << i;
        }
        // A "bound" that is not one still gets the right answer.
        EXPECT_EQ((*d)->closestNear(p, 0.5 * std::fabs(full.distance)).distance, full.distance);
    }
}

TEST(MeshDistance, OpenBoundariesAgainstBruteForce) {
    // The head is open at the neck and the eyes: every triangle edge with one
    // face is an open boundary; openBoundaryWithin(p, r) says whether one is
    // within r, exactly.
    const auto m = loadGltf(headPath());
    ASSERT_TRUE(m);
    auto d = MeshDistance::build(m->primitives);
    ASSERT_TRUE(d);
    std::map<std::array<float, 3>, uint32_t> weld;
    std::vector<glm::dvec3> verts;
    std::map<std::pair<uint32_t, uint32_t>, std::pair<int, std::pair<glm::dvec3, glm::dvec3>>>
        edges;
    for (const MeshPrimitive& prim : m->primitives)
        for (size_t t = 0; t + 2 < prim.indices.size(); t += 3) {
            uint32_t v[3];
            for (int k = 0; k < 3; ++k) {
                glm::vec3 q = prim.positions[prim.indices[t + size_t(k)]];
                auto [it, added] = weld.insert({{q.x, q.y, q.z}, uint32_t(verts.size())});
                if (added)
                    verts.push_back(glm::dvec3(q));
                v[k] = it->second;
            }
            if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2] ||
                glm::length(glm::cross(verts[v[1]] - verts[v[0]], verts[v[2]] - verts[v[0]])) <
                    1e-30)
                continue;
            for (int k = 0; k < 3; ++k) {
                uint32_t a = v[k], b = v[(k + 1) % 3];
                auto& e = edges[{std::min(a, b), std::max(a, b)}];
                e.first++, e.second = {verts[a], verts[b]};
            }
        }
    std::vector<std::pair<glm::dvec3, glm::dvec3>> open;
    for (const auto& [key, e] : edges)
        if (e.first == 1)
            open.push_back(e.second);
    ASSERT_GT(open.size(), 20u); // the neck cut and the eye holes
    Pcg32 rng(12, 1);
    glm::dvec3 lo(m->boundsMin()), hi(m->boundsMax());
    int near = 0;
    for (int i = 0; i < 400; ++i) {
        glm::dvec3 p(rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z));
        double best = 1e9;
        for (auto [a, b] : open) {
            double t = glm::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
            best = std::min(best, glm::length(p - (a + t * (b - a))));
        }
        for (double r : {0.02, 0.05, 0.1}) {
            if (std::fabs(best - r) < 1e-9)
                continue; // too close to call
            EXPECT_EQ((*d)->openBoundaryWithin(p, r), best <= r) << i << " r " << r;
            EXPECT_NEAR((*d)->openBoundaryDistance(p, r), std::min(best, r), 1e-12) << i;
            near += best <= r;
        }
    }
    EXPECT_GT(near, 20); // both answers were tested
    // A closed cube has no boundary.
    auto box = MeshDistance::build({cube(0.5)});
    ASSERT_TRUE(box);
    EXPECT_FALSE((*box)->openBoundaryWithin(glm::dvec3(0.5, 0, 0), 10.0));
    EXPECT_EQ((*box)->openBoundaryDistance(glm::dvec3(0.5, 0, 0), 10.0), 10.0);
}

TEST(MeshDistance, EmptyMeshIsAnError) {
    auto d = MeshDistance::build({});
    ASSERT_FALSE(d);
    EXPECT_NE(d.error().message.find("no triangles"), std::string::npos);
}

namespace {
struct Head {
    LoadedMesh mesh;
    std::shared_ptr<const MeshDistance> distance;
    const MeshPrimitive* scalp;
};
const Head& head() {
    static Head h = [] {
        Head x;
        x.mesh = *loadGltf(headPath());
        x.distance = *MeshDistance::build(x.mesh.primitives);
        x.scalp = x.mesh.find("scalp");
        return x;
    }();
    return h;
}
// The least signed distance over a cluster's volume: its axis and contour
// sampled densely (64 along, 24 around, and half-way in).
double leastClearance(const ClusterShape& shape, const Obstacle& o) {
    GeneralizedCylinder g(shape);
    double least = 1e9;
    for (int i = 0; i <= 64; ++i)
        for (int k = 0; k < 24; ++k) {
            double u = i / 64.0, th = 6.28318530717959 * k / 24;
            glm::dvec3 c = g.frameAt(u).origin, s = g.surfacePoint(u, th);
            least = std::min({least, o.closest(s).distance, o.closest(0.5 * (c + s)).distance});
        }
    return least;
}
std::vector<GrowRule> styles() {
    GrowRule plain;
    plain.count = 40, plain.length = 0.3, plain.gravity = 0.8, plain.seed = 3;
    GrowRule parted = plain;
    parted.parting = true, parted.partingNormal = {1, 0, 0}, parted.flatten = 2.5,
    parted.curl = 0.05;
    parted.comb = {0, 0, -0.3}, parted.count = 12;
    GrowRule curly = plain;
    curly.count = 80, curly.length = 0.12, curly.gravity = 0.3, curly.curl = 0.1,
    curly.curlWaves = 3;
    curly.clump = 0.4;
    GrowRule pony = plain;
    pony.tie.enabled = true, pony.tie.point = {0, 0.74, -0.13}, pony.tie.radius = 0.02;
    pony.comb = {0, 0, -1}, pony.gravity = 0.3;
    GrowRule braid = pony;
    braid.tie.braid = true;
    return {plain, parted, curly, pony, braid};
}
} // namespace

TEST(ClusterGrowth, NothingEntersTheHeadForAnyStyleOrSeed) {
    const Head& h = head();
    int style = 0;
    for (GrowRule rule : styles()) {
        for (uint64_t seed : {1u, 2u, 3u}) {
            rule.seed = seed;
            auto grown = growClusters(rule, h.scalp, *h.distance, 2);
            ASSERT_TRUE(grown) << grown.error().message;
            ASSERT_EQ(grown->size(), rule.count);
            for (size_t i = 0; i < grown->size(); ++i)
                // Nothing enters the head: the gap is 2 mm, enforced to 1.5 mm at
                // control points and half-way between them; between those
                // samples we allow 1.5 mm of it to go.
                ASSERT_GT(leastClearance((*grown)[i].shape, *h.distance), 0.0005)
                    << "style " << style << " seed " << seed << " cluster " << i;
        }
        ++style;
    }
}

TEST(ClusterGrowth, RootsLieOnTheScalpAndTileIt) {
    const Head& h = head();
    GrowRule rule;
    rule.count = 60, rule.seed = 5, rule.length = 0.2, rule.gravity = 0.8;
    auto a = growClusters(rule, h.scalp, *h.distance, 2);
    auto b = growClusters(rule, h.scalp, *h.distance, 1);
    ASSERT_TRUE(a && b);
    std::vector<glm::dvec3> roots;
    for (size_t i = 0; i < a->size(); ++i) {
        EXPECT_EQ((*a)[i].shape.trajectory, (*b)[i].shape.trajectory); // any thread count
        ASSERT_TRUE((*a)[i].root);
        glm::dvec3 root = *(*a)[i].root;
        double best = 1e9;
        for (size_t t = 0; t + 2 < h.scalp->indices.size(); t += 3)
            best = std::min(best,
                            pointTriangle(root, glm::dvec3(h.scalp->positions[h.scalp->indices[t]]),
                                          glm::dvec3(h.scalp->positions[h.scalp->indices[t + 1]]),
                                          glm::dvec3(h.scalp->positions[h.scalp->indices[t + 2]])));
        EXPECT_LT(best, 1e-5) << i;
        roots.push_back(root);
        // Each cluster's texture starts at its own point of the mirror period.
        EXPECT_EQ((*a)[i].attributes.textureOffset, (*b)[i].attributes.textureOffset);
        EXPECT_GE((*a)[i].attributes.textureOffset, 0.0);
        EXPECT_LT((*a)[i].attributes.textureOffset, 2.0);
        if (i > 0) {
            EXPECT_NE((*a)[i].attributes.textureOffset, (*a)[i - 1].attributes.textureOffset);
        }
    }
    // Footprints (the root cross-section's radius across the surface) cover
    // ≥ 98% of the scalp's area, probed by fresh area-weighted points.
    const double wide = (*a)[0].shape.rootRadius * (*a)[0].shape.aspect;
    RegionSampler sampler(*h.scalp);
    Pcg32 rng(1234, 5);
    int covered = 0;
    const int probes = 4000;
    for (int i = 0; i < probes; ++i) {
        glm::dvec3 p, n;
        sampler.sample(rng.uniform(), rng.uniform(), rng.uniform(), p, n);
        double best = 1e9;
        for (glm::dvec3 r : roots)
            best = std::min(best, glm::length(p - r));
        covered += best <= wide;
    }
    EXPECT_GE(covered, int(0.98 * probes));
    // ...with footprints about the hexagonal spacing, not giant disks.
    const double hex = std::sqrt(2.0 * sampler.area() / (std::sqrt(3.0) * rule.count));
    EXPECT_LT(wide, 1.6 * hex);
    // Poisson: no two roots closer than half the hexagonal spacing.
    for (size_t i = 0; i < roots.size(); ++i)
        for (size_t j = i + 1; j < roots.size(); ++j)
            EXPECT_GT(glm::length(roots[i] - roots[j]), 0.5 * hex);
    rule.seed = 6;
    EXPECT_NE((*growClusters(rule, h.scalp, *h.distance))[0].shape.trajectory,
              (*a)[0].shape.trajectory);
}

TEST(ClusterGrowth, LongHairHangsBelowItsRootsAtAboutItsLength) {
    const Head& h = head();
    GrowRule rule;
    rule.count = 20, rule.seed = 3, rule.length = 0.3, rule.gravity = 0.9;
    auto a = growClusters(rule, h.scalp, *h.distance);
    ASSERT_TRUE(a);
    for (const SceneCluster& c : *a) {
        EXPECT_LT(c.shape.trajectory.back().y, c.root->y - 0.1);
        double len = 0.0;
        for (size_t k = 1; k < c.shape.trajectory.size(); ++k)
            len += glm::length(c.shape.trajectory[k] - c.shape.trajectory[k - 1]);
        EXPECT_NEAR(len, 0.3, 0.06);
    }
}

// A parting ends at the crown: its push fades out where the head faces the
// way the hair is combed, so the clusters rooted behind the crown grow as if
// there were no parting (pushed apart down the back, they had left a strip of
// scalp bare between them, fig7_10's crown), while those in front of the
// crown are still pushed away from it.
TEST(ClusterGrowth, APartingEndsAtTheCrown) {
    const Head& h = head();
    GrowRule combed;
    combed.count = 40, combed.seed = 3, combed.length = 0.3, combed.gravity = 0.7;
    combed.comb = {0, 0, -0.4}, combed.flatten = 2;
    GrowRule parted = combed;
    parted.parting = true, parted.partingNormal = {1, 0, 0}, parted.partingWeight = 0.5;
    auto plain = growClusters(combed, h.scalp, *h.distance, 2);
    auto split = growClusters(parted, h.scalp, *h.distance, 2);
    ASSERT_TRUE(plain && split);
    ASSERT_EQ(plain->size(), split->size());
    int behind = 0, front = 0;
    for (size_t i = 0; i < plain->size(); ++i) {
        const glm::dvec3 n = (*split)[i].shape.startNormal;
        const auto& a = (*plain)[i].shape.trajectory;
        const auto& b = (*split)[i].shape.trajectory;
        if (n.z < -0.5) { // facing the comb by 30° past the top or more: no push
            ++behind;
            EXPECT_EQ(a, b) << "cluster " << i << " behind the crown was pushed";
        } else if (n.z > 0.0 && n.y > 0.7) { // the top of the head in front of the crown
            ++front;
            const double side = (*split)[i].root->x;
            // pushed away from the plane x = 0: its tip lies farther out on its side
            EXPECT_GT(side > 0.0 ? b.back().x - a.back().x : a.back().x - b.back().x, 0.005)
                << "cluster " << i << " in front of the crown was not pushed";
        }
    }
    EXPECT_GE(behind, 3);
    EXPECT_GE(front, 2);
}

TEST(ClusterGrowth, APonytailMeetsAtItsTie) {
    const Head& h = head();
    GrowRule rule = styles()[3];
    auto a = growClusters(rule, h.scalp, *h.distance);
    ASSERT_TRUE(a);
    for (const SceneCluster& c : *a) {
        double nearest = 1e9;
        for (glm::dvec3 p : c.shape.trajectory)
            nearest = std::min(nearest, glm::length(p - glm::dvec3(rule.tie.point)));
        EXPECT_LT(nearest, 2.0 * rule.tie.radius);
    }
}

TEST(ClusterGrowth, FromASphereStaysOutOfIt) {
    GrowRule rule;
    rule.sphereCenter = {0, 1, 0};
    rule.sphereRadius = 0.5f;
    rule.count = 30, rule.gravity = 0.4, rule.length = 0.5;
    SphereObstacle sphere(glm::dvec3(0, 1, 0), 0.5);
    auto a = growClusters(rule, nullptr, sphere);
    ASSERT_TRUE(a);
    for (const auto& c : *a) {
        EXPECT_NEAR(glm::length(*c.root - glm::dvec3(0, 1, 0)), 0.5, 1e-9);
        EXPECT_GT(leastClearance(c.shape, sphere), 0.0005);
    }
}
