#include "texelgen/baker.h"
#include "texelgen/fzt_file.h"

#include <atomic>
#include <gtest/gtest.h>
#include <thread>

using namespace vkh;
using namespace vkh::texelgen;

TEST(Bake, SameRecipeSameBytesAtAnyThreadCount) {
    BakeRecipe r = *presetRecipe("curly");
    r.resolution = {32, 32, 48};
    std::vector<uint8_t> first;
    for (int threads : {1, 2, 5}) {
        BakeOptions o;
        o.threads = threads;
        auto bytes = serializeFzt(bakeRecipe(r, o).texture);
        if (first.empty())
            first = bytes;
        EXPECT_EQ(bytes, first) << threads << " threads";
    }
    r.seed = 2;
    BakeOptions o;
    EXPECT_NE(serializeFzt(bakeRecipe(r, o).texture), first);
}

TEST(Bake, DensityAccountsForEveryVisit) {
    BakeRecipe r = *presetRecipe("wavy");
    r.resolution = {40, 40, 40};
    BakeOptions o;
    auto res = bakeRecipe(r, o);
    EXPECT_GT(res.stats.strands, 500u);
    EXPECT_NEAR(res.stats.depositedDensity, double(res.stats.visits) * r.opacity,
                1e-6 * res.stats.depositedDensity);
    EXPECT_NEAR(res.stats.totalDensityExact, res.stats.depositedDensity,
                1e-5 * res.stats.depositedDensity);
    // Each strand rises through the full height: at least nz visits.
    EXPECT_GE(res.stats.visits, res.stats.strands * 40);
}

TEST(Bake, ReportsItsFractionDoneWithoutChangingTheBytes) {
    BakeRecipe r = *presetRecipe("wavy");
    r.resolution = {24, 24, 32};
    BakeOptions plain;
    plain.threads = 2;
    auto expected = serializeFzt(bakeRecipe(r, plain).texture);
    // Watched from another thread, as the viewer's panel does: never
    // decreasing, ending at exactly 1.
    std::atomic<float> fraction{0.0f};
    std::atomic<bool> done{false}, monotonic{true};
    std::thread watcher([&] {
        float last = 0.0f;
        while (!done.load()) {
            float f = fraction.load();
            if (f < last || f < 0.0f || f > 1.0f)
                monotonic = false;
            last = f;
        }
    });
    BakeOptions watched = plain;
    watched.threads = 1; // one worker, so stores arrive in order
    watched.fraction = &fraction;
    auto bytes = serializeFzt(bakeRecipe(r, watched).texture);
    done = true;
    watcher.join();
    EXPECT_EQ(bytes, expected);
    EXPECT_TRUE(monotonic.load());
    EXPECT_EQ(fraction.load(), 1.0f);
}
