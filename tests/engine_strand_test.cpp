// GPU tests: explicit strands: coverage, level of detail, and scenes at any scale.
#include "engine/scene/close_up_strands.h"
#include "engine/scene/strand_export.h"
#include "tests/engine_fixture.h"

using namespace vkh;
using namespace vkh::test;

TEST_F(Engine, StrandsCoverTheirProjectedWidthTimesLength) {
    // Two horizontal strands across the view, 1 world unit long, seen
    // face-on from 2 units: one 0.3 pixels wide (drawn a pixel wide at 0.3
    // coverage), one 5 pixels wide (opaque). The summed opacity of the image
    // is each strand's projected area in pixels — an independent computation.
    auto tex = bake("straight", 0, 8);
    gRenderer->setVolume(tex);
    gRenderer->setClusters({});
    gRenderer->setShells({});
    gRenderer->setMeshes({});
    gRenderer->setShadowVolume(nullptr);
    RenderSettings s = smallFrame(128, 128);
    s.background = glm::vec4(0.0f);
    s.drawVolumeBox = false;
    s.shadows = false;
    s.camera.eye = {0, 0, 2};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 40;
    const double pixel = 2.0 * 2.0 * std::tan(glm::radians(20.0)) / 128.0; // world a pixel
    auto strand = [&](float y, double widthPx, std::vector<glm::uvec4>& out) {
        for (int i = 0; i <= 10; ++i)
            out.push_back(gpu::packStrandPoint({-0.5f + 0.1f * float(i), y, 0.0f},
                                               float(widthPx * pixel), 1u, i == 10));
    };
    const double lengthPx = 1.0 / pixel;
    for (double widthPx : {0.3, 5.0}) {
        std::vector<glm::uvec4> points;
        strand(0.21f, widthPx, points);
        gRenderer->setStrands(points);
        FrameStats st;
        RgbaImage img = gRenderer->render(s, VolumePlacement::standing(), &st);
        double alpha = 0.0, peak = 0.0;
        for (const glm::vec4& p : img.pixels) {
            alpha += p.a;
            peak = std::max(peak, double(p.a));
        }
        // Coverage × drawn width is the width, below a pixel as above.
        const double expected = lengthPx * widthPx;
        EXPECT_NEAR(alpha, expected, 0.04 * expected) << widthPx << " px";
        EXPECT_NEAR(peak, widthPx < 1.0 ? widthPx : 1.0, 0.02) << widthPx << " px";
        EXPECT_EQ(st.slices, 0u);
    }
    gRenderer->setStrands({});
}

TEST_F(Engine, AModelInMillimetresOrKilometresRendersAsInMetres) {
    // One scene (a sphere, a textured cluster, the strands golden's lock) in
    // metres, then scaled by 1000 and by 1/1000 with its camera: the clipping
    // planes follow the scene's bounds, so the pictures match. (Fixed planes
    // at 0.01 and 100 left the millimetre one empty.) The cluster's texture
    // lies once along it: `repeatLength` is a world length, so a tiled one
    // would repeat 1000 times as often.
    const std::string lock = std::string(VKHAIR_SOURCE_DIR) + "/tests/data/strand_lock.hair";
    auto sceneAt = [&](double k) {
        char camera[200];
        std::snprintf(camera, sizeof camera,
                      R"("camera": {"orbit": {"target": [0, %g, 0], "azimuth": 20,
                         "elevation": 10, "distance": %g}, "fov": 40},)",
                      0.05 * k, 2.2 * k);
        return std::string(R"({"format": "vkhair-scene", "version": 1,
            "image": {"width": 96, "height": 96, "background": [0.1, 0.1, 0.12, 1]},)") +
               camera + R"(
            "textures": {"w": {"recipe": {"resolution": 24, "seeds": [{"preset": "wavy"}]}}},
            "attributes": {"texture": "w", "hairColor": [0.35, 0.2, 0.1]},
            "nodes": [{"name": "all", "transform": {"scale": )" +
               std::to_string(k) + R"(}, "children": [
              {"name": "ball", "transform": {"translate": [0, 0, -0.45]},
               "mesh": {"sphere": 0.35, "color": [0.6, 0.55, 0.5]}},
              {"name": "lock", "strands": {"file": ")" +
               lock + R"("}},
              {"name": "c", "clusters": [{"points": [[-0.3, 0.4, 0], [-0.35, 0.1, 0.1],
                                               [-0.3, -0.3, 0.05]], "radius": [0.06, 0.03],
                                 "attributes": {"tiling": "once"}}]}
            ]}]})";
    };
    std::vector<RgbaImage> images;
    for (double k : {1.0, 1000.0, 0.001}) {
        auto ready = loadIntoRenderer(sceneAt(k));
        ASSERT_TRUE(ready);
        const RenderSettings s = unshadowedFrame(*ready);
        images.push_back(gRenderer->render(s, VolumePlacement::standing(), nullptr));
    }
    auto rms = [](const RgbaImage& a, const RgbaImage& b, double& covered) {
        double sum = 0;
        covered = 0;
        for (size_t i = 0; i < a.pixels.size(); ++i) {
            const glm::vec4 d = a.pixels[i] - b.pixels[i];
            sum += double(glm::dot(d, d));
            covered += std::fabs(a.pixels[i].r - 0.1f) > 0.02f;
        }
        return std::sqrt(sum / (4.0 * double(a.pixels.size())));
    };
    double covered = 0;
    for (size_t i = 1; i < images.size(); ++i) {
        const double e = rms(images[0], images[i], covered);
        std::printf("scale %s: RMS %.5f against metres\n", i == 1 ? "×1000" : "×1/1000", e);
        // Tolerance: the strands' widths are half floats and the depths
        // float; the same picture to well under a grey level.
        EXPECT_LT(e, 0.004);
        if (e >= 0.004) {
            const std::string at = outDir() + "/scale_" + std::to_string(i);
            (void)writeImage(at + "_metres.png", images[0]);
            (void)writeImage(at + "_scaled.png", images[i]);
            (void)writeImage(at + "_diff.png", diffImage(images[0], images[i]));
        }
    }
    EXPECT_GT(covered, 1500.0); // hair and sphere are in the picture
    gRenderer->setStrands({});
    gRenderer->setClusters({});
    gRenderer->setMeshes({});
}

