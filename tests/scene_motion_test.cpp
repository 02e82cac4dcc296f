// A scene's motion (engine/scene/scene_motion.cpp) and its frames
// (engine/scene/scene_animation.h).
#include "common/json_doc.h"
#include "engine/scene/scene.h"
#include "engine/scene/scene_animation.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace vkh;
namespace fs = std::filesystem;

namespace {
fs::path scratch() {
    static fs::path dir = [] {
        fs::path d = fs::temp_directory_path() / "vkhair_scene_motion_test";
        fs::create_directories(d);
        std::ofstream(d / "head.glb") << "glTF";
        return d;
    }();
    return dir;
}
// A head node with `motion` (a JSON object's text), moved by `transform`.
std::string sceneWith(const std::string& motion, const std::string& extra = "") {
    return R"({"format": "vkhair-scene",
  "nodes": [{"name": "head", "transform": {"translate": [0, 1, 0]},
             "mesh": {"file": "head.glb"}, "motion": )" +
           motion + "}" + extra + "]}";
}
Result<Scene> parse(const std::string& text) {
    return parseScene(text, (scratch() / "s.json").string());
}
std::string errorOf(const std::string& text) {
    auto r = parse(text);
    return r ? std::string("(accepted)") : r.error().message;
}
const char* kTurn = R"({"pivot": [0, -0.4, 0], "interpolation": "linear", "fps": 30,
    "wind": [1, 0, 0], "damping": 4, "stiffness": 0.3,
    "keys": [{"time": 0}, {"time": 1, "rotate": [0, 30, 0], "translate": [0.1, 0, 0]}]})";
} // namespace

TEST(SceneMotion, ParsesKeysAndPutsThePivotInTheNodesPlace) {
    auto s = parse(sceneWith(kTurn));
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_TRUE(s->motion);
    const NodeMotion& m = *s->motion;
    EXPECT_EQ(m.node, "head");
    EXPECT_EQ(m.interpolation, Interpolation::Linear);
    EXPECT_EQ(m.fps, 30.0);
    ASSERT_EQ(m.keys.size(), 2u);
    EXPECT_EQ(m.keys[1].rotate, glm::dvec3(0, 30, 0));
    EXPECT_NEAR(m.pivot.y, 0.6, 1e-6); // −0.4 in the node, which stands 1 up
    EXPECT_EQ(m.frameCount(), 31);
    EXPECT_EQ(m.wind, glm::dvec3(1, 0, 0));
    EXPECT_EQ(m.damping, 4.0);
    EXPECT_EQ(m.stiffness, 0.3);
    // Round trip: the same motion back.
    auto b = parse(jsonToPrettyString(sceneToJson(*s)));
    ASSERT_TRUE(b) << b.error().message;
    ASSERT_TRUE(b->motion);
    EXPECT_NEAR(glm::length(b->motion->pivot - m.pivot), 0.0, 1e-6);
    EXPECT_EQ(b->motion->keys[1].translate, m.keys[1].translate);
    EXPECT_EQ(b->motion->interpolation, m.interpolation);
    EXPECT_EQ(b->motion->wind, m.wind);
    EXPECT_EQ(b->motion->stiffness, m.stiffness);
    // Without a motion a scene has none.
    auto still = parse(R"({"format": "vkhair-scene"})");
    ASSERT_TRUE(still);
    EXPECT_FALSE(still->motion);
}

