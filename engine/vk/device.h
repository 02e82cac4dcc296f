#pragma once
// The one Vulkan context of vkhair: instance, optional validation with a
// message counter, device selection, one graphics+compute queue, command
// submission, memory allocation and timestamp support. Serves the headless
// renderer, the tests and the viewer (which asks for a swapchain and the
// window system's instance extensions).
//
//   DeviceOptions o; o.validation = true;           // tests always do this
//   auto dev = Device::create(o);                   // Result<std::unique_ptr<Device>>
//   if (!dev) { print((*dev).error()); }
//   VkCommandBuffer cmd = (*dev)->beginCommands();
//   ...; (*dev)->submitAndWait(cmd);
//   EXPECT_EQ((*dev)->validationMessages(), 0u);
#include "common/result.h"
#include "engine/vk/vk_handles.h"

#include <atomic>
#include <memory>
#include <string>
#include <vector>
#include <vulkan/vulkan.h>

namespace vkh {

struct DeviceOptions {
    bool validation = false;
    // Which device: an index ("1") or part of its name ("llvmpipe"); empty
    // takes VKHAIR_DEVICE from the environment, then the first discrete GPU,
    // then the first device.
    std::string select;
    // For a window: instance extensions the window system needs (from GLFW)
    // and a swapchain on the device. Empty/false: headless.
    std::vector<std::string> instanceExtensions;
    bool swapchain = false;
};

struct DeviceInfo {
    std::string name;
    uint32_t index = 0;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
};

class Device {
  public:
    static Result<std::unique_ptr<Device>> create(const DeviceOptions& options);
    static Result<std::vector<DeviceInfo>> list();
    ~Device();
    Device(const Device&) = delete;
    Device& operator=(const Device&) = delete;

    VkInstance instance() const { return m_instance.get(); }
    VkPhysicalDevice physical() const { return m_physical; }
    VkDevice device() const { return m_device.get(); }
    VkQueue queue() const { return m_queue; }
    uint32_t queueFamily() const { return m_queueFamily; }
    const VkPhysicalDeviceProperties& properties() const { return m_props; }
    const std::string& name() const { return m_name; }
    bool subgroupFragmentBallot() const { return m_subgroupFragment; }
    bool isLavapipe() const { return m_lavapipe; }
    // pipelineStatisticsQuery is enabled (fragment counts without shader atomics).
    bool pipelineStatistics() const { return m_pipelineStatistics; }
    // The largest single allocation the device allows.
    VkDeviceSize maxAllocation() const { return m_maxAllocation; }
    // Nanoseconds per timestamp tick; 0 if the queue has no timestamps.
    double timestampPeriodNs() const { return m_timestampNs; }

    // Validation messages (warnings and errors) seen so far; each is also
    // printed to stderr.
    uint32_t validationMessages() const { return m_messages.load(); }
    bool validationEnabled() const { return m_validation; }

    uint32_t memoryType(uint32_t typeBits, VkMemoryPropertyFlags want) const;
    UniqueMemory allocate(VkMemoryRequirements req, VkMemoryPropertyFlags want) const;

    VkCommandBuffer beginCommands();
    void submitAndWait(VkCommandBuffer cmd);
    // Frees a command buffer the caller submitted itself and waited for.
    void freeCommands(VkCommandBuffer cmd);
    void waitIdle() const;

  private:
    Device() = default;
    // The steps of create().
    Result<void> createInstance(const DeviceOptions& options);
    Result<void> choosePhysical(const DeviceOptions& options);
    Result<void> checkFeatures();
    Result<void> createLogical(const DeviceOptions& options);
    static VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                    VkDebugUtilsMessageTypeFlagsEXT,
                                                    const VkDebugUtilsMessengerCallbackDataEXT*,
                                                    void*);
    // Declared in creation order: destroyed in reverse, the device's objects
    // before the device, the device before the instance.
    UniqueInstance m_instance;
    UniqueDebugMessenger m_messenger;
    VkPhysicalDevice m_physical = VK_NULL_HANDLE;
    UniqueDevice m_device;
    VkQueue m_queue = VK_NULL_HANDLE;
    uint32_t m_queueFamily = 0;
    VkPhysicalDeviceProperties m_props{};
    VkPhysicalDeviceMemoryProperties m_memProps{};
    std::string m_name;
    bool m_subgroupFragment = false;
    bool m_lavapipe = false;
    bool m_pipelineStatistics = false;
    bool m_validation = false;
    double m_timestampNs = 0.0;
    VkDeviceSize m_maxAllocation = 0;
    std::atomic<uint32_t> m_messages{0};
    UniqueCommandPool m_pool;
    UniqueFence m_fence;
};

} // namespace vkh
