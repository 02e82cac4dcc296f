// engine/motion/keyframes.h: a node's motion between its keys.
#include "engine/motion/keyframes.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

using namespace vkh;

namespace {
NodeMotion turnAndNod(Interpolation i) {
    NodeMotion m;
    m.interpolation = i;
    m.pivot = {0, 0.6, 0};
    m.keys = {{0.0},
              {0.5, {0, 0, 0}, {0, 40, 0}},
              {1.5, {0.01, 0, 0}, {0, -40, 0}},
              {2.0, {0, 0, 0}, {20, 0, 0}}};
    return m;
}
glm::dvec3 at(const glm::dmat4& m, glm::dvec3 p) {
    return glm::dvec3(m * glm::dvec4(p, 1.0));
}
} // namespace

TEST(Keyframes, EachKeyIsMetExactlyAndTheEndsAreHeld) {
    for (Interpolation i : {Interpolation::Linear, Interpolation::Smooth}) {
        const NodeMotion m = turnAndNod(i);
        for (const MotionKey& k : m.keys) {
            const MotionKey p = m.pose(k.time);
            EXPECT_EQ(p.rotate, k.rotate) << k.time;
            EXPECT_EQ(p.translate, k.translate) << k.time;
        }
        EXPECT_EQ(m.pose(-1.0).rotate, m.keys.front().rotate);
        EXPECT_EQ(m.pose(9.0).rotate, m.keys.back().rotate);
    }
    // Linear: half way is the mean.
    EXPECT_NEAR(turnAndNod(Interpolation::Linear).pose(1.0).rotate.y, 0.0, 1e-12);
    EXPECT_NEAR(turnAndNod(Interpolation::Linear).pose(0.25).rotate.y, 20.0, 1e-12);
}

TEST(Keyframes, SmoothHasNoKinkAtAKeyAndLinearDoes) {
    // The slope just before a key and just after it, by finite differences.
    auto slopes = [](const NodeMotion& m, double t) {
        const double h = 1e-6;
        return std::pair{(m.pose(t).rotate.y - m.pose(t - h).rotate.y) / h,
                         (m.pose(t + h).rotate.y - m.pose(t).rotate.y) / h};
    };
    auto [in, out] = slopes(turnAndNod(Interpolation::Smooth), 0.5);
    EXPECT_NEAR(in, out, 1e-3 * std::max(1.0, std::fabs(in)));
    auto [lin, lout] = slopes(turnAndNod(Interpolation::Linear), 0.5);
    EXPECT_GT(std::fabs(lin - lout), 50.0); // 80°/s in, −80°/s out
    // Smooth eases out of the first key: no speed at the start.
    auto [s0, s1] = slopes(turnAndNod(Interpolation::Smooth), 1e-5);
    EXPECT_LT(std::fabs(s0), 0.1);
    (void)s1;
}

TEST(Keyframes, TheNodeTurnsAboutItsPivot) {
    const NodeMotion m = turnAndNod(Interpolation::Linear);
    const glm::dmat4 turned = m.at(0.5); // 40° about y through (0, 0.6, 0)
    EXPECT_NEAR(glm::length(at(turned, m.pivot) - m.pivot), 0.0, 1e-12);
    const glm::dvec3 nose = at(turned, {0, 0.6, 0.1});
    EXPECT_NEAR(nose.x, 0.1 * std::sin(glm::radians(40.0)), 1e-12);
    EXPECT_NEAR(nose.z, 0.1 * std::cos(glm::radians(40.0)), 1e-12);
    // A nod (x) tips the crown forwards (+z).
    const glm::dvec3 crown = at(m.at(2.0), {0, 0.8, 0});
    EXPECT_NEAR(crown.z, 0.2 * std::sin(glm::radians(20.0)), 1e-12);
    // Translation moves the pivot too.
    EXPECT_NEAR(at(m.at(1.5), m.pivot).x, 0.01, 1e-12);
    EXPECT_EQ(m.frameCount(), 49); // 2 s at 24 frames a second, both ends
}
