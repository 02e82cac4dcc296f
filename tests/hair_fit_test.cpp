// vkhair fit (engine/fit/): strands generated inside known cylinders come
// back as those cylinders; the texture mapping inverts the cylinder's own;
// every strand lands in a cluster; the same input gives the same bytes;
// models a fit cannot use are refused with a reason.
#include "common/rng.h"
#include "engine/fit/fitted_scene.h"
#include "engine/fit/hair_fit.h"
#include "texelgen/fzt_file.h"

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace vkh;
using namespace vkh::fit;

namespace {

struct KnownLock {
    glm::dvec3 root, tip;
    double radius;
};

// `perLock` straight strands, 20 points each, rooted uniformly in the disc
// of each lock's radius about its root and running parallel to its axis.
StrandModel strandsInside(const std::vector<KnownLock>& locks, int perLock, uint64_t seed = 3) {
    StrandModel m;
    Pcg32 rng(seed, 1);
    for (const KnownLock& l : locks) {
        const glm::dvec3 axis = glm::normalize(l.tip - l.root);
        const glm::dvec3 a = glm::normalize(
            glm::cross(axis, std::fabs(axis.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0)));
        const glm::dvec3 b = glm::cross(axis, a);
        for (int s = 0; s < perLock; ++s) {
            const double r = l.radius * std::sqrt(rng.uniform()), t = 6.283185307 * rng.uniform();
            const glm::dvec3 off = r * (std::cos(t) * a + std::sin(t) * b);
            m.counts.push_back(20);
            for (int k = 0; k < 20; ++k)
                m.points.push_back(glm::vec3(l.root + off + (l.tip - l.root) * (k / 19.0)));
        }
    }
    m.thickness.assign(m.points.size(), 0.0002f);
    return m;
}

const std::vector<KnownLock> kThree = {
    {{0.0, 1.0, 0.0}, {0.0, 0.6, 0.0}, 0.02},
    {{0.3, 1.0, 0.0}, {0.5, 0.7, 0.1}, 0.03},
    {{-0.3, 1.0, 0.2}, {-0.3, 1.0, -0.2}, 0.015},
};

// One lock's strands fitted as one cluster, 16 cells across.
HairFit fitOneLock(StrandModel& m) {
    m.thickness.assign(m.points.size(), 0.0002f);
    HairFitOptions o;
    o.clusters = 1;
    o.textureResolution = 16;
    auto fit = fitHair(m, o);
    EXPECT_TRUE(fit) << fit.error().message;
    EXPECT_EQ(fit ? fit->clusters.size() : 0u, 1u);
    return fit ? std::move(*fit) : HairFit{};
}

} // namespace

TEST(HairFit, RecoversKnownCylinders) {
    const StrandModel m = strandsInside(kThree, 150);
    HairFitOptions o;
    o.clusters = 3;
    o.textureResolution = 16;
    auto fit = fitHair(m, o);
    ASSERT_TRUE(fit) << fit.error().message;
    ASSERT_EQ(fit->clusters.size(), 3u);
    std::vector<bool> found(3, false);
    for (const FittedCluster& c : fit->clusters) {
        // Every strand of a fitted cluster comes from one known lock.
        const uint32_t lock = c.strands.front() / 150;
        for (uint32_t s : c.strands)
            EXPECT_EQ(s / 150, lock);
        EXPECT_EQ(c.strands.size(), 150u);
        found[lock] = true;
        const KnownLock& k = kThree[lock];
        const GeneralizedCylinder g(c.shape);
        // Its axis runs from the known root to the known tip (the strands
        // are straight, so the length quantile is the length) ...
        EXPECT_LT(glm::length(g.frameAt(0.0).origin - k.root), 0.1 * k.radius);
        EXPECT_LT(glm::length(g.frameAt(1.0).origin - k.tip), 0.1 * k.radius);
        EXPECT_NEAR(c.length, glm::length(k.tip - k.root), 0.01 * c.length);
        // ... and its contour holds 95% of a uniform disc: radius √0.95·R
        // along both axes (a round lock: aspect near 1).
        EXPECT_NEAR(c.meanRadius * std::sqrt(c.shape.aspect), std::sqrt(0.95) * k.radius,
                    0.1 * k.radius);
        EXPECT_LT(c.shape.aspect, 1.3);
        EXPECT_EQ(c.shape.trajectory.size(), 2u); // a straight axis takes two points
    }
    EXPECT_EQ(found, std::vector<bool>(3, true));
    // Every strand mapped into its cluster; about 95% of the points inside.
    EXPECT_EQ(fit->stats.strandsDropped, 0u);
    const double all =
        double(fit->stats.pointsInside + fit->stats.pointsPulledIn + fit->stats.pointsCut);
    EXPECT_GT(double(fit->stats.pointsInside) / all, 0.9);
    EXPECT_EQ(fit->textures.size(), 3u); // fewer clusters than the limit: one texture each
}

