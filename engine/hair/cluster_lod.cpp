#include "engine/hair/cluster_lod.h"

#include "common/budget.h"
#include "engine/geometry/generalized_cylinder.h"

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
    return clampedTo<uint32_t>(std::ceil(std::sqrt(2.0f * sag / thick) - 1e-3f), 1u, 8u);
}

uint32_t stretchDisks(float cellsAlong) {
    return clampedTo<uint32_t>(std::ceil(cellsAlong / 8.0f), 1u, kMaxDisksPerStretch);
}

ClusterStretches ClusterStretches::from(const ClusterRings& r) {
    ClusterStretches st;
    st.firstRing = r.stretchFirstRing;
    st.rings = r.rings;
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

namespace {

// One span: stretches [first, first + count) of one cluster, rings
// firstRing[first] … firstRing[first] + count.
struct Span {
    uint32_t first = 0, count = 1;
};

glm::vec3 xyz(const glm::vec4& v) {
    return glm::vec3(v);
}

// The contour of ring r as the slice pass places it: centre, the axes scaled
// by the radii, and the bend's offset at the wide axis's end (cluster_slice.comp
// ringPoint). A point of the contour is centre + x·axisN + y·axisB − y²·bendN
// with |x|, |y| ≤ 1, so the sum of these vectors' deviations bounds its own.
struct Contour {
    glm::vec3 centre, axisN, axisB, bendN;
};
Contour contourOf(const gpu::ClusterRing& r) {
    const float wide = r.normal.w * r.binormal.w;
    return {xyz(r.origin), xyz(r.normal) * r.normal.w, xyz(r.binormal) * wide,
            xyz(r.normal) * (0.5f * r.shape.x * wide * wide)};
}

// How far ring i lies from where the quads from ring a to ring b put it
// (fraction t between them), in world units; and whether its frame is within
// kSpanFrameDegrees of theirs.
float contourDeviation(const Contour& a, const Contour& b, const Contour& c, float t) {
    auto dev = [&](glm::vec3 Contour::*m) { return glm::length(c.*m - glm::mix(a.*m, b.*m, t)); };
    return dev(&Contour::centre) + dev(&Contour::axisN) + dev(&Contour::axisB) +
           dev(&Contour::bendN);
}
bool frameFollows(const gpu::ClusterRing& a, const gpu::ClusterRing& b, const gpu::ClusterRing& c,
                  float t) {
    const float cosMax = std::cos(glm::radians(kSpanFrameDegrees));
    auto close = [&](glm::vec3 va, glm::vec3 vb, glm::vec3 vc) {
        const glm::vec3 m = glm::mix(va, vb, t);
        const float len = glm::length(m);
        return len > 1e-6f && glm::dot(m / len, vc) >= cosMax;
    };
    return close(xyz(a.normal), xyz(b.normal), xyz(c.normal)) &&
           close(xyz(a.binormal), xyz(b.binormal), xyz(c.binormal));
}

// Stretches joined into spans, greedily from each cluster's root: a span
// grows while every ring it skips stays within `pixels` (at that ring's depth),
// its texture slides round the contour by no more, and its frame follows.
// pixels 0: one span a stretch.
std::vector<Span> joinStretches(const ClusterStretches& st, const RenderSettings& s, float pixels,
                                double pixelsPerWorld) {
    const uint32_t n = st.size();
    std::vector<Span> spans;
    spans.reserve(n);
    const glm::vec3 eye = s.camera.eye, fwd = s.camera.forward();
    // World units a pixel covers at ring r's depth (at least the near plane's).
    auto worldPerPixel = [&](const gpu::ClusterRing& r) {
        const float depth = std::max(glm::dot(xyz(r.origin) - eye, fwd), 1e-3f);
        return float(depth / pixelsPerWorld);
    };
    // The contour angle nearest the eye in ring r's own frame (cluster_slice.comp
    // nearestAngle): each ring places its chords, and their texture
    // coordinates, from it.
    auto nearestAngle = [&](const gpu::ClusterRing& r) {
        const glm::vec3 toEye = eye - xyz(r.origin);
        return std::atan2(glm::dot(toEye, xyz(r.binormal)) / std::max(r.binormal.w, 1e-6f),
                          glm::dot(toEye, xyz(r.normal)));
    };
    // Where the span's quads put a skipped ring's texture, against where that
    // ring would: the nearest angles interpolate, and the texture slides round
    // the contour by the difference, so many world units at its widest radius.
    auto textureSlide = [&](uint32_t ra, uint32_t rb, uint32_t rc, float t) {
        const float na = nearestAngle(st.rings[ra]);
        auto wrapped = [](float d) { return std::remainder(d, 2.0f * 3.14159265f); };
        const float nb = na + wrapped(nearestAngle(st.rings[rb]) - na);
        const float nc = na + wrapped(nearestAngle(st.rings[rc]) - na);
        const gpu::ClusterRing& c = st.rings[rc];
        return std::fabs(nc - glm::mix(na, nb, t)) * c.normal.w * std::max(1.0f, c.binormal.w);
    };
    // Stretches seen near their axis get disks, weighted by that axis: they
    // stay on their own (joined, the span's axis would weigh them).
    auto endOn = [&](uint32_t j) {
        const glm::vec3 toEye = eye - st.middle[j];
        const float d = glm::length(toEye);
        return d > 0.0f && axialWeight(std::fabs(glm::dot(toEye, st.axis[j])) / d) > 0.0f;
    };
    for (uint32_t i = 0; i < n;) {
        Span sp{i, 1};
        if (pixels > 0.0f && !st.rings.empty() && !endOn(i)) {
            const uint32_t ra = st.firstRing[i];
            const Contour ca = contourOf(st.rings[ra]);
            // Try one more stretch while it is the same cluster's next one.
            while (sp.count < kMaxSpan && i + sp.count < n &&
                   st.cluster[i + sp.count] == st.cluster[i] &&
                   st.firstRing[i + sp.count] == ra + sp.count && !endOn(i + sp.count)) {
                const uint32_t rb = ra + sp.count + 1;
                const Contour cb = contourOf(st.rings[rb]);
                bool ok = true;
                for (uint32_t rc = ra + 1; rc < rb && ok; ++rc) {
                    const float t = float(rc - ra) / float(rb - ra);
                    const gpu::ClusterRing& c = st.rings[rc];
                    const float tolerance = pixels * worldPerPixel(c);
                    ok = contourDeviation(ca, cb, contourOf(c), t) <= tolerance &&
                         textureSlide(ra, rb, rc, t) <= tolerance &&
                         frameFollows(st.rings[ra], st.rings[rb], c, t);
                }
                if (!ok)
                    break;
                ++sp.count;
            }
        }
        spans.push_back(sp);
        i += sp.count;
    }
    return spans;
}

} // namespace

StretchPlan planStretches(const ClusterStretches& st, const RenderSettings& s, float slicePixels,
                          bool allowDisks) {
    const double pixelsPerWorld = s.camera.pixelsPerUnit(s.height);
    // Spans follow the slices' level of detail: none at full (thesis) detail.
    // The span tolerance is in output pixels, as slicePixels (scaled with it
    // when supersampling).
    const float spanPixels = slicePixels > 0.0f && s.clusterSlicePixels > 0.0f
                                 ? s.clusterSpanPixels * slicePixels / s.clusterSlicePixels
                                 : 0.0f;
    const std::vector<Span> spans = joinStretches(st, s, spanPixels, pixelsPerWorld);
    const uint32_t n = uint32_t(spans.size());
    // Each span as one stretch: its end rings, its widest radius and pieces.
    std::vector<glm::vec3> middle(n), axis(n);
    std::vector<float> radius(n, 0.0f), cellsAlong(n);
    std::vector<uint32_t> pieces(n, 1), cluster(n);
    for (uint32_t i = 0; i < n; ++i) {
        const Span& sp = spans[i];
        const uint32_t last = sp.first + sp.count - 1;
        cluster[i] = st.cluster[sp.first];
        for (uint32_t j = sp.first; j <= last; ++j) {
            radius[i] = std::max(radius[i], st.radius[j]);
            pieces[i] = std::max(pieces[i], st.pieces[j]);
        }
        if (sp.count == 1) {
            middle[i] = st.middle[sp.first], axis[i] = st.axis[sp.first];
            cellsAlong[i] = st.cellsAlong[sp.first];
            continue;
        }
        const gpu::ClusterRing &a = st.rings[st.firstRing[sp.first]],
                               &b = st.rings[st.firstRing[sp.first] + sp.count];
        middle[i] = 0.5f * (xyz(a.origin) + xyz(b.origin));
        const glm::vec3 d = xyz(b.origin) - xyz(a.origin);
        const float len = glm::length(d);
        axis[i] = len > 0.0f ? d / len : glm::vec3(0.0f, 0.0f, 1.0f);
        cellsAlong[i] =
            len * a.params.y / (2.0f * std::max(1e-6f, 0.5f * (a.normal.w + b.normal.w)));
    }
    std::vector<uint32_t> order(n);
    std::vector<float> dist(n);
    for (uint32_t i = 0; i < n; ++i) {
        order[i] = i;
        dist[i] = glm::dot(middle[i] - s.camera.eye, s.camera.forward());
    }
    // Far to near (near to far when testing the sorting path).
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        return s.reverseSliceOrder ? dist[a] < dist[b] : dist[a] > dist[b];
    });
    const uint32_t k = clusterSlicesForDegrees(s.clusterSliceDegrees);
    // A stretch D pixels across gets ⌈D / pixels⌉ slices (4 at least, k at
    // most), packed one after another.
    // One count a cluster (its spans' mean, weighted by the stretches each
    // joins, rounded up), so that neighbouring spans' slices meet at their
    // shared ring; the mean rather than the largest, so a long cluster's far
    // end does not pay for its near one.
    const size_t clusters = st.cluster.empty() ? 0 : st.cluster.back() + 1;
    std::vector<uint32_t> clusterSum(clusters, 0), clusterStretches(clusters, 0);
    for (uint32_t i = 0; i < n; ++i) {
        uint32_t used = k;
        if (slicePixels > 0.0f && dist[i] > 1e-4f) {
            double px = 2.0 * radius[i] * pixelsPerWorld / dist[i];
            used = clampedTo<uint32_t>(std::ceil(px / slicePixels), std::min(4u, k), k);
        }
        clusterSum[cluster[i]] += used * spans[i].count;
        clusterStretches[cluster[i]] += spans[i].count;
    }
    std::vector<uint32_t> clusterUsed(clusters, k);
    for (size_t c = 0; c < clusters; ++c)
        if (clusterStretches[c] > 0)
            clusterUsed[c] = (clusterSum[c] + clusterStretches[c] - 1) / clusterStretches[c];
    // Merged slices follow the level of detail: none at full (thesis) detail.
    const uint32_t merge = slicePixels > 0.0f
                               ? std::clamp(s.clusterSliceMerge, 1u, uint32_t(VKH_MAX_SLICE_MERGE))
                               : 1u;
    StretchPlan plan;
    plan.merge = merge;
    plan.perStretch.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t j = order[i];
        const uint32_t used = clusterUsed[cluster[j]];
        const glm::vec3 toEye = s.camera.eye - middle[j];
        const float eyeDist = glm::length(toEye);
        const float cosAxis = eyeDist > 0.0f ? std::fabs(glm::dot(toEye, axis[j])) / eyeDist : 0.0f;
        // Disks follow the level of detail too: at most half the stretch's
        // slice count (a thin cluster is many cells long for its width, and
        // 40 of them gathered at a tie would otherwise stack 8 disks a stretch).
        const uint32_t disks = allowDisks && axialWeight(cosAxis) > 0.0f
                                   ? std::min(stretchDisks(cellsAlong[j]), std::max(1u, used / 2))
                                   : 0u;
        plan.perStretch[i] =
            glm::uvec4(st.firstRing[spans[j].first], plan.slots, used,
                       pieces[j] | spans[j].count << 8 | disks << 16 | merge << 24);
        plan.slots += stretchSlots(plan.perStretch[i]);
        plan.slices += used + disks;
        plan.drawnSlices += (used + merge - 1) / merge + disks;
        plan.disks += disks;
    }
    return plan;
}

uint64_t coarsestSlots(const ClusterStretches& st, const RenderSettings& s) {
    const uint32_t merge = std::clamp(s.clusterSliceMerge, 1u, uint32_t(VKH_MAX_SLICE_MERGE));
    const uint32_t used =
        (std::min(4u, clusterSlicesForDegrees(s.clusterSliceDegrees)) + merge - 1) / merge;
    uint64_t slots = 0;
    for (uint32_t i = 0; i < st.size(); ++i)
        slots += uint64_t(used) * st.pieces[i];
    return slots;
}

} // namespace vkh
