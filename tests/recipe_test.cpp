#include "texelgen/recipe.h"
#include "texelgen/strand_growth.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace vkh;
using namespace vkh::texelgen;

namespace {
std::string errorOf(const std::string& text) {
    auto r = parseRecipe(text, "r.json");
    return r ? std::string("(accepted)") : r.error().message;
}
#define EXPECT_ERROR(text, needle)                                                                 \
    do {                                                                                           \
        std::string e_ = errorOf(text);                                                            \
        EXPECT_NE(e_.find(needle), std::string::npos)                                              \
            << "wanted '" << (needle) << "', got: " << e_;                                         \
    } while (0)
} // namespace

TEST(Recipe, DefaultsAndRoundTripThroughJson) {
    auto r = parseRecipe("{}", "r.json");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->resolution[0], 64u);
    ASSERT_EQ(r->seeds.size(), 1u);
    EXPECT_EQ(r->seeds[0].preset, "curly");
    // The provenance form parses back to the same recipe.
    std::string text = recipeToJson(*r).toStyledString();
    auto again = parseRecipe(text, "again.json");
    ASSERT_TRUE(again) << again.error().message;
    EXPECT_EQ(recipeToJson(*again), recipeToJson(*r));
}

TEST(Recipe, ExplicitControlPointsAndPresets) {
    auto r = parseRecipe(R"({"resolution": [32, 16, 64], "seeds": [
        {"points": [[0.5, 0.5, 0], [0.6, 0.5, 0.5], [0.5, 0.5, 1]], "tension": 0.2},
        {"preset": "zigzag", "amplitude": 0.05, "frequency": 4}]})",
                         "r.json");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->resolution[1], 16u);
    EXPECT_EQ(r->seeds[0].points.size(), 3u);
    EXPECT_EQ(r->seeds[1].points.size(), 9u);
    for (const auto& name : presetNames()) {
        auto p = presetRecipe(name);
        ASSERT_TRUE(p) << name;
        EXPECT_GE(p->seeds[0].points.size(), 2u);
        EXPECT_EQ(p->seeds[0].points.front(), glm::dvec3(0.0));
        EXPECT_NEAR(p->seeds[0].points.back().z, 1.0, 1e-12);
    }
}

TEST(Recipe, MalformedJsonNamesLineAndColumn) {
    EXPECT_ERROR("{\n  \"seed\": 1,\n  \"opacity\": ,\n}", "r.json:3:");
    EXPECT_ERROR("{\"seed\": 1", "r.json:1:");
    EXPECT_ERROR("[1, 2]", "r.json:1:1: expected a JSON object");
}

TEST(Recipe, OutOfRangeValuesNameFileLineAndField) {
    EXPECT_ERROR("{\n\"resolution\": 0}", "r.json:2:15: field 'resolution'");
    EXPECT_ERROR("{\"resolution\": 513}", "field 'resolution'");
    EXPECT_ERROR("{\"resolution\": [64, 64]}", "expected one integer or [x, y, z]");
    EXPECT_ERROR("{\"roots\": {\"poissonDistance\": 0}}", "field 'roots.poissonDistance'");
    EXPECT_ERROR("{\"roots\": {\"poissonDistance\": -0.1}}", "must be in [0.002, 1]");
    EXPECT_ERROR("{\"seeds\": [{\"preset\": \"curly\", \"tension\": 1.5}]}",
                 "field 'seeds[0].tension': must be in [-1, 1], got 1.5");
    EXPECT_ERROR("{\"opacity\": 0}", "field 'opacity': must be in (0, 1]");
    EXPECT_ERROR("{\"seed\": \"x\"}", "field 'seed': expected an integer");
    EXPECT_ERROR("{\"filter\": \"box\"}", "expected \"gaussian\" or \"none\"");
    EXPECT_ERROR("{\"tension\": 0.5}", "unknown field 'tension'");
    EXPECT_ERROR("{\"clusters\": {\"count\": 3, \"radious\": 0.2}}",
                 "unknown field 'clusters.radious'");
    EXPECT_ERROR("{\"seeds\": [{\"preset\": \"frizzy\"}]}", "unknown preset 'frizzy'");
}

TEST(Recipe, BadControlPoints) {
    EXPECT_ERROR("{\"seeds\": [{\"points\": [[0, 0, 0]]}]}", "at least two control points");
    // JSON has no NaN; an overflowing literal (the infinite case) is refused
    // by the parser at its position.
    EXPECT_ERROR("{\"seeds\": [{\"points\": [[0, 0, 0], [0, 1e999, 1]]}]}",
                 "r.json:1:39: invalid JSON: '1e999' is not a number");
    EXPECT_ERROR("{\"seeds\": [{\"points\": [[0, 0, 0], [0, 1]]}]}", "expected [x, y, z]");
    EXPECT_ERROR("{\"seeds\": [{\"points\": [[0, 0, 0], [0, \"a\", 1]]}]}", "expected a number");
    BakeRecipe r = *presetRecipe("straight");
    r.seeds[0].points[1].x = std::nan("");
    auto st = validateRecipe(r, "cli");
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message.find("non-finite"), std::string::npos);
}

TEST(StrandGrowth, ClustersFollowTheirSeedAndAreReproducible) {
    BakeRecipe r = *presetRecipe("curly");
    auto a = growStrands(r);
    auto b = growStrands(r);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i)
        ASSERT_EQ(a[i].points, b[i].points);
    // Every strand starts at a root on the base and has the seed's shape
    // (same control point count, rising z).
    for (const auto& s : a) {
        EXPECT_EQ(s.points.size(), r.seeds[0].points.size());
        EXPECT_EQ(s.points.front().z, 0.0);
        EXPECT_NEAR(s.points.back().z, 1.0, 1e-12);
    }
    // Without clustering every strand is an unrotated copy of the seed.
    r.clusters = 0;
    auto plain = growStrands(r);
    for (const auto& s : plain)
        for (size_t k = 0; k < s.points.size(); ++k) {
            glm::dvec3 off = s.points[k] - s.points[0];
            glm::dvec3 want = r.seeds[0].points[k] - r.seeds[0].points[0];
            EXPECT_NEAR(off.x, want.x, 1e-12);
            EXPECT_NEAR(off.y, want.y, 1e-12);
        }
    // Clustering rotates: strands of different clusters differ in shape.
    r.clusters = 6;
    r.clump = 0.0;
    auto clustered = growStrands(r);
    int rotated = 0;
    for (const auto& s : clustered) {
        glm::dvec3 off = s.points[3] - s.points[0];
        glm::dvec3 want = r.seeds[0].points[3] - r.seeds[0].points[0];
        rotated += std::abs(off.x - want.x) > 1e-6;
    }
    EXPECT_GT(rotated, int(clustered.size()) / 2);
}
