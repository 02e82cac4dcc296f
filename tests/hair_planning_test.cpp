// What the renderer plans on the CPU: screen buckets, overflow splits and the
// cluster level of detail, checked against direct counts.
#include "engine/hair/bucket_plan.h"
#include "engine/hair/cluster_lod.h"
#include "shared/shared_types.h"

#include <cmath>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>
#include <random>

using namespace vkh;

namespace {

// Every pixel of the frame in exactly one rectangle.
void expectTiles(const std::vector<PixelRect>& rects, PixelRect frame) {
    std::vector<int> hits(size_t(frame.x1 - frame.x0) * (frame.y1 - frame.y0), 0);
    for (const PixelRect& r : rects) {
        ASSERT_LT(r.x0, r.x1);
        ASSERT_LT(r.y0, r.y1);
        ASSERT_GE(r.x0, frame.x0);
        ASSERT_LE(r.x1, frame.x1);
        ASSERT_GE(r.y0, frame.y0);
        ASSERT_LE(r.y1, frame.y1);
        for (uint32_t y = r.y0; y < r.y1; ++y)
            for (uint32_t x = r.x0; x < r.x1; ++x)
                ++hits[size_t(y - frame.y0) * (frame.x1 - frame.x0) + (x - frame.x0)];
    }
    for (size_t i = 0; i < hits.size(); ++i)
        ASSERT_EQ(hits[i], 1) << "pixel " << i;
}

uint64_t tileSum(const std::vector<uint32_t>& tiles, uint32_t tx, const PixelRect& r) {
    constexpr uint32_t T = VKH_COUNT_TILE;
    uint64_t sum = 0;
    for (uint32_t y = r.y0 / T; y < (r.y1 + T - 1) / T; ++y)
        for (uint32_t x = r.x0 / T; x < (r.x1 + T - 1) / T; ++x)
            sum += tiles[y * tx + x];
    return sum;
}

} // namespace

TEST(BucketPlan, EverythingFitsInOneBucket) {
    std::vector<uint32_t> tiles(4 * 3, 10);
    auto b = planBuckets(tiles.data(), 4, 3, 100, 70, 120);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(b[0], (PixelRect{0, 0, 100, 70}));
}

TEST(BucketPlan, BucketsTileTheFrameAndKeepTheirBudget) {
    std::mt19937 gen(7);
    auto rng = [&] { return uint32_t(gen()); };
    for (int trial = 0; trial < 50; ++trial) {
        const uint32_t w = 1 + rng() % 300, h = 1 + rng() % 300;
        const uint32_t tx = (w + VKH_COUNT_TILE - 1) / VKH_COUNT_TILE,
                       ty = (h + VKH_COUNT_TILE - 1) / VKH_COUNT_TILE;
        std::vector<uint32_t> tiles(tx * ty);
        for (uint32_t& t : tiles)
            t = rng() % 4 == 0 ? 0 : rng() % 1000; // empty tiles too
        const uint64_t budget = 200 + rng() % 3000;
        auto b = planBuckets(tiles.data(), tx, ty, w, h, budget);
        expectTiles(b, {0, 0, w, h});
        for (const PixelRect& r : b) {
            const bool oneTile = r.x1 - r.x0 <= VKH_COUNT_TILE && r.y1 - r.y0 <= VKH_COUNT_TILE;
            if (!oneTile) {
                EXPECT_LE(tileSum(tiles, tx, r), budget) << "trial " << trial;
            }
        }
    }
}

