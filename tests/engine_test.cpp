// GPU renderer tests on lavapipe, validation layer always on: any validation
// message fails the test that caused it.
#include "common/rng.h"
#include "engine/geometry/generalized_cylinder.h"
#include "engine/hair/cluster_lod.h"
#include "engine/hair/hair_renderer.h"
#include "engine/hair/hair_textures.h"
#include "engine/reference/cpu_reference.h"
#include "engine/reference/strand_reference.h"
#include "engine/scene/cluster_geometry.h"
#include "engine/scene/scene_setup.h"
#include "interchange/strand_files.h"
#include "shared/strand_points.h"
#include "texelgen/baker.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <optional>

using namespace vkh;

namespace {

std::unique_ptr<Device> gDevice;
std::unique_ptr<HairRenderer> gRenderer;

texelgen::FuzzyTexture bake(const std::string& preset, uint32_t clusters, uint32_t res = 32) {
    auto r = texelgen::presetRecipe(preset);
    r->resolution = {res, res, res};
    r->clusters = clusters;
    texelgen::BakeOptions o;
    return texelgen::bakeRecipe(*r, o).texture;
}

RenderSettings smallFrame(uint32_t w = 96, uint32_t h = 96) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.background = {0.1f, 0.1f, 0.12f, 1.0f};
    return s;
}

// Parses and prepares an in-memory scene and hands all of it to the renderer
// (textures, cluster rings, meshes). On failure the test fails and the result
// is empty.
std::optional<PreparedScene> loadIntoRenderer(const std::string& text) {
    auto scene = parseScene(text, "mem.json");
    if (!scene) {
        ADD_FAILURE() << scene.error().message;
        return std::nullopt;
    }
    auto ready = prepareScene(*scene, 1);
    if (!ready) {
        ADD_FAILURE() << ready.error().message;
        return std::nullopt;
    }
    gRenderer->setVolumes(texturePointers(ready->textures));
    gRenderer->setClusters(ready->rings);
    gRenderer->setMeshes(ready->meshes, ready->meshImages);
    return std::move(*ready);
}

// All of `ready` in the renderer but its light through hair, and its
// settings for one sample a pixel without shadows.
RenderSettings unshadowedFrame(const PreparedScene& ready) {
    gRenderer->setScene(ready);
    gRenderer->setShadowVolume(nullptr);
    RenderSettings s = ready.settings;
    s.supersample = 1;
    s.shadows = false;
    return s;
}

std::string outDir() {
    auto d = std::filesystem::path("test-output");
    std::filesystem::create_directories(d);
    return d.string();
}

class Engine : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        DeviceOptions o;
        o.validation = true;
        auto d = Device::create(o);
        ASSERT_TRUE(d) << d.error().message;
        gDevice = std::move(*d);
        auto r = HairRenderer::create(*gDevice);
        ASSERT_TRUE(r) << r.error().message;
        gRenderer = std::move(*r);
    }
    static void TearDownTestSuite() {
        gRenderer.reset();
        gDevice.reset();
    }
    void SetUp() override { m_messagesBefore = gDevice->validationMessages(); }
    void TearDown() override {
        EXPECT_EQ(gDevice->validationMessages(), m_messagesBefore) << "Vulkan validation messages";
    }
    uint32_t m_messagesBefore = 0;
};

} // namespace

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
// front and from behind so that every lobe shows.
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

TEST_F(Engine, MeshesHideHairBehindThemAndHairCompositesOverMeshes) {
    // A cluster running left to right behind a sphere, seen along −z.
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 96, "height": 96, "background": [0, 0, 0, 1]},
      "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "fov": 40},
      "lights": [{"type": "directional", "direction": [0, 0, 1], "color": [1, 1, 1]}],
      "textures": {"t": {"recipe": {"resolution": 24, "roots": {"poissonDistance": 0.08}}}},
      "attributes": {"texture": "t", "hairColor": [0.2, 0.9, 0.2], "densityScale": 4},
      "nodes": [
        {"name": "ball", "transform": {"translate": [0, 0, 0.3]},
         "mesh": {"sphere": 0.3, "color": [0.9, 0.1, 0.1]}},
        {"name": "hair", "clusters": [{"points": [[-0.9, 0, -0.3], [0.9, 0, -0.3]], "radius": 0.2}]}
      ]})";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    FrameStats withMesh, without;
    RgbaImage a = gRenderer->render(ready->settings, VolumePlacement::standing(), &withMesh);
    gRenderer->setMeshes({});
    RgbaImage b = gRenderer->render(ready->settings, VolumePlacement::standing(), &without);
    // Fragments behind the sphere never reach the lists.
    EXPECT_GT(without.nodes, 0u);
    EXPECT_LT(withMesh.nodes, without.nodes);
    // Centre: the sphere exactly as the mesh pass lights it (ambient 0.15 plus
    // a head-on light: 1.15 × its colour), no hair over it; without the
    // sphere, green hair.
    glm::vec4 c = a.at(48, 48), h = b.at(48, 48);
    EXPECT_NEAR(c.r, 0.9f * 1.15f, 0.02f);
    EXPECT_NEAR(c.g, 0.1f * 1.15f, 0.02f);
    EXPECT_GT(h.g, 0.2f);
    // Far left: hair in front of the black background in both.
    EXPECT_NEAR(a.at(10, 48).g, b.at(10, 48).g, 1e-6f);
    // Cluster slices drawn near to far (lists arrive unsorted): same image.
    RenderSettings reversed = ready->settings;
    reversed.reverseSliceOrder = true;
    RgbaImage r = gRenderer->render(reversed, VolumePlacement::standing(), nullptr);
    EXPECT_LT(compareImages(r, b, 2e-3).maxError, 2e-3);
    gRenderer->setClusters({});
}

