// The fuzzy-texture atlas's plan (engine/hair/hair_textures.h): columns within
// the device's largest 3D image, no two textures overlapping. No device.
#include "engine/hair/hair_textures.h"

#include <gtest/gtest.h>

using namespace vkh;

TEST(VolumeAtlas, TexturesFillColumnsWithinTheLargestImageAndNeverOverlap) {
    // Textures 8 and 16 cells across, 30…100 tall, in an image of at most 256
    // texels a side: each column fills in height before the next begins; every
    // texture lies inside the atlas within its texel of zeros, apart from the rest.
    std::vector<texelgen::FuzzyTexture> ts(12);
    for (size_t i = 0; i < ts.size(); ++i)
        ts[i].nx = i % 2 ? 8 : 16, ts[i].ny = 16, ts[i].nz = 30 + uint32_t(i) * 7;
    std::vector<const texelgen::FuzzyTexture*> ptr;
    for (const auto& t : ts)
        ptr.push_back(&t);
    auto l = planVolumeAtlas(ptr, 256, 1ull << 30);
    ASSERT_TRUE(l) << l.error().message;
    EXPECT_LE(l->nz, 256u);
    EXPECT_EQ(l->nx % 18u, 0u); // columns of the widest texture and its zeros
    EXPECT_GT(l->nx, 18u);      // more than one
    for (size_t i = 0; i < ts.size(); ++i) {
        const glm::uvec3 o = l->origins[i];
        EXPECT_GE(o.x, 1u);
        EXPECT_GE(o.z, 1u);
        EXPECT_LE(o.x + ts[i].nx + 1, l->nx);
        EXPECT_LE(o.z + ts[i].nz + 1, l->nz);
        for (size_t j = 0; j < i; ++j) {
            const glm::uvec3 p = l->origins[j];
            const bool apart = o.x >= p.x + ts[j].nx + 2 || p.x >= o.x + ts[i].nx + 2 ||
                               o.z >= p.z + ts[j].nz + 2 || p.z >= o.z + ts[i].nz + 2;
            EXPECT_TRUE(apart) << i << " and " << j;
        }
    }
    // Too tall for the image, too many columns, too many bytes: errors that say so.
    auto tall = planVolumeAtlas(ptr, 64, 1ull << 30);
    ASSERT_FALSE(tall);
    EXPECT_NE(tall.error().message.find("largest 3D image (64 texels)"), std::string::npos);
    auto wide = planVolumeAtlas(ptr, 110, 1ull << 30);
    ASSERT_FALSE(wide);
    EXPECT_NE(wide.error().message.find("columns"), std::string::npos) << wide.error().message;
    auto heavy = planVolumeAtlas(ptr, 256, 1u << 16);
    ASSERT_FALSE(heavy);
    EXPECT_NE(heavy.error().message.find("MiB"), std::string::npos);
}
