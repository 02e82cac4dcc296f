#include "common/rng.h"
#include "engine/geometry/generalized_cylinder.h"
#include "engine/scene/cluster_geometry.h"
#include "shared/cluster_mapping.h"
#include "shared/material_word.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <numbers>

using namespace vkh;

namespace {
constexpr double kPi = std::numbers::pi;

void expectOrthonormal(const Frame& f, const char* what) {
    EXPECT_NEAR(glm::length(f.tangent), 1.0, 1e-9) << what;
    EXPECT_NEAR(glm::length(f.normal), 1.0, 1e-9) << what;
    EXPECT_NEAR(glm::length(f.binormal), 1.0, 1e-9) << what;
    EXPECT_NEAR(glm::dot(f.tangent, f.normal), 0.0, 1e-9) << what;
    EXPECT_NEAR(glm::dot(f.tangent, f.binormal), 0.0, 1e-9) << what;
    EXPECT_NEAR(glm::dot(f.normal, f.binormal), 0.0, 1e-9) << what;
    EXPECT_GT(glm::dot(glm::cross(f.tangent, f.normal), f.binormal), 0.999) << what;
}

// Largest change of the normal between neighbouring u, over many samples.
double worstNormalJump(const GeneralizedCylinder& g, int n = 2000) {
    double worst = 0.0;
    Frame prev = g.frameAt(0.0);
    for (int i = 1; i <= n; ++i) {
        Frame f = g.frameAt(double(i) / n);
        worst = std::max(worst, glm::length(f.normal - prev.normal));
        prev = f;
    }
    return worst;
}

// A rotation-minimizing frame does not spin about the tangent: between close
// samples the normal turns no more than the tangent does. Returns the largest
// excess of |ΔN| over |ΔT|.
double worstSpin(const GeneralizedCylinder& g, int n = 4000) {
    double worst = 0.0;
    Frame prev = g.frameAt(0.0);
    for (int i = 1; i <= n; ++i) {
        Frame f = g.frameAt(double(i) / n);
        double dn = glm::length(f.normal - prev.normal);
        double dt = glm::length(f.tangent - prev.tangent);
        worst = std::max(worst, dn - dt);
        prev = f;
    }
    return worst;
}

ClusterShape shape(std::vector<glm::dvec3> pts, FrameMethod m = FrameMethod::kRotationMinimizing) {
    ClusterShape c;
    c.trajectory = std::move(pts);
    c.frames = m;
    return c;
}
} // namespace