TEST_F(Engine, ClusterSlicePassMatchesTheCpuGeometry) {
    // One straight, untwisted cluster: the GPU's chords must be the CPU's
    // (engine/geometry/generalized_cylinder.h sliceStretch) for every stretch.
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 64, "height": 64},
      "camera": {"eye": [1.5, 0.2, 2], "target": [0, 0, 0]},
      "textures": {"t": {"recipe": {"resolution": 16, "roots": {"poissonDistance": 0.2}}}},
      "attributes": {"texture": "t", "repeatLength": 0.5},
      "nodes": [{"clusters": [{"points": [[0, 0.5, 0], [0.1, 0, 0.05], [0, -0.5, 0]], "radius": [0.15, 0.1]}]}]
    })";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    RenderSettings s = ready->settings;
    s.clusterSlicePixels = 0.0f; // every slice, as sliceStretch makes them
    gRenderer->render(s, VolumePlacement::standing(), nullptr);
    auto verts = gRenderer->readClusterVertices();
    GeneralizedCylinder g(ready->clusters[0].shape);
    const uint32_t stretches = uint32_t(ready->rings.stretchFirstRing.size());
    const double step = s.clusterSliceDegrees * 3.14159265358979 / 180.0;
    const uint32_t k = clusterSlicesForDegrees(s.clusterSliceDegrees);
    ASSERT_GE(verts.size(), size_t(stretches) * k * 6);
    double worst = 0.0, worstTex = 0.0;
    // Slot order: stretches sorted far to near, slices far to near within
    // each — so match each GPU quad to the CPU slice with the nearest corner.
    std::vector<glm::dvec3> cpuCorners;
    std::vector<glm::dvec3> cpuTex;
    for (uint32_t st = 0; st < stretches; ++st) {
        double u0 = double(st) / stretches, u1 = double(st + 1) / stretches;
        for (const ClusterSlice& cs : sliceStretch(g, u0, u1, glm::dvec3(s.camera.eye), step,
                                                   ready->clusters[0].attributes.repeatLength)) {
            cpuCorners.push_back(cs.corner[0]);
            cpuTex.push_back(cs.tex[0]);
        }
    }
    for (uint32_t q = 0; q < stretches * k; ++q) {
        glm::dvec3 p(verts[q * 6].world);
        double best = 1e9;
        size_t bi = 0;
        for (size_t i = 0; i < cpuCorners.size(); ++i) {
            double d = glm::length(cpuCorners[i] - p);
            if (d < best)
                best = d, bi = i;
        }
        worst = std::max(worst, best);
        worstTex = std::max(worstTex, glm::length(cpuTex[bi] - glm::dvec3(verts[q * 6].tex)));
    }
    EXPECT_LT(worst, 2e-3);    // world units; the cluster is 0.3 across
    EXPECT_LT(worstTex, 2e-2); // texture units
    gRenderer->setClusters({});
}

TEST_F(Engine, MeshBaseColourTextures) {
    // A textured quad in a glTF written here: 2×2 texels red, green / blue, white.
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / "vkhair_textured_quad";
    fs::create_directories(dir);
    RgbaImage tex(2, 2);
    tex.at(0, 0) = {1, 0, 0, 1};
    tex.at(1, 0) = {0, 1, 0, 1};
    tex.at(0, 1) = {0, 0, 1, 1};
    tex.at(1, 1) = {1, 1, 1, 1};
    ASSERT_TRUE(writeImage((dir / "tex.png").string(), tex));
    const float pos[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const float nrm[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
    const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    {
        std::ofstream bin(dir / "quad.bin", std::ios::binary);
        bin.write(reinterpret_cast<const char*>(pos), sizeof pos);
        bin.write(reinterpret_cast<const char*>(nrm), sizeof nrm);
        bin.write(reinterpret_cast<const char*>(uv), sizeof uv);
        bin.write(reinterpret_cast<const char*>(idx), sizeof idx);
    }
    std::ofstream(dir / "quad.gltf") << R"({
      "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"mesh": 0}],
      "meshes": [{"name": "quad", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                                  "indices": 3, "material": 0}]}],
      "materials": [{"name": "paint", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
      "textures": [{"source": 0}], "images": [{"uri": "tex.png"}],
      "buffers": [{"uri": "quad.bin", "byteLength": 140}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                      {"buffer": 0, "byteOffset": 48, "byteLength": 48},
                      {"buffer": 0, "byteOffset": 96, "byteLength": 32},
                      {"buffer": 0, "byteOffset": 128, "byteLength": 12}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
        {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}]
    })";
    auto mesh = loadGltf((dir / "quad.gltf").string());
    ASSERT_TRUE(mesh) << mesh.error().message;
    ASSERT_EQ(mesh->images.size(), 1u);
    ASSERT_EQ(mesh->primitives[0].baseColorImage, 0);
    gRenderer->setVolume(bake("straight", 0, 8));
    gRenderer->setClusters({});
    gRenderer->setMeshes(mesh->primitives, mesh->images);
    RenderSettings s = smallFrame(64, 64);
    s.drawVolumeBox = false;
    s.camera.eye = {0, 0, 3};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 36.8699f; // 2·atan(1/3): the quad exactly fills the frame
    s.lights = {Light{false, {0, 0, 1}, {1, 1, 1}}};
    RgbaImage img = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    // Ambient 0.15 plus the head-on light: 1.15 × the texel, in each quadrant.
    // Pixel centres sit 1/64 of a texel off the texel centres: linear filtering
    // bleeds about 1.6% from each neighbour, hence the tolerance.
    auto near = [](glm::vec4 a, glm::vec3 b) { return glm::length(glm::vec3(a) - b) < 0.06f; };
    EXPECT_TRUE(near(img.at(16, 16), {1.15f, 0, 0})) << img.at(16, 16).r << " " << img.at(16, 16).g;
    EXPECT_TRUE(near(img.at(48, 16), {0, 1.15f, 0}));
    EXPECT_TRUE(near(img.at(16, 48), {0, 0, 1.15f}));
    EXPECT_TRUE(near(img.at(48, 48), {1.15f, 1.15f, 1.15f}));
    gRenderer->setMeshes({});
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

TEST_F(Engine, MeshLevelsOfDetailOnlyWhenAskedAndCloseToTheFullMesh) {
    // A sphere seen small: with a pixel of allowed error the mesh pass draws a
    // coarser level; the image stays within a pixel's worth of the full one.
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 64, "height": 64, "background": [0, 0, 0, 1]},
      "camera": {"eye": [0, 0, 6], "target": [0, 0, 0], "fov": 40},
      "textures": {"t": {"recipe": {"resolution": 16, "roots": {"poissonDistance": 0.1}}}},
      "attributes": {"texture": "t"},
      "nodes": [{"name": "ball", "mesh": {"sphere": 0.8, "color": [0.9, 0.5, 0.2]}},
                {"name": "offscreen", "clusters": [{"points": [[9, 9, 0], [10, 9, 0]], "radius": 0.1}]}]})";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    RenderSettings s = ready->settings;
    FrameStats full, coarse;
    RgbaImage a = gRenderer->render(s, VolumePlacement::standing(), &full);
    s.meshLodPixels = 1.0f;
    RgbaImage b = gRenderer->render(s, VolumePlacement::standing(), &coarse);
    EXPECT_NE(a.pixels, b.pixels); // a coarser level was drawn
    ImageDiff d = compareImages(a, b, 0.1);
    EXPECT_LT(d.rmse, 0.03);
    EXPECT_LT(d.failFraction, 0.03); // silhouette pixels only
    gRenderer->setMeshes({});
}