TEST(BucketPlan, OverflowSplitsTileTheBucketIntoEnoughParts) {
    const PixelRect r{32, 64, 232, 164}; // 200 × 100
    for (uint64_t needed : {1001ull, 2500ull, 9999ull, 100000ull}) {
        auto parts = splitOverflow(r, needed, 1000);
        expectTiles(parts, r);
        const uint64_t want = std::max<uint64_t>(2, (needed * 5 / 4 + 999) / 1000);
        EXPECT_GE(parts.size(), std::min<uint64_t>(want, r.area())) << needed;
        // About square in pixels: no part more than 4× as wide as tall or v.v.
        for (const PixelRect& p : parts) {
            const double aspect = double(p.x1 - p.x0) / double(p.y1 - p.y0);
            EXPECT_LT(aspect, 4.0);
            EXPECT_GT(aspect, 0.25);
        }
    }
    // A one-pixel-wide strip still splits, along its length.
    auto strip = splitOverflow({5, 0, 6, 40}, 3000, 1000);
    expectTiles(strip, {5, 0, 6, 40});
    EXPECT_GE(strip.size(), 2u);
}

TEST(ClusterLod, SlicesForDegreesIsHalfATurnOverTheStep) {
    EXPECT_EQ(clusterSlicesForDegrees(5.0f), 36u);
    EXPECT_EQ(clusterSlicesForDegrees(45.0f), 4u);
    EXPECT_EQ(clusterSlicesForDegrees(0.1f), 360u); // clamped to 0.5°
}

TEST(ClusterLod, StretchesFarToNearWithFewerSlicesWhenSmallOnScreen) {
    // Two clusters of two stretches each along the view axis, one near, one far.
    ClusterRings rings;
    auto ring = [](float z) {
        gpu::ClusterRing r{};
        r.origin = glm::vec4(0, 0, z, 0);
        r.normal = glm::vec4(1, 0, 0, 0.05f);
        r.binormal = glm::vec4(0, 1, 0, 1.0f);
        return r;
    };
    for (float z : {0.0f, -0.1f, -0.2f})
        rings.rings.push_back(ring(z));
    for (float z : {-10.0f, -10.1f, -10.2f})
        rings.rings.push_back(ring(z));
    rings.stretchFirstRing = {0, 1, 3, 4};
    ClusterStretches st = ClusterStretches::from(rings);
    EXPECT_EQ(st.cluster, (std::vector<uint32_t>{0, 0, 1, 1}));
    RenderSettings s;
    s.camera.eye = {0, 0, 1};
    s.camera.target = {0, 0, 0};
    s.width = s.height = 256;
    StretchPlan full = planStretches(st, s, 0.0f);
    const uint32_t k = clusterSlicesForDegrees(s.clusterSliceDegrees);
    // Seen along the axis, every stretch also gets its cross-section disks.
    EXPECT_EQ(full.disks, 4 * stretchDisks(st.cellsAlong[0]));
    EXPECT_EQ(full.slices, 4 * k + full.disks);
    // Far to near: the far cluster's stretches (rings 4, 3) come first.
    EXPECT_EQ(full.perStretch[0].x, 4u);
    EXPECT_EQ(full.perStretch[1].x, 3u);
    EXPECT_EQ(full.perStretch[3].x, 0u);
    // Slots are packed one after another.
    for (size_t i = 1; i < full.perStretch.size(); ++i)
        EXPECT_EQ(full.perStretch[i].y,
                  full.perStretch[i - 1].y + stretchSlots(full.perStretch[i - 1]));
    EXPECT_EQ(full.slots, full.perStretch.back().y + stretchSlots(full.perStretch.back()));
    // At 4 pixels a slice: the far cluster (0.1 wide, ~11 units away: ~3 px)
    // gets the minimum of 4, the near one (~1 unit: ~35 px) about 9.
    StretchPlan lod = planStretches(st, s, 4.0f);
    EXPECT_EQ(lod.perStretch[0].z, 4u);
    EXPECT_EQ(lod.perStretch[1].z, 4u);
    EXPECT_GT(lod.perStretch[3].z, 4u);
    EXPECT_LT(lod.perStretch[3].z, k);
    // One count per cluster: its stretches agree.
    EXPECT_EQ(lod.perStretch[2].z, lod.perStretch[3].z);
    // Slices merge only with a level of detail (the append pass picks its
    // merged pipeline by the plan's merge), each stretch as the plan says.
    EXPECT_EQ(full.merge, 1u);
    EXPECT_EQ(lod.merge, s.clusterSliceMerge);
    EXPECT_GT(lod.merge, 1u);
    for (size_t i = 0; i < lod.perStretch.size(); ++i) {
        EXPECT_EQ(stretchMerge(full.perStretch[i]), full.merge);
        EXPECT_EQ(stretchMerge(lod.perStretch[i]), lod.merge);
    }
}

