// GPU tests: per-pixel lists: order, resolve, buckets, the exact-sort limit, statistics and the
// coverage report.
#include "tests/engine_fixture.h"

using namespace vkh;
using namespace vkh::test;

TEST_F(Engine, SameImageWhicheverOrderFragmentsArrive) {
    // Slices drawn far to near make every list arrive nearest first, which
    // sends resolve down its general sorting path; the image must not change
    // beyond blending round-off.
    auto tex = bake("wavy", 4);
    gRenderer->setVolume(tex);
    RenderSettings s = smallFrame();
    RgbaImage a = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    s.reverseSliceOrder = true;
    RgbaImage b = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    ImageDiff d = compareImages(a, b, 2e-3);
    EXPECT_LT(d.maxError, 2e-3);
    // Same inputs, same pixels.
    s.reverseSliceOrder = false;
    RgbaImage c = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    EXPECT_EQ(a.pixels, c.pixels);
}

TEST_F(Engine, ResolveOrdersKnownDepths) {
    // Two layers of known depth: near the camera opaque-ish hair running along
    // x, far behind it hair running along y, with a light that makes the two
    // directions shade very differently. Composite order decides the colour.
    texelgen::FuzzyTexture t;
    t.nx = t.ny = t.nz = 8;
    t.density.assign(512, 0);
    t.tangent.assign(512, {0, 0, 0, 0});
    for (uint32_t y = 0; y < 8; ++y)
        for (uint32_t x = 0; x < 8; ++x) {
            // Texture y maps to world −z: y = 1 is nearer a camera on +z.
            for (uint32_t z = 0; z < 8; ++z) {
                t.density[t.index(x, 1, z)] = texelgen::floatToHalf(3.0f);
                t.tangent[t.index(x, 1, z)] = {127, 0, 0, 127}; // along x
                t.density[t.index(x, 6, z)] = texelgen::floatToHalf(3.0f);
                t.tangent[t.index(x, 6, z)] = {0, 0, 127, 127}; // along texture z = world y
            }
        }
    gRenderer->setVolume(t);
    RenderSettings s = smallFrame(64, 64);
    s.camera = Camera::orbit({0, 0, 0}, 0.0f, 0.0f, 3.0f);    // on +z, looking at −z
    s.lights = {Light{false, {0.0f, 1.0f, 0.0f}, {1, 1, 1}}}; // from above: lights x-hair only
    s.shading.ambient = 0.0f;
    s.shading.ks = 0.0f;
    s.background = {0, 0, 0, 1};
    for (bool reverse : {false, true}) {
        s.reverseSliceOrder = reverse;
        RgbaImage img = gRenderer->render(s, VolumePlacement::standing(), nullptr);
        // Centre pixel: the near layer (tangent ⟂ light: sin = 1) is bright and
        // nearly opaque; the far layer (tangent ∥ light: sin = 0) is black.
        glm::vec4 c = img.at(32, 32);
        RgbaImage cpu = renderReference(t, s, VolumePlacement::standing());
        glm::vec4 r = cpu.at(32, 32);
        EXPECT_GT(c.r, 0.3f) << "reverse=" << reverse;
        EXPECT_NEAR(c.r, r.r, 0.01f);
        EXPECT_NEAR(c.g, r.g, 0.01f);
    }
    // Seen from behind, the dark layer is in front and hides the bright one.
    s.reverseSliceOrder = false;
    s.camera = Camera::orbit({0, 0, 0}, 180.0f, 0.0f, 3.0f);
    RgbaImage back = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    EXPECT_LT(back.at(32, 32).r, 0.05f);
}