TEST(SceneMotion, BadMotionIsRefusedWithItsPosition) {
    const auto e = [](const std::string& motion) { return errorOf(sceneWith(motion)); };
    auto has = [](const std::string& msg, const std::string& needle) {
        EXPECT_NE(msg.find(needle), std::string::npos) << msg;
        EXPECT_NE(msg.find("s.json:"), std::string::npos) << msg; // file:line:column
    };
    has(e(R"({"keys": [{"time": 1}, {"time": 0.5}]})"), "not after the key before it");
    has(e(R"({"keys": [{"time": 1}, {"time": 1}]})"), "keys go in time order");
    has(e(R"({"keys": []})"), "give the motion's keys");
    has(e(R"({"pivot": [0, 0, 0]})"), "give the motion's keys");
    has(e(R"({"keys": [{"rotate": [0, 1, 0]}]})"), "needs its 'time'");
    has(e(R"({"keys": [{"time": "soon"}]})"), "time");
    has(e(R"({"keys": [{"time": 0, "rotate": [0, "NaN", 0]}]})"), "rotate");
    has(e(R"({"keys": [{"time": 0, "rotate": [0, 1e300, 0]}]})"), "beyond");
    has(e(R"({"keys": [{"time": 0, "spin": [0, 1, 0]}]})"), "spin");
    has(e(R"({"keys": [{"time": 0}], "interpolation": "cubic"})"), "\"linear\" or \"smooth\"");
    has(e(R"({"keys": [{"time": 0}], "fps": 0})"), "fps");
    has(e(R"({"keys": [{"time": -1}]})"), "time");
    has(e(R"({"keys": [{"time": 1e9}]})"), "time");
    has(e(R"({"keys": [{"time": 0}], "node": "head"})"), "node");
    has(e(R"({"keys": [{"time": 0}], "wind": [500, 0, 0]})"), "ten times gravity");
    has(e(R"({"keys": [{"time": 0}], "stiffness": 2})"), "stiffness");
    has(e(R"({"keys": [{"time": 0}], "damping": -1})"), "damping");
    // Only a mesh node moves, and only one.
    has(errorOf(
            R"({"format": "vkhair-scene", "nodes": [{"name": "empty", "motion": {"keys": [{"time": 0}]}}]})"),
        "only a mesh node moves");
    has(errorOf(sceneWith(kTurn, R"(, {"name": "other", "mesh": {"sphere": 0.1}, "motion": )" +
                                     std::string(kTurn) + "}")),
        "'head' already does");
}

namespace {
const PreparedScene& turningHead() {
    static PreparedScene p = [] {
        auto s = loadScene(std::string(VKHAIR_SOURCE_DIR) + "/scenes/fig7_9_turn.json");
        EXPECT_TRUE(s) << s.error().message;
        auto r = prepareScene(*s, 2);
        EXPECT_TRUE(r) << r.error().message;
        r->settings.shadows = false; // light through hair each frame: 0.13 s (the CLI's frames)
        return std::move(*r);
    }();
    return p;
}
} // namespace

TEST(SceneAnimation, FramesCarryTheHeadAndKeepTheHairOnItAndOutOfIt) {
    const PreparedScene& rest = turningHead();
    ASSERT_TRUE(rest.motion);
    auto anim = SceneAnimation::create(rest);
    ASSERT_TRUE(anim) << anim.error().message;
    SceneAnimation& a = **anim;
    EXPECT_EQ(a.frameCount(), 241);  // 10 s at 24 frames a second
    EXPECT_EQ(a.stepsPerFrame(), 3); // 72 steps a second: at least 60
    double least = 1e9, inside = 1e9, stretched = 0.0, rootOff = 0.0, meshOff = 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < a.frameCount(); ++f) {
        const PreparedScene& frame = a.frame(f);
        const glm::dmat4 m = a.motion().at(a.timeOf(f));
        least = std::min(least, a.dynamics().leastClearance());
        // Inside the head, away from its open boundary (the neck and
        // shoulders' cut rim): within 1 cm of it the sign of the distance
        // says nothing of inside (open boundaries count as outside, and the
        // sign flips in mid-air), and a lock's tip hanging at the shoulders'
        // rim measured 1.8 mm "inside" there.
        const glm::dmat4 toHead = glm::inverse(m);
        for (const SceneCluster& c : frame.clusters)
            for (size_t i = 2; i < c.shape.trajectory.size(); ++i) {
                const glm::dvec3 q(toHead * glm::dvec4(c.shape.trajectory[i], 1));
                if (!rest.meshDistance->openBoundaryWithin(q, 0.01))
                    inside = std::min(inside, rest.meshDistance->closest(q).distance);
            }
        stretched = std::max(stretched, a.dynamics().lengthError());
        // Roots ride with the head exactly; so do the mesh's vertices.
        for (size_t c = 0; c < frame.clusters.size(); ++c) {
            const glm::dvec3 want =
                glm::dvec3(m * glm::dvec4(rest.clusters[c].shape.trajectory[0], 1));
            rootOff = std::max(rootOff, glm::length(frame.clusters[c].shape.trajectory[0] - want));
        }
        const glm::dvec3 v(rest.meshes[0].positions[100]);
        meshOff = std::max(meshOff, glm::length(glm::dvec3(frame.meshes[0].positions[100]) -
                                                glm::dvec3(m * glm::dvec4(v, 1))));
        ASSERT_EQ(frame.clusters.size(), rest.clusters.size());
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("fig7_9_turn: %d frames, least clearance %.2f mm (%.2f mm away from the open "
                "boundary), length error at most %.3f%%, %.1f ms a frame (simulation and rings)\n",
                a.frameCount(), 1e3 * least, 1e3 * inside, 100.0 * stretched, ms / a.frameCount());
    EXPECT_GT(inside, -0.001);  // never 1 mm inside the head
    EXPECT_GT(least, -0.003);   // nor 3 mm at its rim
    EXPECT_LT(stretched, 0.01); // inextensible within 1%
    EXPECT_LT(rootOff, 1e-9);
    EXPECT_LT(meshOff, 1e-5); // float vertices
}

