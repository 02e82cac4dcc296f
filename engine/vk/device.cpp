#include "engine/vk/device.h"

#include "engine/vk/vk_check.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace vkh {

namespace {
constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool hasLayer(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    for (const auto& l : layers)
        if (std::strcmp(l.layerName, name) == 0)
            return true;
    return false;
}

Result<VkInstance> makeInstance(bool validation, const std::vector<std::string>& extra = {}) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "vkhair";
    app.apiVersion = VK_API_VERSION_1_3;
    std::vector<const char*> layers, exts;
    if (validation) {
        if (!hasLayer(kValidationLayer))
            return makeError("the Vulkan validation layer (", kValidationLayer,
                             ") is not installed: apt-get install vulkan-validationlayers");
        layers.push_back(kValidationLayer);
        exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    for (const std::string& e : extra)
        exts.push_back(e.c_str());
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pApplicationInfo = &app;
    ci.enabledLayerCount = uint32_t(layers.size());
    ci.ppEnabledLayerNames = layers.data();
    ci.enabledExtensionCount = uint32_t(exts.size());
    ci.ppEnabledExtensionNames = exts.data();
    VkInstance inst = VK_NULL_HANDLE;
    VkResult r = vkCreateInstance(&ci, nullptr, &inst);
    if (r != VK_SUCCESS)
        return makeError("cannot create a Vulkan 1.3 instance (", vkResultName(r),
                         "): is a Vulkan driver installed? (apt-get install mesa-vulkan-drivers)");
    return inst;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance inst) {
    uint32_t n = 0;
    vkEnumeratePhysicalDevices(inst, &n, nullptr);
    std::vector<VkPhysicalDevice> devs(n);
    vkEnumeratePhysicalDevices(inst, &n, devs.data());
    return devs;
}
} // namespace

VKAPI_ATTR VkBool32 VKAPI_CALL Device::onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                 VkDebugUtilsMessageTypeFlagsEXT,
                                                 const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                 void* user) {
    auto* self = static_cast<Device*>(user);
    self->m_messages.fetch_add(1);
    std::fprintf(stderr, "vulkan validation %s: %s\n",
                 severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error" : "warning",
                 data->pMessage ? data->pMessage : "");
    return VK_FALSE;
}

Result<std::vector<DeviceInfo>> Device::list() {
    auto inst = makeInstance(false);
    if (!inst)
        return inst.error();
    std::vector<DeviceInfo> out;
    uint32_t i = 0;
    for (VkPhysicalDevice pd : physicalDevices(*inst)) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(pd, &p);
        out.push_back({p.deviceName, i++, p.deviceType});
    }
    vkDestroyInstance(*inst, nullptr);
    return out;
}

Result<std::unique_ptr<Device>> Device::create(const DeviceOptions& options) {
    std::unique_ptr<Device> d(new Device());
    for (auto step : {&Device::createInstance, &Device::choosePhysical})
        if (auto ok = (d.get()->*step)(options); !ok)
            return ok.error();
    if (auto ok = d->checkFeatures(); !ok)
        return ok.error();
    if (auto ok = d->createLogical(options); !ok)
        return ok.error();
    return d;
}

Result<void> Device::createInstance(const DeviceOptions& options) {
    auto inst = makeInstance(options.validation, options.instanceExtensions);
    if (!inst)
        return inst.error();
    m_instance.reset(*inst);
    m_validation = options.validation;
    if (options.validation) {
        VkDebugUtilsMessengerCreateInfoEXT mi{
            VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                             VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        mi.pfnUserCallback = &Device::onMessage;
        mi.pUserData = this;
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m_instance.get(), "vkCreateDebugUtilsMessengerEXT"));
        VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
        VK_CHECK(create(m_instance.get(), &mi, nullptr, &messenger));
        m_messenger = UniqueDebugMessenger(m_instance.get(), messenger);
    }

    return {};
}

