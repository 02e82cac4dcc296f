#include "common/json_doc.h"
#include "engine/frame/camera.h"
#include "engine/scene/scene.h"

#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace vkh;
namespace fs = std::filesystem;

namespace {
// A scratch folder with a (fake) mesh and texture file, so paths resolve.
fs::path scratch() {
    static fs::path dir = [] {
        fs::path d = fs::temp_directory_path() / "vkhair_scene_test";
        fs::create_directories(d / "assets");
        std::ofstream(d / "assets" / "head.glb") << "glTF";
        std::ofstream(d / "curly.fzt") << "x";
        return d;
    }();
    return dir;
}
Result<Scene> parse(const std::string& text) {
    return parseScene(text, (scratch() / "s.json").string());
}
std::string errorOf(const std::string& text) {
    auto r = parse(text);
    return r ? std::string("(accepted)") : r.error().message;
}
const char* kGood = R"({
  "format": "vkhair-scene", "version": 1,
  "image": {"width": 320, "height": 240, "background": [0.1, 0.1, 0.1, 1]},
  "camera": {"orbit": {"target": [0, 0.75, 0], "azimuth": 20, "elevation": 10, "distance": 0.8}, "fov": 35},
  "lights": [{"type": "directional", "direction": [0, 1, 1], "color": [1, 1, 1]},
             {"type": "point", "position": [0.5, 1, 0.5], "color": [0.3, 0.3, 0.3]}],
  "textures": {"curly": {"file": "curly.fzt"},
               "wavy": {"recipe": {"resolution": 32, "seeds": [{"preset": "wavy"}]}}},
  "attributes": {"texture": "curly", "hairColor": [0.3, 0.2, 0.1], "tiling": "repeat"},
  "nodes": [
    {"name": "head", "transform": {"translate": [0, 0.1, 0], "rotate": [30, 0, 1, 0]},
     "mesh": {"file": "assets/head.glb"},
     "attributes": {"ks": 0.5},
     "children": [
       {"name": "lock", "transform": {"rotate": [90, 0, 0, 1], "scale": 2},
        "clusters": [{"points": [[0, 0, 0], [1, 0, 0]], "radius": [0.01, 0.005], "twist": 90}],
        "attributes": {"texture": "wavy"}}
     ]}
  ]
})";
} // namespace

TEST(Scene, ParsesHierarchyTransformsAndAttributes) {
    auto s = parse(kGood);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->width, 320u);
    EXPECT_NEAR(s->camera.fovYDegrees, 35.0f, 1e-6f);
    ASSERT_EQ(s->lights.size(), 2u);
    EXPECT_TRUE(s->lights[1].point);
    ASSERT_EQ(s->meshes.size(), 1u);
    EXPECT_TRUE(fs::path(s->meshes[0].file).is_absolute());
    EXPECT_NEAR(s->meshes[0].transform[3].y, 0.1f, 1e-6f);
    ASSERT_EQ(s->clusters.size(), 1u);
    const SceneCluster& c = s->clusters[0];
    // translate(0, 0.1, 0) · rotate 30° about y · rotate 90° about z · scale 2:
    // (1, 0, 0) → (0, 2, 0) → (0, 2.1, 0).
    EXPECT_LT(glm::length(c.shape.trajectory[1] - glm::dvec3(0, 2.1, 0)), 1e-6);
    EXPECT_NEAR(c.shape.rootRadius, 0.02, 1e-9); // scaled with the node
    EXPECT_NEAR(c.shape.twist, 3.14159265 / 2, 1e-6);
    // Inherited colour from the root, ks from "head", texture from "lock".
    EXPECT_NEAR(c.attributes.shading.hairColor.r, 0.3f, 1e-6f);
    EXPECT_NEAR(c.attributes.shading.ks, 0.5f, 1e-6f);
    EXPECT_EQ(c.attributes.texture, "wavy");
    EXPECT_EQ(c.attributes.tiling, HairAttributes::Tiling::kRepeat); // inherited from the root
    EXPECT_EQ(c.attributes.tilesAcross, 1);                          // the default
    // Unset root fade: a placed cluster starts cut, a grown one fades in.
    EXPECT_FALSE(c.attributes.rootFade.has_value());
    EXPECT_EQ(clusterRootFade(c), 0.0);
    SceneCluster grown = c;
    grown.root = glm::dvec3(0.0);
    EXPECT_EQ(clusterRootFade(grown), kGrownRootFade);
    grown.attributes.rootFade = 0.0; // named: as given
    EXPECT_EQ(clusterRootFade(grown), 0.0);
    // Unset tip fade: the default; named, as given.
    EXPECT_FALSE(c.attributes.tipFade.has_value());
    EXPECT_EQ(clusterTipFade(c), kDefaultTipFade);
    grown.attributes.tipFade = 0.0;
    EXPECT_EQ(clusterTipFade(grown), 0.0);
    ASSERT_TRUE(s->textures.at("wavy").recipe.has_value());
    EXPECT_EQ(s->textures.at("wavy").recipe->resolution[0], 32u);
}

