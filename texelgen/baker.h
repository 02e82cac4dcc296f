#pragma once
// End-to-end bake: strands → marching cells (threaded over strands) → splat,
// filter and tensor reduction (threaded over slices) → FuzzyTexture with its
// provenance. Same inputs give the same bytes at any thread count.
//
//   BakeOptions o; o.threads = 2;
//   BakeResult r = bakeRecipe(recipe, o);      // grows strands first
//   BakeResult s = bakeStrands(dims, strands, filter, provenanceJson, o);
#include "texelgen/fuzzy_texture.h"
#include "texelgen/recipe.h"
#include "texelgen/strand_growth.h"
#include "texelgen/texel_volume.h"

#include <atomic>
#include <string>
#include <vector>

namespace vkh::texelgen {

struct BakeOptions {
    int threads = 0;                        // 0: all hardware threads
    bool progress = false;                  // progress lines on stderr for bakes over a second
    std::string progressLabel = "fzt-bake"; // what they start with
    // If set, the bake keeps its completed fraction in [0, 1] here, for a UI on
    // another thread (marching cells is the first 30%, the volume the rest).
    std::atomic<float>* fraction = nullptr;
};

struct BakeStats {
    size_t roots = 0;
    size_t strands = 0;
    size_t visits = 0;
    size_t crossingsSolved = 0;
    double depositedDensity = 0.0;
    double totalDensityExact = 0.0;
    double growSeconds = 0.0;
    double marchSeconds = 0.0;
    double volumeSeconds = 0.0;
    size_t workingBytes = 0; // the bake's own buffers at their peak
};

struct BakeResult {
    FuzzyTexture texture;
    std::vector<Strand> strands;
    BakeStats stats;
};

int resolveThreads(int requested);
BakeResult bakeRecipe(const BakeRecipe& recipe, const BakeOptions& options);
BakeResult bakeStrands(GridDims dims, std::vector<Strand> strands, FilterSettings filter,
                       const std::string& provenance, const BakeOptions& options);

} // namespace vkh::texelgen