TEST_F(Engine, OverflowRendersInBucketsWithTheSameImage) {
    auto tex = bake("curly", 6);
    gRenderer->setVolume(tex);
    RenderSettings s = smallFrame(128, 128);
    FrameStats whole, split;
    RgbaImage a = gRenderer->render(s, VolumePlacement::standing(), &whole);
    ASSERT_EQ(whole.buckets, 1u);
    s.nodePoolBytes = (whole.nodes / 5) * 16; // a fifth of what the frame needs
    // Planned from the counting pre-pass, and found by overflowing and splitting.
    for (bool plan : {true, false}) {
        s.planBuckets = plan;
        RgbaImage b = gRenderer->render(s, VolumePlacement::standing(), &split);
        EXPECT_GT(split.buckets, 4u) << plan;
        if (!plan) {
            EXPECT_GE(split.overflowedPasses, 1u);
        }
        EXPECT_EQ(split.nodes, whole.nodes) << plan;
        EXPECT_EQ(split.fragments, whole.fragments) << plan;
        EXPECT_EQ(split.longestList, whole.longestList) << plan;
        EXPECT_EQ(a.pixels, b.pixels) << plan;
    }
}

// The same with clusters drawn as merged slices (four samples a node, the
// default): buckets cut where they may, and nothing is lost or changed.
TEST_F(Engine, MergedClusterSlicesRenderInBucketsWithTheSameImage) {
    auto tex = bake("curly", 6);
    gRenderer->setVolumes({&tex});
    std::vector<SceneCluster> clusters(3);
    for (int i = 0; i < 3; ++i) {
        SceneCluster& c = clusters[size_t(i)];
        const double x = 0.35 * (i - 1);
        c.shape.trajectory = {{x, 0.7, 0.0}, {x + 0.1, 0.0, 0.2}, {x, -0.7, 0.0}};
        c.shape.rootRadius = 0.22, c.shape.tipRadius = 0.12;
        c.attributes.repeatLength = 0.5;
    }
    gRenderer->setClusters(buildClusterRings(clusters, {0u, 0u, 0u}, tex.nx));
    RenderSettings s = smallFrame(128, 128);
    s.drawVolumeBox = false;
    s.camera.eye = {0.4f, 0.3f, 2.6f};
    s.camera.target = {0, 0, 0};
    ASSERT_EQ(s.clusterSliceMerge, 4u);
    FrameStats whole, split;
    RgbaImage a = gRenderer->render(s, VolumePlacement::standing(), &whole);
    ASSERT_EQ(whole.buckets, 1u);
    ASSERT_GT(whole.nodes, 5000u);
    s.nodePoolBytes = (whole.nodes / 5) * 16;
    for (bool plan : {true, false}) {
        s.planBuckets = plan;
        RgbaImage b = gRenderer->render(s, VolumePlacement::standing(), &split);
        // (The pool has a floor of 64 KiB: as many buckets as that needs.)
        EXPECT_GT(split.buckets, 1u) << plan;
        EXPECT_GE(uint64_t(split.buckets) * split.nodeCapacity, whole.nodes) << plan;
        EXPECT_EQ(split.nodes, whole.nodes) << plan;
        EXPECT_EQ(split.fragments, whole.fragments) << plan;
        EXPECT_EQ(a.pixels, b.pixels) << plan;
    }
    gRenderer->setClusters({});
}

TEST_F(Engine, ListsBeyondTheExactSortLimitStayClose) {
    // Slices a tenth of a cell apart make lists of several hundred nodes. Drawn far to
    // near they arrive sorted and resolve exactly at any length; drawn near to
    // far they take the sorting path, exact for the nearest 256 nodes with the
    // rest blended as one averaged layer — documented to stay close, since
    // those nodes lie behind an almost opaque front.
    auto tex = bake("wavy", 4, 24);
    gRenderer->setVolume(tex);
    RenderSettings s = smallFrame(48, 48);
    s.sliceSpacing = 0.1f;
    s.shading.densityScale = 0.3f;
    FrameStats exact, approx;
    RgbaImage a = gRenderer->render(s, VolumePlacement::standing(), &exact);
    s.reverseSliceOrder = true;
    RgbaImage b = gRenderer->render(s, VolumePlacement::standing(), &approx);
    EXPECT_GT(exact.longestList, uint32_t(VKH_EXACT_SORT_NODES));
    EXPECT_EQ(exact.tailNodes, 0u);
    EXPECT_GT(approx.tailNodes, 0u);
    ImageDiff d = compareImages(a, b, 0.02);
    EXPECT_LT(d.rmse, 0.01);
    EXPECT_LT(d.maxError, 0.05);
}

