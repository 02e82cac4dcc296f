#include "engine/viewer/swapchain.h"

#include "engine/vk/vk_check.h"

#include <algorithm>

namespace vkh {

namespace {
VkSurfaceFormatKHR surfaceFormat(const Device& dev, VkSurfaceKHR surface) {
    uint32_t n = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(dev.physical(), surface, &n, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(n);
    vkGetPhysicalDeviceSurfaceFormatsKHR(dev.physical(), surface, &n, formats.data());
    VkSurfaceFormatKHR fmt = formats[0];
    for (const auto& f : formats)
        if (f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB)
            fmt = f; // blits into sRGB encode, matching the PNG output
    return fmt;
}
} // namespace

VkFormat Swapchain::chooseFormat(const Device& dev, VkSurfaceKHR surface) {
    return surfaceFormat(dev, surface).format;
}

Swapchain Swapchain::create(const Device& dev, const Window& window, VkRenderPass pass,
                            const Swapchain* old) {
    VkSurfaceCapabilitiesKHR caps;
    VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(dev.physical(), window.surface(), &caps));
    const VkSurfaceFormatKHR fmt = surfaceFormat(dev, window.surface());
    Swapchain sc;
    const VkExtent2D fb = window.framebufferSize();
    sc.m_extent = caps.currentExtent.width != UINT32_MAX
                      ? caps.currentExtent
                      : VkExtent2D{std::max(fb.width, 1u), std::max(fb.height, 1u)};
    VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    ci.surface = window.surface();
    ci.minImageCount = std::max(2u, caps.minImageCount);
    if (caps.maxImageCount)
        ci.minImageCount = std::min(ci.minImageCount, caps.maxImageCount);
    ci.imageFormat = fmt.format;
    ci.imageColorSpace = fmt.colorSpace;
    ci.imageExtent = sc.m_extent;
    ci.imageArrayLayers = 1;
    ci.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.preTransform = caps.currentTransform;
    ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    ci.presentMode = VK_PRESENT_MODE_FIFO_KHR;
    ci.clipped = VK_TRUE;
    ci.oldSwapchain = old ? old->get() : VK_NULL_HANDLE;
    VkDevice d = dev.device();
    VkSwapchainKHR handle = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSwapchainKHR(d, &ci, nullptr, &handle));
    sc.m_handle = UniqueSwapchain(d, handle);
    uint32_t n = 0;
    vkGetSwapchainImagesKHR(d, handle, &n, nullptr);
    sc.m_images.resize(n);
    vkGetSwapchainImagesKHR(d, handle, &n, sc.m_images.data());
    for (VkImage im : sc.m_images) {
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = im;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = fmt.format;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView v = VK_NULL_HANDLE;
        VK_CHECK(vkCreateImageView(d, &vi, nullptr, &v));
        sc.m_views.emplace_back(d, v);
        VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fi.renderPass = pass;
        fi.attachmentCount = 1;
        fi.pAttachments = &v;
        fi.width = sc.m_extent.width;
        fi.height = sc.m_extent.height;
        fi.layers = 1;
        VkFramebuffer f = VK_NULL_HANDLE;
        VK_CHECK(vkCreateFramebuffer(d, &fi, nullptr, &f));
        sc.m_framebuffers.emplace_back(d, f);
    }
    return sc;
}

} // namespace vkh
