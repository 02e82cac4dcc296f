// The fuzzy-texture atlas (engine/hair/hair_textures.h): its plan, columns
// within the device's largest 3D image, no two textures overlapping, and its
// packing, each texel where the plan puts it. No device.
#include "common/rng.h"
#include "engine/hair/hair_textures.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/packing.hpp>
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

TEST(VolumeAtlas, PackingPutsEachTexelAtItsOriginAndZerosEverywhereElse) {
    // Textures of unlike sizes in several columns (an image of at most 30
    // texels a side), with random texels; each atlas texel checked against
    // the texel it should hold, decoded here from the snorm8 and half rules
    // rather than by the packing's table.
    vkh::Pcg32 rng(11, 1);
    std::vector<texelgen::FuzzyTexture> ts(5);
    const uint32_t sizes[5][3] = {{4, 3, 4}, {3, 6, 9}, {2, 2, 11}, {4, 5, 3}, {3, 6, 7}};
    for (size_t i = 0; i < ts.size(); ++i) {
        texelgen::FuzzyTexture& t = ts[i];
        t.nx = sizes[i][0], t.ny = sizes[i][1], t.nz = sizes[i][2];
        t.density.resize(t.cells());
        t.tangent.resize(t.cells());
        for (size_t c = 0; c < t.cells(); ++c) {
            t.density[c] = uint16_t(1 + rng.below(0x7bff)); // a finite positive half
            for (int k = 0; k < 4; ++k)
                t.tangent[c][size_t(k)] = int8_t(int(rng.below(256)) - 128);
        }
    }
    std::vector<const texelgen::FuzzyTexture*> ptr;
    for (const auto& t : ts)
        ptr.push_back(&t);
    auto l = planVolumeAtlas(ptr, 30, 1ull << 30);
    ASSERT_TRUE(l) << l.error().message;
    ASSERT_GT(l->nx, l->columnWidth); // more than one column
    const size_t texels = size_t(l->nx) * l->ny * l->nz;
    ASSERT_EQ(uint64_t(texels) * 8, l->bytes());
    std::vector<uint16_t> out(texels * 4, 0xdead); // a value packing never writes
    packVolumeAtlas(ptr, *l, out.data());
    std::vector<int> owner(texels, -1);
    for (size_t i = 0; i < ts.size(); ++i) {
        const texelgen::FuzzyTexture& t = ts[i];
        const glm::uvec3 o = l->origins[i];
        for (uint32_t z = 0; z < t.nz; ++z)
            for (uint32_t y = 0; y < t.ny; ++y)
                for (uint32_t x = 0; x < t.nx; ++x) {
                    const size_t at = (size_t(o.z + z) * l->ny + o.y + y) * l->nx + o.x + x;
                    const size_t src = (size_t(z) * t.ny + y) * t.nx + x;
                    owner[at] = int(i);
                    const float w = std::max(0.0f, float(t.tangent[src][3]) / 127.0f);
                    for (int k = 0; k < 3; ++k) {
                        const float c = std::max(-1.0f, float(t.tangent[src][size_t(k)]) / 127.0f);
                        ASSERT_NEAR(glm::unpackHalf1x16(out[at * 4 + size_t(k)]), w * c,
                                    1e-3f * std::abs(w * c) + 1e-7f)
                            << "texture " << i << " texel " << x << "," << y << "," << z;
                    }
                    ASSERT_EQ(out[at * 4 + 3], t.density[src]);
                }
    }
    for (size_t at = 0; at < texels; ++at) {
        if (owner[at] >= 0)
            continue;
        for (int k = 0; k < 4; ++k)
            ASSERT_EQ(out[at * 4 + size_t(k)], 0u) << "atlas texel " << at;
    }
}
