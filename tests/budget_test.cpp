// The budget arithmetic (common/budget.h) at its limits: one below passes,
// one above is refused, and products past 64 bits are refused, not wrapped.
#include "common/budget.h"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>

using namespace vkh;

TEST(Budget, ProductsPast64BitsAreCaughtNotWrapped) {
    EXPECT_EQ(productOf({}), 1u);
    EXPECT_EQ(productOf({256, 256, 1'000'000, 64}), uint64_t(256) * 256 * 1'000'000 * 64);
    EXPECT_EQ(productOf({uint64_t(1) << 32, (uint64_t(1) << 32) - 1}),
              (uint64_t(1) << 32) * ((uint64_t(1) << 32) - 1));
    // 2^32 · 2^32 wraps to 0 in plain arithmetic.
    EXPECT_EQ(productOf({uint64_t(1) << 32, uint64_t(1) << 32}), std::nullopt);
    EXPECT_EQ(productOf({3, 0x5555555555555556u}), std::nullopt); // wraps to 2
    EXPECT_EQ(productOf({uint64_t(1) << 63, 4, 0}), 0u) << "a zero factor is no work at all";
    EXPECT_EQ(productOf({uint64_t(1) << 63, 4, 1}), std::nullopt) << "overflow mid-way counts";
}

TEST(Budget, TheLimitItselfPassesAndOneMoreIsRefusedWithTheNumbers) {
    EXPECT_TRUE(checkBudget("a.json:3:4", "the drape", {10, 10}, 100, "steps", "lower it"));
    auto over = checkBudget("a.json:3:4", "the drape", {101}, 100, "steps", "lower 'steps'");
    ASSERT_FALSE(over);
    EXPECT_EQ(
        over.error().message,
        "a.json:3:4: the drape asks for 101 = 101 steps, over the limit of 100; lower 'steps'");
    auto wrapped = checkBudget("x", "it", {uint64_t(1) << 32, uint64_t(1) << 32}, 100, "b", "h");
    ASSERT_FALSE(wrapped);
    EXPECT_NE(wrapped.error().message.find("4294967296 × 4294967296 = more than 2^64"),
              std::string::npos)
        << wrapped.error().message;
}
