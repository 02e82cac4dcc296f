// GPU tests: the GPU renderer against the CPU reference (ray marcher and strand ribbons).
#include "tests/engine_fixture.h"

using namespace vkh;
using namespace vkh::test;

TEST_F(Engine, MatchesCpuReference) {
    auto tex = bake("curly", 6);
    gRenderer->setVolume(tex);
    RenderSettings s = smallFrame(128, 128);
    FrameStats st;
    RgbaImage gpu = gRenderer->render(s, VolumePlacement::standing(), &st);
    RgbaImage cpu = renderReference(tex, s, VolumePlacement::standing());
    // Tolerance: the two differ only by rasterizer vs exact edge coverage, 8-bit
    // sub-texel filtering precision, 10-bit tangents and 16-bit alpha in nodes.
    ImageDiff d = compareImages(gpu, cpu, 0.03);
    if (d.rmse > 0.01 || d.failFraction > 0.01) {
        (void)writeImage(outDir() + "/reference_gpu.png", gpu);
        (void)writeImage(outDir() + "/reference_cpu.png", cpu);
        (void)writeImage(outDir() + "/reference_diff.png", diffImage(gpu, cpu));
    }
    EXPECT_LT(d.rmse, 0.01);
    EXPECT_LT(d.failFraction, 0.01);
    EXPECT_GT(st.nodes, 10000u);
    // The image is not trivially empty: hair covers a good part of it.
    size_t covered = 0;
    for (const auto& p : cpu.pixels)
        covered += std::abs(p.r - 0.1f) > 0.05f;
    EXPECT_GT(covered, cpu.pixels.size() / 5);
}

// Light through hair in both renderers: the GPU's fetch of the shadow grid
// and the reference's trilinear lookup of the same grid agree.
TEST_F(Engine, MatchesCpuReferenceWithShadows) {
    auto tex = bake("curly", 6);
    gRenderer->setVolume(tex);
    RenderSettings s = smallFrame(128, 128);
    ShadowOptions o;
    o.resolution = 48;
    ShadowVolume vol = buildTextureShadowVolume(tex, VolumePlacement::standing().texToWorld,
                                                s.shading.densityScale, s.lights, o);
    gRenderer->setShadowVolume(&vol, s.lights);
    RgbaImage gpu = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    RgbaImage cpu = renderReference(tex, s, VolumePlacement::standing(),
                                    ReferenceSampling::kSlicePlanes, 0.25f, 0, &vol);
    ImageDiff d = compareImages(gpu, cpu, 0.03);
    EXPECT_LT(d.rmse, 0.01);
    EXPECT_LT(d.failFraction, 0.01);
    // The shadows darken the image (they are applied at all).
    s.shadows = false;
    RgbaImage lit = renderReference(tex, s, VolumePlacement::standing());
    double sumShadowed = 0, sumLit = 0;
    for (size_t i = 0; i < cpu.pixels.size(); ++i)
        sumShadowed += cpu.pixels[i].r, sumLit += lit.pixels[i].r;
    EXPECT_LT(sumShadowed, 0.9 * sumLit);
    gRenderer->setShadowVolume(nullptr);
}

// The lobe model (R, TRT, TT) through the same comparison, lit from the
// front and from behind so that every lobe shows; the light behind draws its
// highlights at 0.4 (Light::specular), which the reference scales as the GPU.
TEST_F(Engine, MatchesCpuReferenceWithHairLobes) {
    auto tex = bake("curly", 6);
    gRenderer->setVolume(tex);
    RenderSettings s = smallFrame(128, 128);
    s.shading.model = Shading::Model::kLobes;
    s.shading.ks = 0.5f;
    s.shading.transmission = 1.0f;
    Light back;
    back.vector = {-0.3f, 0.4f, -1.0f};
    back.color = {0.8f, 0.8f, 0.9f};
    back.specular = 0.4f;
    s.lights.push_back(back);
    RgbaImage gpu = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    RgbaImage cpu = renderReference(tex, s, VolumePlacement::standing());
    ImageDiff d = compareImages(gpu, cpu, 0.03);
    EXPECT_LT(d.rmse, 0.01);
    EXPECT_LT(d.failFraction, 0.01);
    // ...and the model changes the image (it is used at all).
    s.shading.model = Shading::Model::kKajiyaKay;
    RgbaImage kk = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    EXPECT_GT(compareImages(gpu, kk, 0.03).rmse, 0.005);
}

