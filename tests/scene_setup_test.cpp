// Scene set-up limits that need no device (engine/scene/scene_setup.h).
#include "engine/scene/scene.h"
#include "engine/scene/scene_setup.h"

#include <gtest/gtest.h>
#include <string>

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
