// GPU tests: meshes: depth against hair, base-colour textures, levels of detail, the hair's shadow
// on them.
#include "engine/grooming/cluster_growth.h"
#include "tests/engine_fixture.h"

#include <glm/gtc/matrix_transform.hpp>

using namespace vkh;
using namespace vkh::test;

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

// A sphere seen small, and a cluster off screen (a scene needs hair).
constexpr const char* kBallScene = R"({
  "format": "vkhair-scene",
  "image": {"width": 64, "height": 64, "background": [0, 0, 0, 1]},
  "camera": {"eye": [0, 0, 6], "target": [0, 0, 0], "fov": 40},
  "textures": {"t": {"recipe": {"resolution": 16, "roots": {"poissonDistance": 0.1}}}},
  "attributes": {"texture": "t"},
  "nodes": [{"name": "ball", "mesh": {"sphere": 0.8, "color": [0.9, 0.5, 0.2]}},
            {"name": "offscreen", "clusters": [{"points": [[9, 9, 0], [10, 9, 0]], "radius": 0.1}]}]})";

TEST_F(Engine, MeshLevelsOfDetailOnlyWhenAskedAndCloseToTheFullMesh) {
    // A sphere seen small: with a pixel of allowed error the mesh pass draws a
    // coarser level; the image stays within a pixel's worth of the full one.
    auto ready = loadIntoRenderer(kBallScene);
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

TEST_F(Engine, MovedMeshesDrawAsTheSameMeshesSetMoved) {
    // An animation's frame moves the meshes in place (moveMeshes, keeping
    // their levels of detail): at level 0 the image equals setMeshes of the
    // moved meshes, bit for bit, and differs from the unmoved image.
    auto ready = loadIntoRenderer(kBallScene);
    ASSERT_TRUE(ready);
    const RenderSettings s = ready->settings; // meshLodPixels 0: the full mesh
    const RgbaImage still = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    const glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f, 0.2f, 0.0f)) *
                        glm::rotate(glm::mat4(1.0f), 0.7f, glm::vec3(0, 0, 1));
    std::vector<MeshPrimitive> moved;
    for (const MeshPrimitive& p : ready->meshes)
        moved.push_back(transformed(p, m));
    gRenderer->moveMeshes(moved);
    const RgbaImage inPlace = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    gRenderer->setMeshes(moved, ready->meshImages);
    const RgbaImage rebuilt = gRenderer->render(s, VolumePlacement::standing(), nullptr);
    EXPECT_NE(inPlace.pixels, still.pixels);
    EXPECT_EQ(inPlace.pixels, rebuilt.pixels);
    gRenderer->setMeshes({});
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