TEST_F(Engine, StrandLevelOfDetailKeepsTheExpectedCoverage) {
    // A synthetic sheet: 30 000 short strands, each 0.1 pixels wide and 10
    // long, at random places and angles over a 256² frame and beyond (about
    // 3 over each pixel). With the level of detail at 1 pixel each strand is
    // kept with probability 0.1 and drawn opaque a pixel wide, so a pixel's
    // expected transmittance, ∏(1 − 0.1), is the full strands' exactly: the
    // mean opacity over the frame must agree (the draw is seeded, so this is
    // one fixed sample; 0.02 is several standard errors of its ~4 000
    // independent pixels), while about a tenth of the fragments are drawn.
    const double pixel = 2.0 * 2.0 * std::tan(glm::radians(20.0)) / 256.0;
    StrandModel m;
    Pcg32 rng(11, 0);
    for (int j = 0; j < 30000; ++j) {
        const glm::dvec2 c(rng.uniform(-0.85, 0.85), rng.uniform(-0.85, 0.85));
        const double a = rng.uniform(0.0, 3.14159265358979);
        const glm::dvec2 d = 5.0 * pixel * glm::dvec2(std::cos(a), std::sin(a));
        m.counts.push_back(3);
        for (double t : {-1.0, 0.0, 1.0})
            m.points.emplace_back(glm::vec3(float(c.x + t * d.x), float(c.y + t * d.y), 0.0f));
    }
    m.defaultThickness = float(0.1 * pixel);
    const std::string file = outDir() + "/lod_sheet.hair";
    ASSERT_TRUE(writeCyHair(file, m));
    auto ready = loadIntoRenderer(
        R"({"format": "vkhair-scene", "camera": {"eye": [0, 0, 2], "target": [0, 0, 0],
            "fov": 40}, "image": {"width": 256, "height": 256},
            "nodes": [{"name": "sheet", "strands": {"file": ")" +
        std::filesystem::absolute(file).generic_string() + R"("}}]})");
    ASSERT_TRUE(ready);
    RenderSettings s = unshadowedFrame(*ready);
    s.background = glm::vec4(0.0f);
    double meanAlpha[2] = {0, 0};
    uint64_t fragments[2] = {0, 0};
    for (int lod = 0; lod < 2; ++lod) {
        s.strandLodPixels = lod ? 1.0f : 0.0f;
        FrameStats st;
        const RgbaImage img = gRenderer->render(s, VolumePlacement::standing(), &st);
        for (const glm::vec4& p : img.pixels)
            meanAlpha[lod] += p.a / double(img.pixels.size());
        fragments[lod] = st.fragments;
    }
    std::printf("mean opacity %.4f full, %.4f with the level of detail; fragments %llu, %llu\n",
                meanAlpha[0], meanAlpha[1], (unsigned long long)fragments[0],
                (unsigned long long)fragments[1]);
    EXPECT_GT(meanAlpha[0], 0.2); // a sheet neither empty nor opaque
    EXPECT_LT(meanAlpha[0], 0.8);
    EXPECT_NEAR(meanAlpha[1], meanAlpha[0], 0.02);
    EXPECT_LT(double(fragments[1]), 0.15 * double(fragments[0]));
    EXPECT_GT(double(fragments[1]), 0.05 * double(fragments[0]));
    gRenderer->setStrands({});
}

