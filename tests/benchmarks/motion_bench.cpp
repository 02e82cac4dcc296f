// One simulation step of clusters grown on the head (issue #24: 45 clusters
// ≤ 1 ms, 200 ≤ 5 ms), the head turning, against its mesh. Run:
//   build/tests/benchmarks/motion_bench
#include "engine/geometry/gltf_mesh.h"
#include "engine/geometry/mesh_distance.h"
#include "engine/grooming/cluster_growth.h"
#include "engine/motion/cluster_dynamics.h"

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

using namespace vkh;

namespace {
const LoadedMesh& head() {
    static LoadedMesh m =
        *loadGltf(std::string(VKHAIR_SOURCE_DIR) + "/scenes/assets/head/head.glb");
    return m;
}

// Steps the grown clusters while the head turns 1° a step about y.
void BM_Step(benchmark::State& state) {
    GrowRule r;
    r.count = uint32_t(state.range(0)), r.seed = 11, r.length = 0.32, r.gravity = 0.7;
    r.flatten = 2;
    auto d = *MeshDistance::build(head().primitives);
    const std::vector<SceneCluster> hair = *growClusters(r, head().find("scalp"), *d, 2);
    ClusterDynamics sim(hair, d.get());
    size_t points = 0;
    for (const SceneCluster& c : hair)
        points += c.shape.trajectory.size();
    int n = 0;
    double least = 1e9, stretched = 0.0;
    for (auto _ : state) {
        ++n;
        sim.step(glm::rotate(glm::dmat4(1.0), glm::radians(double(n % 360)), glm::dvec3(0, 1, 0)));
        if (n % 16 == 0) { // every 16th step measured, untimed
            state.PauseTiming();
            least = std::min(least, sim.leastClearance());
            stretched = std::max(stretched, sim.lengthError());
            state.ResumeTiming();
        }
    }
    state.counters["clusters"] = double(hair.size());
    state.counters["points"] = double(points);
    state.counters["leastClearance_mm"] = 1e3 * least;
    state.counters["lengthError_pct"] = 100.0 * stretched;
}
} // namespace

BENCHMARK(BM_Step)->Arg(45)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
