#pragma once
// A bake recipe: everything that decides a fuzzy texture's bytes. Read from
// JSON (docs/recipe-format.md), overridden by fzt-bake flags, and written back
// into each .fzt as its provenance. Defaults are the values below.
//
//   auto r = loadRecipe("curly.json");          // or presetRecipe("curly")
//   if (!r) { report(r.error()); }
//   Json::Value provenance = recipeToJson(*r);  // canonical, with defaults
#include "common/result.h"
#include "texelgen/poisson_disk.h"

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <json/value.h>
#include <optional>
#include <string>
#include <vector>

namespace vkh {
class JsonDoc;
}

namespace vkh::texelgen {

constexpr uint32_t kMaxResolution = 512;

enum class FilterKind { kNone, kGaussian };

// One seed strand: a named preset or explicit control points. Points are
// unit-cube positions; only their offsets from the first point matter, since
// every grown strand is the seed translated to its own root.
struct SeedStrand {
    std::string preset = "curly"; // "" when `points` were given
    double amplitude = 0.1;       // cube units: wave amplitude / helix radius
    double frequency = 2.5;       // waves or turns over the cube's height
    int pointsPerPeriod = 8;
    double tension = 0.5;
    // wavy and curly: each grown strand's wave starts at its own phase, up to
    // ±phaseJitter·π from its cluster's (whose phase is random when this is
    // above 0), so strands of a lock are not all in step and their highlights
    // scatter instead of lining up into bands. 0: every strand the seed's copy.
    double phaseJitter = 0.0;
    std::vector<glm::dvec3> points; // resolved control points (phase 0)
};

struct BakeRecipe {
    std::array<uint32_t, 3> resolution{64, 64, 64};
    uint64_t seed = 1;
    double opacity = 0.25;
    FilterKind filter = FilterKind::kGaussian;
    double sigma = 0.7; // in cells
    PoissonSettings roots;
    uint32_t clusters = 6;
    double clusterRadius = 0.3;
    double strandDensity = 1.0; // fraction of roots in a cluster that grow a strand
    double clump = 0.7;         // how far tips pull towards the cluster's own seed copy
    std::vector<SeedStrand> seeds;
};

// The presets: straight, wavy, curly (helical) and zigzag (Fig. 3.4).
const std::vector<std::string>& presetNames();
// Fills seed.points from seed.preset and its parameters; `phase` (radians)
// starts a wavy or curly seed that far into its period, root still at 0.
Status resolvePreset(SeedStrand& seed, double phase = 0.0);
// Whether a preset has a phase resolvePreset can shift (wavy, curly).
bool presetHasPhase(const std::string& preset);
// The default recipe with one seed of the given preset (and that preset's tension).
Result<BakeRecipe> presetRecipe(const std::string& preset);

Result<BakeRecipe> loadRecipe(const std::string& path);
Result<BakeRecipe> parseRecipe(const std::string& text, const std::string& fileName);
// A recipe embedded in another JSON document (a scene's inline texture);
// `prefix` is its dotted field path there, for error messages.
Result<BakeRecipe> parseRecipeValue(const JsonDoc& doc, const Json::Value& value,
                                    const std::string& prefix);
// Checks every range; the error names `origin` (a file or "command line").
Status validateRecipe(const BakeRecipe& r, const std::string& origin);

// The recipe a texture's provenance JSON records (a recipe bake's), or none
// (a bake from strands, or provenance that does not parse).
std::optional<BakeRecipe> recipeFromProvenance(const std::string& provenance);

Json::Value recipeToJson(const BakeRecipe& r);
const char* filterName(FilterKind f);
const char* poissonModeName(PoissonMode m);

// Reads an array of at least two finite [x, y, z] at `v`; `field` names it in errors.
Status parseControlPoints(const JsonDoc& doc, const Json::Value& v, const std::string& field,
                          std::vector<glm::dvec3>& out);
Json::Value pointsToJson(const std::vector<glm::dvec3>& points);

// Checks control points (at least two, all finite); names `where` in errors.
Status validateControlPoints(const std::vector<glm::dvec3>& pts, const std::string& where);

} // namespace vkh::texelgen
