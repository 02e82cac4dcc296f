#pragma once
// Presentation: the renderer's frame blitted (scaled if smaller) to the
// swapchain image, the panel drawn over it, submitted and presented, one
// frame in flight (simple, and enough for a CPU driver). The swapchain is
// remade between frames when the window's size changes or the surface says
// it is out of date.
//
//   Presenter out(device, window);
//   out.ui().newFrame(); ...panel...; ImGui::Render();
//   if (!out.present(renderer.outputImage(), {w, h}, moving)) continue;  // remade: draw again
#include "engine/viewer/swapchain.h"
#include "engine/viewer/ui_layer.h"

#include <memory>

namespace vkh {

class Presenter {
  public:
    Presenter(Device& dev, const Window& window);
    ~Presenter();
    UiLayer& ui() { return *m_ui; }
    VkExtent2D extent() const { return m_swapchain.extent(); }
    // `frame` (RGBA32F, layout GENERAL, size `frameSize`) to the window,
    // linear filtering if `smooth`. False: nothing presented, the swapchain
    // was remade (render at the new size and try again).
    bool present(VkImage frame, VkExtent2D frameSize, bool smooth);

  private:
    void recordBlit(VkCommandBuffer cmd, VkImage frame, VkExtent2D frameSize, VkImage dst,
                    bool smooth) const;
    Device& m_dev;
    const Window& m_window;
    Swapchain m_swapchain;
    std::unique_ptr<UiLayer> m_ui;
    UniqueSemaphore m_acquired;
    bool m_recreate = false;
};

} // namespace vkh
