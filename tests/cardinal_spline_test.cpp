#include "common/rng.h"
#include "texelgen/cardinal_spline.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace vkh;
using namespace vkh::texelgen;

namespace {
std::vector<glm::dvec3> randomPoints(Pcg32& rng, int n) {
    std::vector<glm::dvec3> p;
    for (int i = 0; i < n; ++i)
        p.push_back({rng.uniform(), rng.uniform(), rng.uniform()});
    return p;
}
// Largest distance from sampled curve points to the control polygon.
double maxDeviationFromPolygon(const CardinalSpline& s) {
    double worst = 0.0;
    for (int k = 0; k < s.segmentCount(); ++k) {
        glm::dvec3 a = s.points()[size_t(k)], b = s.points()[size_t(k) + 1];
        for (int i = 0; i <= 50; ++i) {
            glm::dvec3 p = s.segment(k).position(i / 50.0);
            glm::dvec3 ab = b - a;
            double t = glm::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
            worst = std::max(worst, glm::length(p - (a + t * ab)));
        }
    }
    return worst;
}
} // namespace

TEST(CardinalSpline, PassesThroughControlPoints) {
    Pcg32 rng(7, 1);
    for (double t : {-1.0, -0.5, 0.0, 0.5, 0.9, 1.0}) {
        auto pts = randomPoints(rng, 7);
        CardinalSpline s(pts, t);
        for (size_t i = 0; i < pts.size(); ++i)
            EXPECT_LT(glm::length(s.position(double(i)) - pts[i]), 1e-12)
                << "t=" << t << " i=" << i;
    }
}

TEST(CardinalSpline, IsC1AtJoins) {
    Pcg32 rng(8, 1);
    for (double t : {-0.5, 0.0, 0.5, 0.95}) {
        auto pts = randomPoints(rng, 6);
        CardinalSpline s(pts, t);
        for (int k = 0; k + 1 < s.segmentCount(); ++k) {
            glm::dvec3 left = s.segment(k).derivative(1.0);
            glm::dvec3 right = s.segment(k + 1).derivative(0.0);
            EXPECT_LT(glm::length(left - right), 1e-12);
            EXPECT_LT(glm::length(s.segment(k).position(1.0) - s.segment(k + 1).position(0.0)),
                      1e-12);
        }
    }
}

TEST(CardinalSpline, KnotTangentsFollowEquation33) {
    Pcg32 rng(9, 1);
    auto pts = randomPoints(rng, 6);
    for (double t : {-1.0, 0.0, 0.3, 1.0}) {
        CardinalSpline s(pts, t);
        for (size_t k = 1; k + 1 < pts.size(); ++k) {
            glm::dvec3 expected = 0.5 * (1.0 - t) * (pts[k + 1] - pts[k - 1]);
            EXPECT_LT(glm::length(s.derivative(double(k)) - expected), 1e-12);
        }
        // Documented end rule: reflected phantom points give (1 - t)(p1 - p0).
        EXPECT_LT(glm::length(s.derivative(0.0) - (1.0 - t) * (pts[1] - pts[0])), 1e-12);
        size_t n = pts.size();
        EXPECT_LT(glm::length(s.derivative(double(n - 1)) - (1.0 - t) * (pts[n - 1] - pts[n - 2])),
                  1e-12);
    }
}

TEST(CardinalSpline, TensionTightensTowardsControlPolygon) {
    // Fig. 3.3: raising the tension pulls the curve onto the control polygon;
    // at t = 1 every segment is the straight chord.
    std::vector<glm::dvec3> zig{{0, 0, 0}, {0.3, 0, 0.2}, {0, 0, 0.4}, {0.3, 0, 0.6}, {0, 0, 0.8}};
    double prev = 1e9;
    for (double t : {-0.5, 0.0, 0.5, 0.8, 1.0}) {
        double dev = maxDeviationFromPolygon(CardinalSpline(zig, t));
        EXPECT_LT(dev, prev) << "t=" << t;
        prev = dev;
    }
    EXPECT_LT(prev, 1e-12);
}

TEST(CardinalSpline, SecondDerivativeMatchesFiniteDifference) {
    Pcg32 rng(10, 1);
    CardinalSpline s(randomPoints(rng, 5), 0.2);
    for (double u : {0.3, 1.7, 2.5, 3.9}) {
        double h = 1e-5;
        glm::dvec3 fd = (s.derivative(u + h) - s.derivative(u - h)) / (2 * h);
        EXPECT_LT(glm::length(fd - s.secondDerivative(u)), 1e-6);
        glm::dvec3 fd1 = (s.position(u + h) - s.position(u - h)) / (2 * h);
        EXPECT_LT(glm::length(fd1 - s.derivative(u)), 1e-6);
    }
}

TEST(CardinalSpline, ArcLength) {
    CardinalSpline line({{0, 0, 0}, {0.3, 0.4, 0}}, 0.0);
    EXPECT_NEAR(line.arcLength(), 0.5, 1e-12);
    // Against a dense polyline.
    Pcg32 rng(11, 1);
    CardinalSpline s(randomPoints(rng, 6), 0.4);
    double poly = 0.0;
    const int n = 200000;
    glm::dvec3 prev = s.position(0.0);
    for (int i = 1; i <= n; ++i) {
        glm::dvec3 p = s.position(s.maxParameter() * i / n);
        poly += glm::length(p - prev);
        prev = p;
    }
    EXPECT_NEAR(s.arcLength(), poly, 1e-8);
}

TEST(CardinalSpline, UnitTangentWhereSpeedVanishes) {
    // t = 1 stops at every knot; the tangent there still points along the chord.
    CardinalSpline s({{0, 0, 0}, {0, 0, 0.5}, {0.5, 0, 0.5}}, 1.0);
    EXPECT_LT(glm::length(s.derivative(1.0)), 1e-12);
    glm::dvec3 before = s.unitTangent(1.0 - 1e-13);
    EXPECT_NEAR(glm::length(s.unitTangent(1.0)), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(before.z), 1.0, 1e-6);
}