TEST(Scene, RoundTrips) {
    auto a = parse(kGood);
    ASSERT_TRUE(a) << a.error().message;
    std::string text = jsonToPrettyString(sceneToJson(*a));
    auto b = parse(text);
    ASSERT_TRUE(b) << b.error().message << "\n" << text;
    EXPECT_EQ(jsonToCompactString(sceneToJson(*a)), jsonToCompactString(sceneToJson(*b)));
    ASSERT_EQ(b->clusters.size(), 1u);
    EXPECT_EQ(b->clusters[0].shape.trajectory, a->clusters[0].shape.trajectory);
    EXPECT_EQ(b->clusters[0].attributes.tiling, HairAttributes::Tiling::kRepeat);
    EXPECT_EQ(b->camera.eye, a->camera.eye);
    ASSERT_EQ(b->meshes.size(), 1u);
    EXPECT_EQ(b->meshes[0].transform, a->meshes[0].transform); // rotation survives
    EXPECT_NE(a->meshes[0].transform[0].z, 0.0f);
    // A tip fade is written only where a scene gives one, and reads back.
    EXPECT_EQ(text.find("tipFade"), std::string::npos);
    Scene faded = *a;
    faded.clusters[0].attributes.tipFade = 0.05;
    auto c = parse(jsonToPrettyString(sceneToJson(faded)));
    ASSERT_TRUE(c) << c.error().message;
    EXPECT_EQ(c->clusters[0].attributes.tipFade, 0.05);
}

