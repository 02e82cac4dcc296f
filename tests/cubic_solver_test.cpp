#include "common/rng.h"
#include "texelgen/cubic_solver.h"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>

using namespace vkh;
using namespace vkh::texelgen;

namespace {
// a·(u - r0)(u - r1)(u - r2) expanded.
Cubic fromRoots(double a, double r0, double r1, double r2) {
    return {-a * r0 * r1 * r2, a * (r0 * r1 + r0 * r2 + r1 * r2), -a * (r0 + r1 + r2), a};
}
std::vector<double> solveAll(const Cubic& c) {
    double r[3];
    int n = cubicRealRoots(c, r);
    return {r, r + n};
}
} // namespace

TEST(CubicSolver, RandomDistinctRoots) {
    Pcg32 rng(1, 2);
    for (int trial = 0; trial < 20000; ++trial) {
        double r[3] = {rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)};
        std::sort(r, r + 3);
        if (r[1] - r[0] < 1e-3 || r[2] - r[1] < 1e-3)
            continue;
        double a = rng.uniform(0.1, 10.0) * (rng.uniform() < 0.5 ? -1 : 1);
        auto got = solveAll(fromRoots(a, r[0], r[1], r[2]));
        ASSERT_EQ(got.size(), 3u) << r[0] << " " << r[1] << " " << r[2];
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(got[size_t(i)], r[i], 1e-9);
    }
}

TEST(CubicSolver, OneRealRootAndComplexPair) {
    Pcg32 rng(2, 2);
    for (int trial = 0; trial < 5000; ++trial) {
        double r = rng.uniform(-2, 2), re = rng.uniform(-2, 2), im = rng.uniform(0.05, 2);
        // (u - r)(u² - 2·re·u + re² + im²)
        double q1 = -2 * re, q0 = re * re + im * im;
        Cubic c{-r * q0, q0 - r * q1, q1 - r, 1.0};
        auto got = solveAll(c);
        ASSERT_EQ(got.size(), 1u);
        EXPECT_NEAR(got[0], r, 1e-9);
    }
}

TEST(CubicSolver, DoubleAndTripleRoots) {
    Pcg32 rng(3, 2);
    for (int trial = 0; trial < 2000; ++trial) {
        // Exactly representable roots (multiples of 1/8) so the coefficients are exact.
        double d = std::round(rng.uniform(-8, 8)) / 8.0;
        double s = std::round(rng.uniform(-8, 8)) / 8.0;
        if (std::fabs(d - s) < 0.1)
            continue;
        auto dbl = solveAll(fromRoots(1.0, d, d, s));
        ASSERT_EQ(dbl.size(), 2u) << d << " " << s;
        EXPECT_NEAR(dbl[0], std::min(d, s), 1e-7);
        EXPECT_NEAR(dbl[1], std::max(d, s), 1e-7);
        auto tri = solveAll(fromRoots(2.0, d, d, d));
        ASSERT_EQ(tri.size(), 1u) << d;
        EXPECT_NEAR(tri[0], d, 1e-5);
    }
}

TEST(CubicSolver, VanishingLeadingCoefficients) {
    // Quadratic (a = 0), linear (a = b = 0), constant, and identically zero.
    auto q = solveAll({-0.75, 1.0, 1.0, 0.0}); // (u + 1.5)(u - 0.5)
    ASSERT_EQ(q.size(), 2u);
    EXPECT_NEAR(q[0], -1.5, 1e-12);
    EXPECT_NEAR(q[1], 0.5, 1e-12);
    auto l = solveAll({-0.25, 2.0, 0.0, 0.0});
    ASSERT_EQ(l.size(), 1u);
    EXPECT_NEAR(l[0], 0.125, 1e-15);
    EXPECT_TRUE(solveAll({1.0, 0.0, 0.0, 0.0}).empty());
    EXPECT_TRUE(solveAll({0.0, 0.0, 0.0, 0.0}).empty());
    // A tiny leading coefficient: the roots of the quadratic stay, the third
    // root runs off far away.
    auto tiny = solveAll({-0.75, 1.0, 1.0, 1e-12});
    ASSERT_EQ(tiny.size(), 3u);
    EXPECT_NEAR(tiny[1], -1.5, 1e-9);
    EXPECT_NEAR(tiny[2], 0.5, 1e-9);
    EXPECT_LT(tiny[0], -1e11);
}

TEST(CubicSolver, RootsOnIntervalEnds) {
    double r[3];
    // Roots at exactly 0 and 1, and one outside.
    int n = cubicRootsInInterval(fromRoots(1.0, 0.0, 1.0, 3.0), 0.0, 1.0, r);
    ASSERT_EQ(n, 2);
    EXPECT_EQ(r[0], 0.0);
    EXPECT_EQ(r[1], 1.0);
    // The interval excludes roots just outside it.
    n = cubicRootsInInterval(fromRoots(1.0, -1e-9, 1.0 + 1e-9, 0.5), 0.0, 1.0, r);
    ASSERT_EQ(n, 1);
    EXPECT_NEAR(r[0], 0.5, 1e-15);
}

TEST(CubicSolver, IntervalRootsAgreeWithAllRoots) {
    Pcg32 rng(4, 2);
    for (int trial = 0; trial < 20000; ++trial) {
        Cubic c{rng.uniform(-1, 1), rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)};
        auto all = solveAll(c);
        double r[3];
        int n = cubicRootsInInterval(c, 0.0, 1.0, r);
        std::vector<double> inside;
        for (double x : all)
            if (x >= 0.0 && x <= 1.0)
                inside.push_back(x);
        ASSERT_EQ(size_t(n), inside.size());
        for (int i = 0; i < n; ++i) {
            EXPECT_NEAR(r[i], inside[size_t(i)], 1e-9);
            EXPECT_LT(std::fabs(evalCubic(c, r[i])), 1e-12);
        }
    }
}
