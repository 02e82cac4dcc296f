#include "texelgen/baker.h"

#include "common/json_doc.h"
#include "common/parallel.h"
#include "common/progress.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <glm/geometric.hpp>
#include <thread>

namespace vkh::texelgen {
namespace {
constexpr float kMarchShare = 0.3f; // of BakeOptions::fraction
double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
} // namespace

int resolveThreads(int requested) {
    if (requested > 0)
        return requested;
    return int(std::max(1u, std::thread::hardware_concurrency()));
}

BakeResult bakeStrands(GridDims dims, std::vector<Strand> strands, FilterSettings filter,
                       const std::string& provenance, const BakeOptions& options) {
    BakeResult r;
    r.strands = std::move(strands);
    r.stats.strands = r.strands.size();
    const int threads = resolveThreads(options.threads);
    auto t0 = std::chrono::steady_clock::now();

    std::vector<std::vector<CellVisit>> visits(r.strands.size());
    std::vector<size_t> solved(r.strands.size(), 0);
    {
        Progress progress(options.progressLabel + ": marching cells", r.strands.size(),
                          options.progress);
        std::atomic<size_t> next{0}, marched{0};
        auto worker = [&] {
            for (;;) {
                size_t i = next.fetch_add(1);
                if (i >= r.strands.size())
                    break;
                const Strand& s = r.strands[i];
                CardinalSpline spline(s.points, s.tension);
                solved[i] =
                    marchStrand(spline, dims, float(s.opacity), visits[i], s.opacityByLength);
                progress.advance();
                if (options.fraction)
                    options.fraction->store(kMarchShare * float(marched.fetch_add(1) + 1) /
                                            float(r.strands.size()));
            }
        };
        runOnThreads(threads, worker);
    }
    for (size_t i = 0; i < visits.size(); ++i) {
        r.stats.visits += visits[i].size();
        r.stats.crossingsSolved += solved[i];
    }
    r.stats.marchSeconds = since(t0);

    auto t1 = std::chrono::steady_clock::now();
    VolumeStats vs;
    {
        struct Report {
            Progress progress;
            std::atomic<float>* fraction;
            uint32_t slices;
            std::atomic<uint32_t> done{0};
        } report{Progress(options.progressLabel + ": building volume", dims.nz, options.progress),
                 options.fraction, dims.nz};
        r.texture = buildTexture(
            dims, visits, filter, threads, &vs,
            [](void* p) {
                auto* rep = static_cast<Report*>(p);
                rep->progress.advance();
                if (rep->fraction)
                    rep->fraction->store(kMarchShare + (1.0f - kMarchShare) *
                                                           float(rep->done.fetch_add(1) + 1) /
                                                           float(rep->slices));
            },
            &report);
    }
    r.texture.provenance = provenance;
    r.stats.depositedDensity = vs.depositedDensity;
    r.stats.totalDensityExact = vs.totalDensityExact;
    r.stats.volumeSeconds = since(t1);
    // Peak: visits twice (per strand and bucketed), the output, slice buffers.
    r.stats.workingBytes = 2 * r.stats.visits * sizeof(CellVisit) + dims.cells() * 6 +
                           size_t(threads) * dims.nx * dims.ny * 8 * sizeof(float);
    return r;
}

BakeResult bakeRecipe(const BakeRecipe& recipe, const BakeOptions& options) {
    auto t0 = std::chrono::steady_clock::now();
    GrowthStats gs;
    std::vector<Strand> strands = growStrands(recipe, &gs);
    double grow = since(t0);
    Json::Value prov(Json::objectValue);
    prov["generator"] = "fzt-bake";
    prov["recipe"] = recipeToJson(recipe);
    BakeResult r = bakeStrands({recipe.resolution[0], recipe.resolution[1], recipe.resolution[2]},
                               std::move(strands), {recipe.filter, recipe.sigma},
                               jsonToCompactString(prov), options);
    r.stats.roots = gs.roots;
    r.stats.growSeconds = grow;
    return r;
}

} // namespace vkh::texelgen
