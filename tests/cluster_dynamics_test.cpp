// Clusters as guide curves that move (engine/motion/cluster_dynamics.h):
// against a sphere head turned and nodded, checked against what the model
// promises — inextensible, out of the head, the groomed shape at rest,
// bounded, the same bits twice.
#include "engine/motion/cluster_dynamics.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

using namespace vkh;

namespace {

constexpr double kHead = 0.1; // the sphere head's radius, m

// 24 clusters rooted round the top of the head, lying over it 5 mm off the
// surface down to its equator and below, then hanging 10 cm.
std::vector<SceneCluster> groom() {
    std::vector<SceneCluster> out;
    for (int k = 0; k < 24; ++k) {
        const double phi = 2.0 * M_PI * k / 24.0;
        SceneCluster c;
        for (int i = 0; i < 10; ++i) { // polar angle 30° … 120° at 1.05 R
            const double th = glm::radians(30.0 + 10.0 * i);
            c.shape.trajectory.push_back(1.05 * kHead *
                                         glm::dvec3(std::sin(th) * std::cos(phi), std::cos(th),
                                                    std::sin(th) * std::sin(phi)));
        }
        const glm::dvec3 last = c.shape.trajectory.back();
        for (int i = 1; i <= 4; ++i)
            c.shape.trajectory.push_back(last + glm::dvec3(0.0, -0.025 * i, 0.0));
        c.shape.rootRadius = 0.01;
        c.shape.tipRadius = 0.006;
        out.push_back(std::move(c));
    }
    return out;
}

// A 10 s turn and nod: the head turns 60° about y and back, nodding 20°
// about x twice, smoothly (zero velocity at the ends).
glm::dmat4 headAt(double t) {
    const double s = 0.5 - 0.5 * std::cos(2.0 * M_PI * std::min(t, 10.0) / 10.0);
    const double nod = std::sin(4.0 * M_PI * std::min(t, 10.0) / 10.0);
    glm::dmat4 m = glm::rotate(glm::dmat4(1.0), glm::radians(60.0 * s), glm::dvec3(0, 1, 0));
    return glm::rotate(m, glm::radians(20.0 * nod), glm::dvec3(1, 0, 0));
}

} // namespace

