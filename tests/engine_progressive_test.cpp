// GPU tests: progressive refinement (HairRenderer::renderProgressive), the
// viewer's still view: its n² one-sample frames, averaged, are the
// supersampled frame `vkhair render` writes.
#include "tests/engine_fixture.h"

using namespace vkh;
using namespace vkh::test;

namespace {

struct Difference {
    double maxAbs = 0.0, sumAbs = 0.0;
    size_t over = 0; // values that differ by more than 1/255
};
Difference compare(const RgbaImage& a, const RgbaImage& b) {
    Difference d;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        for (int c = 0; c < 4; ++c) {
            const double e = std::fabs(double(a.pixels[i][c]) - double(b.pixels[i][c]));
            d.maxAbs = std::max(d.maxAbs, e);
            d.sumAbs += e;
            d.over += e > 1.0 / 255.0;
        }
    return d;
}

// The scene of both tests: a mesh (hard edges), a textured cluster and,
// with `strands`, explicit strands thinner than a pixel (drawn at the least
// width, which is a sample's, not a pixel's); shadows on.
std::string progressiveScene(bool strands) {
    const std::string lock = std::string(VKHAIR_SOURCE_DIR) + "/tests/data/strand_lock.hair";
    return std::string(R"({"format": "vkhair-scene", "version": 1,
        "image": {"width": 72, "height": 60, "background": [0.1, 0.1, 0.12, 1]},
        "camera": {"orbit": {"target": [0, 0.05, 0], "azimuth": 20, "elevation": 10,
                   "distance": 2.0}, "fov": 40},
        "textures": {"w": {"recipe": {"resolution": 24, "seeds": [{"preset": "wavy"}]}}},
        "attributes": {"texture": "w", "hairColor": [0.35, 0.2, 0.1]},
        "nodes": [
          {"name": "ball", "transform": {"translate": [0, 0, -0.45]},
           "mesh": {"sphere": 0.35, "color": [0.6, 0.55, 0.5]}},)") +
           (strands ? R"({"name": "lock", "strands": {"file": ")" + lock + R"("}},)" : "") + R"(
          {"name": "c", "clusters": [{"points": [[-0.3, 0.4, 0], [-0.35, 0.1, 0.1],
                                           [-0.3, -0.3, 0.05]], "radius": [0.06, 0.03]}]}
        ]})";
}

// Renders the scene supersampled n× and as n² progressive samples; the
// difference between the two, and between the first sample alone and the
// supersampled frame.
void renderBothWays(const PreparedScene& ready, uint32_t n, Difference& d, Difference& d0,
                    const std::string& name) {
    RenderSettings s = ready.settings;
    s.supersample = n;
    const RgbaImage reference = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    RgbaImage running, first;
    for (uint32_t k = 0; k < n * n; ++k) {
        FrameStats st;
        // The viewer's path (no readback) for all but the first and last.
        const bool last = k + 1 == n * n;
        RgbaImage img =
            gRenderer->renderProgressive(s, k, VolumePlacement::standing(), &st, last || k == 0);
        EXPECT_EQ(st.supersample, 1u); // each is a one-sample frame
        if (k == 0)
            first = img;
        if (last)
            running = std::move(img);
    }
    ASSERT_EQ(running.width, 72u);
    ASSERT_EQ(running.height, 60u);
    EXPECT_EQ(gRenderer->outputSize().width, 72u); // the running image, at the output size
    d = compare(running, reference), d0 = compare(first, reference);
    std::printf("%s, %ux%u: the mean of %u samples differs from the supersampled frame by at "
                "most %.2g (%zu values over 1/255 of %zu); the first sample alone by %.3g\n",
                name.c_str(), n, n, n * n, d.maxAbs, d.over, running.pixels.size() * 4, d0.maxAbs);
    if (d.maxAbs >= 2e-4) {
        const std::string at = outDir() + "/progressive_" + name + std::to_string(n);
        (void)writeImage(at + "_running.png", running);
        (void)writeImage(at + "_supersampled.png", reference);
        (void)writeImage(at + "_diff.png", diffImage(running, reference));
    }
}

} // namespace

TEST_F(Engine, ProgressiveSamplesAverageToTheSupersampledFrame) {
    auto ready = loadIntoRenderer(progressiveScene(false));
    ASSERT_TRUE(ready);
    gRenderer->setScene(*ready);
    for (uint32_t n : {2u, 3u}) {
        Difference d, d0;
        renderBothWays(*ready, n, d, d0, "mesh_cluster");
        // Tolerance: float rounding of the running mean (1/(k+1) steps) and
        // of the shifted projection, a quarter of one 8-bit level (0.004).
        EXPECT_LT(d.maxAbs, 1e-3) << n;
        // The samples differ: one alone is visibly off the antialiased frame.
        EXPECT_GT(d0.maxAbs, 0.1) << n;
    }
    // After a progressive frame, render() shows its own output again.
    RenderSettings s = ready->settings;
    s.supersample = 2;
    gRenderer->render(s, VolumePlacement::standing(), nullptr, false);
    EXPECT_EQ(gRenderer->outputSize().width, 144u);
    gRenderer->setClusters({});
    gRenderer->setMeshes({});
}

TEST_F(Engine, ProgressiveSamplesOfSubPixelStrandsAverageToTheSupersampledFrame) {
    auto ready = loadIntoRenderer(progressiveScene(true));
    ASSERT_TRUE(ready);
    gRenderer->setScene(*ready);
    for (uint32_t n : {2u, 3u}) {
        Difference d, d0;
        renderBothWays(*ready, n, d, d0, "strands");
        // Tolerance: strands under a pixel wide are ribbons a sample wide,
        // and the rasterizer snaps their vertices to 1/256 of the frame's
        // pixel (lavapipe's sub-pixel precision), which is n× coarser in the
        // one-sample frames than in the supersampled one: a sample near a
        // ribbon's edge may fall either side, changing a pixel by one of its
        // n² samples' strand (≤ 0.03 here). Rare: ≤ 0.5% of the values move
        // by more than an 8-bit level. (Without strands: 2e-4, above.)
        EXPECT_LT(d.maxAbs, 0.03) << n;
        EXPECT_LT(double(d.over), 0.005 * 72 * 60 * 4) << n;
        EXPECT_GT(d0.maxAbs, 0.1) << n;
    }
    gRenderer->setStrands({});
    gRenderer->setClusters({});
    gRenderer->setMeshes({});
}
