#pragma once
// A strand model turned into the hybrid: clusters (generalized cylinders)
// mapped with fuzzy textures baked from the model's own strands — what
// `vkhair fit` does (docs/fitting.md).
//
// 1. Strands of two or more points and non-zero length are grouped into
//    locks (strand_clustering.h); the rest are skipped and counted.
// 2. Each lock becomes a cluster (cylinder_fit.h), its axis pushed out of
//    the obstacle when one is given, and its strands are mapped into its
//    texture space.
// 3. Textures: a scene holds at most VKH_MAX_HAIR_TEXTURES (64). With that
//    many clusters or fewer, each has its own; with more, clusters are grouped
//    by how their strands run in texture space (how far they wave off a
//    straight line, how much they turn) and each group shares one texture
//    baked from all of its clusters' strands, each strand's opacity divided
//    by the clusters sharing it. A strand's opacity is the share of a texture
//    cell its width covers: width · n / (2 · radius · √aspect), n cells across.
// 4. Every texture is nx = ny = textureResolution across and 4× that along
//    the cluster (the texture spans a cluster once: tiling "once"), baked by
//    texelgen's marching cells (bakeStrands), the same bytes at any thread count.
//
//   auto model = readStrandFile("groom.hair");
//   HairFitOptions o; o.clusters = 64;
//   auto fit = fitHair(*model, o, &headDistance);       // Result<HairFit>
#include "common/result.h"
#include "engine/fit/cylinder_fit.h"
#include "engine/fit/strand_clustering.h"
#include "texelgen/fuzzy_texture.h"

#include <optional>
#include <string>

namespace vkh::fit {

struct HairFitOptions {
    uint32_t clusters = 64;
    // > 0: as many clusters as it takes for no lock's strands to spread
    // more than this about their mean strand (RMS, model units:
    // lockSpread), up to kMaxFitClusters, instead of `clusters`.
    double maxError = 0.0;
    uint64_t seed = 1;
    uint32_t textureResolution = 32; // cells across a cluster's texture (4× along it)
    uint32_t maxTextures = 64;       // ≤ VKH_MAX_HAIR_TEXTURES
    int shapeSamples = 12;           // resampled points a strand is compared by
    ClusterFitOptions cluster;
    std::optional<double> width; // every strand's width, model units (default: the model's
                                 // thickness, each strand's averaged along it)
    int threads = 0;
    bool progress = false; // progress lines on stderr for stages over a second
};

// The most clusters a fit makes (--clusters' range, and an error bound's).
constexpr uint32_t kMaxFitClusters = 4096;

struct HairFitStats {
    size_t strands = 0, strandsUsed = 0, strandsSkipped = 0; // skipped: < 2 points or no length
    size_t pointsInside = 0, pointsPulledIn = 0, pointsCut = 0, strandsDropped = 0;
    size_t clustersPushedOut = 0;
    int clusteringIterations = 0;
    double widestSpread = 0.0; // the widest lock's spread (lockSpread), model units
    bool errorMet = true;      // with maxError: every lock within it
    double clusterSeconds = 0.0, fitSeconds = 0.0, bakeSeconds = 0.0;
};

struct HairFit {
    std::vector<FittedCluster> clusters;
    std::vector<uint32_t> clusterTexture; // index into textures, per cluster
    std::vector<texelgen::FuzzyTexture> textures;
    glm::dvec3 boundsMin{0.0}, boundsMax{0.0}; // the model's points
    glm::vec3 hairColor{0.32f, 0.19f, 0.09f};  // the model's mean colour, if it has colours
    HairFitStats stats;
};

// `name` goes into errors and the textures' provenance.
Result<HairFit> fitHair(const StrandModel& model, const HairFitOptions& options,
                        const Obstacle* obstacle = nullptr, const std::string& name = "model");

} // namespace vkh::fit