TEST_F(Engine, FragmentsCountedExactlyOnlyWhenAskedAndTheImageIsTheSame) {
    // Full statistics count every append-pass fragment in the shader; other
    // frames skip that atomic and read a pipeline-statistics query, which may
    // include helper invocations but never misses a covered fragment.
    auto tex = bake("curly", 7);
    gRenderer->setVolume(tex);
    RenderSettings s = smallFrame(96, 96);
    FrameStats exact, fast;
    RgbaImage a = gRenderer->render(s, VolumePlacement::standing(), &exact);
    s.fullListStats = false;
    RgbaImage b = gRenderer->render(s, VolumePlacement::standing(), &fast);
    EXPECT_EQ(a.pixels, b.pixels);
    EXPECT_EQ(fast.nodes, exact.nodes);
    ASSERT_GT(exact.fragments, exact.nodes);    // empty samples are fragments, not nodes
    ASSERT_TRUE(gDevice->pipelineStatistics()); // lavapipe has them
    EXPECT_EQ(fast.fragments, 0u);
    EXPECT_EQ(fast.fragmentInvocations, exact.fragmentInvocations);
    EXPECT_GE(exact.fragmentInvocations, exact.fragments);
    EXPECT_LE(double(exact.fragmentInvocations), 1.3 * double(exact.fragments));
}

// The coverage report against a computation of its own from four images:
// the scalp white or black under the same hair (C, D) and without hair
// (A, B). Where A ≠ B the scalp is the nearest mesh; there the hair's
// transmittance is (C − D) / (A − B), and "bare" means it is above 0.5.
TEST_F(Engine, CoverageReportMatchesAnIndependentCount) {
    const std::string head = std::string(VKHAIR_SOURCE_DIR) + "/scenes/assets/head/head.glb";
    std::string text = R"({
      "format": "vkhair-scene",
      "image": {"width": 96, "height": 96, "background": [0, 0, 0, 1], "antialias": 1},
      "camera": {"orbit": {"target": [0, 0.72, 0.0], "azimuth": 20, "elevation": 40, "distance": 0.6}},
      "textures": {"t": {"recipe": {"resolution": 16, "roots": {"poissonDistance": 0.2}}}},
      "attributes": {"texture": "t", "repeatLength": 0.1},
      "nodes": [{"name": "head", "mesh": {"file": ")" +
                       head + R"("},
                 "grow": {"from": {"mesh": "head", "material": "scalp"}, "count": 12, "seed": 2,
                          "length": 0.15, "gravity": 0.8}}]
    })";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    FrameStats st;
    gRenderer->render(ready->settings, VolumePlacement::standing(), &st);
    ASSERT_GT(st.regionPixels, 200u);
    auto recoloured = [&](float scalp) {
        std::vector<MeshPrimitive> m = ready->meshes;
        for (MeshPrimitive& p : m) {
            p.baseColor = glm::vec4(p.hairRegion ? scalp : 0.0f, 0.0f, 0.0f, 1.0f);
            p.baseColorImage = -1;
            p.hairRegion = false;
        }
        return m;
    };
    auto image = [&](float scalp, bool hair) {
        gRenderer->setMeshes(recoloured(scalp));
        gRenderer->setClusters(hair ? ready->rings : ClusterRings{});
        return gRenderer->render(ready->settings, VolumePlacement::standing(), nullptr);
    };
    RgbaImage a = image(1, false), b = image(0, false), c = image(1, true), d = image(0, true);
    uint64_t region = 0, bare = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        float under = a.pixels[i].r - b.pixels[i].r;
        if (under <= 1e-4f)
            continue;
        ++region;
        bare += (c.pixels[i].r - d.pixels[i].r) / under > 0.5f;
    }
    EXPECT_EQ(st.regionPixels, region);
    EXPECT_NEAR(double(st.regionBarePixels), double(bare), 0.01 * double(region));
    EXPECT_GT(bare, 0u); // 12 clusters leave some of the scalp bare here
    EXPECT_LT(bare, region);
    // Supersampled, the report counts samples: the same fraction, closely.
    gRenderer->setMeshes(ready->meshes);
    gRenderer->setClusters(ready->rings);
    RenderSettings aa = ready->settings;
    aa.supersample = 2;
    FrameStats st2;
    gRenderer->render(aa, VolumePlacement::standing(), &st2);
    EXPECT_NEAR(double(st2.regionPixels), 4.0 * double(st.regionPixels),
                0.05 * 4.0 * double(st.regionPixels));
    EXPECT_NEAR(st2.bareFraction(), st.bareFraction(), 0.02);
    gRenderer->setMeshes({});
    gRenderer->setClusters({});
}