TEST(HairFit, ALockReachesItsLongestStrandsTips) {
    // One straight lock whose strands end anywhere from 60% to 100% of the
    // way: the cluster runs to the longest tip, so no point is cut past it
    // (a cluster as long as 95% of the lengths cut the longest strands'
    // tips: a curly fringe's ringlets ended at the eyes, docs/fitting.md).
    const KnownLock lock{{0.0, 1.0, 0.0}, {0.0, 0.6, 0.0}, 0.02};
    const StrandModel whole = strandsInside({lock}, 200);
    Pcg32 rng(5, 2);
    StrandModel m;
    double longest = 0.0;
    for (size_t s = 0, a = 0; s < whole.counts.size(); a += whole.counts[s], ++s) {
        const double f = 0.6 + 0.4 * rng.uniform(); // the share of the lock it runs
        const glm::dvec3 root = whole.points[a], tip = whole.points[a + whole.counts[s] - 1];
        m.counts.push_back(20);
        for (int k = 0; k < 20; ++k)
            m.points.push_back(glm::vec3(root + (tip - root) * (f * k / 19.0)));
        longest = std::max(longest, f * glm::length(tip - root));
    }
    const HairFit fit = fitOneLock(m);
    ASSERT_EQ(fit.clusters.size(), 1u);
    EXPECT_NEAR(fit.clusters[0].length, longest, 0.01 * longest);
    EXPECT_EQ(fit.stats.pointsCut, 0u);
    EXPECT_EQ(fit.stats.strandsDropped, 0u);
}

TEST(HairFit, ALocksLastFewStrandsDoNotLoopItsAxis) {
    // 100 straight strands and one that runs on 16 cm further in a curl of
    // 1 cm radius about the lock's axis: past the others' tips the axis
    // keeps the lock's direction, leaning towards that strand by a share,
    // rather than following its curl (a loop folded the cylinder into a
    // flat card).
    const KnownLock lock{{0.0, 1.0, 0.0}, {0.0, 0.6, 0.0}, 0.02};
    StrandModel m = strandsInside({lock}, 100);
    const double curl = 0.01;
    m.counts.push_back(60);
    for (int k = 0; k < 60; ++k) {
        const double y = 1.0 - 0.56 * k / 59.0; // 0.16 m past the others' tips at the end
        // A curl about the lock's axis, its radius growing over its first 2 cm.
        const double past = std::max(0.0, 0.6 - y), a = past / 0.01;
        const double r = curl * std::min(1.0, past / 0.02);
        m.points.push_back(glm::vec3(r * std::sin(a), y, r * std::cos(a)));
    }
    const HairFit fit = fitOneLock(m);
    ASSERT_EQ(fit.clusters.size(), 1u);
    const GeneralizedCylinder g(fit.clusters[0].shape);
    double off = 0.0;
    for (int i = 0; i <= 64; ++i) {
        const glm::dvec3 p = g.frameAt(i / 64.0).origin;
        if (p.y < 0.6)
            off = std::max(off, std::hypot(p.x, p.z));
    }
    EXPECT_LT(off, 0.3 * curl);
    EXPECT_EQ(fit.stats.pointsCut, 0u);
}

