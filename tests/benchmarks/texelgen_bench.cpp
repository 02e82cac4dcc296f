// Bake benchmarks (issue #2). Figures go to docs/BENCHMARKS.md:
//   build/tests/benchmarks/texelgen_bench --benchmark_counters_tabular=true
#include "texelgen/baker.h"

#include <benchmark/benchmark.h>
#include <sys/resource.h>

using namespace vkh::texelgen;

namespace {
BakeRecipe curly(uint32_t res, double d, PoissonMode mode, uint32_t darts) {
    BakeRecipe r = *presetRecipe("curly");
    r.resolution = {res, res, res};
    r.roots = {d, mode, darts};
    return r;
}
void report(benchmark::State& state, const BakeResult& r) {
    state.counters["strands"] = double(r.stats.strands);
    state.counters["visits"] = double(r.stats.visits);
    state.counters["strands/s"] =
        benchmark::Counter(double(r.stats.strands), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["cells/s"] =
        benchmark::Counter(double(r.stats.visits), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["grow_ms"] = r.stats.growSeconds * 1e3;
    state.counters["march_ms"] = r.stats.marchSeconds * 1e3;
    state.counters["volume_ms"] = r.stats.volumeSeconds * 1e3;
    state.counters["work_MiB"] = double(r.stats.workingBytes) / (1 << 20);
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    state.counters["maxrss_MiB"] = double(u.ru_maxrss) / 1024.0;
}

// Bakes `r` once per iteration on state.range(0) threads and reports the last.
void timeBake(benchmark::State& state, const BakeRecipe& r) {
    BakeOptions o;
    o.threads = int(state.range(0));
    BakeResult res;
    for (auto _ : state)
        res = bakeRecipe(r, o);
    report(state, res);
}

void BM_Curly64(benchmark::State& state) {
    timeBake(state, curly(64, 0.02, PoissonMode::kDarts, 1330));
}
BENCHMARK(BM_Curly64)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_Curly256(benchmark::State& state) {
    // About 5,000 strands: maximal Poisson coverage at d = 0.0118.
    BakeRecipe r = curly(256, 0.0118, PoissonMode::kMaximal, 0);
    r.clusterRadius = 2.0; // every root grows a strand
    timeBake(state, r);
}
BENCHMARK(BM_Curly256)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3);

// Marching cells against testing every cell against every strand, on a small
// case (16³, 40 strands), single thread.
std::vector<Strand> smallCase() {
    BakeRecipe r = curly(16, 0.12, PoissonMode::kDarts, 1330);
    auto s = growStrands(r);
    s.resize(std::min<size_t>(s.size(), 40));
    return s;
}
void BM_MarchingSmall(benchmark::State& state) {
    auto strands = smallCase();
    GridDims dims{16, 16, 16};
    size_t n = 0;
    for (auto _ : state) {
        std::vector<CellVisit> v;
        for (const auto& s : strands)
            marchStrand(CardinalSpline(s.points, s.tension), dims, 1.0f, v);
        n = v.size();
        benchmark::DoNotOptimize(v.data());
    }
    state.counters["cells"] = double(n);
}
BENCHMARK(BM_MarchingSmall)->Unit(benchmark::kMicrosecond);

void BM_BruteForceSmall(benchmark::State& state) {
    auto strands = smallCase();
    GridDims dims{16, 16, 16};
    size_t n = 0;
    for (auto _ : state) {
        n = 0;
        for (const auto& s : strands)
            n += bruteForceCells(CardinalSpline(s.points, s.tension), dims).size();
    }
    state.counters["cells"] = double(n);
}
BENCHMARK(BM_BruteForceSmall)->Unit(benchmark::kMicrosecond);
} // namespace

BENCHMARK_MAIN();
