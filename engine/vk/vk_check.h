#pragma once
// Fatal Vulkan failures: VK_CHECK(call) prints the call, file:line and the
// VkResult's name, then aborts. For calls that fail only through a bug or a
// lost device; recoverable conditions (no device, no validation layer) are
// Results (common/result.h).
//
//   VK_CHECK(vkCreateBuffer(dev, &info, nullptr, &buf));
#include <vulkan/vulkan.h>

namespace vkh {
const char* vkResultName(VkResult r);
[[noreturn]] void vkCheckFailed(const char* call, const char* file, int line, VkResult r);
} // namespace vkh

#define VK_CHECK(call)                                                                             \
    do {                                                                                           \
        VkResult vkhResult_ = (call);                                                              \
        if (vkhResult_ != VK_SUCCESS)                                                              \
            ::vkh::vkCheckFailed(#call, __FILE__, __LINE__, vkhResult_);                           \
    } while (0)