TEST_F(Engine, MirroredTilesReflectAtTheirBoundary) {
    // A straight cluster across a nearly orthographic view, lit and seen
    // symmetrically about x = 0 (two lights mirrored in x), with the texture tiled four times along
    // it: x = 0 is the boundary between tiles 2 and 3 and the image's middle. Mirrored tiles make
    // the image reflect there (continuous, no seam); repeated tiles do not.
    auto sceneText = [](const char* tiling) {
        return std::string(R"({
      "format": "vkhair-scene",
      "image": {"width": 256, "height": 64, "background": [0, 0, 0, 1]},
      "camera": {"eye": [0, 0, 20], "target": [0, 0, 0], "fov": 2.5},
      "lights": [{"type": "directional", "direction": [0.6, 0.3, 1], "color": [0.7, 0.7, 0.7]},
                 {"type": "directional", "direction": [-0.6, 0.3, 1], "color": [0.7, 0.7, 0.7]}],
      "textures": {"t": {"recipe": {"resolution": 32, "seed": 3, "seeds": [{"preset": "curly"}]}}},
      "attributes": {"texture": "t", "densityScale": 2, "repeatLength": 0.3, "tiling": ")") +
               tiling + R"("},
      "nodes": [{"name": "hair", "clusters": [{"points": [[-0.6, 0, 0], [0.6, 0, 0]], "radius": 0.12}]}]})";
    };
    // (Under lights mirrored in x, Kajiya–Kay cannot tell a reflected tangent
    // from an unreflected one, so this checks density and placement; the
    // tangent reflection in hair_append.frag follows from the geometry.)
    double reflection[2] = {0, 0};
    const char* modes[2] = {"repeat", "mirror"};
    for (int i = 0; i < 2; ++i) {
        auto ready = loadIntoRenderer(sceneText(modes[i]));
        ASSERT_TRUE(ready);
        RgbaImage img = gRenderer->render(ready->settings, VolumePlacement::standing(), nullptr);
        // A tile is 0.3 of the image's 2·20·tan 1.25°·4 = 3.49 width: 22 columns.
        const uint32_t mid = img.width / 2, tile = 20;
        double sum = 0.0, lum = 0.0;
        for (uint32_t y = 0; y < img.height; ++y)
            for (uint32_t k = 0; k < tile; ++k) {
                glm::vec4 a = img.at(mid + k, y), b = img.at(mid - 1 - k, y);
                sum += std::abs((a.r + a.g + a.b) - (b.r + b.g + b.b));
                lum += (a.r + a.g + a.b);
            }
        ASSERT_GT(lum, 0.0);
        reflection[i] = sum / lum; // relative to the brightness there
    }
    gRenderer->setClusters({});
    EXPECT_LT(reflection[1], 0.25 * reflection[0])
        << "mirror " << reflection[1] << ", repeat " << reflection[0];
    EXPECT_LT(reflection[1], 0.05);
}

TEST_F(Engine, ClustersEachDrawTheirOwnFuzzyTexture) {
    // Two clusters side by side with different textures (and resolutions:
    // the smaller sits in a corner of the atlas). Each half of the image must
    // equal that cluster rendered alone with its texture, and the textures
    // must matter.
    auto sceneText = [](const char* left, const char* right) {
        std::string nodes;
        if (left)
            nodes +=
                std::string(R"({"name": "l", "attributes": {"texture": ")") + left +
                R"("}, "clusters": [{"points": [[-0.5, -0.5, 0], [-0.5, 0.5, 0]], "radius": 0.2}]})";
        if (right)
            nodes +=
                std::string(left ? ", " : "") + R"({"name": "r", "attributes": {"texture": ")" +
                right +
                R"("}, "clusters": [{"points": [[0.5, -0.5, 0], [0.5, 0.5, 0]], "radius": 0.2}]})";
        return std::string(R"({
      "format": "vkhair-scene",
      "image": {"width": 96, "height": 64, "background": [0, 0, 0, 1]},
      "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "fov": 30},
      "lights": [{"type": "directional", "direction": [0.3, 0.5, 1], "color": [1, 1, 1]}],
      "textures": {"curly": {"recipe": {"resolution": 32, "seed": 4, "seeds": [{"preset": "curly"}]}},
                   "straight": {"recipe": {"resolution": 24, "seed": 4, "seeds": [{"preset": "straight"}]}}},
      "attributes": {"densityScale": 2},
      "nodes": [)") +
               nodes + "]}";
    };
    auto render = [&](const std::string& text, size_t* textures) {
        auto ready = loadIntoRenderer(text);
        if (!ready)
            return RgbaImage();
        if (textures)
            *textures = ready->textures.size();
        return gRenderer->render(ready->settings, VolumePlacement::standing(), nullptr);
    };
    size_t count = 0;
    RgbaImage both = render(sceneText("curly", "straight"), &count);
    EXPECT_EQ(count, 2u);
    RgbaImage left = render(sceneText("curly", nullptr), nullptr);
    RgbaImage right = render(sceneText(nullptr, "straight"), nullptr);
    RgbaImage wrong = render(sceneText(nullptr, "curly"), nullptr);
    gRenderer->setClusters({});
    auto half = [](const RgbaImage& img, bool rightHalf) {
        RgbaImage h(img.width / 2, img.height);
        for (uint32_t y = 0; y < img.height; ++y)
            for (uint32_t x = 0; x < h.width; ++x)
                h.at(x, y) = img.at(x + (rightHalf ? h.width : 0), y);
        return h;
    };
    EXPECT_LT(compareImages(half(both, false), half(left, false), 1e-3).maxError, 1e-3);
    EXPECT_LT(compareImages(half(both, true), half(right, true), 1e-3).maxError, 1e-3);
    EXPECT_GT(compareImages(half(both, true), half(wrong, true), 0.02).rmse, 0.01);
}

