#pragma once
// A GLFW window with a Vulkan surface the device can present to. Failures are
// Results that say what is missing (no display, no Vulkan surface support).
//
//   auto glfw = GlfwSession::open();                // Result; terminates GLFW when gone
//   auto exts = GlfwSession::instanceExtensions();  // for DeviceOptions
//   auto win = Window::create(device, 512, 512, "vkhair view");
#include "common/result.h"
#include "engine/vk/device.h"

#include <memory>
#include <string>
#include <vector>

struct GLFWwindow;

namespace vkh {

class GlfwSession {
  public:
    static Result<std::unique_ptr<GlfwSession>> open();
    static std::vector<std::string> instanceExtensions();
    ~GlfwSession();

  private:
    GlfwSession() = default;
};

class Window {
  public:
    static Result<std::unique_ptr<Window>> create(const Device& dev, uint32_t width,
                                                  uint32_t height, const char* title);
    ~Window();
    GLFWwindow* get() const { return m_window; }
    VkSurfaceKHR surface() const { return m_surface.get(); }
    // The framebuffer's size in pixels (0 × 0 while minimised).
    VkExtent2D framebufferSize() const;

  private:
    Window() = default;
    GLFWwindow* m_window = nullptr;
    UniqueSurface m_surface;
};

} // namespace vkh