// Antialiasing: mesh edges go from hard (one sample a pixel: alpha 0 or 1)
// to stepped in quarters with 2×2 samples, and a thin hair cluster seen
// edge-on gets closer to a 4×4-sampled image as the samples grow.
TEST_F(Engine, SupersamplingGivesEdgesIntermediateCoverage) {
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 64, "height": 64, "antialias": 1},
      "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "fov": 40},
      "lights": [{"type": "directional", "direction": [0, 0, 1], "color": [1, 1, 1]}],
      "textures": {"t": {"recipe": {"resolution": 24, "roots": {"poissonDistance": 0.08}}}},
      "attributes": {"texture": "t", "densityScale": 8},
      "nodes": [
        {"name": "ball", "transform": {"translate": [-0.45, 0.2, 0]},
         "mesh": {"sphere": 0.35, "color": [0.9, 0.1, 0.1]}},
        {"name": "hair", "clusters": [{"points": [[0.1, -0.8, 0], [0.9, 0.7, 0]],
                                       "radius": 0.12, "aspect": 0.08}]}
      ]})";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    EXPECT_EQ(ready->settings.supersample, 1u); // the scene's own
    RenderSettings s = ready->settings;
    auto render = [&](uint32_t n) {
        s.supersample = n;
        FrameStats st;
        RgbaImage img = gRenderer->render(s, VolumePlacement::standing(), &st);
        EXPECT_EQ(st.supersample, n);
        EXPECT_EQ(img.width, 64u);
        return img;
    };
    RgbaImage one = render(1), two = render(2), four = render(4);
    // The sphere: the left half of the frame, where no hair is.
    int hard = 0, stepped = 0, offQuarter = 0;
    for (uint32_t y = 0; y < 64; ++y)
        for (uint32_t x = 0; x < 30; ++x) {
            const float a1 = one.at(x, y).a, a2 = two.at(x, y).a;
            hard += a1 > 0.01f && a1 < 0.99f;
            if (a2 > 0.01f && a2 < 0.99f) {
                ++stepped;
                offQuarter += std::abs(a2 * 4.0f - std::round(a2 * 4.0f)) > 1e-3f;
            }
        }
    EXPECT_EQ(hard, 0);
    // The silhouette is about 2π·r ≈ 60 pixels round; most are partly covered.
    EXPECT_GT(stepped, 30);
    EXPECT_EQ(offQuarter, 0);
    // The thin cluster (right half): error against 4×4 samples falls.
    double err1 = 0.0, err2 = 0.0;
    for (uint32_t y = 0; y < 64; ++y)
        for (uint32_t x = 34; x < 64; ++x) {
            err1 += std::abs(one.at(x, y).a - four.at(x, y).a);
            err2 += std::abs(two.at(x, y).a - four.at(x, y).a);
        }
    std::printf("sphere edge pixels partly covered: %d at 2x2 samples, %d at one; cluster "
                "alpha error against 4x4: %.2f at one sample, %.2f at 2x2\n",
                stepped, hard, err1, err2);
    EXPECT_GT(err1, 0.5); // one sample a pixel is visibly off somewhere
    EXPECT_LT(err2, 0.6 * err1) << err1;
    gRenderer->setClusters({});
    gRenderer->setMeshes({});
}
