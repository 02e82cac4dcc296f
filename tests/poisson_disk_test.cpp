#include "common/rng.h"
#include "texelgen/poisson_disk.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace vkh;
using namespace vkh::texelgen;

namespace {
double minPairDistance(const std::vector<glm::dvec2>& p) {
    double best = 1e9;
    for (size_t i = 0; i < p.size(); ++i)
        for (size_t j = i + 1; j < p.size(); ++j) {
            glm::dvec2 d = p[i] - p[j];
            best = std::min(best, std::sqrt(d.x * d.x + d.y * d.y));
        }
    return best;
}
} // namespace

TEST(PoissonDisk, MinimumDistanceHoldsInBothModes) {
    for (PoissonMode mode : {PoissonMode::kDarts, PoissonMode::kMaximal})
        for (double d : {0.02, 0.05, 0.07})
            for (uint64_t seed : {1u, 2u, 3u}) {
                auto pts = poissonDisk({d, mode, 1330}, seed);
                ASSERT_GT(pts.size(), 10u);
                EXPECT_GE(minPairDistance(pts), d);
                for (auto p : pts) {
                    EXPECT_GE(p.x, 0.0);
                    EXPECT_LT(p.x, 1.0);
                    EXPECT_GE(p.y, 0.0);
                    EXPECT_LT(p.y, 1.0);
                }
            }
}

TEST(PoissonDisk, DartBudgetReproducesFigure35Counts) {
    // Fig. 3.5: 707 roots at d = 0.02 and 132 at d = 0.07. The fixed budget of
    // 1330 darts lands on both within a few percent, over several seeds.
    double sum02 = 0, sum07 = 0;
    for (uint64_t seed = 1; seed <= 8; ++seed) {
        sum02 += double(poissonDisk({0.02, PoissonMode::kDarts, 1330}, seed).size());
        sum07 += double(poissonDisk({0.07, PoissonMode::kDarts, 1330}, seed).size());
    }
    EXPECT_NEAR(sum02 / 8, 707, 707 * 0.05);
    EXPECT_NEAR(sum07 / 8, 132, 132 * 0.08);
}

TEST(PoissonDisk, MaximalModeLeavesNoRoomForAnotherRoot) {
    const double d = 0.04;
    auto pts = poissonDisk({d, PoissonMode::kMaximal, 0}, 5);
    // Probe points: almost none may lie farther than d from every sample.
    Pcg32 rng(99, 9);
    int free = 0;
    const int probes = 20000;
    for (int i = 0; i < probes; ++i) {
        glm::dvec2 q{rng.uniform(), rng.uniform()};
        bool covered = false;
        for (auto p : pts) {
            glm::dvec2 e = p - q;
            if (e.x * e.x + e.y * e.y < d * d) {
                covered = true;
                break;
            }
        }
        free += !covered;
    }
    EXPECT_LT(double(free) / probes, 0.002);
    // And it is denser than the thesis's budgeted dart throwing.
    EXPECT_GT(pts.size(), poissonDisk({d, PoissonMode::kDarts, 1330}, 5).size());
}

TEST(PoissonDisk, SameSeedSameRoots) {
    auto a = poissonDisk({0.03, PoissonMode::kMaximal, 0}, 42);
    auto b = poissonDisk({0.03, PoissonMode::kMaximal, 0}, 42);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i)
        EXPECT_EQ(a[i], b[i]);
    EXPECT_NE(poissonDisk({0.03, PoissonMode::kDarts, 1330}, 43)[0], a[0]);
}