TEST(HairFit, AnErrorBoundChoosesTheClusterCount) {
    // Strands uniform in a disc of radius R spread R/√2 about their mean
    // strand (RMS): the three known locks 0.0141, 0.0212 and 0.0106. A bound
    // above all three gives exactly the three locks; one under the widest
    // splits it, and only it; every lock is then within the bound.
    const StrandModel m = strandsInside(kThree, 150);
    const StrandShapes shapes = resampleStrands(m, 12);
    for (uint32_t lock = 0; lock < 3; ++lock) {
        std::vector<uint32_t> strands;
        for (uint32_t s = 0; s < 150; ++s)
            strands.push_back(lock * 150 + s);
        EXPECT_NEAR(lockSpread(shapes, strands), kThree[lock].radius / std::sqrt(2.0),
                    0.1 * kThree[lock].radius)
            << lock;
    }
    auto locksFor = [&](double bound) {
        ClusteringOptions co;
        co.clusters = 4096;
        co.maxSpread = bound;
        return clusterStrands(shapes, co);
    };
    const Clustering three = locksFor(0.025);
    EXPECT_EQ(three.groups, 3u);
    EXPECT_TRUE(three.converged);
    for (size_t s = 0; s < three.assignment.size(); ++s)
        EXPECT_EQ(three.assignment[s], three.assignment[(s / 150) * 150]) << s; // a known lock each
    const Clustering four = locksFor(0.018);
    EXPECT_EQ(four.groups, 4u);
    std::vector<std::vector<uint32_t>> members(four.groups);
    for (size_t s = 0; s < four.assignment.size(); ++s)
        members[four.assignment[s]].push_back(uint32_t(s));
    for (const auto& mem : members)
        EXPECT_LE(lockSpread(shapes, mem), 0.018);
    // The same bytes twice, and a tighter bound never fewer locks.
    EXPECT_EQ(locksFor(0.018).assignment, four.assignment);
    EXPECT_GE(locksFor(0.008).groups, four.groups);
    // Through the fit: the clusters and the widest spread it reports.
    HairFitOptions o;
    o.maxError = 0.025;
    o.textureResolution = 8;
    auto fit = fitHair(m, o);
    ASSERT_TRUE(fit) << fit.error().message;
    EXPECT_EQ(fit->clusters.size(), 3u);
    EXPECT_TRUE(fit->stats.errorMet);
    EXPECT_NEAR(fit->stats.widestSpread, 0.03 / std::sqrt(2.0), 0.003);
    // A bound no count can meet stops at the cap and says so.
    o.maxError = 1e-9;
    auto tight = fitHair(m, o);
    ASSERT_TRUE(tight);
    EXPECT_FALSE(tight->stats.errorMet);
    EXPECT_EQ(tight->clusters.size(), 450u / 4u); // a lock of 4 strands each, at most
}

TEST(HairFit, ATwistedRibbonComesBackTwisted) {
    // Strands across a flat ribbon 4 cm wide and 0.5 cm thick, straight down
    // 30 cm, whose cross-section turns `turn` radians root to tip: each
    // strand keeps its place across it, so it winds about the axis.
    auto ribbon = [](double turn) {
        StrandModel m;
        Pcg32 rng(9, 2);
        for (int s = 0; s < 400; ++s) {
            const double a = rng.uniform(-1.0, 1.0), b = rng.uniform(-1.0, 1.0);
            m.counts.push_back(40);
            for (int k = 0; k < 40; ++k) {
                const double u = k / 39.0, t = turn * u;
                const glm::dvec3 wide(std::cos(t), 0.0, std::sin(t)),
                    thin(-std::sin(t), 0.0, std::cos(t));
                m.points.push_back(glm::vec3(glm::dvec3(0.0, 1.0 - 0.3 * u, 0.0) + 0.02 * a * wide +
                                             0.0025 * b * thin));
            }
        }
        m.thickness.assign(m.points.size(), 0.0002f);
        return m;
    };
    HairFitOptions o;
    o.clusters = 1;
    o.textureResolution = 8;
    for (double turn : {1.5707963, -1.0, 0.0}) {
        auto fit = fitHair(ribbon(turn), o);
        ASSERT_TRUE(fit) << fit.error().message;
        ASSERT_EQ(fit->clusters.size(), 1u);
        const ClusterShape& c = fit->clusters[0].shape;
        std::printf("ribbon turned %.2f rad: fitted twist %.3f, aspect %.2f\n", turn, c.twist,
                    c.aspect);
        // The axis runs down −y, so a turn about +y is the other way round
        // the axis: the twist's magnitude is the ribbon's.
        EXPECT_NEAR(std::fabs(c.twist), std::fabs(turn), 0.1) << turn;
        // The ribbon's shape comes back (a uniform 4 × 0.5 box: its RMS
        // widths' ratio is 8), where an untwisted fit of a quarter turn
        // reads a round lock.
        EXPECT_GT(c.aspect, 5.0) << turn;
        // The scene it writes says so (in degrees).
        FittedSceneFiles files;
        files.scene = "/tmp/ribbon.json";
        files.textures = {"/tmp/ribbon.fit0.fzt"};
        const std::string text = fittedSceneText(*fit, files, FittedSceneContent::kClusters);
        EXPECT_EQ(text.find("\"twist\"") != std::string::npos, turn != 0.0) << turn;
    }
}

