#include "engine/hair/frame_stats.h"

#include "shared/gpu_types.h"

#include <cstdio>

namespace vkh {

namespace {
template <class... A> std::string format(const char* fmt, A... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, fmt, args...);
    return buf;
}
using ull = unsigned long long;
} // namespace

std::string describeCounts(const FrameStats& st, uint32_t width, uint32_t height) {
    const std::string samples = st.supersample > 1
                                    ? format(" (antialias %u: %ux%u samples)", st.supersample,
                                             width * st.supersample, height * st.supersample)
                                    : std::string();
    return format("%ux%u%s: %u slices (%llu triangles), %llu fragments, %llu nodes, longest list "
                  "%u, %llu pixels "
                  "sorted, %llu tail nodes, %u bucket(s)%s",
                  width, height, samples.c_str(), st.slices, ull(st.sliceTriangles),
                  ull(st.fragments), ull(st.nodes), st.longestList, ull(st.sortedPixels),
                  ull(st.tailNodes), st.buckets, st.overflowedPasses ? " after overflow" : "") +
           (st.hairPixels ? format("; hair covers %llu %s, %.1f fragments and %.1f nodes each",
                                   ull(st.hairPixels), st.supersample > 1 ? "samples" : "pixels",
                                   double(st.fragments) / double(st.hairPixels),
                                   double(st.nodes) / double(st.hairPixels))
                          : std::string());
}

std::string describeTimes(const FrameStats& st) {
    return format("GPU: mesh %.2f ms, slice %.2f ms, count %.2f ms, append %.2f ms, resolve %.2f "
                  "ms, total %.2f ms; wall %.2f ms",
                  st.meshMs, st.sliceMs, st.countMs, st.appendMs, st.resolveMs, st.gpuMs,
                  st.wallMs);
}

std::string describeCoverage(const FrameStats& st) {
    if (!st.regionPixels)
        return {};
    return format("coverage: %.1f%% of %llu visible hair-region pixels under hair of opacity < 0.5",
                  100.0 * st.bareFraction(), ull(st.regionPixels));
}

std::string describeBrief(const FrameStats& st, bool exact) {
    return format("%s%llu frags, %llu nodes, longest %s %u, %u bucket(s)", exact ? "" : "~",
                  ull(exact ? st.fragments : st.fragmentInvocations), ull(st.nodes),
                  exact ? "list" : "walked", st.longestList, st.buckets);
}

Json::Value statsJson(const FrameStats& st, uint32_t width, uint32_t height) {
    Json::Value j(Json::objectValue);
    j["width"] = width;
    j["height"] = height;
    j["antialias"] = st.supersample; // the counts are of its n² samples a pixel
    j["slices"] = st.slices;
    j["sliceTriangles"] = Json::UInt64(st.sliceTriangles);
    j["fragments"] = Json::UInt64(st.fragments);
    j["fragmentInvocations"] = Json::UInt64(st.fragmentInvocations);
    j["nodes"] = Json::UInt64(st.nodes);
    j["longestList"] = st.longestList;
    j["walkedNodes"] = Json::UInt64(st.walkedNodes);
    j["tailNodes"] = Json::UInt64(st.tailNodes);
    j["sortedPixels"] = Json::UInt64(st.sortedPixels);
    j["buckets"] = st.buckets;
    // Pixels (samples) hair covers: the lists that hold a node.
    j["hairPixels"] = Json::UInt64(st.hairPixels);
    if (st.hairPixels) {
        j["fragmentsPerHairPixel"] = double(st.fragments) / double(st.hairPixels);
        j["nodesPerHairPixel"] = double(st.nodes) / double(st.hairPixels);
    }
    j["overflowedPasses"] = st.overflowedPasses;
    j["nodeCapacity"] = Json::UInt64(st.nodeCapacity);
    j["nodePoolBytesPerPixel"] = double(st.nodeCapacity) * double(gpu::kNodeBytes) /
                                 (double(width) * height * st.supersample * st.supersample);
    j["meshMs"] = st.meshMs;
    j["sliceMs"] = st.sliceMs;
    j["countMs"] = st.countMs;
    j["appendMs"] = st.appendMs;
    j["resolveMs"] = st.resolveMs;
    j["gpuMs"] = st.gpuMs;
    j["wallMs"] = st.wallMs;
    if (st.regionPixels) {
        j["regionPixels"] = Json::UInt64(st.regionPixels);
        j["regionBarePixels"] = Json::UInt64(st.regionBarePixels);
        j["regionBareFraction"] = st.bareFraction();
    }
    return j;
}

} // namespace vkh
