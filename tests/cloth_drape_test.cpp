// The cloth drape of thesis ch. 4 (engine/grooming/cloth_drape.h): against an
// analytic sphere and over the head.
#include "engine/geometry/gltf_mesh.h"
#include "engine/grooming/cloth_drape.h"
#include "engine/grooming/drape_shell.h"
#include "engine/light/shadow_volume.h"
#include "engine/scene/scene_setup.h"

#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <set>

using namespace vkh;

namespace {
DrapeSettings overSphere() {
    DrapeSettings d;
    d.centre = {0.0, 0.12, 0.0};
    d.size = {0.4, 0.4};
    d.nx = d.nz = 24;
    d.snap = 0.0; // the simulation alone (snapping moves particles onto the surface)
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
            EXPECT_NEAR(
                glm::length(g->positions[g->index(i + 1, j)] - g->positions[g->index(i, j)]),
                g->restLength, 0.1 * g->restLength);
}

// Snapping lays the particles of folds that end near the surface onto it.
TEST(ClothDrape, SnappingLaysNearParticlesOntoTheSurface) {
    const double r = 0.1;
    SphereObstacle sphere({0, 0, 0}, r);
    DrapeSettings d = overSphere();
    auto plain = drapeCloth(d, sphere);
    d.snap = 1.5;
    auto snapped = drapeCloth(d, sphere);
    ASSERT_TRUE(plain && snapped);
    size_t before = 0, after = 0;
    for (size_t p = 0; p < plain->positions.size(); ++p) {
        before += plain->touching[p];
        after += snapped->touching[p];
        if (snapped->touching[p] && !plain->touching[p]) {
            // Within 1.5 spacings of the sphere before, on it now.
            EXPECT_LT(glm::length(plain->positions[p]) - r, 1.5 * plain->restLength + d.thickness);
            EXPECT_NEAR(glm::length(snapped->positions[p]) - r, d.thickness, 1e-9);
        }
    }
    EXPECT_GT(after, before);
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
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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

// The shell volume over a settled grid: cells kept only where they rest,
// texture coordinates continuous from cell to cell, shells at their height,
// each fin edge once.
TEST(DrapeShell, ContinuousTextureCoordinatesOverRestingCells) {
    const double r = 0.1;
    SphereObstacle sphere({0, 0, 0}, r);
    auto g = drapeCloth(overSphere(), sphere);
    ASSERT_TRUE(g);
    ShellSettings s;
    s.height = 0.02, s.layers = 4, s.tileCells = 5.0;
    const ShellTexture tex{1, 0, 32, 32};
    ShellGeometry shell = buildShell(*g, s, tex);
    size_t restingCells = 0;
    for (uint32_t j = 0; j + 1 < g->nz; ++j)
        for (uint32_t i = 0; i + 1 < g->nx; ++i)
            restingCells += g->touching[g->index(i, j)] && g->touching[g->index(i + 1, j)] &&
                            g->touching[g->index(i, j + 1)] && g->touching[g->index(i + 1, j + 1)];
    EXPECT_EQ(shell.cells, restingCells);
    ASSERT_GT(shell.cells, 20u);
    EXPECT_EQ(shell.shellQuads, shell.cells * s.layers);
    EXPECT_EQ(shell.vertices.size(), size_t(shell.shellQuads + shell.finQuads) * 6);
    // Every vertex's (s, t) is its grid point's (i, j) / tile, whichever cell
    // it belongs to: the mapping is continuous across cells. Its position
    // lies on the segment from that grid point up its height.
    size_t checked = 0;
    for (const gpu::SliceVertex& v : shell.vertices) {
        const double fi = v.tex.x * s.tileCells, fj = v.tex.y * s.tileCells;
        const uint32_t i = uint32_t(std::lround(fi)), j = uint32_t(std::lround(fj));
        ASSERT_NEAR(fi, double(i), 1e-4);
        ASSERT_NEAR(fj, double(j), 1e-4);
        ASSERT_LT(i, g->nx);
        ASSERT_LT(j, g->nz);
        const glm::dvec3 base = g->positions[g->index(i, j)], n = g->normals[g->index(i, j)];
        const glm::dvec3 want = base + double(v.tex.z) * s.height * n;
        EXPECT_NEAR(glm::length(glm::dvec3(v.world) - want), 0.0, 1e-5);
        EXPECT_EQ(uint32_t(v.tex.w), tex.material);
        ++checked;
    }
    EXPECT_EQ(checked, shell.vertices.size());
    // Fins: each edge of a kept cell once, so the count is the number of
    // distinct edges.
    std::vector<uint8_t> kept(size_t(g->nx - 1) * (g->nz - 1), 0);
    std::set<std::pair<size_t, size_t>> edges;
    for (uint32_t j = 0; j + 1 < g->nz; ++j)
        for (uint32_t i = 0; i + 1 < g->nx; ++i) {
            if (!(g->touching[g->index(i, j)] && g->touching[g->index(i + 1, j)] &&
                  g->touching[g->index(i, j + 1)] && g->touching[g->index(i + 1, j + 1)]))
                continue;
            const size_t a = g->index(i, j), b = g->index(i + 1, j), c = g->index(i + 1, j + 1),
                         d = g->index(i, j + 1);
            for (auto e : {std::pair{a, b}, std::pair{b, c}, std::pair{d, c}, std::pair{a, d}})
                edges.insert(e);
        }
    EXPECT_EQ(shell.finQuads, edges.size());
    // A region test drops what is off it.
    ShellGeometry half = buildShell(*g, s, tex, [](glm::dvec3 p) { return p.x > 0.0; });
    EXPECT_GT(half.cells, 0u);
    EXPECT_LT(half.cells, shell.cells);
}

// The scene path: fig7_5's drape prepared, then re-run with an edited rule
// (what the viewer's panel does): same grid, taller shells.
TEST(DrapeShell, TheSceneDrapesAndRedrapesWithEditedRules) {
    auto scene = loadScene(std::string(VKHAIR_SOURCE_DIR) + "/scenes/fig7_5.json");
    ASSERT_TRUE(scene) << scene.error().message;
    auto ready = prepareScene(*scene, 1);
    ASSERT_TRUE(ready) << ready.error().message;
    ASSERT_EQ(ready->drapes.size(), 1u);
    ASSERT_FALSE(ready->shellVertices.empty());
    EXPECT_GT(ready->drapes[0].cells, 300u);
    auto extent = [](const std::vector<gpu::SliceVertex>& vs) {
        float top = -1e9f;
        for (const auto& v : vs)
            top = std::max(top, v.world.y);
        return top;
    };
    const float before = extent(ready->shellVertices);
    PreparedScene edited = *ready;
    edited.drapes[0].rule.shell.height *= 2.0;
    ASSERT_TRUE(redrapeScene(edited));
    EXPECT_EQ(edited.drapes[0].grid.positions, ready->drapes[0].grid.positions); // the same drape
    EXPECT_EQ(edited.drapes[0].cells, ready->drapes[0].cells);
    EXPECT_EQ(edited.shellVertices.size(), ready->shellVertices.size());
    EXPECT_GT(extent(edited.shellVertices), before + 0.01f); // the crown's hair twice as tall
}

// Light through short hair: the drapes' cells go into the shadow grid, so
// the roots of fig7_5's hair are darker (less ambient light reaches them)
// than the air above it.
TEST(DrapeShell, ShortHairShadowsItsRoots) {
    auto scene = loadScene(std::string(VKHAIR_SOURCE_DIR) + "/scenes/fig7_5.json");
    ASSERT_TRUE(scene) << scene.error().message;
    auto ready = prepareScene(*scene, 1);
    ASSERT_TRUE(ready) << ready.error().message;
    ASSERT_EQ(ready->shellProxies.size(), ready->drapes[0].cells);
    ShadowVolume v = sceneShadowVolume(*ready, ready->settings.lights);
    ASSERT_FALSE(v.empty());
    int darker = 0, n = 0;
    for (size_t i = 0; i < ready->shellProxies.size(); i += 7) {
        const auto& t = ready->shellProxies[i].cluster.shape.trajectory;
        const glm::dvec3 up = glm::normalize(t[1] - t[0]);
        if (up.y < 0.7)
            continue; // the crown, under the key light
        const glm::vec4 root = v.lightAt(t[0] + 0.1 * (t[1] - t[0]));
        const glm::vec4 above = v.lightAt(t[1] + 2.0 * (t[1] - t[0]));
        darker += root.z < above.z; // ambient visibility
        ++n;
    }
    ASSERT_GT(n, 10);
    EXPECT_GT(darker, n * 9 / 10) << darker << " of " << n;
}
