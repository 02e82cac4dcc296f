// The cloth drape of thesis ch. 4 (engine/scene/cloth_drape.h): against an
// analytic sphere and over the head.
#include "engine/scene/cloth_drape.h"
#include "engine/scene/gltf_mesh.h"

#include <chrono>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace vkh;

namespace {
DrapeSettings overSphere() {
    DrapeSettings d;
    d.centre = {0.0, 0.12, 0.0};
    d.size = {0.4, 0.4};
    d.nx = d.nz = 24;
    return d;
}
} // namespace

TEST(ClothDrape, SettlesOnASphereWithoutEnteringIt) {
    const double r = 0.1;
    SphereObstacle sphere({0, 0, 0}, r);
    const DrapeSettings d = overSphere();
    auto g = drapeCloth(d, sphere);
    ASSERT_TRUE(g) << g.error().message;
    EXPECT_TRUE(g->settled) << g->steps << " steps";
    size_t touching = 0;
    for (size_t p = 0; p < g->positions.size(); ++p) {
        const double gap = glm::length(g->positions[p]) - r; // analytic distance
        EXPECT_GE(gap, d.thickness - 1e-9) << p;
        if (g->touching[p]) {
            ++touching;
            EXPECT_NEAR(gap, d.thickness, 1e-9) << p; // rests on it
            EXPECT_NEAR(glm::length(g->normals[p] - glm::normalize(g->positions[p])), 0.0, 1e-9);
        }
    }
    // The grid's middle lands on the top; the sphere's cap under the grid is
    // covered (the grid is 2× its diameter wide, so its corners hang free).
    EXPECT_TRUE(g->touching[g->index(12, 12)]);
    EXPECT_GT(touching, g->positions.size() / 8);
    EXPECT_LT(touching, g->positions.size());
    // Energy falls to the threshold: the last step is below it, and well
    // below the largest it reached while falling.
    ASSERT_FALSE(g->energy.empty());
    EXPECT_LT(g->energy.back(), d.restEnergy);
    EXPECT_GT(*std::max_element(g->energy.begin(), g->energy.end()), 100.0 * d.restEnergy);
    // Structural springs keep their length within a few percent.
    for (uint32_t j = 0; j < g->nz; ++j)
        for (uint32_t i = 0; i + 1 < g->nx; ++i)
            EXPECT_NEAR(glm::length(g->positions[g->index(i + 1, j)] - g->positions[g->index(i, j)]),
                        g->restLength, 0.1 * g->restLength);
}

TEST(ClothDrape, ReproducibleToTheBit) {
    SphereObstacle sphere({0, 0, 0}, 0.1);
    auto a = drapeCloth(overSphere(), sphere), b = drapeCloth(overSphere(), sphere);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->positions, b->positions);
    EXPECT_EQ(a->touching, b->touching);
    EXPECT_EQ(a->steps, b->steps);
}

TEST(ClothDrape, A64By64DrapeOverTheHeadRestsOnItAndNeverEntersIt) {
    auto mesh = loadGltf(std::string(VKHAIR_SOURCE_DIR) + "/scenes/assets/head/head.glb");
    ASSERT_TRUE(mesh) << mesh.error().message;
    auto head = MeshDistance::build(mesh->primitives);
    ASSERT_TRUE(head) << head.error().message;
    DrapeSettings d;
    d.centre = {0.0, 0.92, 0.0};
    d.size = {0.3, 0.3};
    const auto t0 = std::chrono::steady_clock::now();
    auto g = drapeCloth(d, **head);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(g) << g.error().message;
    size_t touching = 0;
    double least = 1e9;
    for (size_t p = 0; p < g->positions.size(); ++p) {
        const SurfacePoint s = (*head)->closest(g->positions[p]);
        least = std::min(least, s.distance);
        if (g->touching[p]) {
            ++touching;
            // Placed `thickness` off its closest point; in the head's concave
            // parts another feature may then be closer (measured: up to 14%).
            EXPECT_GE(s.distance, 0.5 * d.thickness) << p;
            EXPECT_LE(s.distance, 1.05 * d.thickness) << p;
        }
    }
    std::printf("64x64 drape over the head: %u steps (%s), %.2f s, %zu of %zu particles touching, "
                "least distance %.6f\n",
                g->steps, g->settled ? "settled" : "step limit", secs, touching,
                g->positions.size(), least);
    EXPECT_TRUE(g->settled);
    // Never inside: every particle at least half the rest offset off the head.
    EXPECT_GE(least, 0.5 * d.thickness);
    EXPECT_GT(touching, g->positions.size() / 4); // it covers the crown
}

TEST(ClothDrape, BadSettingsAreRefusedByName) {
    SphereObstacle sphere({0, 0, 0}, 0.1);
    auto errorOf = [&](DrapeSettings d) {
        auto g = drapeCloth(d, sphere);
        return g ? std::string("(accepted)") : g.error().message;
    };
    DrapeSettings d = overSphere();
    d.nx = 0;
    EXPECT_NE(errorOf(d).find("grid"), std::string::npos);
    d = overSphere(), d.size = {0.0, 0.3};
    EXPECT_NE(errorOf(d).find("size"), std::string::npos);
    d = overSphere(), d.friction = 2.0;
    EXPECT_NE(errorOf(d).find("friction"), std::string::npos);
    d = overSphere(), d.maxSteps = 0;
    EXPECT_NE(errorOf(d).find("steps"), std::string::npos);
    d = overSphere(), d.centre.x = std::nan("");
    EXPECT_NE(errorOf(d).find("centre"), std::string::npos);
}
