// RGBA images (engine/frame/rgba_image.h): the antialiasing box filter.
#include "engine/frame/rgba_image.h"

#include <gtest/gtest.h>

using namespace vkh;

TEST(BoxDownsample, AveragesEachBlock) {
    RgbaImage img(4, 2);
    for (uint32_t y = 0; y < 2; ++y)
        for (uint32_t x = 0; x < 4; ++x)
            img.at(x, y) = glm::vec4(float(x + 4 * y), 1.0f, 0.0f, x < 2 ? 1.0f : 0.0f);
    RgbaImage half = boxDownsample(img, 2);
    ASSERT_EQ(half.width, 2u);
    ASSERT_EQ(half.height, 1u);
    EXPECT_FLOAT_EQ(half.at(0, 0).r, (0 + 1 + 4 + 5) / 4.0f);
    EXPECT_FLOAT_EQ(half.at(1, 0).r, (2 + 3 + 6 + 7) / 4.0f);
    EXPECT_FLOAT_EQ(half.at(0, 0).a, 1.0f);
    EXPECT_FLOAT_EQ(half.at(1, 0).a, 0.0f);
}