// The device VKHAIR_DEVICE or options.select names, else the first discrete
// GPU, else the first.
Result<void> Device::choosePhysical(const DeviceOptions& options) {
    auto devs = physicalDevices(m_instance.get());
    if (devs.empty())
        return makeError("no Vulkan device found (apt-get install mesa-vulkan-drivers gives the "
                         "lavapipe CPU driver)");
    std::string select = options.select;
    if (select.empty())
        if (const char* env = std::getenv("VKHAIR_DEVICE"))
            select = env;
    int chosen = -1;
    std::string names;
    for (size_t i = 0; i < devs.size(); ++i) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(devs[i], &p);
        names += (names.empty() ? "" : ", ") + std::to_string(i) + ": " + p.deviceName;
        if (!select.empty()) {
            bool isIndex = std::all_of(select.begin(), select.end(), ::isdigit);
            if ((isIndex && std::to_string(i) == select) ||
                (!isIndex && std::strstr(p.deviceName, select.c_str())))
                if (chosen < 0)
                    chosen = int(i);
        } else if (chosen < 0 && p.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU) {
            chosen = int(i);
        }
    }
    if (chosen < 0 && !select.empty())
        return makeError("no Vulkan device matches '", select, "' (devices: ", names, ")");
    if (chosen < 0)
        chosen = 0;
    m_physical = devs[size_t(chosen)];
    vkGetPhysicalDeviceProperties(m_physical, &m_props);
    vkGetPhysicalDeviceMemoryProperties(m_physical, &m_memProps);
    m_name = m_props.deviceName;
    if (m_props.apiVersion < VK_API_VERSION_1_3)
        return makeError(m_name, " supports Vulkan ", VK_API_VERSION_MAJOR(m_props.apiVersion), ".",
                         VK_API_VERSION_MINOR(m_props.apiVersion), "; vkhair needs 1.3");

    return {};
}