TEST(GeneralizedCylinder, FramesOrthonormalAndContinuousOnRandomTrajectories) {
    Pcg32 rng(3, 7);
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<glm::dvec3> pts;
        for (int i = 0; i < 6; ++i)
            pts.push_back({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
        GeneralizedCylinder g(shape(pts));
        for (int i = 0; i <= 50; ++i)
            expectOrthonormal(g.frameAt(i / 50.0), "random");
        // Continuous, and turning only as much as the trajectory makes it.
        EXPECT_LT(worstSpin(g), 2e-3) << trial;
        Frame f = g.frameAt(0.37), f2 = g.frameAt(0.37 + 1e-7);
        EXPECT_LT(glm::length(f.normal - f2.normal), 1e-4) << trial;
    }
}

TEST(GeneralizedCylinder, DegenerateTrajectories) {
    // Straight: the Frenet frame does not exist; the default frame is still
    // orthonormal and does not turn at all.
    GeneralizedCylinder straight(shape({{0, 0, 0}, {0, -0.3, 0}, {0, -0.6, 0}, {0, -1, 0}}));
    Frame a = straight.frameAt(0.0), b = straight.frameAt(1.0);
    expectOrthonormal(a, "straight");
    EXPECT_LT(glm::length(a.normal - b.normal), 1e-9);
    // Planar curve: the rotation-minimizing normal stays in or perpendicular
    // to the plane (no drift out of it).
    GeneralizedCylinder planar(shape({{0, 0, 0}, {0.3, -0.3, 0}, {0, -0.6, 0}, {0.4, -1, 0}}));
    for (int i = 0; i <= 20; ++i) {
        Frame f = planar.frameAt(i / 20.0);
        expectOrthonormal(f, "planar");
        EXPECT_NEAR(std::fabs(f.binormal.z), 1.0, 1e-6);
    }
}

TEST(GeneralizedCylinder, RotationMinimizingFrameDoesNotFlipAtInflections) {
    // An S curve: the Frenet normal points to the centre of curvature and so
    // flips sides at the inflection; the rotation-minimizing one does not.
    std::vector<glm::dvec3> s{
        {0, 0, 0}, {0.3, -0.25, 0}, {0, -0.5, 0}, {-0.3, -0.75, 0}, {0, -1, 0}};
    GeneralizedCylinder rmf(shape(s));
    GeneralizedCylinder frenet(shape(s, FrameMethod::kFrenet));
    EXPECT_LT(worstNormalJump(rmf), 0.05);
    EXPECT_GT(worstNormalJump(frenet), 1.0); // a jump of nearly 2 at the inflection
    // Where it exists, the Frenet normal points to the centre of curvature.
    Frame f = frenet.frameAt(0.2);
    expectOrthonormal(f, "frenet");
}

TEST(GeneralizedCylinder, RadiusProfileEllipseAndTwist) {
    ClusterShape c = shape({{0, 0, 0}, {0, -0.5, 0}, {0, -1, 0}});
    c.rootRadius = 0.1;
    c.tipRadius = 0.02;
    c.aspect = 0.5;
    c.twist = kPi / 2;
    GeneralizedCylinder g(c);
    EXPECT_NEAR(g.length(), 1.0, 1e-9);
    EXPECT_NEAR(g.radiusAt(0.5), 0.06, 1e-12);
    Frame f0 = g.frameAt(0.0);
    EXPECT_NEAR(glm::length(g.surfacePoint(0.0, 0.0) - f0.origin), 0.1, 1e-9);
    EXPECT_NEAR(glm::length(g.surfacePoint(0.0, kPi / 2) - f0.origin), 0.05, 1e-9);
    // At the tip the contour has turned a quarter: θ = 0 lands on the binormal.
    Frame f1 = g.frameAt(1.0);
    glm::dvec3 d = g.surfacePoint(1.0, 0.0) - f1.origin;
    EXPECT_NEAR(glm::dot(d, f1.binormal), 0.02 * 0.5, 1e-9);
    EXPECT_NEAR(glm::dot(d, f1.normal), 0.0, 1e-9);
}

TEST(CylinderMapping, MatchesEachCaseOfEquation59) {
    auto eq = [](glm::dvec2 a, glm::dvec2 b) { return glm::length(a - b) < 1e-12; };
    EXPECT_TRUE(eq(cylinderTexCoord(0.0), {1.0, 0.5}));
    EXPECT_TRUE(eq(cylinderTexCoord(kPi / 8), {1.0, (kPi / 8 + kPi / 4) / (kPi / 2)}));
    EXPECT_TRUE(eq(cylinderTexCoord(kPi / 2), {0.5, 1.0}));
    EXPECT_TRUE(eq(cylinderTexCoord(kPi), {0.0, 0.5}));
    EXPECT_TRUE(eq(cylinderTexCoord(3 * kPi / 2), {0.5, 0.0}));
    EXPECT_TRUE(
        eq(cylinderTexCoord(15 * kPi / 8), {1.0, (15 * kPi / 8 - 7 * kPi / 4) / (kPi / 2)}));
    // Corners.
    EXPECT_TRUE(eq(cylinderTexCoord(kPi / 4), {1.0, 1.0}));
    EXPECT_TRUE(eq(cylinderTexCoord(3 * kPi / 4), {0.0, 1.0}));
    EXPECT_TRUE(eq(cylinderTexCoord(5 * kPi / 4), {0.0, 0.0}));
    EXPECT_TRUE(eq(cylinderTexCoord(7 * kPi / 4), {1.0, 0.0}));
    // Periodic.
    EXPECT_TRUE(eq(cylinderTexCoord(2 * kPi + 0.3), cylinderTexCoord(0.3)));
    EXPECT_TRUE(eq(cylinderTexCoord(-0.3), cylinderTexCoord(2 * kPi - 0.3)));
}

TEST(CylinderMapping, ContinuousAroundTheContourAndOnTheSquare) {
    const int n = 100000;
    glm::dvec2 prev = cylinderTexCoord(0.0);
    double perimeter = 0.0;
    for (int i = 1; i <= n; ++i) {
        glm::dvec2 st = cylinderTexCoord(2 * kPi * i / n);
        double step = glm::length(st - prev);
        EXPECT_LT(step, 1e-4) << i;
        perimeter += step;
        // On the boundary of the unit square.
        bool onEdge = std::fabs(st.x) < 1e-12 || std::fabs(st.x - 1) < 1e-12 ||
                      std::fabs(st.y) < 1e-12 || std::fabs(st.y - 1) < 1e-12;
        EXPECT_TRUE(onEdge) << i;
        prev = st;
    }
    EXPECT_NEAR(perimeter, 4.0, 1e-6); // uniform speed: the whole perimeter once
}

// The fragment stage's mapping of a cluster's cross-section
// (shared/cluster_mapping.h) is the export's, the fit's and the shadow
// grid's (contourTexCoord): a unit-disk point goes to eq. 5.9's boundary at
// its angle, scaled in by its radius.
TEST(ClusterMapping, DiskToTextureIsContourTexCoord) {
    Pcg32 rng(7, 1);
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
        const double th = rng.uniform(-4.0 * kPi, 4.0 * kPi), rho = rng.uniform(0.0, 1.3);
        const glm::vec2 q(float(rho * std::cos(th)), float(rho * std::sin(th)));
        const glm::dvec2 want = contourTexCoord(th, rho);
        worst = std::max(worst, glm::length(glm::dvec2(gpu::diskToTexture(q)) - want));
    }
    EXPECT_LT(worst, 5e-5); // float, and atanUnit's 2e-5 rad
    EXPECT_EQ(gpu::diskToTexture({0.0f, 0.0f}), glm::vec2(0.5f, 0.5f));
    // Outside the disk, outside the square (the fragment stage drops it).
    const glm::vec2 out = gpu::diskToTexture({-1.0f, -1.0f});
    EXPECT_GT(std::max(std::fabs(out.x - 0.5f), std::fabs(out.y - 0.5f)) * 2.0f, 1.0f);
}