TEST(Scene, ClusterProfileAndNormalParseScaleAndRoundTrip) {
    // vkhair fit writes a radius profile and a root normal; a node's scale
    // scales the radii and turns (not stretches) the normal.
    auto a = parse(R"({"format": "vkhair-scene", "textures": {"c": {"file": "curly.fzt"}},
      "nodes": [{"transform": {"scale": 2, "rotate": [90, 0, 0, 1]},
        "clusters": [{"points": [[0, 0, 0], [0, -1, 0]], "profile": [[0, 0.01], [0.5, 0.02], [1, 0.005]],
                      "normal": [1, 0, 0], "attributes": {"texture": "c"}}]}]})");
    ASSERT_TRUE(a) << a.error().message;
    const ClusterShape& s = a->clusters[0].shape;
    ASSERT_EQ(s.radiusProfile.size(), 3u);
    EXPECT_NEAR(s.radiusProfile[1].x, 0.5, 1e-12);
    EXPECT_NEAR(s.radiusProfile[1].y, 0.04, 1e-6);
    EXPECT_NEAR(s.startNormal.y, 1.0, 1e-6); // +x turned 90° about +z
    EXPECT_NEAR(glm::length(s.startNormal), 1.0, 1e-9);
    auto b = parse(jsonToPrettyString(sceneToJson(*a)));
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_EQ(b->clusters[0].shape.radiusProfile, s.radiusProfile);
    EXPECT_NEAR(glm::length(b->clusters[0].shape.startNormal - s.startNormal), 0.0, 1e-6);
    auto bad = [](const std::string& field, const std::string& needle) {
        std::string e =
            errorOf(R"({"format": "vkhair-scene", "textures": {"c": {"file": "curly.fzt"}},
          "nodes": [{"clusters": [{"points": [[0, 0, 0], [0, -1, 0]], )" +
                    field + R"(, "attributes": {"texture": "c"}}]}]})");
        EXPECT_NE(e.find(needle), std::string::npos) << "wanted '" << needle << "', got: " << e;
        EXPECT_NE(e.find("s.json:"), std::string::npos) << e;
    };
    bad(R"("profile": [[0.5, 0.01], [0.2, 0.02]])", "profile[1]': u must ascend within [0, 1]");
    bad(R"("profile": [[0, 0.01], [1, 0]])", "profile[1]': the radius must be > 0");
    bad(R"("profile": [[0, 0.01]])", "expected 2 … 64 [u, radius] pairs");
    bad(R"("profile": [[0, 0.01], [1]])", "profile[1]': expected [u, radius]");
    bad(R"("normal": [0, 0, 0])", "normal': the root normal must not be zero");
}

TEST(Scene, EveryClassOfMalformedSceneNamesFileLineAndField) {
    auto expect = [](const std::string& text, const std::string& needle) {
        std::string e = errorOf(text);
        EXPECT_NE(e.find(needle), std::string::npos) << "wanted '" << needle << "', got: " << e;
        EXPECT_NE(e.find("s.json:"), std::string::npos) << e;
    };
    const std::string head =
        R"({"format": "vkhair-scene", "textures": {"c": {"file": "curly.fzt"}},)";
    expect("{\n  \"format\": \"vkhair-scene\",\n  \"nodes\": [}\n", "s.json:3:");
    expect(R"({"format": "scene"})", "field 'format'");
    expect(R"({"format": "vkhair-scene", "version": 2})", "field 'version'");
    expect(R"({"format": "vkhair-scene", "image": {"width": 0}})", "field 'image.width'");
    expect(R"({"format": "vkhair-scene", "image": {"clusterStrandPixels": -1}})",
           "field 'image.clusterStrandPixels'");
    expect(R"({"format": "vkhair-scene", "camera": {"eye": [0, 0, 1], "target": [0, 0, 1]}})",
           "the eye must differ");
    expect(R"({"format": "vkhair-scene", "camera": {"near": 0.1}})", "give both \"near\"");
    expect(R"({"format": "vkhair-scene", "camera": {"near": 2, "far": 1}})",
           "field 'camera.far': must be beyond");
    expect(R"({"format": "vkhair-scene", "camera": {"near": 0, "far": 1}})", "'camera.near'");
    expect(R"({"format": "vkhair-scene", "lights": [{"type": "spot"}]})", "lights[0].type");
    expect(R"({"format": "vkhair-scene", "textures": {"c": {"file": "missing.fzt"}}})",
           "texture file 'missing.fzt' not found");
    expect(R"({"format": "vkhair-scene", "textures": {"c": {"recipe": {"resolution": 0}}}})",
           "field 'textures.c.recipe.resolution'");
    expect(head + R"("nodes": [{"mesh": {"file": "assets/none.glb"}}]})",
           "field 'nodes[0].mesh.file': mesh file 'assets/none.glb' not found");
    expect(head + R"("nodes": [{"transform": {"rotate": [90, 0, 0, 0]}}]})", "axis cannot be zero");
    expect(head + R"("nodes": [{"transform": {"scale": 0}}]})", "scale cannot be zero");
    expect(
        head +
            R"("nodes": [{"clusters": [{"points": [[0, 0, 0]], "attributes": {"texture": "c"}}]}]})",
        "field 'nodes[0].clusters[0].points': a trajectory needs at least two control points");
    expect(head + R"("nodes": [{"clusters": [{"points": [[0, 0, 0], [1, 0, 0]]}]}]})",
           "no texture for this cluster");
    expect(head + R"("nodes": [{"attributes": {"texture": "nope"}}]})", "no texture named 'nope'");
    expect(head + R"("nodes": [{"attributes": {"tiling": "wrap"}}]})",
           "field 'nodes[0].attributes.tiling': expected \"mirror\", \"repeat\" or \"once\"");
    expect(head + R"("nodes": [{"attributes": {"tilesAcross": 1.5}}]})",
           "field 'nodes[0].attributes.tilesAcross': expected a whole number of tiles");
    expect(head + R"("nodes": [{"attributes": {"tilesAcross": 17}}]})",
           "nodes[0].attributes.tilesAcross");
    expect(head + R"("nodes": [{"attributes": {"rootFade": 0.3}}]})",
           "nodes[0].attributes.rootFade");
    expect(head + R"("nodes": [{"attributes": {"rootFade": -0.01}}]})",
           "nodes[0].attributes.rootFade");
    expect(head + R"("nodes": [{"attributes": {"tipFade": 0.26}}]})",
           "nodes[0].attributes.tipFade");
    expect(head + R"("nodes": [{"attributes": {"tipFade": "none"}}]})",
           "nodes[0].attributes.tipFade");
    expect(
        head +
            R"("nodes": [{"clusters": [{"points": [[0, 0, 0], [1, 0, 0]], "radius": -1, "attributes": {"texture": "c"}}]}]})",
        "radii must be > 0");
    expect(
        head +
            R"("nodes": [{"clusters": [{"points": [[0, 0, 0], [1, 0, 0]], "tension": 3, "attributes": {"texture": "c"}}]}]})",
        "field 'nodes[0].clusters[0].tension'");
    expect(head + R"("nodes": [{"grow": {"count": 3, "attributes": {"texture": "c"}}}]})",
           "missing 'from'");
    // Numbers float geometry cannot hold (fuzz_export: a control point at
    // 1e300 became inf and its spline NaN), in the file and after transforms.
    expect(
        head +
            R"("nodes": [{"clusters": [{"points": [[0, 0, 0], [0, 0, 1e300]], "attributes": {"texture": "c"}}]}]})",
        "field 'nodes[0].clusters[0].points[1]': 1e+300 is beyond the ±1000000");
    expect(head + R"("nodes": [{"transform": {"scale": 1e7}}]})",
           "field 'nodes[0].transform.scale': 10000000 is beyond the ±1000000");
    expect(
        head +
            R"("nodes": [{"transform": {"scale": 1e5}, "children": [{"transform": {"scale": 1e5}, "clusters": [{"points": [[0, 0, 0], [0, 0, 1]], "attributes": {"texture": "c"}}]}]}]})",
        "field 'nodes[0].children[0].clusters[0].points[1]': the node transforms put this point at "
        "(0, 0, 1e+10)");
    expect(head + R"("nodes": [{"grow": []}]})",
           "field 'nodes[0].grow': an empty list grows nothing");
    expect(head + R"("nodes": [{"clusters": []}]})",
           "field 'nodes[0].clusters': an empty list draws nothing");
    expect(head + R"("nodes": [{"children": [{"colour": 1}]}]})",
           "unknown field 'nodes[0].children[0].colour'");
    expect(head + R"("nodes": [{"name": "n", "atributes": {"texture": "c"}}]})",
           "unknown field 'nodes[0].atributes' (did you mean 'attributes'?)");
}

TEST(Camera, ClipPlanesHoldTheBoxAtAnyScale) {
    // A unit box 4 units in front of the eye, then the same ×1000 and ×0.001:
    // the planes hold it with a little to spare, and scale with it.
    for (float k : {1.0f, 1000.0f, 0.001f}) {
        Camera c;
        c.eye = glm::vec3(0, 0, 4) * k;
        c.target = glm::vec3(0.0f);
        const Camera d = c.clippedTo(glm::vec3(-0.5f) * k, glm::vec3(0.5f) * k);
        EXPECT_LT(d.nearPlane, 3.5f * k);
        EXPECT_GT(d.nearPlane, 3.4f * k);
        EXPECT_GT(d.farPlane, 4.5f * k);
        EXPECT_LT(d.farPlane, 4.6f * k);
        EXPECT_EQ(d.eye, c.eye);
    }
    // The eye inside the box: the near plane just off the eye (far / 10⁴).
    Camera in;
    in.eye = {0.1f, 0, 0};
    const Camera d = in.clippedTo(glm::vec3(-1.0f), glm::vec3(1.0f));
    EXPECT_FLOAT_EQ(d.nearPlane, d.farPlane * 1e-4f);
    EXPECT_GT(d.farPlane, 1.1f); // the far face, 1.1 ahead along −x
    // Fixed planes (a scene's "near" and "far") and an empty box keep the camera's.
    Camera fixed;
    fixed.fixedClip = true;
    EXPECT_EQ(fixed.clippedTo(glm::vec3(-1.0f), glm::vec3(1.0f)), fixed);
    EXPECT_EQ(Camera().clippedTo(glm::vec3(1.0f), glm::vec3(-1.0f)), Camera());
}

TEST(Scene, CameraNearAndFarParseAndRoundTrip) {
    auto s =
        parseScene(R"({"format": "vkhair-scene", "camera": {"near": 0.5, "far": 40}})", "s.json");
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_TRUE(s->camera.fixedClip);
    EXPECT_FLOAT_EQ(s->camera.nearPlane, 0.5f);
    EXPECT_FLOAT_EQ(s->camera.farPlane, 40.0f);
    auto again = parseScene(jsonToPrettyString(sceneToJson(*s)), "s.json");
    ASSERT_TRUE(again) << again.error().message;
    EXPECT_EQ(again->camera, s->camera);
    auto free = parseScene(R"({"format": "vkhair-scene"})", "s.json");
    ASSERT_TRUE(free);
    EXPECT_FALSE(free->camera.fixedClip);
}

TEST(Scene, ALightsSpecularParsesRoundTripsAndIsRangeChecked) {
    auto s = parseScene(R"({"format": "vkhair-scene", "lights": [
        {"direction": [0, 1, 0], "color": [1, 1, 1]},
        {"direction": [0, 0, -1], "color": [0.3, 0.3, 0.4], "specular": 0.25}]})",
                        "s.json");
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s->lights.size(), 2u);
    EXPECT_EQ(s->lights[0].specular, 1.0f); // unset: whole highlights
    EXPECT_EQ(s->lights[1].specular, 0.25f);
    const Json::Value j = sceneToJson(*s);
    EXPECT_FALSE(j["lights"][0].isMember("specular")); // the default is not written
    auto again = parseScene(jsonToPrettyString(j), "s.json");
    ASSERT_TRUE(again) << again.error().message;
    EXPECT_EQ(again->lights, s->lights);
    const std::string e = errorOf(
        R"({"format": "vkhair-scene", "lights": [{"direction": [0, 1, 0], "specular": 1.5}]})");
    EXPECT_NE(e.find("s.json:1:"), std::string::npos) << e;
    EXPECT_NE(e.find("field 'lights[0].specular'"), std::string::npos) << e;
}

TEST(Scene, AClusterStrandBoundParsesAndRoundTripsOnlyWhereGiven) {
    auto s = parseScene(R"({"format": "vkhair-scene", "image": {"clusterStrandPixels": 1.5}})",
                        "s.json");
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->clusterStrandPixels, 1.5);
    auto again = parseScene(jsonToPrettyString(sceneToJson(*s)), "s.json");
    ASSERT_TRUE(again) << again.error().message;
    EXPECT_EQ(again->clusterStrandPixels, 1.5);
    // Not given: the renderer's own, and not written back.
    auto plain = parseScene(R"({"format": "vkhair-scene"})", "s.json");
    ASSERT_TRUE(plain);
    EXPECT_LT(plain->clusterStrandPixels, 0.0);
    EXPECT_FALSE(sceneToJson(*plain)["image"].isMember("clusterStrandPixels"));
}
