#pragma once
// What a frame drew and what it cost, and the one place that formats it (the
// CLI's --stats and --json, the viewer's panel and title).
//
//   FrameStats st;  renderer.render(settings, placement, &st);
//   std::puts(describeCounts(st, w, h).c_str());
#include <cstdint>
#include <json/value.h>
#include <string>

namespace vkh {

struct FrameStats {
    // Samples a pixel along each axis (RenderSettings::supersample): the
    // counts below are of samples, the frame's size times this squared.
    uint32_t supersample = 1;
    uint32_t slices = 0;
    // Triangles the cluster slices make (a bent slice is several quads; a
    // disk is kDiskSlots quads): what a CPU driver's set-up pays for.
    uint64_t sliceTriangles = 0;
    // Rasterized by the append pass (all buckets), counted exactly — only in
    // frames with RenderSettings::fullListStats where pipeline statistics
    // exist (counting costs an atomic a fragment), otherwise 0.
    uint64_t fragments = 0;
    // The same from a pipeline-statistics query, free but approximate: it may
    // include helper invocations (lavapipe's does, ~10% more). 0 if unsupported.
    uint64_t fragmentInvocations = 0;
    uint64_t nodes = 0;       // appended to lists (all buckets)
    uint64_t walkedNodes = 0; // read by resolve (whole lists only with fullListStats)
    uint32_t longestList = 0;
    uint64_t tailNodes = 0;    // nodes past the exact-sort limit
    uint64_t sortedPixels = 0; // pixels whose lists arrived out of order and were sorted
    uint32_t buckets = 0;      // 1 when everything fit at once
    uint64_t hairPixels = 0;   // pixels (samples) whose lists hold a node: what hair covers
    // Coverage report: pixels where a mesh region hair grows from is the
    // nearest mesh, and those of them under hair of opacity < 0.5.
    uint64_t regionPixels = 0, regionBarePixels = 0;
    double bareFraction() const {
        return regionPixels ? double(regionBarePixels) / double(regionPixels) : 0.0;
    }
    uint32_t overflowedPasses = 0;
    uint64_t nodeCapacity = 0;
    double meshMs = 0, sliceMs = 0, countMs = 0, appendMs = 0, resolveMs = 0; // GPU timestamps
    double gpuMs = 0;  // mesh + slice + count + append + resolve
    double wallMs = 0; // host time for the whole frame, readback included
};

// "512x512: 9700 slices, 1.2 M fragments, ..." (exact counts).
std::string describeCounts(const FrameStats& st, uint32_t width, uint32_t height);
// "GPU: mesh 1.20 ms, slice ..., total ...; wall ..."
std::string describeTimes(const FrameStats& st);
// "coverage: ..." or empty when no hair region is visible.
std::string describeCoverage(const FrameStats& st);
// Short, for the viewer: fragments (exact, or "~" the free estimate), longest
// list (or walked), buckets.
std::string describeBrief(const FrameStats& st, bool exact);
Json::Value statsJson(const FrameStats& st, uint32_t width, uint32_t height);

} // namespace vkh
