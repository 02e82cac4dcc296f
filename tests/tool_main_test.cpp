// A tool's top level (common/tool_main.h): what its work throws becomes a
// message and exit 1, never an abort.
#include "common/tool_main.h"

#include <gtest/gtest.h>
#include <new>
#include <stdexcept>
#include <vector>

using namespace vkh;

TEST(ToolMain, ThrownOutOfMemoryIsReportedAndExitsOne) {
    EXPECT_EQ(runTool("t", "ask less", [] { return 0; }), 0);
    EXPECT_EQ(runTool("t", "ask less", [] { return 2; }), 2);
    testing::internal::CaptureStderr();
    EXPECT_EQ(runTool("t sub", "lower --size", []() -> int { throw std::bad_alloc(); }), 1);
    EXPECT_EQ(testing::internal::GetCapturedStderr(),
              "t sub: out of host memory: the input asks for more than this machine can "
              "allocate; lower --size\n");
    testing::internal::CaptureStderr();
    EXPECT_EQ(runTool("t", "ask less",
                      []() -> int {
                          std::vector<double> v;
                          v.resize(v.max_size() + 1); // std::length_error
                          return 0;
                      }),
              1);
    EXPECT_NE(testing::internal::GetCapturedStderr().find("a size no buffer can hold"),
              std::string::npos);
    testing::internal::CaptureStderr();
    EXPECT_EQ(runTool("t", "x", []() -> int { throw std::runtime_error("boom"); }), 1);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "t: failed: boom\n");
}