// diskTangent is the derivative of the mapping: a texture step d at a point
// moves its disk point by 2·(a, b) — checked against central differences of
// the inverse mapping written out here on its own (Chebyshev radius, then
// eq. 5.9's boundary point back to its angle).
TEST(ClusterMapping, DiskTangentIsTheMappingsDerivative) {
    auto toDisk = [](glm::dvec2 st) {
        const glm::dvec2 c = st - 0.5;
        const double rho = 2.0 * std::max(std::fabs(c.x), std::fabs(c.y));
        const glm::dvec2 b = c / (0.5 * rho); // on the square [-1, 1]²
        double th;
        if (b.x >= 1.0 - 1e-12)
            th = b.y * kPi / 4;
        else if (b.y >= 1.0 - 1e-12)
            th = kPi / 2 - b.x * kPi / 4;
        else if (b.x <= -1.0 + 1e-12)
            th = kPi - b.y * kPi / 4;
        else
            th = 3 * kPi / 2 + b.x * kPi / 4;
        return rho * glm::dvec2(std::cos(th), std::sin(th));
    };
    Pcg32 rng(11, 1);
    double worst = 0.0;
    int checked = 0;
    for (int i = 0; i < 5000; ++i) {
        const glm::dvec2 st(rng.uniform(0.05, 0.95), rng.uniform(0.05, 0.95));
        const glm::dvec2 c = st - 0.5;
        // Off the diagonals, where the mapping kinks, and off the centre.
        if (std::fabs(std::fabs(c.x) - std::fabs(c.y)) < 0.01 || glm::length(c) < 0.05)
            continue;
        const double a = rng.uniform(0.0, 2.0 * kPi);
        const glm::dvec2 d(std::cos(a), std::sin(a));
        const double h = 1e-5;
        const glm::dvec2 want = 0.5 * (toDisk(st + h * d) - toDisk(st - h * d)) / (2.0 * h);
        const glm::dvec2 q = toDisk(st);
        const glm::vec2 got = gpu::diskTangent(glm::vec2(q), glm::vec2(d));
        worst = std::max(worst, glm::length(glm::dvec2(got) - want));
        ++checked;
    }
    EXPECT_GT(checked, 4000);
    EXPECT_LT(worst, 1e-4);
    // On the contour's normal axis (θ = 0) a step in s is radial and keeps its
    // length; a step in t is along the contour, π/4 as long (a quarter of the
    // contour's angle spans the square's side).
    EXPECT_NEAR(gpu::diskTangent({0.5f, 0.0f}, {1.0f, 0.0f}).x, 1.0f, 1e-6f);
    EXPECT_NEAR(gpu::diskTangent({0.5f, 0.0f}, {0.0f, 1.0f}).y, float(kPi / 4), 1e-6f);
}