TEST(SceneAnimation, AFrameIsTheSameWhateverWasAskedBefore) {
    // A render farm renders pieces of a range: frame 30 must come out the
    // same after frames 0..29, after a restart, and twice.
    const PreparedScene& rest = turningHead();
    auto a = SceneAnimation::create(rest);
    auto b = SceneAnimation::create(rest);
    ASSERT_TRUE(a && b);
    const std::vector<SceneCluster> direct = (*a)->frame(30).clusters;
    for (int f = 0; f <= 40; ++f)
        (*b)->frame(f);
    const std::vector<SceneCluster> again = (*b)->frame(30).clusters; // starts over
    ASSERT_EQ(direct.size(), again.size());
    for (size_t c = 0; c < direct.size(); ++c)
        ASSERT_EQ(direct[c].shape.trajectory, again[c].shape.trajectory) << c;
    // And the hair has moved from the rigidly carried groom (it swings).
    double swing = 0.0;
    const glm::dmat4 m = (*a)->motion().at((*a)->timeOf(30));
    for (size_t c = 0; c < direct.size(); ++c) {
        const glm::dvec3 tip = rest.clusters[c].shape.trajectory.back();
        swing = std::max(swing, glm::length(direct[c].shape.trajectory.back() -
                                            glm::dvec3(m * glm::dvec4(tip, 1))));
    }
    std::printf("tips up to %.1f cm from the rigidly carried groom at frame 30\n", 1e2 * swing);
    EXPECT_GT(swing, 0.01);
}

TEST(SceneAnimation, ShortHairIsCarriedWithTheHead) {
    // fig7_5_turn: a drape and no clusters. Its shells and shadow proxies
    // ride with the head exactly, their texture frames turned with it.
    auto s = loadScene(std::string(VKHAIR_SOURCE_DIR) + "/scenes/fig7_5_turn.json");
    ASSERT_TRUE(s) << s.error().message;
    auto rest = prepareScene(*s, 2);
    ASSERT_TRUE(rest) << rest.error().message;
    rest->settings.shadows = false;
    ASSERT_GT(rest->shellVertices.size(), 1000u);
    ASSERT_TRUE(rest->clusters.empty());
    auto a = SceneAnimation::create(*rest);
    ASSERT_TRUE(a) << a.error().message;
    const int f = 19; // turned 40°
    const PreparedScene& frame = (*a)->frame(f);
    const glm::dmat4 m = (*a)->motion().at((*a)->timeOf(f));
    double off = 0.0, turnOff = 0.0, moved = 0.0;
    for (size_t i = 0; i < rest->shellVertices.size(); i += 7) {
        const glm::dvec3 p(rest->shellVertices[i].world);
        const glm::dvec3 want(m * glm::dvec4(p, 1.0));
        off = std::max(off, glm::length(glm::dvec3(frame.shellVertices[i].world) - want));
        moved = std::max(moved, glm::length(want - p));
        const glm::dvec3 n(rest->shellVertices[i].frameN);
        turnOff = std::max(
            turnOff, glm::length(glm::dvec3(frame.shellVertices[i].frameN) - glm::dmat3(m) * n));
    }
    EXPECT_GT(moved, 0.05); // the head did turn
    EXPECT_LT(off, 1e-5);
    EXPECT_LT(turnOff, 1e-5);
    ASSERT_EQ(frame.shellProxies.size(), rest->shellProxies.size());
    if (!rest->shellProxies.empty()) {
        const glm::dvec3 p = rest->shellProxies[0].cluster.shape.trajectory[0];
        EXPECT_LT(glm::length(frame.shellProxies[0].cluster.shape.trajectory[0] -
                              glm::dvec3(m * glm::dvec4(p, 1.0))),
                  1e-9);
    }
}