Result<void> Device::checkFeatures() {
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.pNext = &f13;
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    f2.pNext = &f12;
    vkGetPhysicalDeviceFeatures2(m_physical, &f2);
    if (!f2.features.fragmentStoresAndAtomics)
        return makeError(m_name, " lacks fragmentStoresAndAtomics, needed for per-pixel lists");
    if (!f2.features.shaderInt64 || !f12.shaderBufferInt64Atomics)
        return makeError(m_name, " lacks 64-bit integers or 64-bit buffer atomics (list heads "
                                 "hold a depth and an index)");
    if (!f13.dynamicRendering || !f13.synchronization2 || !f13.maintenance4)
        return makeError(m_name, " lacks dynamicRendering, synchronization2 or maintenance4");

    VkPhysicalDeviceVulkan11Properties p11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES};
    VkPhysicalDeviceVulkan12Properties p12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES};
    p11.pNext = &p12;
    VkPhysicalDeviceMaintenance3Properties m3{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
    p12.pNext = &m3;
    VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    p2.pNext = &p11;
    vkGetPhysicalDeviceProperties2(m_physical, &p2);
    m_subgroupFragment = (p11.subgroupSupportedStages & VK_SHADER_STAGE_FRAGMENT_BIT) &&
                         (p11.subgroupSupportedOperations & VK_SUBGROUP_FEATURE_BALLOT_BIT) &&
                         (p11.subgroupSupportedOperations & VK_SUBGROUP_FEATURE_ARITHMETIC_BIT);
    m_lavapipe = p12.driverID == VK_DRIVER_ID_MESA_LLVMPIPE;
    m_maxAllocation = m3.maxMemoryAllocationSize;
    m_pipelineStatistics = f2.features.pipelineStatisticsQuery == VK_TRUE;

    uint32_t nq = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(m_physical, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> qs(nq);
    vkGetPhysicalDeviceQueueFamilyProperties(m_physical, &nq, qs.data());
    int family = -1;
    for (uint32_t i = 0; i < nq; ++i)
        if ((qs[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) &&
            (qs[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) {
            family = int(i);
            break;
        }
    if (family < 0)
        return makeError(m_name, " has no queue that does both graphics and compute");
    m_queueFamily = uint32_t(family);
    if (qs[size_t(family)].timestampValidBits > 0)
        m_timestampNs = m_props.limits.timestampPeriod;

    return {};
}

Result<void> Device::createLogical(const DeviceOptions& options) {
    float prio = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = m_queueFamily;
    qci.queueCount = 1;
    qci.pQueuePriorities = &prio;
    VkPhysicalDeviceVulkan13Features e13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    e13.dynamicRendering = VK_TRUE;
    e13.synchronization2 = VK_TRUE;
    e13.maintenance4 = VK_TRUE; // glslc's vulkan1.3 target emits LocalSizeId
    VkPhysicalDeviceVulkan12Features e12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    e12.pNext = &e13;
    e12.shaderBufferInt64Atomics = VK_TRUE;
    VkPhysicalDeviceFeatures2 e2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    e2.pNext = &e12;
    e2.features.fragmentStoresAndAtomics = VK_TRUE;
    e2.features.shaderInt64 = VK_TRUE;
    e2.features.pipelineStatisticsQuery = m_pipelineStatistics ? VK_TRUE : VK_FALSE;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &e2;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    const char* swapchainExt = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
    if (options.swapchain) {
        dci.enabledExtensionCount = 1;
        dci.ppEnabledExtensionNames = &swapchainExt;
    }
    VkDevice device = VK_NULL_HANDLE;
    VkResult r = vkCreateDevice(m_physical, &dci, nullptr, &device);
    if (r != VK_SUCCESS)
        return makeError("cannot create a device on ", m_name, ": ", vkResultName(r));
    m_device.reset(device);
    vkGetDeviceQueue(device, m_queueFamily, 0, &m_queue);

    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = m_queueFamily;
    VkCommandPool pool = VK_NULL_HANDLE;
    VK_CHECK(vkCreateCommandPool(device, &pci, nullptr, &pool));
    m_pool = UniqueCommandPool(device, pool);
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence = VK_NULL_HANDLE;
    VK_CHECK(vkCreateFence(device, &fci, nullptr, &fence));
    m_fence = UniqueFence(device, fence);
    return {};
}

Device::~Device() {
    // Members go in reverse order once the GPU is done.
    if (m_device)
        vkDeviceWaitIdle(m_device.get());
}

uint32_t Device::memoryType(uint32_t typeBits, VkMemoryPropertyFlags want) const {
    for (uint32_t i = 0; i < m_memProps.memoryTypeCount; ++i)
        if ((typeBits & (1u << i)) && (m_memProps.memoryTypes[i].propertyFlags & want) == want)
            return i;
    std::fprintf(stderr, "vkhair: no memory type with flags 0x%x among 0x%x\n", want, typeBits);
    std::abort();
}

UniqueMemory Device::allocate(VkMemoryRequirements req, VkMemoryPropertyFlags want) const {
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = memoryType(req.memoryTypeBits, want);
    VkDeviceMemory mem = VK_NULL_HANDLE;
    const VkResult r = vkAllocateMemory(m_device.get(), &ai, nullptr, &mem);
    if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY) {
        // Out of memory is the user's to fix, not a bug: say how much and
        // which options need less, and exit 1 instead of aborting. Exiting
        // here (not a Result through every allocation) is safe for the
        // tools: they write outputs only when a frame is done, atomically.
        std::fprintf(stderr,
                     "vkhair: out of %s memory: %s could not allocate %.1f MiB (%s); a smaller "
                     "--size or --antialias, a smaller --node-pool-mib (frames are then split "
                     "into buckets) or a lower --shadow-resolution needs less\n",
                     r == VK_ERROR_OUT_OF_DEVICE_MEMORY ? "device" : "host", name().c_str(),
                     double(req.size) / double(1u << 20), vkResultName(r));
        std::exit(1);
    }
    VK_CHECK(r);
    return UniqueMemory(m_device.get(), mem);
}

VkCommandBuffer Device::beginCommands() {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = m_pool.get();
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VK_CHECK(vkAllocateCommandBuffers(m_device.get(), &ai, &cmd));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    return cmd;
}

void Device::submitAndWait(VkCommandBuffer cmd) {
    VK_CHECK(vkEndCommandBuffer(cmd));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    VkFence fence = m_fence.get();
    VK_CHECK(vkQueueSubmit(m_queue, 1, &si, fence));
    VK_CHECK(vkWaitForFences(m_device.get(), 1, &fence, VK_TRUE, UINT64_MAX));
    VK_CHECK(vkResetFences(m_device.get(), 1, &fence));
    vkFreeCommandBuffers(m_device.get(), m_pool.get(), 1, &cmd);
}

void Device::freeCommands(VkCommandBuffer cmd) {
    vkFreeCommandBuffers(m_device.get(), m_pool.get(), 1, &cmd);
}

void Device::waitIdle() const {
    VK_CHECK(vkDeviceWaitIdle(m_device.get()));
}

} // namespace vkh
