#include "engine/cluster_growth.h"
#include "engine/gltf_mesh.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace vkh;

namespace {
std::string headPath() {
    return std::string(VKHAIR_SOURCE_DIR) + "/scenes/assets/head/head.glb";
}

// Distance from p to triangle (a, b, c).
double pointTriangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
    double d = glm::dot(p - a, n);
    glm::dvec3 q = p - d * n;
    auto inside = [&](glm::dvec3 x, glm::dvec3 y) {
        return glm::dot(glm::cross(y - x, q - x), n) >= -1e-9;
    };
    if (inside(a, b) && inside(b, c) && inside(c, a))
        return std::fabs(d);
    auto seg = [&](glm::dvec3 x, glm::dvec3 y) {
        double t = glm::clamp(glm::dot(p - x, y - x) / glm::dot(y - x, y - x), 0.0, 1.0);
        return glm::length(p - (x + t * (y - x)));
    };
    return std::min({seg(a, b), seg(b, c), seg(c, a)});
}
} // namespace

TEST(Gltf, LoadsTheHeadWithItsScalp) {
    auto m = loadGltf(headPath());
    ASSERT_TRUE(m) << m.error().message;
    const MeshPrimitive* scalp = m->find("scalp");
    const MeshPrimitive* skin = m->find("skin");
    ASSERT_NE(scalp, nullptr);
    ASSERT_NE(skin, nullptr);
    // Figures from the asset's README.
    EXPECT_EQ(scalp->triangles(), 1992u);
    EXPECT_EQ(skin->triangles(), 50928u);
    glm::vec3 lo = m->boundsMin(), hi = m->boundsMax();
    EXPECT_NEAR(lo.x, -0.187f, 0.002f);
    EXPECT_NEAR(hi.y, 0.848f, 0.002f);
    EXPECT_NEAR(hi.z, 0.168f, 0.002f);
    EXPECT_EQ(scalp->normals.size(), scalp->positions.size());
    EXPECT_NEAR(scalp->baseColor.r, 0.55f, 0.01f);
}

TEST(Gltf, BadFilesGiveClearErrors) {
    auto missing = loadGltf("/nonexistent/head.glb");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("no such file"), std::string::npos);
    std::string junk = std::string(VKHAIR_SOURCE_DIR) + "/tests/data/bad_syntax.json";
    auto bad = loadGltf(junk);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("not a readable glTF"), std::string::npos);
}

TEST(ClusterGrowth, RootsOnTheScalpAlongNormalsReproducibly) {
    auto m = loadGltf(headPath());
    ASSERT_TRUE(m);
    const MeshPrimitive* scalp = m->find("scalp");
    GrowRule rule;
    rule.count = 12;
    rule.seed = 3;
    rule.length = 0.3;
    rule.gravity = 0.8;
    auto a = growClusters(rule, scalp);
    auto b = growClusters(rule, scalp);
    ASSERT_EQ(a.size(), 12u);
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].shape.trajectory, b[i].shape.trajectory);
        glm::dvec3 root = a[i].shape.trajectory[0];
        double best = 1e9;
        for (size_t t = 0; t + 2 < scalp->indices.size(); t += 3)
            best =
                std::min(best, pointTriangle(root, glm::dvec3(scalp->positions[scalp->indices[t]]),
                                             glm::dvec3(scalp->positions[scalp->indices[t + 1]]),
                                             glm::dvec3(scalp->positions[scalp->indices[t + 2]])));
        EXPECT_LT(best, 1e-5) << i; // on the scalp surface
        // The tips hang below the roots (gravity) and the length is about right.
        EXPECT_LT(a[i].shape.trajectory.back().y, root.y);
        double len = 0.0;
        for (size_t k = 1; k < a[i].shape.trajectory.size(); ++k)
            len += glm::length(a[i].shape.trajectory[k] - a[i].shape.trajectory[k - 1]);
        EXPECT_NEAR(len, 0.3, 0.05);
    }
    // Spread: best-candidate roots keep apart.
    double closest = 1e9;
    for (size_t i = 0; i < a.size(); ++i)
        for (size_t j = i + 1; j < a.size(); ++j)
            closest =
                std::min(closest, glm::length(a[i].shape.trajectory[0] - a[j].shape.trajectory[0]));
    EXPECT_GT(closest, 0.02);
    rule.seed = 4;
    EXPECT_NE(growClusters(rule, scalp)[0].shape.trajectory, a[0].shape.trajectory);
}

TEST(ClusterGrowth, FromASphereLeaveAlongTheNormal) {
    GrowRule rule;
    rule.sphereCenter = {0, 1, 0};
    rule.sphereRadius = 0.5f;
    rule.count = 20;
    rule.gravity = 0.0;
    for (const auto& c : growClusters(rule, nullptr)) {
        glm::dvec3 root = c.shape.trajectory[0];
        EXPECT_NEAR(glm::length(root - glm::dvec3(0, 1, 0)), 0.5, 1e-9);
        glm::dvec3 out = glm::normalize(c.shape.trajectory[1] - root);
        EXPECT_GT(glm::dot(out, glm::normalize(root - glm::dvec3(0, 1, 0))), 0.99);
    }
}