TEST(VolumeAtlas, TexturesFillColumnsWithinTheLargestImageAndNeverOverlap) {
    // Textures 8 and 16 cells across, 30…100 tall, in an image of at most 256
    // texels a side: each column fills in height before the next begins; every
    // texture lies inside the atlas within its texel of zeros, apart from the rest.
    std::vector<texelgen::FuzzyTexture> ts(12);
    for (size_t i = 0; i < ts.size(); ++i)
        ts[i].nx = i % 2 ? 8 : 16, ts[i].ny = 16, ts[i].nz = 30 + uint32_t(i) * 7;
    std::vector<const texelgen::FuzzyTexture*> ptr;
    for (const auto& t : ts)
        ptr.push_back(&t);
    auto l = planVolumeAtlas(ptr, 256, 1ull << 30);
    ASSERT_TRUE(l) << l.error().message;
    EXPECT_LE(l->nz, 256u);
    EXPECT_EQ(l->nx % 18u, 0u); // columns of the widest texture and its zeros
    EXPECT_GT(l->nx, 18u);      // more than one
    for (size_t i = 0; i < ts.size(); ++i) {
        const glm::uvec3 o = l->origins[i];
        EXPECT_GE(o.x, 1u);
        EXPECT_GE(o.z, 1u);
        EXPECT_LE(o.x + ts[i].nx + 1, l->nx);
        EXPECT_LE(o.z + ts[i].nz + 1, l->nz);
        for (size_t j = 0; j < i; ++j) {
            const glm::uvec3 p = l->origins[j];
            const bool apart = o.x >= p.x + ts[j].nx + 2 || p.x >= o.x + ts[i].nx + 2 ||
                               o.z >= p.z + ts[j].nz + 2 || p.z >= o.z + ts[i].nz + 2;
            EXPECT_TRUE(apart) << i << " and " << j;
        }
    }
    // Too tall for the image, too many columns, too many bytes: errors that say so.
    auto tall = planVolumeAtlas(ptr, 64, 1ull << 30);
    ASSERT_FALSE(tall);
    EXPECT_NE(tall.error().message.find("largest 3D image (64 texels)"), std::string::npos);
    auto wide = planVolumeAtlas(ptr, 110, 1ull << 30);
    ASSERT_FALSE(wide);
    EXPECT_NE(wide.error().message.find("columns"), std::string::npos) << wide.error().message;
    auto heavy = planVolumeAtlas(ptr, 256, 1u << 16);
    ASSERT_FALSE(heavy);
    EXPECT_NE(heavy.error().message.find("MiB"), std::string::npos);
}

TEST_F(Engine, ATextureInTheAtlassNextColumnDrawsAsItDoesAlone) {
    // 21 empty textures 200 cells tall fill more than lavapipe's 4096-texel
    // column, so the curly texture after them starts another: a cluster
    // drawing it must look as the same cluster with the texture alone.
    texelgen::FuzzyTexture curly = bake("curly", 4, 32), empty;
    empty.nx = empty.ny = 1, empty.nz = 200;
    empty.density.assign(200, 0);
    empty.tangent.assign(200, {0, 0, 0, 0});
    std::vector<const texelgen::FuzzyTexture*> many(21, &empty);
    many.push_back(&curly);
    auto l = planVolumeAtlas(many, gDevice->properties().limits.maxImageDimension3D,
                             gDevice->maxAllocation());
    ASSERT_TRUE(l) << l.error().message;
    ASSERT_GT(l->origins.back().x, 1u) << "the curly texture should start a column";
    ASSERT_TRUE(gRenderer->checkVolumes(many));
    SceneCluster c;
    c.shape.trajectory = {{0, -0.5, 0}, {0, 0.5, 0}};
    c.shape.rootRadius = c.shape.tipRadius = 0.2;
    RenderSettings s = smallFrame(64, 64);
    s.drawVolumeBox = false;
    s.shadows = false;
    s.background = glm::vec4(0.0f);
    s.camera.eye = {0, 0, 3};
    gRenderer->setShadowVolume(nullptr);
    gRenderer->setVolumes(many);
    gRenderer->setClusters(
        buildClusterRings({c}, {0}, {21}, {1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u,
                                           1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 1u, 32u}));
    const RgbaImage inColumn = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    gRenderer->setVolume(curly);
    gRenderer->setClusters(buildClusterRings({c}, {0}, 32));
    const RgbaImage alone = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    gRenderer->setClusters({});
    double alpha = 0;
    for (const glm::vec4& p : alone.pixels)
        alpha += p.a;
    EXPECT_GT(alpha, 200.0); // the cluster is in the picture
    EXPECT_LT(compareImages(inColumn, alone, 1e-3).maxError, 2e-3);
}

TEST(SceneSetup, MoreFuzzyTexturesThanTheAtlasHoldsIsAnError) {
    std::string textures, nodes;
    for (int i = 0; i <= VKH_MAX_HAIR_TEXTURES; ++i) {
        std::string n = std::string("t").append(std::to_string(i));
        if (i > 0)
            textures.append(", "), nodes.append(", ");
        textures.append("\"").append(n).append(R"(": {"recipe": {"resolution": 16}})");
        nodes.append(R"({"attributes": {"texture": ")")
            .append(n)
            .append(R"("}, "clusters": [{"points": [[0, 0, 0], [0, 1, 0]]}]})");
    }
    auto scene = parseScene(R"({"format": "vkhair-scene", "textures": {)" + textures +
                                R"(}, "nodes": [)" + nodes + "]}",
                            "many.json");
    ASSERT_TRUE(scene) << scene.error().message;
    auto ready = prepareScene(*scene, 1);
    ASSERT_FALSE(ready);
    EXPECT_NE(ready.error().message.find("many.json: the hair uses more than " +
                                         std::to_string(VKH_MAX_HAIR_TEXTURES) + " fuzzy textures"),
              std::string::npos)
        << ready.error().message;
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

