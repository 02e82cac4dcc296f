#pragma once
// Invariant checks: a failed check is a bug in vkhair, never bad user input
// (that is a Result, common/result.h). They stay on in release builds and print
// the expression, both values and file:line before aborting.
//
//   VKH_ASSERT(count <= capacity);
//   VKH_ASSERT_EQ(visits.size(), expected);   // prints both sides
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace vkh::detail {
[[noreturn]] inline void assertFailed(const char* expr, const char* file, int line,
                                      const std::string& values) {
    std::fprintf(stderr, "%s:%d: assertion failed: %s%s\n", file, line, expr, values.c_str());
    std::abort();
}
template <class A, class B> std::string describePair(const A& a, const B& b) {
    std::ostringstream s;
    s << " (left = " << a << ", right = " << b << ")";
    return s.str();
}
} // namespace vkh::detail

#define VKH_ASSERT(cond)                                                                           \
    do {                                                                                           \
        if (!(cond))                                                                               \
            ::vkh::detail::assertFailed(#cond, __FILE__, __LINE__, "");                            \
    } while (0)

#define VKH_ASSERT_OP(a, op, b)                                                                    \
    do {                                                                                           \
        const auto& vkhA_ = (a);                                                                   \
        const auto& vkhB_ = (b);                                                                   \
        if (!(vkhA_ op vkhB_))                                                                     \
            ::vkh::detail::assertFailed(#a " " #op " " #b, __FILE__, __LINE__,                     \
                                        ::vkh::detail::describePair(vkhA_, vkhB_));                \
    } while (0)

#define VKH_ASSERT_EQ(a, b) VKH_ASSERT_OP(a, ==, b)
#define VKH_ASSERT_LE(a, b) VKH_ASSERT_OP(a, <=, b)
#define VKH_ASSERT_LT(a, b) VKH_ASSERT_OP(a, <, b)
