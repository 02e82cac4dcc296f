#include "engine/vk/vk_check.h"

#include <cstdio>
#include <cstdlib>

namespace vkh {

const char* vkResultName(VkResult r) {
    switch (r) {
#define VKH_CASE(x)                                                                                \
    case x:                                                                                        \
        return #x;
        VKH_CASE(VK_SUCCESS)
        VKH_CASE(VK_NOT_READY)
        VKH_CASE(VK_TIMEOUT)
        VKH_CASE(VK_EVENT_SET)
        VKH_CASE(VK_EVENT_RESET)
        VKH_CASE(VK_INCOMPLETE)
        VKH_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        VKH_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        VKH_CASE(VK_ERROR_INITIALIZATION_FAILED)
        VKH_CASE(VK_ERROR_DEVICE_LOST)
        VKH_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        VKH_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        VKH_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        VKH_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        VKH_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        VKH_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        VKH_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        VKH_CASE(VK_ERROR_FRAGMENTED_POOL)
        VKH_CASE(VK_ERROR_UNKNOWN)
        VKH_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
        VKH_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        VKH_CASE(VK_ERROR_FRAGMENTATION)
        VKH_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
        VKH_CASE(VK_PIPELINE_COMPILE_REQUIRED)
        VKH_CASE(VK_ERROR_SURFACE_LOST_KHR)
        VKH_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
        VKH_CASE(VK_SUBOPTIMAL_KHR)
        VKH_CASE(VK_ERROR_OUT_OF_DATE_KHR)
#undef VKH_CASE
    default:
        return "VK_RESULT_UNKNOWN";
    }
}

void vkCheckFailed(const char* call, const char* file, int line, VkResult r) {
    std::fprintf(stderr, "%s:%d: Vulkan call failed with %s (%d): %s\n", file, line,
                 vkResultName(r), int(r), call);
    std::abort();
}

} // namespace vkh
