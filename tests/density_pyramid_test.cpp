#include "engine/light/density_pyramid.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace vkh;

namespace {
// An 8 × 4 × 6 texture whose density is a known function of the cell.
texelgen::FuzzyTexture rampTexture() {
    texelgen::FuzzyTexture t;
    t.nx = 8, t.ny = 4, t.nz = 6;
    t.density.resize(t.cells());
    t.tangent.assign(t.cells(), {0, 0, 127, 127});
    for (uint32_t z = 0; z < t.nz; ++z)
        for (uint32_t y = 0; y < t.ny; ++y)
            for (uint32_t x = 0; x < t.nx; ++x)
                t.density[t.index(x, y, z)] = texelgen::floatToHalf(float(x + 2 * y + 3 * (z % 2)));
    return t;
}
} // namespace

// Level 0 is the texture: at a texel's centre, its own density; between two,
// their mean; outside, the edge texel's.
TEST(DensityPyramid, LevelZeroIsTheTextureClampedAtItsEdges) {
    const texelgen::FuzzyTexture t = rampTexture();
    DensityPyramid p(t);
    auto centre = [&](uint32_t x, uint32_t y, uint32_t z) {
        return glm::dvec3((x + 0.5) / t.nx, (y + 0.5) / t.ny, (z + 0.5) / t.nz);
    };
    for (uint32_t z = 0; z < t.nz; ++z)
        for (uint32_t y = 0; y < t.ny; ++y)
            for (uint32_t x = 0; x < t.nx; ++x)
                ASSERT_EQ(p.sample(centre(x, y, z), 1.0, 1.0), double(t.densityAt(x, y, z)));
    EXPECT_DOUBLE_EQ(p.sample({2.0 / 8, 0.125, 0.5 / 6}, 1.0, 1.0), 0.5 * (1 + 2));
    EXPECT_EQ(p.sample({-1.0, 0.125, 0.5 / 6}, 1.0, 1.0), double(t.densityAt(0, 0, 0)));
    EXPECT_EQ(p.sample({2.0, 0.125, 0.5 / 6}, 1.0, 1.0), double(t.densityAt(7, 0, 0)));
}

// A coarser level holds the mean of the texels it covers, summed here from
// the texture directly: 2 × 2 across and 2 along, then everything at once.
TEST(DensityPyramid, CoarserLevelsAreBoxMeansOfTheTexels) {
    const texelgen::FuzzyTexture t = rampTexture();
    DensityPyramid p(t);
    EXPECT_EQ(p.levelsAcross(), 4u); // 8×4, 4×2, 2×1, 1×1
    EXPECT_EQ(p.levelsAlong(), 4u);  // 6, 3, 2, 1
    auto boxMean = [&](uint32_t x0, uint32_t y0, uint32_t z0, uint32_t w, uint32_t h, uint32_t d) {
        double sum = 0.0;
        for (uint32_t z = z0; z < z0 + d; ++z)
            for (uint32_t y = y0; y < y0 + h; ++y)
                for (uint32_t x = x0; x < x0 + w; ++x)
                    sum += t.densityAt(x, y, z);
        return sum / (w * h * d);
    };
    // Level (1, 1): cells 2 texels each way; the centre of cell (1, 0, 2).
    EXPECT_NEAR(p.sample({3.0 / 8, 1.0 / 4, 5.0 / 6}, 2.0, 2.0), boxMean(2, 0, 4, 2, 2, 2), 1e-6);
    // A footprint of 3 texels still reads level 1 (the largest no wider).
    EXPECT_NEAR(p.sample({3.0 / 8, 1.0 / 4, 5.0 / 6}, 3.0, 3.0), boxMean(2, 0, 4, 2, 2, 2), 1e-6);
    // Wider than the texture: its mean anywhere.
    const double all = boxMean(0, 0, 0, 8, 4, 6);
    EXPECT_NEAR(p.sample({0.1, 0.9, 0.3}, 100.0, 100.0), all, 1e-5);
    // An odd count halves into a short last cell, weighted by its texels:
    // z of 6 goes 3, 2, 1, and the coarsest is still the plain mean
    // (a mean of the means of 2, 2 and 2, then of 4 and 2, would not be).
    texelgen::FuzzyTexture odd = t;
    for (uint32_t z = 0; z < t.nz; ++z)
        odd.density[odd.index(0, 0, z)] = texelgen::floatToHalf(float(z * z));
    DensityPyramid oddPyramid(odd);
    EXPECT_NEAR(oddPyramid.sample({0.5 / 8, 0.5 / 4, 0.5}, 1.0, 100.0),
                (0 + 1 + 4 + 9 + 16 + 25) / 6.0, 1e-5);
    // Along only: z alternates 0, 3, so two along average to +1.5.
    EXPECT_NEAR(p.sample({0.5 / 8, 0.5 / 4, 1.0 / 6}, 1.0, 2.0), 1.5, 1e-6);
}

TEST(DensityPyramid, AnEmptyTextureReadsZero) {
    const texelgen::FuzzyTexture empty;
    DensityPyramid p(empty);
    EXPECT_EQ(p.levelsAcross(), 0u);
    EXPECT_EQ(p.sample({0.5, 0.5, 0.5}, 1.0, 1.0), 0.0);
}
