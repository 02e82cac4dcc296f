// Growth of 200 clusters on the head (issue: under 0.5 s with the distance
// structure built, under 0.1 s with it cached). Run:
//   build/tests/benchmarks/growth_bench
#include "engine/geometry/gltf_mesh.h"
#include "engine/geometry/mesh_distance.h"
#include "engine/grooming/cluster_growth.h"

#include <benchmark/benchmark.h>

using namespace vkh;

namespace {
const LoadedMesh& head() {
    static LoadedMesh m =
        *loadGltf(std::string(VKHAIR_SOURCE_DIR) + "/scenes/assets/head/head.glb");
    return m;
}
GrowRule rule200() {
    GrowRule r;
    r.count = 200, r.seed = 1, r.length = 0.3, r.gravity = 0.8, r.flatten = 2;
    r.parting = true;
    return r;
}

void BM_BuildDistance(benchmark::State& state) {
    for (auto _ : state)
        benchmark::DoNotOptimize(MeshDistance::build(head().primitives));
}
void BM_Grow200Cached(benchmark::State& state) {
    auto d = *MeshDistance::build(head().primitives);
    for (auto _ : state)
        benchmark::DoNotOptimize(growClusters(rule200(), head().find("scalp"), *d, 2));
}
void BM_Grow200WithDistance(benchmark::State& state) {
    for (auto _ : state) {
        auto d = *MeshDistance::build(head().primitives);
        benchmark::DoNotOptimize(growClusters(rule200(), head().find("scalp"), *d, 2));
    }
}
} // namespace

BENCHMARK(BM_BuildDistance)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Grow200Cached)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Grow200WithDistance)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