// A bent cluster (wide axis curved, as growth lays one round the head): every
// GPU slice, cut into pieces across, starts and ends on the CPU's bent
// contour at the same points and texture coordinates as sliceStretch says.
TEST_F(Engine, BentClusterSlicesFollowTheBentContour) {
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 64, "height": 64},
      "camera": {"eye": [1.2, 0.9, 1.6], "target": [0, 0, 0]},
      "textures": {"t": {"recipe": {"resolution": 16, "roots": {"poissonDistance": 0.2}}}},
      "attributes": {"texture": "t", "repeatLength": 0.5},
      "nodes": [{"clusters": [{"points": [[0, 0.5, 0], [0.05, 0, 0.02], [0, -0.5, 0]],
                               "radius": 0.05, "aspect": 4, "bend": 5}]}]
    })";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    RenderSettings s = ready->settings;
    s.clusterSlicePixels = 0.0f;
    FrameStats st;
    gRenderer->render(s, VolumePlacement::standing(), &st);
    EXPECT_GT(st.nodes, 0u);
    auto verts = gRenderer->readClusterVertices();
    GeneralizedCylinder g(ready->clusters[0].shape);
    const auto& rings = ready->rings;
    const uint32_t stretches = uint32_t(rings.stretchFirstRing.size());
    const double step = s.clusterSliceDegrees * 3.14159265358979 / 180.0;
    const uint32_t k = clusterSlicesForDegrees(s.clusterSliceDegrees);
    std::vector<glm::dvec3> cpu;
    for (uint32_t i = 0; i < stretches; ++i)
        for (const ClusterSlice& cs :
             sliceStretch(g, double(i) / stretches, double(i + 1) / stretches,
                          glm::dvec3(s.camera.eye), step, 0.5))
            cpu.insert(cpu.end(), {cs.corner[0], cs.corner[1]});
    auto nearest = [&](glm::dvec3 p) {
        double best = 1e9;
        for (glm::dvec3 c : cpu)
            best = std::min(best, glm::length(c - p));
        return best;
    };
    // Slots: stretches sorted far to near, each k slices of P pieces (the
    // same P for every stretch of this uniform cluster).
    const uint32_t pieces = clusterSlicePieces(rings.rings[0], rings.rings[1]);
    ASSERT_GT(pieces, 1u); // the bend is strong enough to need pieces
    ASSERT_GE(verts.size(), size_t(stretches) * k * pieces * 6);
    // Where each stretch's slices start (stretches seen end-on also have
    // disks after their slices), as the engine planned them.
    const StretchPlan plan = planStretches(ClusterStretches::from(rings), s, 0.0f);
    double worst = 0.0, sagSeen = 0.0;
    for (uint32_t q = 0; q < stretches * k; ++q) {
        const size_t slot = plan.perStretch[q / k].y + size_t(q % k) * pieces;
        const gpu::SliceVertex* first = &verts[slot * 6];
        const gpu::SliceVertex* last = first + size_t(pieces - 1) * 6;
        glm::dvec3 a(first[0].world), b(last[1].world);
        worst = std::max({worst, nearest(a), nearest(b)});
        // Mid-chord, the bent slice leaves the straight chord.
        glm::dvec3 mid(first[size_t(pieces / 2) * 6].world);
        glm::dvec3 ab = b - a;
        double t = glm::dot(mid - a, ab) / std::max(1e-12, glm::dot(ab, ab));
        sagSeen = std::max(sagSeen, glm::length(mid - (a + t * ab)));
    }
    EXPECT_LT(worst, 2e-3); // world units; the cluster is 0.4 wide
    // The widest chord sags by bend·(aspect·r)²/2 = 5·0.2²/2 = 0.1 at its middle.
    EXPECT_GT(sagSeen, 0.05);
    gRenderer->setClusters({});
}

// Light through hair: a sphere behind a lock (from the light) receives the
// lock's shadow where the lock stands between them, and is lit as before
// elsewhere; the lock itself is darker on its far side.
TEST_F(Engine, ASphereBehindALockReceivesItsShadow) {
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 96, "height": 96, "background": [0, 0, 0, 1]},
      "camera": {"eye": [1.5, 0, 1.5], "target": [0, 0, 0.2], "fov": 40},
      "lights": [{"type": "directional", "direction": [0, 0, 1], "color": [1, 1, 1]}],
      "textures": {"t": {"recipe": {"resolution": 32, "seed": 3, "seeds": [{"preset": "straight"}]}}},
      "attributes": {"texture": "t", "repeatLength": 0.5, "densityScale": 4},
      "nodes": [{"name": "ball", "mesh": {"sphere": 0.3, "color": [1, 1, 1]}},
                {"clusters": [{"points": [[0, 0.45, 0.55], [0, 0, 0.55], [0, -0.45, 0.55]], "radius": 0.08}]}]
    })";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    RenderSettings s = ready->settings;
    ShadowVolume vol = sceneShadowVolume(*ready, s.lights);
    ASSERT_FALSE(vol.empty());
    RgbaImage off = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    gRenderer->setShadowVolume(&vol, s.lights);
    RgbaImage on = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    s.shadows = false;
    RgbaImage offAgain = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    EXPECT_EQ(offAgain.pixels, off.pixels); // shadows off is exactly the old image
    // Sphere pixels: what a render of the sphere alone covers.
    gRenderer->setClusters({});
    gRenderer->setShadowVolume(nullptr);
    s.shadows = true;
    RgbaImage ball = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    size_t sphere = 0, shadowed = 0, lit = 0;
    for (size_t i = 0; i < ball.pixels.size(); ++i) {
        // Lit sphere pixels (more than the 0.15 ambient) with no hair over them.
        if (ball.pixels[i].r < 0.3f || std::fabs(off.pixels[i].r - ball.pixels[i].r) > 1e-4f)
            continue;
        ++sphere;
        float ratio = on.pixels[i].r / off.pixels[i].r;
        shadowed += ratio < 0.5f;
        lit += ratio > 0.98f;
    }
    ASSERT_GT(sphere, 300u);
    // The lock's shadow is a band across the lit side; the rest is as lit as before.
    EXPECT_GT(shadowed, sphere / 20) << sphere;
    EXPECT_GT(lit, sphere / 4) << sphere;
    // A light marked unshadowed casts no shadow (only the ambient term dims).
    std::vector<Light> unshadowed = s.lights;
    unshadowed[0].shadow = false;
    RenderSettings su = s;
    su.lights = unshadowed;
    ShadowVolume none = sceneShadowVolume(*ready, unshadowed);
    gRenderer->setClusters(ready->rings);
    gRenderer->setShadowVolume(&none, unshadowed);
    RgbaImage noShadow = gRenderer->render(su, VolumePlacement::standing(), nullptr);
    size_t darkened = 0;
    for (size_t i = 0; i < ball.pixels.size(); ++i)
        if (ball.pixels[i].r >= 0.3f && std::fabs(off.pixels[i].r - ball.pixels[i].r) <= 1e-4f)
            darkened += noShadow.pixels[i].r / off.pixels[i].r < 0.5f;
    EXPECT_EQ(darkened, 0u);
    gRenderer->setShadowVolume(nullptr);
    gRenderer->setClusters({});
    gRenderer->setMeshes({});
}

