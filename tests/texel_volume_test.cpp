#include "common/rng.h"
#include "texelgen/texel_volume.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace vkh;
using namespace vkh::texelgen;

namespace {
std::vector<std::vector<CellVisit>> randomVisits(GridDims dims, int n, uint64_t seed) {
    Pcg32 rng(seed, 4);
    std::vector<std::vector<CellVisit>> v(4);
    for (int i = 0; i < n; ++i) {
        double z = rng.uniform(-1, 1), a = rng.uniform(0, 6.283);
        double r = std::sqrt(1 - z * z);
        CellVisit c{dims.index(rng.below(dims.nx), rng.below(dims.ny), rng.below(dims.nz)),
                    float(rng.uniform(0.05, 1.0)),
                    {float(r * std::cos(a)), float(r * std::sin(a)), float(z)}};
        v[size_t(i) % 4].push_back(c);
    }
    return v;
}
} // namespace

TEST(TexelVolume, GaussianPreservesTotalDensityBordersIncluded) {
    GridDims dims{9, 7, 5}; // small, so most visits touch a border
    auto visits = randomVisits(dims, 3000, 1);
    for (FilterKind k : {FilterKind::kNone, FilterKind::kGaussian})
        for (double sigma : {0.4, 0.7, 1.5}) {
            VolumeStats st;
            auto tex = buildTexture(dims, visits, {k, sigma}, 2, &st);
            // Float accumulation: a lost border weight would be off by percents.
            EXPECT_NEAR(st.totalDensityExact, st.depositedDensity, 1e-5 * st.depositedDensity);
            // The half floats written keep it to their precision.
            EXPECT_NEAR(computeStats(tex).totalDensity, st.depositedDensity,
                        1e-3 * st.depositedDensity);
        }
}

TEST(TexelVolume, GaussianSpreadsIntoTheNeighbours) {
    GridDims dims{5, 5, 5};
    std::vector<std::vector<CellVisit>> v{{{dims.index(2, 2, 2), 1.0f, {0, 0, 1}}}};
    auto tex = buildTexture(dims, v, {FilterKind::kGaussian, 0.7}, 1);
    double g = std::exp(-1.0 / (2 * 0.49));
    double norm = std::pow(1 + 2 * g, 3);
    EXPECT_NEAR(tex.densityAt(2, 2, 2), 1.0 / norm, 1e-3);
    EXPECT_NEAR(tex.densityAt(1, 2, 2), g / norm, 1e-3);
    EXPECT_NEAR(tex.densityAt(1, 1, 1), g * g * g / norm, 1e-3);
    EXPECT_EQ(tex.densityAt(0, 2, 2), 0.0f);
}

TEST(TexelVolume, OppositeTangentsDoNotCancel) {
    GridDims dims{2, 2, 2};
    std::vector<std::vector<CellVisit>> v{{{0, 0.5f, {0.6f, 0.0f, 0.8f}}},
                                          {{0, 0.5f, {-0.6f, 0.0f, -0.8f}}}};
    auto tex = buildTexture(dims, v, {FilterKind::kNone, 0.7}, 1);
    EXPECT_NEAR(tex.tangent[0][0] / 127.0, 0.6, 0.01);
    EXPECT_NEAR(tex.tangent[0][2] / 127.0, 0.8, 0.01);
    EXPECT_EQ(tex.tangent[0][3], 127);
    EXPECT_NEAR(tex.densityAt(0, 0, 0), 1.0, 1e-3);
}

TEST(TexelVolume, PrincipalDirectionOfKnownTensors) {
    double dir[3], coh;
    // Two perpendicular directions with weights 3 and 1: the heavier wins.
    const double t[6] = {3, 0, 1, 0, 0, 0};
    ASSERT_TRUE(principalDirection(t, dir, coh));
    EXPECT_NEAR(std::fabs(dir[0]), 1.0, 1e-9);
    EXPECT_NEAR(coh, (3.0 / 4.0 - 1.0 / 3.0) * 1.5, 1e-9);
    // Isotropic: coherence 0.
    const double iso[6] = {1, 1, 1, 0, 0, 0};
    ASSERT_TRUE(principalDirection(iso, dir, coh));
    EXPECT_NEAR(coh, 0.0, 1e-9);
    const double zero[6] = {0, 0, 0, 0, 0, 0};
    EXPECT_FALSE(principalDirection(zero, dir, coh));
    // A rotated rank-one tensor gives back its vector, sign canonicalised.
    const double v[3] = {-0.48, 0.6, -0.64};
    const double r1[6] = {v[0] * v[0], v[1] * v[1], v[2] * v[2],
                          v[0] * v[1], v[0] * v[2], v[1] * v[2]};
    ASSERT_TRUE(principalDirection(r1, dir, coh));
    EXPECT_NEAR(dir[0], 0.48, 1e-9);
    EXPECT_NEAR(dir[1], -0.6, 1e-9);
    EXPECT_NEAR(dir[2], 0.64, 1e-9);
}

TEST(TexelVolume, SameBytesAtAnyThreadCount) {
    GridDims dims{16, 16, 16};
    auto visits = randomVisits(dims, 5000, 2);
    auto a = buildTexture(dims, visits, {FilterKind::kGaussian, 0.7}, 1);
    for (int threads : {2, 3, 8}) {
        auto b = buildTexture(dims, visits, {FilterKind::kGaussian, 0.7}, threads);
        EXPECT_EQ(a.density, b.density) << threads;
        EXPECT_EQ(a.tangent, b.tangent) << threads;
    }
}

TEST(TexelVolume, HalfFloatConversionRoundsToNearestEven) {
    EXPECT_EQ(floatToHalf(1.0f), 0x3c00);
    EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);
    EXPECT_EQ(floatToHalf(1e6f), 0x7c00);
    EXPECT_EQ(floatToHalf(5.9604645e-8f), 0x0001);         // smallest subnormal
    EXPECT_EQ(floatToHalf(1.0f + 1.0f / 2048.0f), 0x3c00); // tie to even
    EXPECT_EQ(floatToHalf(1.0f + 3.0f / 2048.0f), 0x3c02);
    for (uint32_t h = 0; h < 0x7c00; ++h)
        ASSERT_EQ(floatToHalf(halfToFloat(uint16_t(h))), h) << h;
}
