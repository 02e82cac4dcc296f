#include "engine/hair/cluster_lod.h"

#include "engine/scene/generalized_cylinder.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace vkh {

uint32_t clusterSlicesForDegrees(float degrees) {
    // (The same expression as ever, so that counts at exact boundaries do not move.)
    return uint32_t(clusterSliceCount(std::max(0.5, double(degrees)) * 3.14159265358979 / 180.0));
}

uint32_t clusterSlicePieces(const gpu::ClusterRing& a, const gpu::ClusterRing& b) {
    // Enough pieces that each one's sag (the whole sag / pieces²) is under a
    // quarter of the thickness, the size of the texture's own detail.
    const float wide = std::max(a.normal.w * a.binormal.w, b.normal.w * b.binormal.w);
    const float sag = 0.5f * std::max(std::fabs(a.shape.x), std::fabs(b.shape.x)) * wide * wide;
    const float thick = std::max(1e-6f, std::min(a.normal.w, b.normal.w));
    return std::clamp(uint32_t(std::ceil(std::sqrt(2.0f * sag / thick) - 1e-3f)), 1u, 8u);
}

uint32_t stretchDisks(float cellsAlong) {
    return std::clamp(uint32_t(std::ceil(cellsAlong / 8.0f)), 1u, kMaxDisksPerStretch);
}

ClusterStretches ClusterStretches::from(const ClusterRings& r) {
    ClusterStretches st;
    st.firstRing = r.stretchFirstRing;
    for (uint32_t first : r.stretchFirstRing) {
        // A cluster's stretches are consecutive and share their rings.
        const bool continues =
            !st.cluster.empty() && first == st.firstRing[st.cluster.size() - 1] + 1;
        st.cluster.push_back(st.cluster.empty() ? 0 : st.cluster.back() + (continues ? 0 : 1));
        const gpu::ClusterRing &a = r.rings[first], &b = r.rings[first + 1];
        st.middle.push_back(0.5f * (glm::vec3(a.origin) + glm::vec3(b.origin)));
        const float wide = std::max(a.normal.w * a.binormal.w, b.normal.w * b.binormal.w);
        st.radius.push_back(std::max(wide, std::max(a.normal.w, b.normal.w)));
        st.pieces.push_back(clusterSlicePieces(a, b));
        const glm::vec3 d = glm::vec3(b.origin) - glm::vec3(a.origin);
        const float len = glm::length(d);
        st.axis.push_back(len > 0.0f ? d / len : glm::vec3(0.0f, 0.0f, 1.0f));
        const float radius = std::max(1e-6f, 0.5f * (a.normal.w + b.normal.w));
        st.cellsAlong.push_back(len * a.params.y / (2.0f * radius));
    }
    return st;
}

StretchPlan planStretches(const ClusterStretches& st, const RenderSettings& s, float slicePixels,
                          bool allowDisks) {
    const uint32_t n = st.size();
    std::vector<uint32_t> order(n);
    std::vector<float> dist(n);
    for (uint32_t i = 0; i < n; ++i) {
        order[i] = i;
        dist[i] = glm::dot(st.middle[i] - s.camera.eye, s.camera.forward());
    }
    // Far to near (near to far when testing the sorting path).
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        return s.reverseSliceOrder ? dist[a] < dist[b] : dist[a] > dist[b];
    });
    const uint32_t k = clusterSlicesForDegrees(s.clusterSliceDegrees);
    // A stretch D pixels across gets ⌈D / pixels⌉ slices (4 at least, k at
    // most), packed one after another.
    const double pixelsPerWorld =
        0.5 * s.height / std::tan(0.5 * glm::radians(double(s.camera.fovYDegrees)));
    // One count a cluster (its stretches' mean, rounded up), so that
    // neighbouring stretches' slices meet at their shared ring; the mean
    // rather than the largest, so a long cluster's far end does not pay for
    // its near one.
    const size_t clusters = st.cluster.empty() ? 0 : st.cluster.back() + 1;
    std::vector<uint32_t> clusterSum(clusters, 0), clusterStretches(clusters, 0);
    for (uint32_t i = 0; i < n; ++i) {
        uint32_t used = k;
        if (slicePixels > 0.0f && dist[i] > 1e-4f) {
            double px = 2.0 * st.radius[i] * pixelsPerWorld / dist[i];
            used = std::clamp(uint32_t(std::ceil(px / slicePixels)), std::min(4u, k), k);
        }
        clusterSum[st.cluster[i]] += used;
        ++clusterStretches[st.cluster[i]];
    }
    std::vector<uint32_t> clusterUsed(clusters, k);
    for (size_t c = 0; c < clusters; ++c)
        if (clusterStretches[c] > 0)
            clusterUsed[c] = (clusterSum[c] + clusterStretches[c] - 1) / clusterStretches[c];
    StretchPlan plan;
    plan.perStretch.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t used = clusterUsed[st.cluster[order[i]]];
        const uint32_t j = order[i], pieces = st.pieces[j];
        const glm::vec3 toEye = s.camera.eye - st.middle[j];
        const float eyeDist = glm::length(toEye);
        const float cosAxis =
            eyeDist > 0.0f ? std::fabs(glm::dot(toEye, st.axis[j])) / eyeDist : 0.0f;
        // Disks follow the level of detail too: at most half the stretch's
        // slice count (a thin cluster is many cells long for its width, and
        // 40 of them gathered at a tie would otherwise stack 8 disks a stretch).
        const uint32_t disks =
            allowDisks && axialWeight(cosAxis) > 0.0f
                ? std::min(stretchDisks(st.cellsAlong[j]), std::max(1u, used / 2))
                : 0u;
        plan.perStretch[i] = glm::uvec4(st.firstRing[j], plan.slots, used, pieces | disks << 16);
        plan.slots += stretchSlots(plan.perStretch[i]);
        plan.slices += used + disks;
        plan.disks += disks;
    }
    return plan;
}

uint64_t coarsestSlots(const ClusterStretches& st, const RenderSettings& s) {
    const uint32_t used = std::min(4u, clusterSlicesForDegrees(s.clusterSliceDegrees));
    uint64_t slots = 0;
    for (uint32_t i = 0; i < st.size(); ++i)
        slots += uint64_t(used) * st.pieces[i];
    return slots;
}

} // namespace vkh
