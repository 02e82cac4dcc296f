// The sub-pixel sample grid of progressive refinement
// (engine/frame/render_settings.h, subPixelSample): no device.
#include "engine/frame/render_settings.h"

#include <cmath>
#include <glm/vec2.hpp>
#include <gtest/gtest.h>
#include <set>
#include <utility>

using namespace vkh;

TEST(SubPixel, EveryCellOnceAndEachPrefixSpreadOverThePixel) {
    for (uint32_t n = 1; n <= 4; ++n) {
        std::set<std::pair<int, int>> cells;
        glm::dvec2 mean(0.0);
        for (uint32_t k = 0; k < n * n; ++k) {
            const SubPixel s = subPixelSample(n, k);
            EXPECT_EQ(s.grid, n);
            const double x = (double(s.offset.x) + 0.5) * n - 0.5,
                         y = (double(s.offset.y) + 0.5) * n - 0.5;
            // On the cell centres of the n × n grid.
            EXPECT_NEAR(x, std::round(x), 1e-5) << n << " " << k;
            EXPECT_NEAR(y, std::round(y), 1e-5) << n << " " << k;
            cells.insert({int(std::lround(x)), int(std::lround(y))});
            mean += glm::dvec2(s.offset);
        }
        EXPECT_EQ(cells.size(), size_t(n) * n) << n;
        EXPECT_NEAR(mean.x, 0.0, 1e-5) << n;
        EXPECT_NEAR(mean.y, 0.0, 1e-5) << n;
    }
    // 4 × 4: the first four samples lie one in each quadrant of the pixel.
    std::set<std::pair<bool, bool>> quadrants;
    for (uint32_t k = 0; k < 4; ++k) {
        const SubPixel s = subPixelSample(4, k);
        quadrants.insert({s.offset.x > 0.0f, s.offset.y > 0.0f});
    }
    EXPECT_EQ(quadrants.size(), 4u);
    EXPECT_EQ(subPixelSample(1, 0).offset, glm::vec2(0.0f));
}
