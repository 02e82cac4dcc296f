// Scene set-up limits that need no device (engine/scene/scene_setup.h).
#include "engine/scene/scene.h"
#include "engine/scene/scene_setup.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <string>
#include <unistd.h>

using namespace vkh;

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

// The meshes' signed distance belongs to the prepared scene: a mesh file
// changed on disk (as the viewer's reload sees it) gives the new distance,
// not one kept for its name and transform. (It was a process-wide cache
// keyed by file and transform.)
TEST(SceneSetup, TheMeshDistanceFollowsTheMeshFileNotItsName) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("vkhair_mesh_distance_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    // A tetrahedron (0,0,0), (k,0,0), (0,k,0), (0,0,k) as .gltf + .bin.
    auto writeTetrahedron = [&](float k) {
        const float pos[12] = {0, 0, 0, k, 0, 0, 0, k, 0, 0, 0, k};
        const float nrm[12] = {-1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1};
        const uint16_t idx[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
        std::ofstream bin(dir / "tet.bin", std::ios::binary);
        bin.write(reinterpret_cast<const char*>(pos), sizeof pos);
        bin.write(reinterpret_cast<const char*>(nrm), sizeof nrm);
        bin.write(reinterpret_cast<const char*>(idx), sizeof idx);
        std::ofstream(dir / "tet.gltf") << R"({"asset": {"version": "2.0"}, "scene": 0,
          "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
          "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
          "buffers": [{"uri": "tet.bin", "byteLength": 120}],
          "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                          {"buffer": 0, "byteOffset": 48, "byteLength": 48},
                          {"buffer": 0, "byteOffset": 96, "byteLength": 24}],
          "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0, 0, 0], "max": [)"
                                        << k << ", " << k << ", " << k << R"(]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5123, "count": 12, "type": "SCALAR"}]})";
    };
    const std::string text = R"({"format": "vkhair-scene",
        "textures": {"t": {"recipe": {"resolution": 8}}}, "attributes": {"texture": "t"},
        "nodes": [{"name": "m", "mesh": {"file": "tet.gltf"}},
                  {"clusters": [{"points": [[2, 2, 2], [2, 3, 2]]}]}]})";
    auto distanceAt = [&](float k) {
        writeTetrahedron(k);
        auto scene = parseScene(text, (dir / "scene.json").string());
        EXPECT_TRUE(scene) << scene.error().message;
        auto ready = prepareScene(*scene, 1);
        EXPECT_TRUE(ready) << ready.error().message;
        EXPECT_TRUE(ready->meshDistance);
        return ready->meshDistance->closest({3, 3, 3}).distance;
    };
    // From (3, 3, 3) to the face x + y + z = k: (9 − k) / √3.
    const double one = distanceAt(1.0f), two = distanceAt(2.0f);
    EXPECT_NEAR(one, 8.0 / std::sqrt(3.0), 1e-5);
    EXPECT_NEAR(two, 7.0 / std::sqrt(3.0), 1e-5);
    std::filesystem::remove_all(dir);
}
