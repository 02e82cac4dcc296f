// Levels of detail (engine/geometry/mesh_lod.h) against the surface they simplify: a
// unit sphere, whose distance from any point is known exactly.
#include "engine/geometry/mesh_lod.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>
#include <set>

using namespace vkh;

namespace {
struct Sphere {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
};

// A welded UV sphere of radius 1 (one vertex per pole, no seam).
Sphere unitSphere(int rings, int segs) {
    Sphere s;
    s.positions.push_back({0, 1, 0});
    for (int i = 1; i < rings; ++i)
        for (int j = 0; j < segs; ++j) {
            float th = 3.14159265f * float(i) / float(rings),
                  ph = 6.2831853f * float(j) / float(segs);
            s.positions.push_back(
                {std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)});
        }
    s.positions.push_back({0, -1, 0});
    auto at = [&](int i, int j) { return uint32_t(1 + (i - 1) * segs + (j % segs)); };
    const uint32_t south = uint32_t(s.positions.size() - 1);
    for (int j = 0; j < segs; ++j) {
        s.indices.insert(s.indices.end(), {0u, at(1, j + 1), at(1, j)});
        s.indices.insert(s.indices.end(), {south, at(rings - 1, j), at(rings - 1, j + 1)});
    }
    for (int i = 1; i + 1 < rings; ++i)
        for (int j = 0; j < segs; ++j) {
            uint32_t a = at(i, j), b = at(i + 1, j), c = at(i, j + 1), d = at(i + 1, j + 1);
            s.indices.insert(s.indices.end(), {a, c, b, c, d, b});
        }
    return s;
}

std::multiset<std::array<uint32_t, 3>> triangleSet(const uint32_t* idx, size_t count) {
    std::multiset<std::array<uint32_t, 3>> set;
    for (size_t t = 0; t + 2 < count; t += 3) {
        // Same triangle, same winding, whichever corner comes first.
        std::array<uint32_t, 3> tri{idx[t], idx[t + 1], idx[t + 2]};
        while (tri[0] != std::min({tri[0], tri[1], tri[2]}))
            std::rotate(tri.begin(), tri.begin() + 1, tri.end());
        set.insert(tri);
    }
    return set;
}
} // namespace

TEST(MeshLod, LevelZeroIsTheWholeMeshAndLevelsShrinkWithinTheirError) {
    Sphere s = unitSphere(64, 128);
    MeshLodChain lods = buildMeshLods(s.positions, s.indices);
    ASSERT_GE(lods.levels.size(), 4u);
    EXPECT_NEAR(lods.radius, 1.0f, 1e-4f);
    EXPECT_LT(glm::length(lods.center), 1e-4f);
    // Level 0: every triangle, reordered only.
    const MeshLodLevel& l0 = lods.levels[0];
    ASSERT_EQ(l0.indexCount, s.indices.size());
    EXPECT_EQ(l0.error, 0.0f);
    EXPECT_EQ(triangleSet(&lods.indices[l0.firstIndex], l0.indexCount),
              triangleSet(s.indices.data(), s.indices.size()));
    // The full mesh's own depth below the sphere: the flat triangles' sag.
    float baseSag = 0.0f;
    for (size_t t = 0; t < s.indices.size(); t += 3) {
        glm::vec3 c = (s.positions[s.indices[t]] + s.positions[s.indices[t + 1]] +
                       s.positions[s.indices[t + 2]]) /
                      3.0f;
        baseSag = std::max(baseSag, 1.0f - glm::length(c));
    }
    for (size_t l = 1; l < lods.levels.size(); ++l) {
        const MeshLodLevel &lv = lods.levels[l], &prev = lods.levels[l - 1];
        SCOPED_TRACE(l);
        EXPECT_LE(lv.indexCount, prev.indexCount * 4 / 5);
        EXPECT_EQ(lv.indexCount % 3, 0u);
        EXPECT_GE(lv.error, prev.error);
        EXPECT_GT(lv.error, 0.0f);
        ASSERT_LE(size_t(lv.firstIndex) + lv.indexCount, lods.indices.size());
        // Measured independently: how far each simplified triangle's centre
        // sinks below the sphere (beyond the full mesh's own sag). The
        // reported error bounds it.
        float sag = 0.0f;
        for (uint32_t t = lv.firstIndex; t < lv.firstIndex + lv.indexCount; t += 3) {
            ASSERT_LT(lods.indices[t], s.positions.size());
            glm::vec3 c = (s.positions[lods.indices[t]] + s.positions[lods.indices[t + 1]] +
                           s.positions[lods.indices[t + 2]]) /
                          3.0f;
            sag = std::max(sag, 1.0f - glm::length(c));
        }
        EXPECT_LE(sag, lv.error + baseSag) << "reported error " << lv.error;
        // And the error is not wildly pessimistic either.
        EXPECT_GE(sag, 0.25f * lv.error);
    }
}

TEST(MeshLod, SelectionKeepsTheErrorUnderTheGivenPixels) {
    Sphere s = unitSphere(64, 128);
    MeshLodChain lods = buildMeshLods(s.positions, s.indices);
    ASSERT_GE(lods.levels.size(), 3u);
    Camera cam;
    cam.target = glm::vec3(0.0f);
    cam.fovYDegrees = 40.0f;
    const uint32_t height = 256;
    for (float distance : {1.5f, 3.0f, 10.0f, 100.0f}) {
        cam.eye = glm::vec3(0.0f, 0.0f, distance);
        float worldPerPixel =
            2.0f * (distance - 1.0f) * std::tan(glm::radians(20.0f)) / float(height);
        EXPECT_EQ(selectMeshLod(lods, cam, height, 0.0f), 0u);
        for (float px : {0.5f, 1.0f, 4.0f}) {
            size_t l = selectMeshLod(lods, cam, height, px);
            SCOPED_TRACE(distance);
            SCOPED_TRACE(px);
            EXPECT_LE(lods.levels[l].error, px * worldPerPixel * 1.0001f);
            if (l + 1 < lods.levels.size()) {
                EXPECT_GT(lods.levels[l + 1].error, px * worldPerPixel * 0.9999f);
            }
        }
    }
    // Far enough away, the coarsest level.
    cam.eye = glm::vec3(0.0f, 0.0f, 1000.0f);
    EXPECT_EQ(selectMeshLod(lods, cam, height, 1.0f), lods.levels.size() - 1);
}