// Colour means what it says: an opaque straight lock across a white key
// light, seen from the light, specular off, unshadowed, averages to its
// hairColor (ambient + Kd = 1 by default).
TEST_F(Engine, ALockUnderAWhiteKeyLightAveragesToItsColour) {
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 96, "height": 96, "background": [0, 0, 0, 0]},
      "camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "fov": 30},
      "lights": [{"type": "directional", "direction": [0, 0, 1], "color": [1, 1, 1]}],
      "textures": {"t": {"recipe": {"resolution": 32, "seed": 3, "seeds": [{"preset": "straight"}]}}},
      "attributes": {"texture": "t", "repeatLength": 0.5, "hairColor": [0.3, 0.18, 0.08], "ks": 0,
                     "densityScale": 6},
      "nodes": [{"clusters": [{"points": [[0, 0.4, 0], [0, 0, 0], [0, -0.4, 0]], "radius": 0.12}]}]
    })";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    RgbaImage img = gRenderer->render(ready->settings, VolumePlacement::standing(), nullptr);
    glm::dvec3 sum(0.0);
    size_t n = 0;
    for (const glm::vec4& p : img.pixels)
        if (p.a > 0.98f) // premultiplied: colour / alpha is the hair's own
            sum += glm::dvec3(glm::vec3(p) / p.a), ++n;
    ASSERT_GT(n, 500u);
    glm::dvec3 mean = sum / double(n), want(0.3, 0.18, 0.08);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(mean[c], want[c], 0.04 * want[c]) << c;
    gRenderer->setClusters({});
}

// A texel's tangent is in the texture's unit cube; the cluster stretches the
// cube 2·radius across and repeatLength along, and the tangent must turn as
// the strands do. Strands slanting 0.3 across per unit up the texture, on a
// cluster 0.1 wide tiled every 0.25, slant 0.12 in the world: lit along the
// axis, Kajiya–Kay's diffuse sin(t, l) is 0.119 (through an orthonormal
// frame they would slant 0.3, and shade 0.287).
TEST_F(Engine, ALocksTangentsSlantAsItsTextureIsStretched) {
    const char* text = R"({
      "format": "vkhair-scene",
      "image": {"width": 96, "height": 96, "background": [0, 0, 0, 0]},
      "camera": {"eye": [0, 0, 1.6], "target": [0, 0, 0], "fov": 30},
      "lights": [{"type": "directional", "direction": [0, 1, 0], "color": [1, 1, 1]}],
      "textures": {"t": {"recipe": {"resolution": 32, "seed": 3,
                                    "seeds": [{"points": [[0, 0, 0], [0.3, 0, 1]], "tension": 0}]}}},
      "attributes": {"texture": "t", "repeatLength": 0.25, "hairColor": [1, 1, 1], "ks": 0,
                     "ambient": 0, "kd": 1, "densityScale": 6},
      "nodes": [{"clusters": [{"points": [[0, 0.4, 0], [0, 0, 0], [0, -0.4, 0]], "radius": 0.05}]}]
    })";
    auto ready = loadIntoRenderer(text);
    ASSERT_TRUE(ready);
    RgbaImage img =
        gRenderer->render(unshadowedFrame(*ready), VolumePlacement::standing(), nullptr);
    double sum = 0.0;
    size_t n = 0;
    for (const glm::vec4& p : img.pixels)
        if (p.a > 0.9f)
            sum += double(p.g / p.a), ++n;
    ASSERT_GT(n, 200u);
    EXPECT_NEAR(sum / double(n), 0.12 / std::sqrt(1.0 + 0.12 * 0.12), 0.02);
    gRenderer->setClusters({});
}

TEST(BoxDownsample, AveragesEachBlock) {
    RgbaImage img(4, 2);
    for (uint32_t y = 0; y < 2; ++y)
        for (uint32_t x = 0; x < 4; ++x)
            img.at(x, y) = glm::vec4(float(x + 4 * y), 1.0f, 0.0f, x < 2 ? 1.0f : 0.0f);
    RgbaImage half = boxDownsample(img, 2);
    ASSERT_EQ(half.width, 2u);
    ASSERT_EQ(half.height, 1u);
    EXPECT_FLOAT_EQ(half.at(0, 0).r, (0 + 1 + 4 + 5) / 4.0f);
    EXPECT_FLOAT_EQ(half.at(1, 0).r, (2 + 3 + 6 + 7) / 4.0f);
    EXPECT_FLOAT_EQ(half.at(0, 0).a, 1.0f);
    EXPECT_FLOAT_EQ(half.at(1, 0).a, 0.0f);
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

// A 16³ texture of density 0.5 everywhere, its tangents along the cluster
// (coherent), and one straight lock of radius 0.3 from a to b that uses it,
// handed to the renderer (the texture must outlive the frames).
texelgen::FuzzyTexture uniformTexture() {
    texelgen::FuzzyTexture t;
    t.nx = t.ny = t.nz = 16;
    t.density.assign(t.cells(), texelgen::floatToHalf(0.5f));
    t.tangent.assign(t.cells(), {0, 0, 127, 127});
    return t;
}
void showUniformLock(const texelgen::FuzzyTexture& t, glm::dvec3 a, glm::dvec3 b) {
    SceneCluster c;
    c.shape.trajectory = {a, b};
    c.shape.rootRadius = c.shape.tipRadius = 0.3;
    c.attributes.repeatLength = 0.5;
    gRenderer->setVolumes({&t});
    gRenderer->setClusters(buildClusterRings({c}, {0u}, 16u));
}

// Seen along its axis, a cluster's chord slices turn edge-on and would show
// as comb stripes; its cross-section disks keep the image smooth: a uniform
// lock seen end-on has no jumps between neighbouring pixels.
TEST_F(Engine, AClusterSeenEndOnHasNoCombStripes) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    showUniformLock(uniform, {0, 0, -1}, {0, 0, 1});
    RenderSettings s = smallFrame(96, 96);
    s.drawVolumeBox = false;
    s.shading.densityScale = 0.05f;
    s.background = glm::vec4(0.0f); // alpha is then the hair's coverage
    s.camera.eye = {0.15f, 0.1f, 3.0f};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 30.0f;
    FrameStats st;
    RgbaImage img = gRenderer->render(s, VolumePlacement::standing(), &st);
    // Within the lock's middle (well inside its silhouette), the largest jump
    // in coverage between neighbouring pixels.
    double jump = 0.0, sum = 0.0;
    int n = 0;
    for (uint32_t y = 42; y < 54; ++y)
        for (uint32_t x = 42; x < 54; ++x) {
            jump = std::max(jump, double(std::abs(img.at(x + 1, y).a - img.at(x, y).a)));
            jump = std::max(jump, double(std::abs(img.at(x, y + 1).a - img.at(x, y).a)));
            sum += img.at(x, y).a;
            ++n;
        }
    (void)writeImage(outDir() + "/end_on_lock.png", img);
    std::printf("end-on lock: mean alpha %.3f, largest neighbour jump %.4f\n", sum / n, jump);
    EXPECT_GT(sum / n, 0.2); // the lock is there
    EXPECT_LT(jump, 0.02);
    // Over a transparent background, hair covers exactly the pixels with any
    // opacity: the pixels whose lists hold a node, as the stats count them.
    size_t covered = 0;
    for (const auto& p : img.pixels)
        covered += p.a > 0.0f;
    EXPECT_GT(covered, 500u);
    EXPECT_EQ(st.hairPixels, covered);
    gRenderer->setClusters({});
}