TEST(ClusterSlicing, EvenInAngleFacingTheEye) {
    ClusterShape c = shape({{0, 0, 0}, {0, -0.5, 0.05}, {0, -1, 0}});
    c.rootRadius = c.tipRadius = 0.1;
    GeneralizedCylinder g(c);
    glm::dvec3 eye{3.0, -0.5, 0.2};
    const double step = 5.0 * kPi / 180.0;
    auto slices = sliceStretch(g, 0.4, 0.5, eye, step, 1.0);
    ASSERT_EQ(slices.size(), 36u); // 2.5°, 7.5°, …, 177.5°: 36 slabs of 5°
    for (size_t k = 0; k < slices.size(); ++k)
        EXPECT_NEAR(slices[k].phi, (double(k) + 0.5) * step, 1e-12);
    // phi = 0 is the contour point nearest the eye; chords at larger phi are
    // farther, and each chord is perpendicular to the eye direction's
    // projection on the contour plane.
    Frame f = g.frameAt(0.45);
    glm::dvec3 toEye = eye - f.origin;
    glm::dvec3 planar = glm::normalize(toEye - glm::dot(toEye, f.tangent) * f.tangent);
    double prevDepth = -1e9;
    for (const auto& s : slices) {
        glm::dvec3 chord = s.corner[1] - s.corner[0];
        EXPECT_NEAR(glm::dot(glm::normalize(chord), planar), 0.0, 0.02);
        double depth = -glm::dot(0.5 * (s.corner[0] + s.corner[1]) - f.origin, planar);
        EXPECT_GT(depth, prevDepth);
        prevDepth = depth;
        for (const auto& t : s.tex) {
            EXPECT_GE(t.x, 0.0);
            EXPECT_LE(t.x, 1.0);
            EXPECT_GE(t.y, 0.0);
            EXPECT_LE(t.y, 1.0);
        }
    }
}

