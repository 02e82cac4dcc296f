// vkhair export: clusters back to explicit strands through their generalized
// cylinders, checked against the cylinder itself (every point inside the
// contour, strands along the axis, as many pieces as tiles), and the .hair
// written reads back as the same strands.
#include "engine/geometry/generalized_cylinder.h"
#include "engine/light/shadow_volume.h"
#include "engine/scene/scene.h"
#include "engine/scene/scene_setup.h"
#include "engine/scene/strand_export.h"
#include "interchange/strand_files.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <sstream>

using namespace vkh;

namespace {

// A number as JSON writes it back exactly (std::to_string rounds 1e-300 to 0).
std::string exact(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
}

PreparedScene straightCluster(const std::string& tiling, double repeat,
                              const std::string& extra = "", const std::string& shape = "",
                              const std::string& seed = R"({"preset": "straight"})",
                              const std::string& clusters = R"("clusters": {"count": 0},)") {
    // One straight cluster 1 long along −y, radius 0.1, a straight texture
    // (no clumps, unless `clusters` says otherwise).
    const std::string text = R"({"format": "vkhair-scene",
      "textures": {"s": {"recipe": {"resolution": 16, "seed": 2, )" +
                             clusters + R"(
                                    "seeds": [)" +
                             seed + R"(]}}},
      "attributes": {"texture": "s", "repeatLength": )" +
                             exact(repeat) + extra + R"(, "tiling": ")" + tiling + R"(",
                     "hairColor": [0.3, 0.2, 0.1]},
      "nodes": [{"name": "c", "clusters": [{"points": [[0, 1, 0], [0, 0.5, 0], [0, 0, 0]],
                                             "radius": 0.1)" +
                             shape + R"(}]}]})";
    auto scene =
        parseScene(text, (std::filesystem::temp_directory_path() / "export.json").string());
    EXPECT_TRUE(scene) << scene.error().message;
    auto ready = prepareScene(*scene);
    EXPECT_TRUE(ready) << ready.error().message;
    return std::move(*ready);
}

} // namespace

TEST(StrandExport, StrandsLieInsideTheClusterAndRunAlongItTileByTile) {
    for (const char* tiling : {"repeat", "mirror", "once"}) {
        const PreparedScene scene = straightCluster(tiling, 0.25);
        StrandExportStats st;
        auto m = exportSceneStrands(scene, {}, &st);
        ASSERT_TRUE(m) << m.error().message;
        const bool once = std::string(tiling) == "once";
        EXPECT_EQ(st.clusters, 1u);
        EXPECT_EQ(st.tiles, once ? 1u : 4u) << tiling; // 1 / 0.25
        // Straight texture strands meet themselves at every seam, so each
        // runs on through the tiles: one whole strand each, root to tip.
        EXPECT_EQ(m->strands(), st.textureStrands) << tiling;
        const std::vector<size_t> first = m->firstPoints();
        double lengthSum = 0.0;
        for (size_t s = 0; s < m->strands(); ++s) {
            for (uint32_t k = 0; k < m->counts[s]; ++k) {
                const glm::vec3 p = m->points[first[s] + k];
                // Inside the contour (a circle of 0.1 about the y axis), on the cluster.
                EXPECT_LE(std::hypot(p.x, p.z), 0.1 + 1e-5) << tiling;
                EXPECT_GE(p.y, -1e-5f);
                EXPECT_LE(p.y, 1.0f + 1e-5f);
            }
            const glm::vec3 a = m->points[first[s]], b = m->points[first[s] + m->counts[s] - 1];
            lengthSum += std::fabs(a.y - b.y);
            EXPECT_GT(a.y, b.y) << tiling << ": strand " << s << " starts at its tip";
            EXPECT_EQ(m->color[first[s]], glm::vec3(0.3f, 0.2f, 0.1f));
        }
        // Together the strands cover the cluster's
        // length, less the tip, where they end one by one: on average half
        // the tip's share.
        EXPECT_NEAR(lengthSum / double(st.textureStrands), 1.0 - 0.5 * kDefaultTipFade, 0.01)
            << tiling;
        // The share still running at u is the renderer's density fade,
        // 1 − smoothstep(1 − kDefaultTipFade, 1, u) (u = 1 − y here).
        for (double f : {0.25, 0.5, 0.75}) {
            const double u = 1.0 - kDefaultTipFade + f * kDefaultTipFade;
            size_t reach = 0;
            for (size_t s = 0; s < m->strands(); ++s) {
                float lowest = 2.0f;
                for (uint32_t k = 0; k < m->counts[s]; ++k)
                    lowest = std::min(lowest, m->points[first[s] + k].y);
                reach += lowest <= 1.0 - u;
            }
            const double expected = 1.0 - f * f * (3.0 - 2.0 * f);
            EXPECT_NEAR(double(reach) / double(st.textureStrands), expected, 0.05)
                << tiling << " at u " << u;
        }
    }
}

// Texture strands with a wave and a quarter end where they began only in a
// mirrored tile (its z = 1 end is the last tile's): mirrored, each runs
// whole through the four tiles, its points going steadily down the cluster;
// repeated, it breaks at every seam, as the rendered texture does.
TEST(StrandExport, MirroredTilesJoinEachStrandAndRepeatedOnesBreakItAtTheSeams) {
    for (const char* tiling : {"mirror", "repeat"}) {
        const PreparedScene scene =
            straightCluster(tiling, 0.25, "", "", R"({"preset": "wavy", "frequency": 1.25})");
        StrandExportStats st;
        auto m = exportSceneStrands(scene, {}, &st);
        ASSERT_TRUE(m) << m.error().message;
        ASSERT_EQ(st.tiles, 4u);
        const bool mirror = std::string(tiling) == "mirror";
        if (mirror)
            EXPECT_EQ(m->strands(), st.textureStrands);
        else
            EXPECT_GT(m->strands(), 3 * st.textureStrands);
        const std::vector<size_t> first = m->firstPoints();
        double reach = 0.0;
        for (size_t s = 0; s < m->strands(); ++s) {
            for (uint32_t k = 1; k < m->counts[s]; ++k)
                ASSERT_LE(m->points[first[s] + k].y, m->points[first[s] + k - 1].y + 1e-6f)
                    << tiling << ": strand " << s << " turns back at point " << k;
            reach += double(m->points[first[s]].y - m->points[first[s] + m->counts[s] - 1].y);
        }
        // Mirrored, a strand spans the cluster less its share of the tip.
        if (mirror)
            EXPECT_NEAR(reach / double(m->strands()), 1.0 - 0.5 * kDefaultTipFade, 0.01);
        else
            EXPECT_LT(reach / double(m->strands()), 0.26);
    }
}

// A seamless texture (docs/recipe-format.md, "Seamless textures"): a wave
// with a whole frequency and no clumps ends every strand where it began, so
// repeated tiles join each strand whole through the four tiles, as fig7_9's
// do; with clumps (their tips pulled towards the clump's seed) the same wave
// breaks at every seam.
TEST(StrandExport, ASeamlessTextureRunsEachStrandWholeThroughRepeatedTiles) {
    for (const bool clumped : {false, true}) {
        // Clumped: the recipe's default clusters.
        const PreparedScene scene = straightCluster(
            "repeat", 0.25, "", "", R"({"preset": "wavy", "frequency": 2, "phaseJitter": 0.35})",
            clumped ? "" : R"("clusters": {"count": 0},)");
        StrandExportStats st;
        auto m = exportSceneStrands(scene, {}, &st);
        ASSERT_TRUE(m) << m.error().message;
        ASSERT_EQ(st.tiles, 4u);
        if (clumped)
            EXPECT_GT(m->strands(), 3 * st.textureStrands);
        else
            EXPECT_EQ(m->strands(), st.textureStrands);
    }
}

// Widths: the strands hold the hair the cluster does — Σ width × length is
// the ∫σ dV that the shadow grid splats for the cluster (a separate
// computation: points spread over the cylinder into voxels) — and they thin
// to nothing over the texture's fuzzy edge as the renderer's density does.
TEST(StrandExport, StrandsHoldTheHairTheClusterShadowsWith) {
    for (const char* extra : {"", R"(, "aspect": 2)"}) {
        for (const char* tiling : {"repeat", "once"}) {
            const PreparedScene scene = straightCluster(tiling, 0.25, "", extra);
            auto m = exportSceneStrands(scene, {});
            ASSERT_TRUE(m) << m.error().message;
            const std::vector<size_t> first = m->firstPoints();
            double held = 0.0, widest = 0.0;
            for (size_t s = 0; s < m->strands(); ++s)
                for (size_t k = first[s]; k + 1 < first[s] + m->counts[s]; ++k) {
                    held += 0.5 * double(m->thickness[k] + m->thickness[k + 1]) *
                            double(glm::length(m->points[k + 1] - m->points[k]));
                    widest = std::max(widest, double(m->thickness[k]));
                }
            const ShadowVolume v = sceneShadowVolume(scene, {}, {});
            const double cast = v.hairVolume();
            EXPECT_NEAR(held / cast, 1.0, 0.03) << tiling << extra;
            // Radius 0.1 and round: a point's distance from the axis (x, z) is
            // its Chebyshev radius in the texture times 0.1.
            if (*extra)
                continue;
            for (size_t k = 0; k < m->points.size(); ++k) {
                const double rho = std::hypot(m->points[k].x, m->points[k].z) / 0.1;
                if (rho < 0.85) {
                    EXPECT_NEAR(m->thickness[k], widest, 1e-6 * widest) << rho;
                }
                if (rho > 0.999) {
                    EXPECT_LT(m->thickness[k], 1e-3 * widest) << rho;
                }
            }
        }
    }
}

// Tiles across (tilesAcross): every texture strand in each, the texture's t
// over 1/across of the square, mirrored in every other tile as the append
// pass fetches it. With two, the strands' roots are the mirror images of
// each other across the plane of the axis and the frame's normal (t → 1 − t
// is θ → −θ about the contour); with one they are not (a random texture).
// And a material's density scale thickens the strands as it does the hair.
TEST(StrandExport, TilesAcrossHoldEveryStrandMirroredAndDensityScaleThickens) {
    auto roots = [](const StrandModel& m) {
        std::vector<glm::dvec3> r;
        const std::vector<size_t> first = m.firstPoints();
        for (size_t s = 0; s < m.strands(); ++s)
            if (m.points[first[s]].y > 1.0f - 1e-5f) // starts at the cluster's root
                r.push_back(glm::dvec3(m.points[first[s]]));
        return r;
    };
    auto mirrored = [](const std::vector<glm::dvec3>& r, const Frame& f) {
        size_t matched = 0;
        for (const glm::dvec3& p : r) {
            const glm::dvec3 q = p - 2.0 * glm::dot(p - f.origin, f.binormal) * f.binormal;
            for (const glm::dvec3& o : r)
                if (glm::length(o - q) < 1e-5) {
                    ++matched;
                    break;
                }
        }
        return double(matched) / double(std::max<size_t>(1, r.size()));
    };
    const PreparedScene one = straightCluster("repeat", 0.25);
    const PreparedScene two = straightCluster("repeat", 0.25, R"(, "tilesAcross": 2)");
    StrandExportStats st1, st2;
    auto m1 = exportSceneStrands(one, {}, &st1);
    auto m2 = exportSceneStrands(two, {}, &st2);
    ASSERT_TRUE(m1 && m2);
    EXPECT_EQ(m2->strands(), 2 * m1->strands());
    const Frame f = GeneralizedCylinder(two.clusters[0].shape).frameAt(0.0);
    const std::vector<glm::dvec3> r1 = roots(*m1), r2 = roots(*m2);
    ASSERT_GT(r1.size(), 20u);
    EXPECT_EQ(r2.size(), 2 * r1.size());
    EXPECT_EQ(mirrored(r2, f), 1.0);
    EXPECT_LT(mirrored(r1, f), 0.5);
    // Σ width × length against the shadow grid's ∫σ dV, which honours the
    // density scale: within 3% for both, and the scaled twice the other.
    auto held = [](const StrandModel& m) {
        const std::vector<size_t> first = m.firstPoints();
        double h = 0.0;
        for (size_t s = 0; s < m.strands(); ++s)
            for (size_t k = first[s]; k + 1 < first[s] + m.counts[s]; ++k)
                h += 0.5 * double(m.thickness[k] + m.thickness[k + 1]) *
                     double(glm::length(m.points[k + 1] - m.points[k]));
        return h;
    };
    const PreparedScene dense = straightCluster("repeat", 0.25, R"(, "densityScale": 2)");
    auto md = exportSceneStrands(dense, {});
    ASSERT_TRUE(md);
    for (const auto& [scene, m] : {std::pair{&two, &*m2}, std::pair{&dense, &*md}}) {
        const ShadowVolume v = sceneShadowVolume(*scene, {}, {});
        const double cast = v.hairVolume();
        EXPECT_NEAR(held(*m) / cast, 1.0, 0.03);
    }
    EXPECT_NEAR(held(*md) / held(*m1), 2.0, 1e-4);
}

// A repeat length so small that the tiles along a cluster would make more
// points than an export writes is refused before anything is allocated, with
// the cluster and the fix named (issue #26: 1e-4 aborted on bad_alloc at
// 2.6 GB; 1e-300 reached an int cast of 1.6e300).
TEST(StrandExport, TooManyTilesAreRefusedBeforeAllocating) {
    for (double repeat : {1e-4, 1e-300}) {
        const PreparedScene scene = straightCluster("mirror", repeat);
        auto m = exportSceneStrands(scene, {});
        ASSERT_FALSE(m) << repeat;
        EXPECT_NE(m.error().message.find("cluster 1 of node 'c': repeatLength"), std::string::npos)
            << m.error().message;
        EXPECT_NE(m.error().message.find("give the cluster a larger repeatLength"),
                  std::string::npos)
            << m.error().message;
    }
}

// A root fade (HairAttributes::rootFade, here 0.2 of the length): strands
// start one by one over it, the share running at u being smoothstep(0, 0.2, u).
TEST(StrandExport, StrandsStartOneByOneOverTheRootFade) {
    const PreparedScene scene = straightCluster("once", 1.0, R"(, "rootFade": 0.2)");
    StrandExportStats st;
    auto m = exportSceneStrands(scene, {}, &st);
    ASSERT_TRUE(m) << m.error().message;
    const std::vector<size_t> first = m->firstPoints();
    for (double f : {0.25, 0.5, 0.75}) {
        const double u = 0.2 * f;
        size_t running = 0;
        for (size_t s = 0; s < m->strands(); ++s) {
            float highest = -1.0f;
            for (uint32_t k = 0; k < m->counts[s]; ++k)
                highest = std::max(highest, m->points[first[s] + k].y);
            running += highest >= 1.0 - u; // started by u (the root is at y = 1)
        }
        EXPECT_NEAR(double(running) / double(st.textureStrands), f * f * (3.0 - 2.0 * f), 0.05)
            << "at u " << u;
    }
}

// A tip fade of the cluster's own (HairAttributes::tipFade): 0 — a fitted
// scene's, whose texture holds where its strands end — runs every strand
// to the tip; 0.24 ends them one by one over the last 0.24, on average
// half of it short.
TEST(StrandExport, StrandsEndOneByOneOverTheClustersOwnTipFade) {
    for (double fade : {0.0, 0.24}) {
        const PreparedScene scene =
            straightCluster("once", 1.0, ", \"tipFade\": " + std::to_string(fade));
        StrandExportStats st;
        auto m = exportSceneStrands(scene, {}, &st);
        ASSERT_TRUE(m) << m.error().message;
        const std::vector<size_t> first = m->firstPoints();
        double lengthSum = 0.0;
        for (size_t s = 0; s < m->strands(); ++s)
            lengthSum +=
                std::fabs(m->points[first[s]].y - m->points[first[s] + m->counts[s] - 1].y);
        EXPECT_NEAR(lengthSum / double(st.textureStrands), 1.0 - 0.5 * fade, 0.01) << fade;
    }
}

TEST(StrandExport, TheHairFileReadsBackAsTheSameStrands) {
    const PreparedScene scene = straightCluster("mirror", 0.4);
    auto m = exportSceneStrands(scene);
    ASSERT_TRUE(m);
    const std::string path = (std::filesystem::temp_directory_path() / "export_test.hair").string();
    ASSERT_TRUE(writeCyHair(path, *m));
    auto back = readStrandFile(path);
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->counts, m->counts);
    EXPECT_EQ(back->points, m->points);
    EXPECT_EQ(back->thickness, m->thickness);
    EXPECT_EQ(back->color, m->color);
    const std::string pbrt = (std::filesystem::temp_directory_path() / "export_test.pbrt").string();
    ASSERT_TRUE(writePbrtCurves(pbrt, *m));
    std::ifstream in(pbrt);
    size_t shapes = 0;
    for (std::string line; std::getline(in, line);)
        shapes += line.find("Shape \"curve\"") != std::string::npos;
    EXPECT_EQ(shapes, m->strands());
}

// The pbrt curves pass through their strands: parsed back from the file
// (the subset written: `Shape "curve"` with a "bezier" basis and `P`), each
// curve's segments, evaluated by de Casteljau, start and end on the strand's
// points — its first at u = 0, its last at u = 1 — for every strand of an
// export with two-point and three-point strands among them.
TEST(StrandExport, PbrtCurvesStartOnTheScalpAndReachTheirTips) {
    StrandModel m;
    m.counts = {2, 3, 5, 1};
    m.points = {{0, 1, 0},         {0, 1.1f, 0.02f}, {0.1f, 1, 0},      {0.1f, 0.9f, 0.03f},
                {0.12f, 0.8f, 0},  {0.2f, 1, 0},     {0.2f, 0.95f, 0},  {0.22f, 0.9f, 0.01f},
                {0.25f, 0.85f, 0}, {0.3f, 0.8f, 0},  {0.5f, 0.5f, 0.5f}};
    m.defaultThickness = 1e-4f;
    const std::string pbrt =
        (std::filesystem::temp_directory_path() / "export_bezier_test.pbrt").string();
    ASSERT_TRUE(writePbrtCurves(pbrt, m));
    std::ifstream in(pbrt);
    std::vector<std::vector<glm::dvec3>> curves;
    for (std::string line; std::getline(in, line);) {
        if (line.find("Shape \"curve\"") == std::string::npos)
            continue;
        EXPECT_NE(line.find("\"string basis\" \"bezier\""), std::string::npos) << line;
        const size_t open = line.find("\"point3 P\" [");
        ASSERT_NE(open, std::string::npos) << line;
        std::istringstream nums(line.substr(open + 12, line.find(']', open) - open - 12));
        std::vector<glm::dvec3> p;
        for (glm::dvec3 q; nums >> q.x >> q.y >> q.z;)
            p.push_back(q);
        curves.push_back(p);
    }
    ASSERT_EQ(curves.size(), m.strands());
    auto bezier = [](const glm::dvec3* b, double u) {
        const double v = 1.0 - u;
        return v * v * v * b[0] + 3.0 * v * v * u * b[1] + 3.0 * v * u * u * b[2] +
               u * u * u * b[3];
    };
    const std::vector<size_t> first = m.firstPoints();
    for (size_t s = 0; s < m.strands(); ++s) {
        const auto& b = curves[s];
        const size_t segments = m.counts[s] > 1 ? m.counts[s] - 1 : 1;
        ASSERT_EQ(b.size(), 3 * segments + 1) << "strand " << s;
        for (size_t k = 0; k < segments; ++k) {
            const glm::dvec3 start = bezier(&b[3 * k], 0.0), end = bezier(&b[3 * k], 1.0);
            const size_t i = std::min(k, size_t(m.counts[s] - 1));
            const size_t j = std::min(k + 1, size_t(m.counts[s] - 1));
            EXPECT_LT(glm::length(start - glm::dvec3(m.points[first[s] + i])), 1e-6)
                << s << " " << k;
            EXPECT_LT(glm::length(end - glm::dvec3(m.points[first[s] + j])), 1e-6) << s << " " << k;
        }
        // A two-point strand is straight: its middle is the points' midpoint.
        if (m.counts[s] == 2) {
            const glm::dvec3 mid = bezier(b.data(), 0.5);
            const glm::dvec3 want = 0.5 * glm::dvec3(m.points[first[s]] + m.points[first[s] + 1]);
            EXPECT_LT(glm::length(mid - want), 1e-6);
        }
    }
}
