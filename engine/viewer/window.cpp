#include "engine/viewer/window.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

namespace vkh {

Result<std::unique_ptr<GlfwSession>> GlfwSession::open() {
    if (!glfwInit())
        return makeError("vkhair view: no display (cannot initialise GLFW; is DISPLAY set?)");
    std::unique_ptr<GlfwSession> s(new GlfwSession);
    if (!glfwVulkanSupported())
        return makeError("vkhair view: no Vulkan surface support on this display");
    return s;
}

std::vector<std::string> GlfwSession::instanceExtensions() {
    uint32_t n = 0;
    const char** ext = glfwGetRequiredInstanceExtensions(&n);
    return std::vector<std::string>(ext, ext + n);
}

GlfwSession::~GlfwSession() {
    glfwTerminate();
}

Result<std::unique_ptr<Window>> Window::create(const Device& dev, uint32_t width, uint32_t height,
                                               const char* title) {
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    std::unique_ptr<Window> w(new Window);
    w->m_window = glfwCreateWindow(int(width), int(height), title, nullptr, nullptr);
    if (!w->m_window)
        return makeError("vkhair view: cannot open a window on this display");
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    if (glfwCreateWindowSurface(dev.instance(), w->m_window, nullptr, &surface) != VK_SUCCESS)
        return makeError("vkhair view: cannot create a Vulkan surface for the window");
    w->m_surface = UniqueSurface(dev.instance(), surface);
    VkBool32 canPresent = VK_FALSE;
    vkGetPhysicalDeviceSurfaceSupportKHR(dev.physical(), dev.queueFamily(), surface, &canPresent);
    if (!canPresent)
        return makeError("vkhair view: ", dev.name(), " cannot present to this window");
    return w;
}

Window::~Window() {
    m_surface.reset();
    if (m_window)
        glfwDestroyWindow(m_window);
}

VkExtent2D Window::framebufferSize() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(m_window, &w, &h);
    return {uint32_t(std::max(w, 0)), uint32_t(std::max(h, 0))};
}

} // namespace vkh