// Root fade (HairAttributes::rootFade): a lock whose density fades in over
// the first quarter of its length is fainter there than the same lock cut,
// more so nearer its start, and the same past the fade.
TEST_F(Engine, RootFadeThinsTheStartOfALock) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    RenderSettings s = smallFrame(96, 96);
    s.drawVolumeBox = false;
    s.shading.densityScale = 0.05f;
    s.background = glm::vec4(0.0f);
    s.camera.eye = {0.0f, 0.0f, 3.0f};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 50.0f;
    // From y = 1 (the start) down to y = −1: row y0 + (1 − y) × 96/2.8 px.
    auto render = [&](std::optional<double> fade) {
        SceneCluster c;
        c.shape.trajectory = {{0, 1, 0}, {0, -1, 0}};
        c.shape.rootRadius = c.shape.tipRadius = 0.3;
        c.attributes.repeatLength = 0.5;
        c.attributes.rootFade = fade;
        gRenderer->setVolumes({&uniform});
        gRenderer->setClusters(buildClusterRings({c}, {0u}, 16u));
        return gRenderer->render(s, VolumePlacement::standing(), nullptr);
    };
    const RgbaImage cut = render(std::nullopt), faded = render(0.25);
    (void)writeImage(outDir() + "/root_fade_cut.png", cut);
    (void)writeImage(outDir() + "/root_fade.png", faded);
    // Mean coverage of the lock's middle columns on the row showing height y.
    const double pxPerUnit = 48.0 / std::tan(glm::radians(25.0)) / 3.0;
    auto coverage = [&](const RgbaImage& img, double y) {
        const uint32_t row = uint32_t(48.0 - y * pxPerUnit);
        double sum = 0.0;
        for (uint32_t x = 44; x < 52; ++x)
            sum += img.at(x, row).a;
        return sum / 8.0;
    };
    // The fade spans y = 1 … 0.5 (a quarter of 2).
    const double near = coverage(faded, 0.92) / coverage(cut, 0.92),
                 mid = coverage(faded, 0.75) / coverage(cut, 0.75),
                 past = coverage(faded, 0.2) / coverage(cut, 0.2);
    std::printf(
        "root fade: faded/cut coverage %.3f at 4%%, %.3f at 12.5%%, %.3f at 40%% of the length\n",
        near, mid, past);
    EXPECT_GT(coverage(cut, 0.92), 0.05); // the cut lock shows there
    EXPECT_LT(near, 0.25);                // smoothstep(0, 0.25, 0.04) ≈ 0.07
    EXPECT_GT(mid, near);
    EXPECT_LT(mid, 0.75);         // smoothstep at ½ of the fade = ½
    EXPECT_NEAR(past, 1.0, 1e-3); // past the fade: the same
    gRenderer->setClusters({});
}

// Merged slices (RenderSettings::clusterSliceMerge): one drawn slice samples
// four along each pixel's ray and appends one node. On a stack of known
// densities — a uniform texture, one tangent — the composite is the same as
// four nodes: the same opacity and colour in the lock's interior, with a
// quarter of the drawn slices and fewer fragments and nodes.
TEST_F(Engine, MergedSlicesComposeAsTheSlicesTheyStandFor) {
    const texelgen::FuzzyTexture uniform = uniformTexture();
    showUniformLock(uniform, {0, -0.8, 0}, {0, 0.8, 0});
    RenderSettings s = smallFrame(96, 96);
    s.drawVolumeBox = false;
    s.shading.densityScale = 0.2f;
    s.camera.eye = {0.3f, 0.2f, 3.0f};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 40.0f;
    s.clusterSlicePixels = 2.0f; // ~14 slices across the lock: groups of four
    FrameStats one, four;
    s.clusterSliceMerge = 1;
    RgbaImage single = gRenderer->render(s, VolumePlacement::standing(), &one);
    s.clusterSliceMerge = 4;
    RgbaImage merged = gRenderer->render(s, VolumePlacement::standing(), &four);
    (void)writeImage(outDir() + "/merged_lock_1.png", single);
    (void)writeImage(outDir() + "/merged_lock_4.png", merged);
    // The interior: pixels where the unmerged lock is nearly opaque's opposite
    // (well inside, away from the silhouette and the tip fades).
    double worst = 0.0;
    int inside = 0;
    for (uint32_t y = 30; y < 66; ++y)
        for (uint32_t x = 40; x < 56; ++x) {
            const auto &a = single.at(x, y), &b = merged.at(x, y);
            worst = std::max({worst, double(std::abs(a.r - b.r)), double(std::abs(a.g - b.g)),
                              double(std::abs(a.b - b.b)), double(std::abs(a.a - b.a))});
            inside += a.a > 0.5f;
        }
    const ImageDiff d = compareImages(merged, single, 0.03);
    std::printf("merged lock: %u vs %u drawn-slice triangles, %llu vs %llu nodes, interior worst "
                "%.4f, rmse %.4f\n",
                unsigned(four.sliceTriangles), unsigned(one.sliceTriangles),
                (unsigned long long)four.nodes, (unsigned long long)one.nodes, worst, d.rmse);
    EXPECT_EQ(inside, 36 * 16);    // the window is inside the lock
    EXPECT_LT(worst, 3.0 / 255.0); // 16-bit alpha and 10-bit tangents in nodes, 8-bit output
    EXPECT_LT(d.rmse, 0.01);       // edges: the drawn slice covers the others to within a pixel
    EXPECT_EQ(one.slices, four.slices);                     // the same samples...
    EXPECT_LE(four.sliceTriangles * 3, one.sliceTriangles); // ...drawn as a quarter of the slices
    EXPECT_LT(four.nodes * 2, one.nodes);
    gRenderer->setClusters({});
}