TEST_F(Engine, ACloseUpDrawsAsTheStrandsItsExportWrites) {
    // A curly lock seen from near: its texture cells cover about 1.9
    // pixels, so drawCloseUpsAsStrands at 1.5 swaps it for its strands. The frame must be
    // the one a scene of its exported .hair draws (the same strands, widths
    // and material; every strand drawn), and not the volume's.
    const std::string common = R"({"format": "vkhair-scene",
      "image": {"width": 160, "height": 160, "background": [0.1, 0.1, 0.12, 1]},
      "camera": {"eye": [0, 0.5, 1.6], "target": [0, 0.5, 0], "fov": 40},
      "textures": {"c": {"recipe": {"resolution": 24, "seed": 3, "seeds": [{"preset": "curly"}]}}},
      "attributes": {"texture": "c", "repeatLength": 0.5, "hairColor": [0.35, 0.2, 0.1]},
      "nodes": [)";
    const std::string lock = R"({"name": "c", "clusters": [{"points": [[0, 1, 0], [0.05, 0.5, 0],
                                   [0, 0, 0]], "radius": [0.15, 0.1]}]})";
    auto scene = parseScene(common + lock + "]}", "close.json");
    ASSERT_TRUE(scene) << scene.error().message;
    auto ready = prepareScene(*scene, 1);
    ASSERT_TRUE(ready) << ready.error().message;
    PreparedScene volume = *ready;
    StrandExportOptions sampled; // as the close-up samples them (cells under 4 px)
    sampled.samplesPerSpan = closeUpSamplesPerSpan(1.9f);
    auto m = exportSceneStrands(*ready, sampled);
    ASSERT_TRUE(m) << m.error().message;
    const std::string hair = outDir() + "/close_up.hair";
    ASSERT_TRUE(writeCyHair(hair, *m));
    ASSERT_EQ(drawCloseUpsAsStrands(*ready, 1.5f).clusters, 1u);
    gRenderer->setVolumes(texturePointers(ready->textures));
    const RgbaImage closeUp =
        gRenderer->render(unshadowedFrame(*ready), VolumePlacement::standing(), nullptr);

    auto strands = parseScene(common + R"({"name": "s", "strands": {"file": ")" + hair + R"("}}]})",
                              "strands.json");
    ASSERT_TRUE(strands) << strands.error().message;
    auto drawn = prepareScene(*strands, 1);
    ASSERT_TRUE(drawn) << drawn.error().message;
    const RgbaImage exported =
        gRenderer->render(unshadowedFrame(*drawn), VolumePlacement::standing(), nullptr);
    const RgbaImage asVolume =
        gRenderer->render(unshadowedFrame(volume), VolumePlacement::standing(), nullptr);

    auto rms = [](const RgbaImage& a, const RgbaImage& b) {
        double sum = 0;
        for (size_t i = 0; i < a.pixels.size(); ++i) {
            const glm::vec4 d = a.pixels[i] - b.pixels[i];
            sum += double(glm::dot(d, d));
        }
        return std::sqrt(sum / (4.0 * double(a.pixels.size())));
    };
    size_t covered = 0;
    for (const glm::vec4& p : closeUp.pixels)
        covered += std::fabs(p.r - 0.1f) > 0.02f;
    const double same = rms(closeUp, exported), other = rms(closeUp, asVolume);
    std::printf("close-up against its export %.5f, against the volume %.5f (%zu px hair)\n", same,
                other, covered);
    // Tolerance: the same strands in another order in the buffer, so only
    // fragments at equal depth may blend differently.
    EXPECT_LT(same, 0.002);
    EXPECT_GT(other, 5.0 * std::max(same, 0.002)); // it is not the volume
    EXPECT_GT(covered, 2000u);
    if (same >= 0.002) {
        (void)writeImage(outDir() + "/close_up.png", closeUp);
        (void)writeImage(outDir() + "/close_up_export.png", exported);
        (void)writeImage(outDir() + "/close_up_diff.png", diffImage(closeUp, exported));
    }
    gRenderer->setStrands({});
    gRenderer->setClusters({});
}