TEST(SceneAnimation, AMeshFilesOwnAnimationMovesItsNode) {
    // tests/data/turning_cube.gltf's 'turn' on a node scaled 2× and moved:
    // the motion is the file's, carried into the scene by the node's
    // transform; the frames run over its keys.
    const std::string cube = std::string(VKHAIR_SOURCE_DIR) + "/tests/data/turning_cube.gltf";
    auto sceneWith = [&](const std::string& motion) {
        return R"({"format": "vkhair-scene",
            "textures": {"t": {"recipe": {"resolution": 8, "seeds": [{"preset": "straight"}]}}},
            "attributes": {"texture": "t"},
            "nodes": [{"name": "box", "transform": {"translate": [1, 0, 0], "scale": 2},
            "clusters": [{"points": [[0, 1.6, 0], [0, 1.6, 0.6]], "radius": 0.05}],
            "mesh": {"file": ")" +
               cube + R"("}, "motion": )" + motion + "}]}";
    };
    auto s = parseScene(sceneWith(R"({"animation": "turn"})"), (scratch() / "a.json").string());
    ASSERT_TRUE(s) << s.error().message;
    auto rest = prepareScene(*s, 1);
    ASSERT_TRUE(rest) << rest.error().message;
    ASSERT_TRUE(rest->motion);
    const NodeMotion& m = *rest->motion;
    EXPECT_EQ(m.frameCount(), 25); // 1 s at 24 frames a second
    // The cube's corner (0.5, 1.5, 0.5) in the file is (2, 3, 1) in the
    // scene; at 1 s the file moves it to (0.6, 1.5, −0.5): (2.2, 3, −1).
    const glm::dvec3 corner = glm::dvec3(m.at(1.0) * glm::dvec4(2, 3, 1, 1));
    EXPECT_LT(glm::length(corner - glm::dvec3(2.2, 3, -1)), 1e-5);
    // Between keys the motion is blended: at 0.25 s 22.5° of turn.
    const glm::dvec3 q = glm::dvec3(m.at(0.25) * glm::dvec4(1, 3, 2, 1)); // the axis + 2 z
    EXPECT_NEAR(std::atan2(q.x - 1.0 - 0.05, q.z), std::atan(1.0) / 2.0, 1e-6);
    auto anim = SceneAnimation::create(*rest);
    ASSERT_TRUE(anim) << anim.error().message;
    const PreparedScene& last = (*anim)->frame(24);
    glm::dvec3 lo(1e9);
    for (const glm::vec3& p : last.meshes[0].positions)
        lo = glm::min(lo, glm::dvec3(p));
    EXPECT_NEAR(lo.y, 1.0, 1e-5); // the cube's bottom, 2 × 0.5 under y = 2 × 1
    // An animation the file does not have, and keys with one, are refused.
    auto missing =
        parseScene(sceneWith(R"({"animation": "spin"})"), (scratch() / "b.json").string());
    ASSERT_TRUE(missing);
    auto notThere = prepareScene(*missing, 1);
    ASSERT_FALSE(notThere);
    EXPECT_NE(notThere.error().message.find("no animation 'spin' (it has 'turn', 'hop')"),
              std::string::npos)
        << notThere.error().message;
    auto both = parseScene(sceneWith(R"({"animation": "turn", "keys": [{"time": 0}]})"),
                           (scratch() / "c.json").string());
    ASSERT_FALSE(both);
    EXPECT_NE(both.error().message.find("not both"), std::string::npos);
}

TEST(SceneAnimation, AStillSceneHasNoAnimation) {
    PreparedScene still;
    auto a = SceneAnimation::create(still);
    ASSERT_FALSE(a);
    EXPECT_NE(a.error().message.find("no motion"), std::string::npos);
}