TEST(ClusterDynamics, ATurnAndNodKeepsTheHairInextensibleAndOutOfTheHead) {
    const std::vector<SceneCluster> hair = groom();
    const SphereObstacle head({0, 0, 0}, kHead);
    ClusterDynamics sim(hair, &head);
    double worstLength = 0.0, leastClear = 1e9, tipLag = 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    const int steps = int(std::lround(12.0 / sim.settings().step));
    for (int n = 1; n <= steps; ++n) {
        const double t = n * sim.settings().step;
        sim.step(headAt(t));
        worstLength = std::max(worstLength, sim.lengthError());
        leastClear = std::min(leastClear, sim.leastClearance());
        // How far the tips are from where the head carries their rest
        // position: the hair swings, it is not glued on.
        if (t > 2.0 && t < 8.0)
            for (size_t c = 0; c < hair.size(); ++c) {
                const glm::dvec3 rigid =
                    glm::dvec3(headAt(t) * glm::dvec4(hair[c].shape.trajectory.back(), 1.0));
                tipLag = std::max(tipLag, glm::length(sim.positions()[c].back() - rigid));
            }
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        steps;
    std::printf("turn and nod: length error at most %.4f%%, least clearance %.2f mm, tips up to "
                "%.1f cm from the rigidly carried groom, %.3f ms a step (%zu clusters)\n",
                100.0 * worstLength, 1e3 * leastClear, 1e2 * tipLag, ms, hair.size());
    EXPECT_LT(worstLength, 0.01);    // inextensible: ≤ 1%
    EXPECT_GT(leastClear, -0.001);   // never more than 1 mm inside the head
    EXPECT_GT(tipLag, 0.01);         // it moves on its own
    EXPECT_LT(sim.topSpeed(), 0.05); // two seconds after the head stopped, it has settled
}

TEST(ClusterDynamics, WithoutForcesOrMotionTheGroomStaysAsItIs) {
    const std::vector<SceneCluster> hair = groom();
    const SphereObstacle head({0, 0, 0}, kHead);
    DynamicsSettings s;
    s.gravity = glm::dvec3(0.0);
    ClusterDynamics sim(hair, &head, s);
    for (int n = 0; n < 120; ++n)
        sim.step(glm::dmat4(1.0));
    double moved = 0.0;
    for (size_t c = 0; c < hair.size(); ++c)
        for (size_t i = 0; i < hair[c].shape.trajectory.size(); ++i)
            moved =
                std::max(moved, glm::length(sim.positions()[c][i] - hair[c].shape.trajectory[i]));
    EXPECT_LT(moved, 1e-12);
}

TEST(ClusterDynamics, TheSameInputsGiveTheSameBitsAndALargeStepStaysBounded) {
    const std::vector<SceneCluster> hair = groom();
    const SphereObstacle head({0, 0, 0}, kHead);
    auto run = [&](double step, int steps) {
        DynamicsSettings s;
        s.step = step;
        s.wind = {3.0, 0.0, 0.0};
        ClusterDynamics sim(hair, &head, s);
        double top = 0.0;
        for (int n = 1; n <= steps; ++n) {
            sim.step(headAt(n * step));
            top = std::max(top, sim.topSpeed());
        }
        return std::make_pair(sim.positions(), top);
    };
    const auto a = run(1.0 / 60.0, 300), b = run(1.0 / 60.0, 300);
    EXPECT_TRUE(a.first == b.first); // bit for bit
    // A tenth of a second a step (six times the default), for 12 s: no
    // explosion — every point finite, never faster than a falling 1 m.
    const auto big = run(0.1, 120);
    bool finite = true;
    for (const auto& chain : big.first)
        for (const glm::dvec3& p : chain)
            finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    std::printf("top speed: %.2f m/s at 1/60 s a step, %.2f m/s at 0.1 s\n", a.second, big.second);
    EXPECT_TRUE(finite);
    EXPECT_LT(big.second, 4.5);
}

TEST(ClusterDynamics, HairWithoutItsShapeFallsOntoTheHeadNotIntoIt) {
    // No pull of the groomed shape: gravity drags every cluster down over
    // the sphere. With the head as obstacle no point goes more than 1 mm
    // into it; without one (the same run), the hair falls through.
    const std::vector<SceneCluster> hair = groom();
    const SphereObstacle head({0, 0, 0}, kHead);
    DynamicsSettings s;
    s.stiffness = 0.0;
    double stretched = 0.0;
    auto deepest = [&](const Obstacle* obstacle) {
        ClusterDynamics sim(hair, obstacle, s);
        double least = 1e9;
        for (int n = 1; n <= 240; ++n) {
            sim.step(headAt(n * s.step));
            if (obstacle)
                stretched = std::max(stretched, sim.lengthError());
            for (const auto& chain : sim.positions())
                for (const glm::dvec3& p : chain)
                    least = std::min(least, glm::length(p) - kHead);
        }
        return least;
    };
    const double with = deepest(&head), without = deepest(nullptr);
    std::printf("shapeless hair: least distance to the head %.2f mm with it as obstacle, %.1f mm "
                "without\n",
                1e3 * with, 1e3 * without);
    std::printf("length error against the head at most %.3f%%\n", 100.0 * stretched);
    EXPECT_GT(with, -0.001);
    EXPECT_LT(without, -0.02);
    EXPECT_LT(stretched, 0.01); // pushed out of the head, still inextensible within 1%
}

namespace {
// A chain pinned at its root and the point below it (the root's direction),
// hanging from there: `free` points `link` apart, laid out from the pinned
// point along `dir`.
std::vector<SceneCluster> chain(int free, double link, glm::dvec3 dir) {
    SceneCluster c;
    c.shape.trajectory = {{0, 0.01, 0}, {0, 0, 0}};
    for (int i = 1; i <= free; ++i)
        c.shape.trajectory.push_back(double(i) * link * glm::normalize(dir));
    return {c};
}
} // namespace

TEST(ClusterDynamics, APendulumSwingsAtItsAnalyticPeriod) {
    // One free point on an inextensible link of L = 0.1 m from the pinned
    // point, no shape pull, no damping, let go 5° from the vertical: a
    // simple pendulum, T = 2π √(L/g) (0.6343 s) at small amplitude (5°
    // lengthens it by 0.05%).
    const double L = 0.1;
    const auto hair = chain(1, L, {std::sin(glm::radians(5.0)), -std::cos(glm::radians(5.0)), 0});
    DynamicsSettings s;
    s.stiffness = 0.0, s.damping = 0.0, s.step = 1.0 / 600.0;
    ClusterDynamics sim(hair, nullptr, s);
    std::vector<double> crossings; // times x passes 0 going the same way
    double lastX = sim.positions()[0][2].x;
    for (int n = 1; n <= 600 * 4; ++n) {
        sim.step(glm::dmat4(1.0));
        const double x = sim.positions()[0][2].x;
        if (lastX > 0.0 && x <= 0.0) // interpolated crossing time
            crossings.push_back(s.step * (n - 1 + lastX / (lastX - x)));
        lastX = x;
    }
    ASSERT_GE(crossings.size(), 5u);
    const double period = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
    const double want = 2.0 * M_PI * std::sqrt(L / 9.81);
    std::printf("pendulum: period %.4f s, analytic %.4f s (%.2f%%), length error %.2e\n", period,
                want, 100.0 * (period / want - 1.0), sim.lengthError());
    EXPECT_NEAR(period, want, 0.01 * want);
    EXPECT_LT(sim.lengthError(), 1e-9);
}

TEST(ClusterDynamics, AHangingChainSettlesStraightDownAtItsRestLength) {
    // Eight links laid out sideways, no shape pull, damped: the chain falls
    // and comes to rest hanging straight down from the pinned point, each
    // link its rest length.
    const double link = 0.02;
    const auto hair = chain(8, link, {1, 0, 0});
    DynamicsSettings s;
    s.stiffness = 0.0, s.damping = 3.0;
    ClusterDynamics sim(hair, nullptr, s);
    for (int n = 1; n <= 60 * 20; ++n)
        sim.step(glm::dmat4(1.0));
    const auto& p = sim.positions()[0];
    double off = 0.0;
    for (size_t i = 2; i < p.size(); ++i)
        off = std::max(off, glm::length(p[i] - glm::dvec3(0, -link * double(i - 1), 0)));
    std::printf("hanging chain: %.3f mm from straight down, %.2e length error, %.2e m/s\n",
                1e3 * off, sim.lengthError(), sim.topSpeed());
    EXPECT_LT(off, 0.001);
    EXPECT_LT(sim.lengthError(), 1e-9);
    EXPECT_LT(sim.topSpeed(), 1e-3);
}

TEST(ClusterDynamics, AChainDroppedOnASphereNeverEntersIt) {
    // Pinned 5 cm above a sphere's top and laid out sideways, the chain
    // falls across the sphere and drapes over it: no point is ever inside.
    const SphereObstacle ball({0, -0.15, 0}, 0.1);
    auto hair = chain(12, 0.02, {1, 0, 0.3});
    DynamicsSettings s;
    s.stiffness = 0.0;
    ClusterDynamics sim(hair, &ball, s);
    double least = 1e9;
    for (int n = 1; n <= 60 * 6; ++n) {
        sim.step(glm::dmat4(1.0));
        for (size_t i = 2; i < sim.positions()[0].size(); ++i)
            least =
                std::min(least, glm::length(sim.positions()[0][i] - glm::dvec3(0, -0.15, 0)) - 0.1);
    }
    std::printf("chain on a sphere: least distance %.2f mm (gap %.1f mm)\n", 1e3 * least,
                1e3 * s.gap);
    EXPECT_GT(least, 0.0);
    // It rests on the sphere, not beside it: the lowest point lies on it.
    double lowest = 1e9;
    for (const glm::dvec3& q : sim.positions()[0])
        lowest = std::min(lowest, q.y);
    EXPECT_LT(lowest, -0.1);
}