TEST(ClusterRings, TilingSetsTheTextureHeightCoordinate) {
    // r runs arc length / repeat length along the cluster when tiled, and
    // 0 → 1 once over the whole cluster as in thesis eq. 5.9 (r = u).
    SceneCluster c;
    c.shape.trajectory = {{0, 0, 0}, {1, 0, 0}};
    c.shape.rootRadius = c.shape.tipRadius = 0.05;
    c.attributes.repeatLength = 0.25;
    for (auto tiling : {HairAttributes::Tiling::kMirror, HairAttributes::Tiling::kRepeat,
                        HairAttributes::Tiling::kOnce}) {
        c.attributes.tiling = tiling;
        ClusterRings rings = buildClusterRings({c}, {0u}, 32u);
        ASSERT_GE(rings.rings.size(), 2u);
        const bool once = tiling == HairAttributes::Tiling::kOnce;
        EXPECT_NEAR(rings.rings.front().origin.w, 0.0f, 1e-6f);
        EXPECT_NEAR(rings.rings.back().origin.w, once ? 1.0f : 4.0f, 1e-4f);
        // The ring word: the tiling, one tile across, no root fade, the
        // default tip fade (shared/material_word.h).
        for (const auto& r : rings.rings) {
            const uint32_t word = uint32_t(r.params.z);
            EXPECT_EQ(gpu::ringTiling(word), uint32_t(tiling));
            EXPECT_EQ(gpu::ringTilesAcross(word), 1u);
            EXPECT_EQ(gpu::ringRootFade(word), 0.0f);
            EXPECT_NEAR(gpu::ringTipFade(word), kDefaultTipFade, 0.5 / VKH_FADE_SCALE);
        }
        // A texture offset advances tiled clusters by that many tiles; the
        // once-over texture ignores it.
        SceneCluster shifted = c;
        shifted.attributes.textureOffset = 0.75;
        ClusterRings moved = buildClusterRings({shifted}, {0u}, 32u);
        EXPECT_NEAR(moved.rings.front().origin.w, once ? 0.0f : 0.75f, 1e-6f);
        EXPECT_NEAR(moved.rings.back().origin.w, once ? 1.0f : 4.75f, 1e-4f);
    }
}

TEST(GeneralizedCylinder, BendCurvesTheWideAxisTowardsMinusNormal) {
    ClusterShape c;
    c.trajectory = {{0, 0, 0}, {0, -0.5, 0}, {0, -1, 0}};
    c.rootRadius = c.tipRadius = 0.02;
    c.aspect = 3.0;
    c.startNormal = {1, 0, 0};
    ClusterShape bent = c;
    bent.bend = 8.0;
    GeneralizedCylinder flat(c), curved(bent);
    for (double th : {0.0, 0.4, 1.0, 1.5707963267949, 2.5, 3.14159265358979, 4.0, 5.5}) {
        Frame f = flat.frameAt(0.5);
        glm::dvec3 p = flat.surfacePoint(0.5, th), q = curved.surfacePoint(0.5, th);
        double y = glm::dot(p - f.origin, f.binormal);
        // The same point moved along −normal by bend·y²/2, nothing else.
        EXPECT_NEAR(glm::dot(q - p, f.normal), -0.5 * 8.0 * y * y, 1e-12) << th;
        EXPECT_NEAR(glm::length((q - p) - glm::dot(q - p, f.normal) * f.normal), 0.0, 1e-12);
    }
    // The frame follows the given start normal.
    EXPECT_NEAR(glm::dot(curved.frameAt(0.0).normal, glm::dvec3(1, 0, 0)), 1.0, 1e-9);
}

// Slab continuity: a stretch's slices end exactly where the next stretch's
// begin (each contour's chords come from that contour's own nearest angle),
// so the sliced volume has no step at ring boundaries. The GPU slices are
// checked against sliceStretch in engine_test.
TEST(ClusterSlicing, NeighbouringStretchesMeetAtTheirSharedContour) {
    ClusterShape c;
    c.trajectory = {{0, 0.5, 0}, {0.2, 0.1, 0.1}, {-0.1, -0.3, 0.05}, {0, -0.6, 0}};
    c.rootRadius = 0.08, c.tipRadius = 0.04;
    GeneralizedCylinder g(c);
    const glm::dvec3 eye(1.5, 0.4, 1.2);
    const double step = 5.0 * std::numbers::pi / 180.0;
    const int n = 24;
    double worst = 0.0;
    for (int i = 0; i + 1 < n; ++i) {
        auto a = sliceStretch(g, double(i) / n, double(i + 1) / n, eye, step, 0.3);
        auto b = sliceStretch(g, double(i + 1) / n, double(i + 2) / n, eye, step, 0.3);
        ASSERT_EQ(a.size(), b.size());
        for (size_t k = 0; k < a.size(); ++k) {
            worst = std::max(worst, glm::length(a[k].corner[3] - b[k].corner[0]));
            worst = std::max(worst, glm::length(a[k].corner[2] - b[k].corner[1]));
            worst = std::max(worst, glm::length(a[k].tex[2] - b[k].tex[1]));
        }
    }
    EXPECT_LT(worst, 1e-9);
}