// Disks join the chord slices only for stretches seen near their axis, and
// take the optical depth over smoothly.
TEST(ClusterLod, DisksOnlyForStretchesSeenAlongTheirAxis) {
    EXPECT_EQ(axialWeight(0.0f), 0.0f);
    EXPECT_EQ(axialWeight(0.7f), 0.0f);
    EXPECT_EQ(axialWeight(0.9f), 1.0f);
    EXPECT_EQ(axialWeight(1.0f), 1.0f);
    for (float c = 0.7f; c < 0.9f; c += 0.01f)
        EXPECT_LE(axialWeight(c), axialWeight(c + 0.01f));
    EXPECT_EQ(stretchDisks(0.0f), 1u);
    EXPECT_EQ(stretchDisks(10.0f), 2u);
    EXPECT_EQ(stretchDisks(1000.0f), kMaxDisksPerStretch);
    ClusterRings rings;
    for (float x : {0.0f, 0.1f}) {
        gpu::ClusterRing r{};
        r.origin = glm::vec4(x, 0, 0, 0);
        r.normal = glm::vec4(0, 1, 0, 0.05f);
        r.binormal = glm::vec4(0, 0, 1, 1.0f);
        r.params = glm::vec4(0, 32, 0, 0);
        rings.rings.push_back(r);
    }
    rings.stretchFirstRing = {0};
    ClusterStretches st = ClusterStretches::from(rings);
    EXPECT_NEAR(st.cellsAlong[0], 0.1f * 32 / 0.1f, 1e-4f); // 32 cells of 2r/nx
    RenderSettings s;
    s.camera.target = {0.05f, 0, 0};
    s.camera.eye = {0.05f, 0, 2}; // from the side
    StretchPlan side = planStretches(st, s, 0.0f);
    EXPECT_EQ(side.disks, 0u);
    EXPECT_EQ(stretchDisksOf(side.perStretch[0]), 0u);
    s.camera.eye = {3, 0.3f, 0}; // along the axis
    StretchPlan end = planStretches(st, s, 0.0f);
    EXPECT_EQ(end.disks, stretchDisks(st.cellsAlong[0]));
    EXPECT_EQ(end.slots, stretchSlots(end.perStretch[0]));
    EXPECT_EQ(end.slots, side.slots + end.disks * kDiskSlots);
}

TEST(ClusterLod, CoarsestSlotsIsThePlanAtTheFewestSlicesWithoutDisks) {
    // Three clusters along x, one bent (more pieces a slice), seen end-on so
    // that the finer plans carry disks.
    ClusterRings rings;
    for (int c = 0; c < 3; ++c)
        for (float x : {0.0f, 0.1f, 0.2f}) {
            gpu::ClusterRing r{};
            r.origin = glm::vec4(x, float(c) * 0.2f, 0, 0);
            r.normal = glm::vec4(0, 1, 0, 0.05f);
            r.binormal = glm::vec4(0, 0, 1, c == 1 ? 3.0f : 1.0f);
            r.shape = glm::vec4(c == 1 ? 8.0f : 0.0f, 0, 0, 0);
            r.params = glm::vec4(0, 32, 0, 0);
            rings.rings.push_back(r);
        }
    rings.stretchFirstRing = {0, 1, 3, 4, 6, 7};
    const ClusterStretches st = ClusterStretches::from(rings);
    ASSERT_GT(st.pieces[2], 1u); // the bent cluster's slices are several quads
    RenderSettings s;
    s.camera.eye = {3, 0.2f, 0};
    s.camera.target = {0.1f, 0.2f, 0};
    uint64_t byHand = 0;
    for (uint32_t i = 0; i < st.size(); ++i)
        byHand += 1ull * st.pieces[i]; // 4 slices at the coarsest, drawn merged as one; no disks
    EXPECT_EQ(coarsestSlots(st, s), byHand);
    EXPECT_EQ(planStretches(st, s, 1e9f, false).slots, byHand);
    const StretchPlan withDisks = planStretches(st, s, 1e9f);
    EXPECT_GT(withDisks.disks, 0u);
    EXPECT_GT(withDisks.slots, byHand);
    EXPECT_GE(planStretches(st, s, 0.0f).slots, withDisks.slots);
}

