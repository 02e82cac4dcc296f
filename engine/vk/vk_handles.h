#pragma once
// Move-only owners of Vulkan objects. A handle is destroyed with its device
// when the owner goes; callers make sure the GPU is done with it first (the
// engine waits for every submission it makes, and destroys after a
// vkDeviceWaitIdle).
//
//   DeviceHandle<VkBuffer, vkDestroyBuffer> buf(device, rawBuffer);
//   vkCmdCopyBuffer(cmd, buf.get(), ...);
#include <utility>
#include <vulkan/vulkan.h>

namespace vkh {

template <class T, void (*Destroy)(VkDevice, T, const VkAllocationCallbacks*)> class DeviceHandle {
  public:
    DeviceHandle() = default;
    DeviceHandle(VkDevice device, T handle) : m_device(device), m_handle(handle) {}
    ~DeviceHandle() { reset(); }
    DeviceHandle(const DeviceHandle&) = delete;
    DeviceHandle& operator=(const DeviceHandle&) = delete;
    DeviceHandle(DeviceHandle&& o) noexcept
        : m_device(o.m_device), m_handle(std::exchange(o.m_handle, VK_NULL_HANDLE)) {}
    DeviceHandle& operator=(DeviceHandle&& o) noexcept {
        if (this != &o) {
            reset();
            m_device = o.m_device;
            m_handle = std::exchange(o.m_handle, VK_NULL_HANDLE);
        }
        return *this;
    }
    void reset() {
        if (m_handle != VK_NULL_HANDLE)
            Destroy(m_device, m_handle, nullptr);
        m_handle = VK_NULL_HANDLE;
    }
    T get() const { return m_handle; }
    explicit operator bool() const { return m_handle != VK_NULL_HANDLE; }

  private:
    VkDevice m_device = VK_NULL_HANDLE;
    T m_handle = VK_NULL_HANDLE;
};

using UniqueBuffer = DeviceHandle<VkBuffer, vkDestroyBuffer>;
using UniqueImage = DeviceHandle<VkImage, vkDestroyImage>;
using UniqueImageView = DeviceHandle<VkImageView, vkDestroyImageView>;
using UniqueMemory = DeviceHandle<VkDeviceMemory, vkFreeMemory>;
using UniqueSampler = DeviceHandle<VkSampler, vkDestroySampler>;
using UniqueShaderModule = DeviceHandle<VkShaderModule, vkDestroyShaderModule>;
using UniquePipeline = DeviceHandle<VkPipeline, vkDestroyPipeline>;
using UniquePipelineLayout = DeviceHandle<VkPipelineLayout, vkDestroyPipelineLayout>;
using UniqueDescriptorSetLayout = DeviceHandle<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout>;
using UniqueDescriptorPool = DeviceHandle<VkDescriptorPool, vkDestroyDescriptorPool>;
using UniqueQueryPool = DeviceHandle<VkQueryPool, vkDestroyQueryPool>;
using UniqueCommandPool = DeviceHandle<VkCommandPool, vkDestroyCommandPool>;
using UniqueFence = DeviceHandle<VkFence, vkDestroyFence>;
using UniqueSemaphore = DeviceHandle<VkSemaphore, vkDestroySemaphore>;
using UniqueRenderPass = DeviceHandle<VkRenderPass, vkDestroyRenderPass>;
using UniqueFramebuffer = DeviceHandle<VkFramebuffer, vkDestroyFramebuffer>;
using UniqueSwapchain = DeviceHandle<VkSwapchainKHR, vkDestroySwapchainKHR>;

// The same for objects owned by the instance (a window's surface).
template <class T, void (*Destroy)(VkInstance, T, const VkAllocationCallbacks*)>
class InstanceHandle {
  public:
    InstanceHandle() = default;
    InstanceHandle(VkInstance instance, T handle) : m_instance(instance), m_handle(handle) {}
    ~InstanceHandle() { reset(); }
    InstanceHandle(const InstanceHandle&) = delete;
    InstanceHandle& operator=(const InstanceHandle&) = delete;
    InstanceHandle(InstanceHandle&& o) noexcept
        : m_instance(o.m_instance), m_handle(std::exchange(o.m_handle, VK_NULL_HANDLE)) {}
    InstanceHandle& operator=(InstanceHandle&& o) noexcept {
        if (this != &o) {
            reset();
            m_instance = o.m_instance;
            m_handle = std::exchange(o.m_handle, VK_NULL_HANDLE);
        }
        return *this;
    }
    void reset() {
        if (m_handle != VK_NULL_HANDLE)
            Destroy(m_instance, m_handle, nullptr);
        m_handle = VK_NULL_HANDLE;
    }
    T get() const { return m_handle; }

  private:
    VkInstance m_instance = VK_NULL_HANDLE;
    T m_handle = VK_NULL_HANDLE;
};

using UniqueSurface = InstanceHandle<VkSurfaceKHR, vkDestroySurfaceKHR>;

// And for the instance and the device themselves.
template <class T, void (*Destroy)(T, const VkAllocationCallbacks*)> class RootHandle {
  public:
    RootHandle() = default;
    explicit RootHandle(T handle) : m_handle(handle) {}
    ~RootHandle() {
        if (m_handle != VK_NULL_HANDLE)
            Destroy(m_handle, nullptr);
    }
    RootHandle(const RootHandle&) = delete;
    RootHandle& operator=(const RootHandle&) = delete;
    void reset(T handle) {
        if (m_handle != VK_NULL_HANDLE)
            Destroy(m_handle, nullptr);
        m_handle = handle;
    }
    T get() const { return m_handle; }
    explicit operator bool() const { return m_handle != VK_NULL_HANDLE; }

  private:
    T m_handle = VK_NULL_HANDLE;
};

using UniqueInstance = RootHandle<VkInstance, vkDestroyInstance>;
using UniqueDevice = RootHandle<VkDevice, vkDestroyDevice>;

// The validation messenger, whose destroy function is an extension's.
class UniqueDebugMessenger {
  public:
    UniqueDebugMessenger() = default;
    UniqueDebugMessenger(VkInstance instance, VkDebugUtilsMessengerEXT handle)
        : m_instance(instance), m_handle(handle) {}
    ~UniqueDebugMessenger() {
        if (m_handle == VK_NULL_HANDLE)
            return;
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m_instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy)
            destroy(m_instance, m_handle, nullptr);
    }
    UniqueDebugMessenger(const UniqueDebugMessenger&) = delete;
    UniqueDebugMessenger& operator=(const UniqueDebugMessenger&) = delete;
    UniqueDebugMessenger& operator=(UniqueDebugMessenger&& o) noexcept {
        std::swap(m_instance, o.m_instance);
        std::swap(m_handle, o.m_handle);
        return *this;
    }

  private:
    VkInstance m_instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT m_handle = VK_NULL_HANDLE;
};

} // namespace vkh