// A lock leaving a parting sideways: its strands run alike along +x, but
// their roots are strung 4 cm along the run. The cluster starts back where
// they begin (behind the roots' mean, by no more than the lock's spread), so
// that their hair is inside it: nearly every root lies at or after its
// first cross-section, where half of them lay before it when the axis
// started at the roots' mean (the bare band along a parting).
TEST(HairFit, ALockStartsWhereItsRootsBegin) {
    StrandModel m;
    Pcg32 rng(7, 1);
    for (int s = 0; s < 200; ++s) {
        const double along = 0.04 * rng.uniform();
        const double r = 0.02 * std::sqrt(rng.uniform()), t = 6.283185307 * rng.uniform();
        const glm::dvec3 root(along, 1.0 + r * std::cos(t), r * std::sin(t));
        m.counts.push_back(20);
        for (int k = 0; k < 20; ++k)
            m.points.push_back(glm::vec3(root + glm::dvec3(0.3 * k / 19.0, 0.0, 0.0)));
    }
    m.thickness.assign(m.points.size(), 0.0002f);
    const std::vector<size_t> first = m.firstPoints();
    std::vector<uint32_t> all(m.strands());
    for (uint32_t i = 0; i < all.size(); ++i)
        all[i] = i;
    for (double upstream : {0.0, 0.95}) {
        ClusterFitOptions o;
        o.rootsUpstream = upstream;
        const FittedCluster c = fitCluster(m, first, all, o);
        const GeneralizedCylinder g(c.shape);
        const Frame start = g.frameAt(0.0);
        size_t behind = 0;
        for (size_t s = 0; s < m.strands(); ++s)
            behind +=
                glm::dot(glm::dvec3(m.points[first[s]]) - start.origin, start.tangent) < -1e-3;
        const double share = double(behind) / double(m.strands());
        if (upstream > 0.0) {
            EXPECT_LT(share, 0.1);
            // Back by about the roots' reach less the 5% left out, 1.8 cm;
            // never past the first of them.
            EXPECT_NEAR(start.origin.x, 0.002, 0.004);
            // The tip stays where the strands end on average.
            EXPECT_NEAR(g.frameAt(1.0).origin.x, 0.02 + 0.3, 0.01);
        } else {
            EXPECT_GT(share, 0.4);
            EXPECT_NEAR(start.origin.x, 0.02, 0.004);
        }
    }
}

TEST(HairFit, MappingInvertsTheCylinder) {
    // A curved, elliptical, bent cluster: a point at contour angle θ,
    // fraction ρ of the way out, u along, maps to ½ + ρ·(eq. 5.9(θ) − ½), u.
    ClusterShape s;
    s.trajectory = {{0, 1, 0}, {0.05, 0.9, 0.05}, {0.0, 0.8, 0.12}, {-0.05, 0.65, 0.1}};
    s.radiusProfile = {{0.0, 0.02}, {0.5, 0.015}, {1.0, 0.01}};
    s.aspect = 2.5;
    s.bend = 8.0;
    s.startNormal = {1, 0, 0};
    const GeneralizedCylinder g(s);
    const AxisTable table(g);
    Pcg32 rng(5, 2);
    double worst = 0.0;
    for (int i = 0; i < 500; ++i) {
        const double u = 0.02 + 0.96 * rng.uniform(), theta = 6.283185307 * rng.uniform();
        const double rho = rng.uniform();
        const Frame f = g.frameAt(u);
        const glm::dvec3 c = g.surfacePoint(f, u, theta);
        // Inside the bent contour: the same bend, the offsets scaled by ρ.
        const double x = glm::dot(c - f.origin, f.normal), y = glm::dot(c - f.origin, f.binormal);
        const double xs = (x + 0.5 * s.bend * y * y) * rho - 0.5 * s.bend * (rho * y) * (rho * y);
        const glm::dvec3 p = f.origin + xs * f.normal + rho * y * f.binormal;
        int hint = -1;
        double got = 0.0;
        const glm::dvec3 t = table.toTexture(p, hint, &got);
        const glm::dvec2 st = cylinderTexCoord(theta);
        const glm::dvec3 want(0.5 + rho * (st.x - 0.5), 0.5 + rho * (st.y - 0.5), u);
        worst = std::max(worst, glm::length(t - want));
        EXPECT_NEAR(got, rho, 1e-3);
    }
    EXPECT_LT(worst, 2e-3);
}

