// A glTF file's own animation (engine/geometry/gltf_mesh.h): the motion of
// its root-most animated node from its rest pose, against the motion worked
// out by hand for tests/data/turning_cube.gltf (tests/data/make_turning_cube.py).
#include "engine/geometry/gltf_mesh.h"

#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <sstream>

using namespace vkh;
namespace fs = std::filesystem;

namespace {
const std::string kCube = std::string(VKHAIR_SOURCE_DIR) + "/tests/data/turning_cube.gltf";
glm::dvec3 apply(const glm::dmat4& m, glm::dvec3 p) {
    return glm::dvec3(m * glm::dvec4(p, 1.0));
}
// The cube file with `from` replaced by `to` (a broken variant), written to
// a scratch file.
std::string variant(const std::string& from, const std::string& to) {
    std::ifstream in(kCube);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos)
        text.replace(at, from.size(), to);
    const fs::path p = fs::temp_directory_path() / "vkhair_gltf_animation_variant.gltf";
    std::ofstream(p) << text;
    return p.string();
}
} // namespace

TEST(GltfAnimation, TheRootMostAnimatedNodesMotionFromItsRestPose) {
    auto m = loadGltf(kCube);
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_EQ(m->animations.size(), 2u);
    const MeshAnimation& turn = m->animations[0];
    EXPECT_EQ(turn.name, "turn");
    // The keys of both channels: rotation at 0, 0.5, 1 s, translation at 0, 1.
    EXPECT_EQ(turn.times, (std::vector<double>{0.0, 0.5, 1.0}));
    // At rest, no motion; at 1 s the head node (under 'body' at y = 1) has
    // turned 90° about its own y and moved 0.1 along x: the corner at
    // (0.5, 1.5, 0.5) in the world goes to (0.6, 1.5, −0.5).
    EXPECT_LT(glm::length(apply(turn.motionAt(0.0), {0.5, 1.5, 0.5}) - glm::dvec3(0.5, 1.5, 0.5)),
              1e-6);
    EXPECT_LT(glm::length(apply(turn.motionAt(1.0), {0.5, 1.5, 0.5}) - glm::dvec3(0.6, 1.5, -0.5)),
              1e-6);
    // Half way: 45°, and half the translation (the linear sampler).
    const double c = std::sqrt(0.5);
    EXPECT_LT(
        glm::length(apply(turn.motionAt(0.5), {0.0, 1.0, 1.0}) - glm::dvec3(0.05 + c, 1.0, c)),
        1e-6);
    // Between keys, spherical: 22.5° at 0.25 s (a point 1 from the node's
    // origin stays 1 from it), and held past the last key.
    const glm::dvec3 q = apply(turn.motionAt(0.25), {0.0, 1.0, 1.0});
    EXPECT_NEAR(std::atan2(q.x - 0.025, q.z), std::atan(1.0) / 2.0, 1e-6); // float keys
    EXPECT_NEAR(glm::length(glm::dvec3(q.x - 0.025, 0, q.z)), 1.0, 1e-6);
    EXPECT_LT(glm::length(apply(turn.motionAt(5.0), {0.5, 1.5, 0.5}) - glm::dvec3(0.6, 1.5, -0.5)),
              1e-6);
    // STEP keys hold until the next: 'hop' is 0.2 up from 0.5 s on.
    const MeshAnimation& hop = m->animations[1];
    EXPECT_EQ(hop.name, "hop");
    EXPECT_LT(glm::length(apply(hop.motionAt(0.49), {0, 1, 0}) - glm::dvec3(0, 1, 0)), 1e-6);
    EXPECT_LT(glm::length(apply(hop.motionAt(0.5), {0, 1, 0}) - glm::dvec3(0, 1.2, 0)), 1e-6);
    // The primitives are at rest: the cube's top at y = 1.5.
    EXPECT_NEAR(m->boundsMax().y, 1.5f, 1e-6f);
}

TEST(GltfAnimation, BrokenAnimationsAreRefusedWithTheirName) {
    auto bad = [](const std::string& from, const std::string& to, const std::string& needle) {
        auto m = loadGltf(variant(from, to));
        ASSERT_FALSE(m) << from;
        EXPECT_NE(m.error().message.find(needle), std::string::npos) << m.error().message;
        EXPECT_NE(m.error().message.find("'turn'"), std::string::npos) << m.error().message;
    };
    bad(R"("interpolation": "LINEAR")", R"("interpolation": "CUBICSPLINE")", "CUBICSPLINE");
    bad(R"("output": 4)", R"("output": 40)", "does not exist");
    bad(R"("output": 4)", R"("output": 6)", "wrong type");
    bad(R"("sampler": 1,)", R"("sampler": 7,)", "sampler 7");
}