TEST_F(Engine, MatchesCpuReferenceWithAPointLight) {
    // Point lights take their own resolve pipeline (positions rebuilt from
    // depth); a warm point light close to the volume, beside a dim fill.
    auto tex = bake("curly", 6);
    gRenderer->setVolume(tex);
    RenderSettings s = smallFrame(96, 96);
    s.lights = {Light{true, {0.9f, 0.4f, 0.7f}, {1.0f, 0.8f, 0.5f}},
                Light{false, {-0.6f, 0.3f, -0.7f}, {0.2f, 0.2f, 0.3f}}};
    RgbaImage gpu = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    RgbaImage cpu = renderReference(tex, s, VolumePlacement::standing());
    ImageDiff d = compareImages(gpu, cpu, 0.03);
    EXPECT_LT(d.rmse, 0.01);
    EXPECT_LT(d.failFraction, 0.01);
    // And the point light matters: the same light made directional differs.
    s.lights[0].point = false;
    RgbaImage directional = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    EXPECT_GT(compareImages(gpu, directional, 0.03).rmse, 0.01);
}

TEST_F(Engine, StrandOpacityMatchesTheCpuReference) {
    // The strands golden's lock (400 wavy strands, tapering), alone: the GPU's
    // composited opacity against renderStrandOpacity, pixel by pixel.
    std::ifstream in(std::string(VKHAIR_SOURCE_DIR) + "/tests/data/strands_scene.json");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto scene =
        parseScene(text, std::string(VKHAIR_SOURCE_DIR) + "/tests/data/strands_scene.json");
    ASSERT_TRUE(scene) << scene.error().message;
    auto ready = prepareScene(*scene, 1);
    ASSERT_TRUE(ready) << ready.error().message;
    gRenderer->setScene(*ready);
    gRenderer->setMeshes({}); // the opacity of the hair alone
    RenderSettings s = ready->settings;
    s.supersample = 1;
    s.shadows = false;
    s.background = glm::vec4(0.0f);
    const RgbaImage gpu = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    const RgbaImage cpu = renderStrandOpacity(ready->strandPoints, s);
    double sumGpu = 0, sumCpu = 0, absDiff = 0;
    size_t covered = 0, far = 0;
    for (size_t i = 0; i < gpu.pixels.size(); ++i) {
        const double a = gpu.pixels[i].a, b = cpu.pixels[i].a;
        sumGpu += a, sumCpu += b, absDiff += std::fabs(a - b);
        covered += (a > 0.0 || b > 0.0);
        far += std::fabs(a - b) > 0.25;
    }
    ASSERT_GT(covered, 2000u);
    std::printf("strand opacity: GPU %.1f, CPU %.1f, mean |difference| %.4f over %zu pixels, "
                "%.4f of them off by more than 0.25\n",
                sumGpu, sumCpu, absDiff / double(covered), covered, double(far) / double(covered));
    // Tolerance: edge pixels of a ribbon fall in or out by the rasterizer's
    // rule against the reference's centre test, and the GPU interpolates the
    // coverage perspective-correctly; the totals agree closely.
    EXPECT_NEAR(sumGpu, sumCpu, 0.02 * sumCpu);
    EXPECT_LT(absDiff / double(covered), 0.03);
    EXPECT_LT(double(far) / double(covered), 0.02);
    gRenderer->setStrands({});
}
