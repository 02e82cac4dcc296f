#pragma once
// What every GPU test shares: one lavapipe device with the validation layer
// on (any message fails the test that caused it) and one renderer, created
// once for the binary, and the helpers that put a scene into it.
//
//   TEST_F(Engine, Something) {
//       auto ready = loadIntoRenderer(R"({"format": "vkhair-scene", ...})");
//       RgbaImage img = gRenderer->render(unshadowedFrame(*ready), VolumePlacement::standing(),
//       nullptr);
//   }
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
#include <functional>
#include <gtest/gtest.h>
#include <optional>

namespace vkh::test {

using namespace vkh;

inline std::unique_ptr<Device> gDevice;
inline std::unique_ptr<HairRenderer> gRenderer;

inline texelgen::FuzzyTexture bake(const std::string& preset, uint32_t clusters,
                                   uint32_t res = 32) {
    auto r = texelgen::presetRecipe(preset);
    r->resolution = {res, res, res};
    r->clusters = clusters;
    texelgen::BakeOptions o;
    return texelgen::bakeRecipe(*r, o).texture;
}

inline RenderSettings smallFrame(uint32_t w = 96, uint32_t h = 96) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.background = {0.1f, 0.1f, 0.12f, 1.0f};
    return s;
}

// Parses and prepares an in-memory scene and hands all of it to the renderer
// (textures, cluster rings, meshes). On failure the test fails and the result
// is empty.
inline std::optional<PreparedScene> loadIntoRenderer(const std::string& text) {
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
inline RenderSettings unshadowedFrame(const PreparedScene& ready) {
    gRenderer->setScene(ready);
    gRenderer->setShadowVolume(nullptr);
    RenderSettings s = ready.settings;
    s.supersample = 1;
    s.shadows = false;
    return s;
}

inline std::string outDir() {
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

// A 16³ texture of density 0.5 everywhere, its tangents along the cluster
// (coherent), and one straight lock of radius 0.3 from a to b that uses it,
// handed to the renderer (the texture must outlive the frames).
inline texelgen::FuzzyTexture uniformTexture() {
    texelgen::FuzzyTexture t;
    t.nx = t.ny = t.nz = 16;
    t.density.assign(t.cells(), texelgen::floatToHalf(0.5f));
    t.tangent.assign(t.cells(), {0, 0, 127, 127});
    return t;
}
// A straight lock of radius 0.3 from a to b; `attributes` may set its own.
inline void showUniformLock(const texelgen::FuzzyTexture& t, glm::dvec3 a, glm::dvec3 b,
                            const std::function<void(HairAttributes&)>& attributes = {}) {
    SceneCluster c;
    c.shape.trajectory = {a, b};
    c.shape.rootRadius = c.shape.tipRadius = 0.3;
    c.attributes.repeatLength = 0.5;
    if (attributes)
        attributes(c.attributes);
    gRenderer->setVolumes({&t});
    gRenderer->setClusters(buildClusterRings({c}, {0u}, 16u));
}

} // namespace vkh::test