// tilesAcross: the texture's (s, t) square tiles n times, mirrored, across a
// flattened cluster's wide axis (texture +y). A texture dense only where
// t < ½, on a flat lock seen face-on: once across, one half of the lock
// shows hair; twice, the two outer quarters (t < ¼ and, mirrored, t > ¾) and
// not the middle.
TEST_F(Engine, TilesAcrossMirrorTheTextureAcrossAFlatCluster) {
    texelgen::FuzzyTexture half;
    half.nx = half.ny = half.nz = 16;
    half.density.assign(half.cells(), texelgen::floatToHalf(0.0f));
    half.tangent.assign(half.cells(), {0, 0, 127, 127});
    for (uint32_t z = 0; z < 16; ++z)
        for (uint32_t y = 0; y < 8; ++y)
            for (uint32_t x = 0; x < 16; ++x)
                half.density[half.index(x, y, z)] = texelgen::floatToHalf(0.8f);
    RenderSettings s = smallFrame(128, 128);
    s.drawVolumeBox = false;
    s.camera.eye = {0.0f, 0.0f, 3.0f};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDegrees = 20.0f; // 128 px over 1.06: 121 px a unit
    // The share of hair pixels (any channel 0.1 off the background) in the
    // middle rows over columns whose offset from the lock's axis is a
    // fraction [f0, f1) of its half-width on the side `side` (+1 or −1). The
    // half-width in pixels is measured from the once-across image.
    double halfWidth = 48.0;
    auto isHair = [](const RgbaImage& img, uint32_t x, uint32_t y) {
        const glm::vec4 a = img.at(x, y), bg = img.at(0, 0);
        return std::max({std::abs(a.r - bg.r), std::abs(a.g - bg.g), std::abs(a.b - bg.b)}) > 0.1f;
    };
    auto band = [&](const RgbaImage& img, double f0, double f1, int side) {
        double sum = 0.0;
        int n = 0;
        for (uint32_t y = 48; y < 80; ++y)
            for (int x = 0; x < int(img.width); ++x) {
                double f = side * (x + 0.5 - 64.0) / halfWidth;
                if (f >= f0 && f < f1)
                    sum += isHair(img, uint32_t(x), y), ++n;
            }
        return n ? sum / n : -1.0;
    };
    RgbaImage images[2];
    for (int n = 1; n <= 2; ++n) {
        SceneCluster c;
        c.shape.trajectory = {{0, -0.8, 0}, {0, 0.8, 0}};
        c.shape.rootRadius = c.shape.tipRadius = 0.1;
        c.shape.aspect = 4.0;            // 0.4 wide either side, along x
        c.shape.startNormal = {0, 0, 1}; // thickness towards the eye
        c.attributes.repeatLength = 0.5;
        c.attributes.tilesAcross = n;
        gRenderer->setVolumes({&half});
        gRenderer->setClusters(buildClusterRings({c}, {0u}, 16u));
        images[n - 1] = gRenderer->render(s, VolumePlacement::standing(), nullptr);
        (void)writeImage(outDir() + "/tiles_across_" + std::to_string(n) + ".png", images[n - 1]);
    }
    gRenderer->setClusters({});
    // Once across: hair on one side of the axis only (which is the frame's);
    // its extent there is the lock's half-width (less the fuzzy edge).
    int first = -1, last = -1;
    for (uint32_t x = 0; x < 128; ++x)
        if (isHair(images[0], x, 64))
            last = int(x), first = first < 0 ? int(x) : first;
    ASSERT_GE(first, 0);
    const bool onLeft = first + last < 128;
    halfWidth = onLeft ? 64.0 - first : last + 1 - 64.0;
    EXPECT_GT(halfWidth, 30.0);
    const double dense1 = band(images[0], 0.15, 0.8, onLeft ? -1 : 1);
    const double empty1 = band(images[0], 0.15, 0.8, onLeft ? 1 : -1);
    std::printf("tiles across 1: half-width %.0f px, dense side %.3f, other %.3f\n", halfWidth,
                dense1, empty1);
    EXPECT_GT(dense1, 0.9);
    EXPECT_LT(empty1, 0.02);
    // Twice: mirrored about the axis, the outer parts dense, the middle empty.
    const double outL = band(images[1], 0.6, 0.85, -1), outR = band(images[1], 0.6, 0.85, 1);
    const double mid = 0.5 * (band(images[1], 0.0, 0.3, -1) + band(images[1], 0.0, 0.3, 1));
    int asymmetric = 0;
    for (uint32_t y = 48; y < 80; ++y)
        for (uint32_t x = 0; x < 64; ++x)
            asymmetric += isHair(images[1], x, y) != isHair(images[1], 127 - x, y);
    std::printf("tiles across 2: outer %.3f / %.3f, middle %.3f, %d columns off mirror\n", outL,
                outR, mid, asymmetric);
    EXPECT_GT(outL, 0.9);
    EXPECT_GT(outR, 0.9);
    EXPECT_LT(mid, 0.02);
    EXPECT_LE(asymmetric, 2 * 32); // a pixel's rounding at each band edge, no more
}

TEST_F(Engine, ClustersTooManyForOneBindingAreRefused) {
    const uint64_t limit = std::min<uint64_t>(gDevice->properties().limits.maxStorageBufferRange,
                                              gDevice->maxAllocation());
    if (limit > (1ull << 30))
        GTEST_SKIP() << "the device binds " << (limit >> 20) << " MiB: too many rings to build";
    // Separate one-stretch clusters: at the coarsest, 4 slices of one quad
    // (6 vertices) each, drawn merged as one (the default four a drawn slice).
    const RenderSettings s = smallFrame(16, 16);
    ASSERT_EQ(s.clusterSliceMerge, 4u);
    const uint64_t perStretch = 1 * 6 * sizeof(gpu::SliceVertex);
    auto clusters = [](uint64_t n) {
        ClusterRings r;
        for (uint64_t i = 0; i < n; ++i) {
            gpu::ClusterRing a{};
            a.origin = glm::vec4(float(i % 100) * 0.01f, float(i / 100) * 0.01f, 0, 0);
            a.normal = glm::vec4(1, 0, 0, 0.005f);
            a.binormal = glm::vec4(0, 1, 0, 1.0f);
            a.params = glm::vec4(0, 16, 0, 0);
            gpu::ClusterRing b = a;
            b.origin.z = -0.01f;
            r.stretchFirstRing.push_back(uint32_t(r.rings.size()));
            r.rings.push_back(a);
            r.rings.push_back(b);
        }
        return r;
    };
    const uint64_t fits = limit / perStretch;
    EXPECT_TRUE(gRenderer->checkClusters(clusters(fits), s));
    Status over = gRenderer->checkClusters(clusters(fits + 1), s);
    ASSERT_FALSE(over);
    EXPECT_NE(over.error().message.find(std::to_string(fits + 1) + " clusters"), std::string::npos)
        << over.error().message;
    EXPECT_NE(over.error().message.find("fewer clusters"), std::string::npos);
}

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
