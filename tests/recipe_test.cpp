#include "common/spelling.h"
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
                 "unknown field 'clusters.radious' (did you mean 'radius'?)");
    // Nothing near: the fields that exist are listed instead.
    EXPECT_ERROR("{\"clusters\": {\"zzz\": 1}}", "(expected one of: ");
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

// A phase-jittered wavy seed: each strand is the same wave started at its own
// phase (root still at the base), within ±jitter·π of its cluster's; jitter 0
// gives exactly the unjittered strands.
TEST(StrandGrowth, PhaseJitterShiftsEachStrandsWaveAndNothingElse) {
    BakeRecipe r = *presetRecipe("wavy");
    r.clusters = 0; // no rotation: every strand's wave lies in x
    SeedStrand& seed = r.seeds[0];
    const double a = seed.amplitude, f = seed.frequency, kTwoPi = 2.0 * 3.14159265358979323846;
    auto base = growStrands(r);
    seed.phaseJitter = 0.5;
    auto jittered = growStrands(r);
    ASSERT_EQ(base.size(), jittered.size());
    double minPhase = 1e9, maxPhase = -1e9;
    for (size_t i = 0; i < jittered.size(); ++i) {
        const auto& s = jittered[i].points;
        ASSERT_EQ(s.size(), base[i].points.size());
        EXPECT_EQ(s.front(), base[i].points.front()); // same root
        // Recover the phase φ from x(z) − x(0) = a(sin(2πfz + φ) − sin φ) at
        // two points a quarter period apart, then check every point.
        glm::dvec3 o = s.front();
        double sinPhi = 0.0, cosPhi = 0.0;
        {
            double zq = 1.0 / (4.0 * f), zh = 1.0 / (2.0 * f); // quarter, half period
            // Control points are evenly spaced in z, pointsPerPeriod per period.
            const double last = double(s.size() - 1);
            size_t iq = size_t(std::lround(zq * last)), ih = size_t(std::lround(zh * last));
            ASSERT_NEAR(s[iq].z - o.z, zq, 1e-12);
            ASSERT_NEAR(s[ih].z - o.z, zh, 1e-12);
            // x(half) = −2a sin φ; x(quarter) = a(cos φ − sin φ).
            sinPhi = -(s[ih].x - o.x) / (2.0 * a);
            cosPhi = (s[iq].x - o.x) / a + sinPhi;
        }
        double phi = std::atan2(sinPhi, cosPhi);
        for (const auto& p : s) {
            double z = p.z - o.z;
            EXPECT_NEAR(p.x - o.x, a * (std::sin(kTwoPi * f * z + phi) - std::sin(phi)), 1e-9);
            EXPECT_NEAR(p.y - o.y, 0.0, 1e-12);
        }
        minPhase = std::min(minPhase, phi);
        maxPhase = std::max(maxPhase, phi);
    }
    // Without clusters the phase is jitter·U(−π, π): spread, within ±π/2.
    EXPECT_LT(minPhase, -1.0);
    EXPECT_GT(maxPhase, 1.0);
    EXPECT_GE(minPhase, -0.5 * 3.14159265358979323846 - 1e-9);
    EXPECT_LE(maxPhase, 0.5 * 3.14159265358979323846 + 1e-9);
    // The recipe's own text keeps it, and rejects it where there is no phase.
    auto back = parseRecipe(recipeToJson(r).toStyledString(), "r.json");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->seeds[0].phaseJitter, 0.5);
    EXPECT_ERROR(R"({"seeds": [{"preset": "straight", "phaseJitter": 0.2}]})",
                 "only the wavy and curly presets");
    EXPECT_ERROR(R"({"seeds": [{"preset": "wavy", "phaseJitter": 2}]})", "phaseJitter");
}

// "Did you mean" (common/spelling.h): a swap, a letter too many or too few,
// case; nothing when a third of the letters or more are off.
TEST(Spelling, TheNearestKnownNameWithinAThirdOfTheLetters) {
    const std::vector<std::string> names = {"radius", "count", "clump", "strandDensity"};
    EXPECT_EQ(nearestName("raduis", names), "radius");
    EXPECT_EQ(nearestName("radious", names), "radius");
    EXPECT_EQ(nearestName("cont", names), "count");
    EXPECT_EQ(nearestName("STRANDdensity", names), "strandDensity");
    EXPECT_EQ(nearestName("strandDensty", names), "strandDensity");
    EXPECT_EQ(nearestName("xyz", names), "");
    EXPECT_EQ(nearestName("", names), "");
    EXPECT_EQ(nearestName("colour", {"color", "texture"}), "color");
}