// Along a cluster the level of detail joins stretches into spans wherever the
// rings it skips lie within clusterSpanPixels of where the span puts them.
TEST(ClusterLod, SpansJoinStraightStretchesOnly) {
    // Three clusters of 8 stretches along −y, seen from +z 2 units away at
    // 256²: straight; zig-zag by 0.02 (~1.7 px) at every other ring; straight
    // with every other ring's frame turned 15° about the axis.
    ClusterRings rings;
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i <= 8; ++i) {
            gpu::ClusterRing r{};
            const float x = float(c) * 0.3f + (c == 1 && i % 2 ? 0.02f : 0.0f);
            r.origin = glm::vec4(x, -0.05f * float(i), 0, 0.1f * float(i));
            const float tw = c == 2 && i % 2 ? glm::radians(15.0f) : 0.0f;
            r.normal = glm::vec4(std::cos(tw), 0, std::sin(tw), 0.03f);
            r.binormal = glm::vec4(-std::sin(tw), 0, std::cos(tw), 1.0f);
            r.params = glm::vec4(0, 32, 0, 0);
            if (i > 0)
                rings.stretchFirstRing.push_back(uint32_t(rings.rings.size()) - 1);
            rings.rings.push_back(r);
        }
    const ClusterStretches st = ClusterStretches::from(rings);
    RenderSettings s;
    s.width = s.height = 256;
    s.camera.eye = {0.3f, -0.2f, 2.0f};
    s.camera.target = {0.3f, -0.2f, 0.0f};
    s.clusterSpanPixels = 0.0f;
    const StretchPlan each = planStretches(st, s, 4.0f);
    EXPECT_EQ(each.perStretch.size(), 24u);
    for (const glm::uvec4& p : each.perStretch)
        EXPECT_EQ(stretchSpan(p), 1u);
    s.clusterSpanPixels = 0.5f;
    const StretchPlan joined = planStretches(st, s, 4.0f);
    // The straight cluster is one span of 8 stretches, the others stay apart.
    std::vector<uint32_t> spanOfFirst(rings.rings.size(), 0);
    uint32_t stretches = 0;
    for (const glm::uvec4& p : joined.perStretch) {
        spanOfFirst[p.x] = stretchSpan(p);
        stretches += stretchSpan(p);
    }
    EXPECT_EQ(stretches, 24u); // every stretch in exactly one span
    EXPECT_EQ(joined.perStretch.size(), 1u + 8u + 8u);
    EXPECT_EQ(spanOfFirst[0], 8u);
    for (uint32_t i = 9; i < 27; ++i) {
        if (i != 17 && i != 26) {
            EXPECT_EQ(spanOfFirst[i], 1u) << "ring " << i;
        }
    }
    // Slots shrink with the spans: the same count a slice, fewer stretches.
    EXPECT_LT(joined.slots, each.slots);
    // At full (thesis) detail nothing is joined, whatever the tolerance.
    EXPECT_EQ(planStretches(st, s, 0.0f).perStretch.size(), 24u);
    // A larger tolerance joins the zig-zag too (1.7 px of it at 256²).
    s.clusterSpanPixels = 4.0f;
    const StretchPlan loose = planStretches(st, s, 4.0f);
    EXPECT_EQ(loose.perStretch.size(), 1u + 1u + 8u);
}
