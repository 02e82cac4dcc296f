#pragma once
// The panel's drawing layer: Dear ImGui (GLFW and Vulkan backends) drawn in a
// render pass over the blitted frame, which the pass leaves ready to present.
//
//   UniqueRenderPass pass = UiLayer::makeRenderPass(device, swapchainFormat);
//   Swapchain sc = Swapchain::create(device, window, pass.get(), nullptr);
//   UiLayer ui(device, window, std::move(pass), sc.imageCount());
//   ui.newFrame();  ... ImGui widgets ...;  ImGui::Render();
//   ui.record(cmd, swapchain.framebuffer(i), swapchain.extent());
#include "engine/viewer/window.h"
#include "engine/vk/vk_handles.h"

namespace vkh {

class UiLayer {
  public:
    static UniqueRenderPass makeRenderPass(const Device& dev, VkFormat format);
    UiLayer(Device& dev, const Window& window, UniqueRenderPass pass, uint32_t imageCount);
    ~UiLayer();
    UiLayer(const UiLayer&) = delete;
    UiLayer& operator=(const UiLayer&) = delete;
    VkRenderPass renderPass() const { return m_pass.get(); }
    void newFrame();
    // Image in TRANSFER_DST_OPTIMAL on entry, PRESENT_SRC_KHR after.
    void record(VkCommandBuffer cmd, VkFramebuffer framebuffer, VkExtent2D extent);
    void swapchainRecreated();

  private:
    UniqueRenderPass m_pass;
    UniqueDescriptorPool m_pool;
};

} // namespace vkh