TEST(HairFit, SameInputSameBytesAtAnyThreadCount) {
    const StrandModel m = strandsInside(kThree, 60);
    HairFitOptions o;
    o.clusters = 12;
    o.maxTextures = 5; // fewer than the clusters: textures shared
    o.textureResolution = 8;
    o.threads = 1;
    auto a = fitHair(m, o);
    o.threads = 3;
    auto b = fitHair(m, o);
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->clusters.size(), b->clusters.size());
    EXPECT_LE(a->textures.size(), 5u);
    for (size_t c = 0; c < a->clusters.size(); ++c) {
        EXPECT_EQ(a->clusters[c].strands, b->clusters[c].strands);
        EXPECT_EQ(a->clusters[c].shape.trajectory, b->clusters[c].shape.trajectory);
        EXPECT_EQ(a->clusterTexture[c], b->clusterTexture[c]);
    }
    for (size_t t = 0; t < a->textures.size(); ++t)
        EXPECT_EQ(texelgen::serializeFzt(a->textures[t]), texelgen::serializeFzt(b->textures[t]));
    o.seed = 2; // another seed may group differently, but still holds every strand once
    auto c = fitHair(m, o);
    ASSERT_TRUE(c);
    size_t held = 0;
    for (const FittedCluster& f : c->clusters)
        held += f.strands.size();
    EXPECT_EQ(held, m.strands());
}

TEST(HairFit, SeparatesStrandsThatStartTogetherAndRunApart) {
    // A parting: the same roots, half combed left and half right.
    const StrandModel m =
        strandsInside({{{0, 1, 0}, {-0.3, 0.8, 0}, 0.01}, {{0, 1, 0}, {0.3, 0.8, 0}, 0.01}}, 100);
    HairFitOptions o;
    o.clusters = 2;
    o.textureResolution = 8;
    auto fit = fitHair(m, o);
    ASSERT_TRUE(fit);
    ASSERT_EQ(fit->clusters.size(), 2u);
    for (const FittedCluster& c : fit->clusters)
        for (uint32_t s : c.strands)
            EXPECT_EQ(s / 100, c.strands.front() / 100);
}

TEST(HairFit, RefusesModelsItCannotUse) {
    HairFitOptions o;
    o.textureResolution = 8;
    StrandModel one = strandsInside({kThree[0]}, 1);
    auto r = fitHair(one, o, nullptr, "one.hair");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("one.hair: 1 strand of two or more points"), std::string::npos)
        << r.error().message;
    EXPECT_NE(r.error().message.find("'strands' node"), std::string::npos);
    StrandModel points; // every strand a single point
    for (int i = 0; i < 50; ++i) {
        points.counts.push_back(1);
        points.points.push_back(glm::vec3(float(i), 0.0f, 0.0f));
    }
    r = fitHair(points, o, nullptr, "points.data");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("0 strands of two or more points with some length (of 50)"),
              std::string::npos)
        << r.error().message;
    StrandModel widthless = strandsInside({kThree[0]}, 20);
    widthless.thickness.clear();
    widthless.defaultThickness = 0.0f;
    r = fitHair(widthless, o, nullptr, "w.hair");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("--width"), std::string::npos) << r.error().message;
    o.width = 0.001; // given, it is used
    EXPECT_TRUE(fitHair(widthless, o, nullptr, "w.hair"));
    // Work is bounded before it starts: 40 000 strands into 4 096 clusters
    // is refused at once, with what to do.
    StrandModel many = strandsInside({kThree[0]}, 40000);
    o.clusters = 4096;
    r = fitHair(many, o, nullptr, "many.hair");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("give fewer --clusters"), std::string::npos)
        << r.error().message;
    StrandModel huge = strandsInside({{{0, 0, 0}, {0, -1e30, 0}, 1.0}}, 10);
    o.clusters = 2;
    r = fitHair(huge, o, nullptr, "huge.hair");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("scale the model down"), std::string::npos)
        << r.error().message;
}
