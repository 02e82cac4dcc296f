// Reading strand files: a 10 MB .hair (issue goal: under 100 ms), from disk
// (page cache) through every check, and the parse alone from memory.
#include "interchange/strand_files.h"

#include <benchmark/benchmark.h>
#include <cmath>
#include <filesystem>

using namespace vkh;

namespace {

// 11 200 strands of 32 points with thickness and colour: 10.0 MB.
StrandModel tenMegabytes() {
    StrandModel m;
    for (int s = 0; s < 11200; ++s) {
        m.counts.push_back(32);
        for (int k = 0; k < 32; ++k) {
            m.points.push_back(
                {std::sin(0.1f * float(s)), -0.01f * float(k), std::cos(0.1f * float(s))});
            m.thickness.push_back(7e-5f);
            m.color.push_back({0.3f, 0.2f, 0.1f});
        }
    }
    return m;
}

void BM_ReadCyHair10MB(benchmark::State& state) {
    const std::string path =
        (std::filesystem::temp_directory_path() / "strand_io_bench.hair").string();
    const StrandModel m = tenMegabytes();
    if (!writeCyHair(path, m)) {
        state.SkipWithError("cannot write the test file");
        return;
    }
    size_t points = 0;
    for (auto _ : state) {
        auto r = readStrandFile(path);
        points = r ? r->points.size() : 0;
        benchmark::DoNotOptimize(points);
    }
    state.counters["MB"] = double(std::filesystem::file_size(path)) / 1e6;
    state.counters["points"] = double(points);
    std::filesystem::remove(path);
}
BENCHMARK(BM_ReadCyHair10MB)->Unit(benchmark::kMillisecond);

void BM_ParseCyHair10MB(benchmark::State& state) {
    const std::vector<uint8_t> bytes = serializeCyHair(tenMegabytes());
    for (auto _ : state) {
        auto r = parseCyHair(bytes.data(), bytes.size(), "mem.hair");
        benchmark::DoNotOptimize(r);
    }
    state.counters["MB"] = double(bytes.size()) / 1e6;
}
BENCHMARK(BM_ParseCyHair10MB)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
