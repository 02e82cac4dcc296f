#include "engine/geometry/generalized_cylinder.h"
#include "engine/light/shadow_volume.h"
#include "shared/strand_points.h"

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
// An n³ texture with density 1 in columns x0 ≤ x < x1, y0 ≤ y < y1 (every
// z), 0 elsewhere.
texelgen::FuzzyTexture hairIn(uint32_t n, uint32_t x0, uint32_t x1, uint32_t y0, uint32_t y1) {
    texelgen::FuzzyTexture t = uniformTexture(n, 0.0f);
    for (uint32_t z = 0; z < n; ++z)
        for (uint32_t y = y0; y < y1; ++y)
            for (uint32_t x = x0; x < x1; ++x)
                t.density[t.index(x, y, z)] = texelgen::floatToHalf(1.0f);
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
    ShadowVolume v =
        buildShadowVolume({lock(0.06)}, {0}, {1}, tex, {Shading{}}, {&ball}, {side}, {});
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

// Explicit strands: a horizontal sheet of parallel strands (y = 0.2, running
// along x, spaced d apart in z, width w) lit from straight above covers
// c = w / d of the light's view, so below it exp(−c) of the light arrives
// (the grid's σ = Σ width·length / voxel volume), above it all of it. An
// independent check: the sheet's σ integrated through it is its coverage.
TEST(ShadowVolume, AStrandSheetLetsThroughExpOfMinusItsCoverage) {
    const double d = 0.004, w = 0.0008; // c = 0.2
    std::vector<glm::uvec4> pts;
    auto point = [](glm::vec3 p, float width, bool last) {
        return gpu::packStrandPoint(p, width, 0, last);
    };
    // The sheet, and a faint one below (c = 0.0005) where the light is read:
    // the grid lights only voxels that hold hair or touch a mesh.
    for (float y : {0.2f, 0.1f})
        for (int k = 0; k <= 100; ++k) {
            const float z = float(-0.2 + k * d);
            for (int i = 0; i <= 20; ++i)
                pts.push_back(point({float(-0.2 + 0.02 * i), y, z},
                                    float(y > 0.15f ? w : 0.0025 * w), i == 20));
        }
    Light top;
    top.vector = {0, 1, 0};
    ShadowOptions o;
    o.resolution = 64;
    // The grid must reach below the sheet to show its shadow.
    o.receiversMin = {-0.2, 0.0, -0.2};
    o.receiversMax = {0.2, 0.4, 0.2};
    ShadowVolume v = buildShadowVolume({}, {}, {}, {}, {}, {}, {top}, o, pts);
    ASSERT_FALSE(v.empty());
    auto lightAt = [&](double y) { return double(v.lightAt({0.01, y, 0.01}).x); };
    EXPECT_NEAR(lightAt(0.1), std::exp(-w / d), 0.01);
    EXPECT_GT(lightAt(0.2), lightAt(0.1)); // within the sheet: part of it
    EXPECT_NEAR(lightAt(0.3), 1.0, 1e-6);
    // No strands, no grid; the same sheet with the end bits of every point
    // set (single points, no segments) casts nothing.
    EXPECT_TRUE(buildShadowVolume({}, {}, {}, {}, {}, {}, {top}, o, {}).empty());
    for (auto& p : pts)
        p.w |= VKH_STRAND_END_BIT;
    ShadowVolume dots = buildShadowVolume({}, {}, {}, {}, {}, {}, {top}, o, pts);
    EXPECT_NEAR(double(dots.lightAt({0.01, 0.1, 0.01}).x), 1.0, 1e-6);
}

// A lock whose texture holds all its hair on one side (texture x < ½, the
// side towards −normal: eq. 5.9 puts s = 1 at +normal) splats it there, not
// spread over the cross-section at the texture's mean; the total stays the
// hair volume the strand export gives such a lock.
TEST(ShadowVolume, ALockSplatsItsTexturesDensityWhereTheTextureHoldsIt) {
    const texelgen::FuzzyTexture half = hairIn(16, 0, 8, 0, 16);
    const SceneCluster c = lock(0.05);
    ShadowOptions o;
    o.resolution = 96;
    Light top;
    top.vector = {0, 1, 0};
    ShadowVolume v = buildShadowVolume({c}, {0}, {1}, {half}, {Shading{}}, {}, {top}, o);
    ASSERT_FALSE(v.empty());
    const Frame f = GeneralizedCylinder(c.shape).frameAt(0.5);
    const double hairSide = v.sigmaAt(f.origin - 0.6 * 0.05 * f.normal);
    const double bareSide = v.sigmaAt(f.origin + 0.6 * 0.05 * f.normal);
    // σ on the hair's side: twice the mean's (ρ = 1 where the mean is ½).
    const double meanSigma = clusterSigma(c, 0.05, 0.5, 16);
    EXPECT_NEAR(hairSide, 2.0 * meanSigma, 0.1 * meanSigma);
    EXPECT_LT(bareSide, 0.05 * meanSigma);
    const double total = v.hairVolume();
    EXPECT_NEAR(total, clusterHairVolume(c, fadedTextureDensity(half), 16), 0.02 * total);
}

// A lock's tip fade (HairAttributes::tipFade) thins the hair it splats: a
// uniform lock fading out over the last 0.15 of its length holds
// 1 − 0.15/2 of the hair the same lock holds with no tip fade (a fitted
// scene's), as the smoothstep's mean is ½; each is what clusterHairVolume
// gives.
TEST(ShadowVolume, ATipFadeThinsTheHairALockSplats) {
    const texelgen::FuzzyTexture full = hairIn(16, 0, 16, 0, 16);
    ShadowOptions o;
    o.resolution = 96;
    Light top;
    top.vector = {0, 1, 0};
    double total[2] = {0.0, 0.0};
    for (int i = 0; i < 2; ++i) {
        SceneCluster c = lock(0.05);
        c.attributes.tiling = HairAttributes::Tiling::kOnce;
        if (i == 1)
            c.attributes.tipFade = 0.0;
        ShadowVolume v = buildShadowVolume({c}, {0}, {1}, {full}, {Shading{}}, {}, {top}, o);
        ASSERT_FALSE(v.empty());
        total[i] = v.hairVolume();
        EXPECT_NEAR(total[i], clusterHairVolume(c, fadedTextureDensity(full), 16), 0.02 * total[i]);
    }
    EXPECT_NEAR(total[0] / total[1], 1.0 - 0.5 * kDefaultTipFade, 0.01);
}

// A texture whose hair keeps off its sides (all of it inside Chebyshev
// radius ½, where the edge fade is 1) splats as much hair as
// clusterHairVolume gives with the texture's faded density, and more than
// the mean density times the edge fade's mean gives (what the strand export
// used, which left fig7_9's strands 8.5% short of the hybrid's hair).
TEST(ShadowVolume, AClustersHairFollowsWhereItsTextureHoldsItUnderTheEdgeFade) {
    const texelgen::FuzzyTexture core = hairIn(16, 4, 12, 4, 12);
    const double mean = meanTextureDensity(core), faded = fadedTextureDensity(core);
    EXPECT_NEAR(faded, mean, 1e-9); // nothing under the fade
    const texelgen::FuzzyTexture even = uniformTexture(16, 0.25f);
    EXPECT_NEAR(meanTextureDensity(even), mean, 1e-9); // the same mean
    EXPECT_LT(fadedTextureDensity(even), 0.9 * faded); // part of it faded
    const SceneCluster c = lock(0.05);
    ShadowOptions o;
    o.resolution = 96;
    Light top;
    top.vector = {0, 1, 0};
    for (const texelgen::FuzzyTexture* t : {&core, &even}) {
        ShadowVolume v = buildShadowVolume({c}, {0}, {1}, {*t}, {Shading{}}, {}, {top}, o);
        const double total = v.hairVolume();
        EXPECT_NEAR(total, clusterHairVolume(c, fadedTextureDensity(*t), 16), 0.02 * total);
    }
}

// A lock only a few voxels wide is splatted in 2-4 rings; each carries the
// edge fade's mean over its annulus, so the total is still the hair
// clusterHairVolume gives. With the fade taken at each ring's own radius, the
// outer ring (5/9 of the area at 3 rings; all of it at 1) kept almost all
// of an annulus that mostly fades out: this lock splatted 12% too much hair,
// fig7_9's clusters 4%, and its hybrid shadowed darker than its strands.
TEST(ShadowVolume, AThinLocksEdgeFadeHoldsAsMuchHairAsItsVolume) {
    const texelgen::FuzzyTexture even = uniformTexture(16, 0.25f);
    const SceneCluster c = lock(0.01);
    Light top;
    top.vector = {0, 1, 0};
    for (uint32_t res : {24u, 32u, 48u, 64u}) {
        ShadowOptions o;
        o.resolution = res;
        ShadowVolume v = buildShadowVolume({c}, {0}, {1}, {even}, {Shading{}}, {}, {top}, o);
        ASSERT_FALSE(v.empty());
        const double total = v.hairVolume();
        const double want = clusterHairVolume(c, fadedTextureDensity(even), 16);
        EXPECT_NEAR(total, want, 0.02 * want) << "resolution " << res << ", voxel " << v.voxel;
    }
}
