// Close-ups as strands (engine/scene/close_up_strands.h): a cluster's cell
// size on screen against the pinhole's own arithmetic, and the clusters seen
// close replaced by exactly the strands the whole scene's export gives them.
#include "engine/scene/close_up_strands.h"
#include "engine/scene/strand_export.h"
#include "shared/strand_points.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

using namespace vkh;

namespace {

// Straight clusters along −y, radius 0.1, one at each z given, under a
// curly 16-wide texture; the camera at (0, 0.5, 2) looks down −z with a 40°
// field of view at a 200-pixel-high image.
PreparedScene clustersAt(const std::vector<double>& zs, const std::string& repeat = "0.5") {
    std::string clusters;
    for (double z : zs) {
        if (!clusters.empty())
            clusters += ", ";
        clusters += "{\"points\": [[0, 1, " + std::to_string(z) + "], [0, 0.5, " +
                    std::to_string(z) + "], [0, 0, " + std::to_string(z) + "]], \"radius\": 0.1}";
    }
    const std::string text = R"({"format": "vkhair-scene",
      "image": {"width": 200, "height": 200},
      "camera": {"eye": [0, 0.5, 2], "target": [0, 0.5, 0], "fov": 40},
      "textures": {"c": {"recipe": {"resolution": 16, "seed": 3,
                                    "seeds": [{"preset": "curly"}]}}},
      "attributes": {"texture": "c", "repeatLength": )" +
                             repeat + R"(, "hairColor": [0.3, 0.2, 0.1]},
      "nodes": [{"name": "c", "clusters": [)" +
                             clusters + "]}]}";
    auto scene =
        parseScene(text, (std::filesystem::temp_directory_path() / "close_up.json").string());
    EXPECT_TRUE(scene) << scene.error().message;
    auto ready = prepareScene(*scene, 1);
    EXPECT_TRUE(ready) << ready.error().message;
    return std::move(*ready);
}

// A point's bits, for comparing packed strands as sets.
std::array<uint32_t, 3> positionBits(const glm::uvec4& p) {
    return {p.x, p.y, p.z};
}

} // namespace

TEST(CloseUps, ACellsSizeIsTheContourOverTheTextureWidthAtItsNearestDepth) {
    const PreparedScene scene = clustersAt({0.0, -3.0});
    // 2r / nx world units across, seen at the contour's nearest depth
    // (2 − r, and 5 − r), where a world unit is H / (2 d tan(fov / 2)) pixels.
    const double perUnit = 200.0 / (2.0 * std::tan(glm::radians(20.0)));
    const double cell = 2.0 * 0.1 / 16.0;
    EXPECT_NEAR(clusterCellPixels(scene, 0, scene.settings), cell * perUnit / 1.9, 1e-3);
    EXPECT_NEAR(clusterCellPixels(scene, 1, scene.settings), cell * perUnit / 4.9, 1e-3);
    // Behind the eye: nothing to measure.
    const PreparedScene behind = clustersAt({3.0});
    EXPECT_EQ(clusterCellPixels(behind, 0, behind.settings), 0.0f);
}

TEST(CloseUps, OnlyTheCloseClustersBecomeTheStrandsTheirExportWrites) {
    // Near: cells of 1.9 px at depth 1.9; far: 0.74 px at 4.9. At 1.5 px
    // the near one is drawn as strands, the far one stays a volume.
    PreparedScene scene = clustersAt({0.0, -3.0});
    // Sampled as close-ups of under 4-pixel cells are: a point a control point.
    StrandExportOptions coarse;
    coarse.samplesPerSpan = 1;
    StrandExportStats whole;
    auto all = exportSceneStrands(scene, coarse, &whole);
    ASSERT_TRUE(all) << all.error().message;
    const PreparedScene farOnly = clustersAt({-3.0});

    const CloseUpStats st = drawCloseUpsAsStrands(scene, 1.5f);
    EXPECT_EQ(st.clusters, 1u);
    EXPECT_NEAR(st.largestCellPixels, 1.807f, 1e-3f);
    ASSERT_EQ(scene.clusters.size(), 1u);
    EXPECT_EQ(scene.clusters[0].shape.trajectory, farOnly.clusters[0].shape.trajectory);
    ASSERT_EQ(scene.rings.rings.size(), farOnly.rings.rings.size());
    EXPECT_EQ(scene.clusterTextures.size(), 1u);
    EXPECT_EQ(scene.clusterMaterials.size(), 1u);

    // The strands are the whole export's strands of cluster 0, every point.
    std::vector<std::array<uint32_t, 3>> want, got;
    size_t wantStrands = 0;
    const std::vector<size_t> first = all->firstPoints();
    for (size_t s = 0; s < all->strands(); ++s) {
        if (whole.strandCluster[s] != 0)
            continue;
        ++wantStrands;
        for (uint32_t k = 0; k < all->counts[s]; ++k) {
            const glm::vec3 p = all->points[first[s] + k];
            want.push_back(
                {glm::floatBitsToUint(p.x), glm::floatBitsToUint(p.y), glm::floatBitsToUint(p.z)});
        }
    }
    ASSERT_GT(wantStrands, 10u);
    EXPECT_EQ(st.strands, wantStrands);
    size_t ends = 0;
    uint32_t lastRank = 0;
    for (const glm::uvec4& p : scene.strandPoints) {
        got.push_back(positionBits(p));
        ends += gpu::strandPointEnds(p);
        // Sorted by rank, as the strand level of detail draws a prefix.
        EXPECT_GE(gpu::strandPointRank(p), lastRank);
        lastRank = gpu::strandPointRank(p);
    }
    EXPECT_EQ(ends, wantStrands);
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want);
    // The bounds hold what is drawn: the strands reach z = 0 ± 0.1.
    EXPECT_GE(scene.settings.boundsMax.z, 0.09f);

    // The same scene, the same strands in the same order.
    PreparedScene again = clustersAt({0.0, -3.0});
    EXPECT_EQ(drawCloseUpsAsStrands(again, 1.5f).clusters, 1u);
    EXPECT_EQ(again.strandPoints, scene.strandPoints);
}

TEST(CloseUps, NothingChangesAtZeroOrWithoutARecipeToRegrowTheStrands) {
    PreparedScene scene = clustersAt({0.0});
    const size_t rings = scene.rings.rings.size();
    EXPECT_EQ(drawCloseUpsAsStrands(scene, 0.0f).clusters, 0u);
    EXPECT_EQ(scene.clusters.size(), 1u);
    // A texture baked from strands (as `vkhair fit` bakes) records none.
    scene.textures[0].provenance = R"({"generator": "vkhair fit"})";
    const CloseUpStats kept = drawCloseUpsAsStrands(scene, 1.0f);
    EXPECT_EQ(kept.clusters, 0u);
    EXPECT_EQ(kept.keptNoRecipe, 1u);
    EXPECT_EQ(scene.clusters.size(), 1u);
    EXPECT_EQ(scene.rings.rings.size(), rings);
    EXPECT_TRUE(scene.strandPoints.empty());
}

TEST(CloseUps, StrandsThatWouldNotFitAScenesLimitStayVolumes) {
    // A repeat length of 10 µm tiles the texture 100 000 times along the
    // lock: its strands would be far over kMaxStrandPoints. Refused before
    // anything is made; the cluster is drawn as a volume, and the stats say why.
    PreparedScene scene = clustersAt({0.0}, "1e-5");
    const CloseUpStats st = drawCloseUpsAsStrands(scene, 1.0f);
    EXPECT_EQ(st.clusters, 0u);
    EXPECT_EQ(st.keptTooMany, 1u);
    EXPECT_NE(st.why.find("repeatLength"), std::string::npos) << st.why;
    EXPECT_EQ(scene.clusters.size(), 1u);
    EXPECT_TRUE(scene.strandPoints.empty());
}

TEST(CloseUps, StrandsAreSampledAsFinelyAsTheirCellsNeed) {
    EXPECT_EQ(closeUpSamplesPerSpan(2.1f), 1);
    EXPECT_EQ(closeUpSamplesPerSpan(4.0f), 1);
    EXPECT_EQ(closeUpSamplesPerSpan(4.7f), 2);
    EXPECT_EQ(closeUpSamplesPerSpan(8.5f), 3);
    EXPECT_EQ(closeUpSamplesPerSpan(500.0f), StrandExportOptions{}.samplesPerSpan);
}
