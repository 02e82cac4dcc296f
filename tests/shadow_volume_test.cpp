#include "engine/scene/shadow_volume.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace vkh;

namespace {
texelgen::FuzzyTexture uniformTexture(uint32_t n, float density) {
    texelgen::FuzzyTexture t;
    t.nx = t.ny = t.nz = n;
    t.density.assign(t.cells(), texelgen::floatToHalf(density));
    t.tangent.assign(t.cells(), {0, 0, 127, 127});
    return t;
}
// A straight vertical lock of radius r from y = 0.5 down to y = 0.
SceneCluster lock(double r) {
    SceneCluster c;
    c.shape.trajectory = {{0, 0.5, 0}, {0, 0.25, 0}, {0, 0, 0}};
    c.shape.rootRadius = c.shape.tipRadius = r;
    return c;
}
} // namespace

// Lit from straight above, the transmittance down the lock's axis falls as
// Beer–Lambert says for σ = densityScale · ρ · nx / 2r (the append pass's
// optical depth per texture cell): the optical depth grows by σ·Δz.
TEST(ShadowVolume, TransmittanceDownAUniformLockFollowsBeerLambert) {
    std::vector<texelgen::FuzzyTexture> tex{uniformTexture(8, 0.5f)};
    Shading sh;
    sh.densityScale = 1.0f;
    Light top;
    top.vector = {0, 1, 0};
    ShadowOptions o;
    o.resolution = 64;
    ShadowVolume v = buildShadowVolume({lock(0.05)}, {0}, {1}, tex, {sh}, {}, {top}, o);
    ASSERT_FALSE(v.empty());
    const double sigma = 1.0 * 0.5 * 8 / (2 * 0.05); // 40 per unit length
    // Optical depth at the voxel holding (0, y, 0), and that voxel centre's y.
    auto tauAt = [&](double y, double* centre = nullptr) {
        glm::dvec3 g = (glm::dvec3(0, y, 0) - v.origin) / v.voxel;
        if (centre)
            *centre = v.origin.y + (std::floor(g.y) + 0.5) * v.voxel;
        glm::vec4 t = v.at(uint32_t(g.x), uint32_t(g.y), uint32_t(g.z));
        return -std::log(double(t.x));
    };
    // Away from the cap (blurred over a voxel or two), slope within 5%.
    for (double y : {0.42, 0.40, 0.38}) {
        double y0, y1;
        double t0 = tauAt(y, &y0), t1 = tauAt(y - 0.04, &y1);
        EXPECT_NEAR((t1 - t0) / (y0 - y1), sigma, 0.05 * sigma) << y;
    }
    // And the depth itself within two voxels' worth of the cap's blur.
    EXPECT_NEAR(tauAt(0.45), sigma * 0.05, sigma * 2 * v.voxel);
    // Above the lock: nothing in the way.
    glm::dvec3 g = (glm::dvec3(0, 0.51, 0) - v.origin) / v.voxel;
    EXPECT_GT(v.at(uint32_t(g.x), uint32_t(g.y), uint32_t(g.z)).x, 0.9f);
}

TEST(ShadowVolume, InsideALockIsDarkerThanItsSurfaceAndMeshesBlockLight) {
    std::vector<texelgen::FuzzyTexture> tex{uniformTexture(8, 0.5f)};
    Light side;
    side.vector = {1, 0, 0};
    // A sphere beside the lock, between it and the light.
    SphereObstacle ball(glm::dvec3(0.12, 0.25, 0), 0.05);
    ShadowVolume v = buildShadowVolume({lock(0.06)}, {0}, {1}, tex, {Shading{}}, {&ball}, {side}, {});
    auto at = [&](glm::dvec3 p) {
        glm::dvec3 g = (p - v.origin) / v.voxel;
        return v.at(uint32_t(g.x), uint32_t(g.y), uint32_t(g.z));
    };
    EXPECT_LT(at({0, 0.25, 0}).z, 0.8f * at({0, 0.25, 0.058}).z); // ambient: axis vs surface
    // Behind the sphere (seen from the light) the lock is dark through hair
    // and mesh (x), but not through hair alone (w) at its lit edge.
    EXPECT_LT(at({0.055, 0.25, 0}).x, 0.01f);
    EXPECT_GT(at({0.055, 0.25, 0}).w, 0.3f);
    // Off the sphere's shadow the lit edge is bright.
    EXPECT_GT(at({0.055, 0.4, 0}).x, 0.3f);
}
