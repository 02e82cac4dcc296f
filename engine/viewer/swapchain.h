#pragma once
// The window's swapchain (FIFO, an sRGB format where there is one, so blits
// encode as the PNG output does) with one framebuffer per image for the
// panel's render pass. Recreated whole between frames, never with an image
// acquired.
//
//   Swapchain sc = Swapchain::create(device, window, uiPass, nullptr);
//   sc = Swapchain::create(device, window, uiPass, &sc);   // on resize
#include "engine/viewer/window.h"
#include "engine/vk/vk_handles.h"

#include <vector>

namespace vkh {

class Swapchain {
  public:
    // The surface's format the swapchain will use (for the render pass).
    static VkFormat chooseFormat(const Device& dev, VkSurfaceKHR surface);
    // `old` (may be null) is retired into the new one.
    static Swapchain create(const Device& dev, const Window& window, VkRenderPass pass,
                            const Swapchain* old);
    Swapchain() = default;
    Swapchain(Swapchain&&) = default;
    // Framebuffers and views go before the swapchain whose images they show.
    Swapchain& operator=(Swapchain&& o) noexcept {
        m_framebuffers.clear();
        m_views.clear();
        m_handle = std::move(o.m_handle);
        m_extent = o.m_extent;
        m_images = std::move(o.m_images);
        m_views = std::move(o.m_views);
        m_framebuffers = std::move(o.m_framebuffers);
        return *this;
    }
    VkSwapchainKHR get() const { return m_handle.get(); }
    VkExtent2D extent() const { return m_extent; }
    uint32_t imageCount() const { return uint32_t(m_images.size()); }
    VkImage image(uint32_t i) const { return m_images[i]; }
    VkFramebuffer framebuffer(uint32_t i) const { return m_framebuffers[i].get(); }

  private:
    UniqueSwapchain m_handle;
    VkExtent2D m_extent{};
    std::vector<VkImage> m_images; // owned by the swapchain
    std::vector<UniqueImageView> m_views;
    std::vector<UniqueFramebuffer> m_framebuffers;
};

} // namespace vkh
