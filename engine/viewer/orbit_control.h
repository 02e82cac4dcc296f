#pragma once
// Mouse camera control about the target, keeping the up axis: orbit with the
// left button, pan with the right or middle, dolly with the wheel. Attach it
// before the panel (ImGui chains to the scroll callback installed first).
//
//   OrbitControl orbit(window);
//   orbit.update(settings.camera, ImGui::GetIO().WantCaptureMouse);
//   orbit.spin(settings.camera, 2.0f);            // scripted: degrees about +Y
#include "engine/frame/camera.h"

#include <glm/vec2.hpp>

struct GLFWwindow;

namespace vkh {

class OrbitControl {
  public:
    explicit OrbitControl(GLFWwindow* window);
    // The panel has the mouse: the camera ignores it. With `headDrag`, a
    // left drag with Ctrl held adds its pixels there instead of orbiting
    // (the viewer turns the head with it).
    void update(Camera& c, bool panelHasMouse, glm::vec2* headDrag = nullptr);
    static void spin(Camera& c, float degrees);

  private:
    static void onScroll(GLFWwindow* w, double dx, double dy);
    GLFWwindow* m_window;
    double m_lastX = 0, m_lastY = 0;
    bool m_orbiting = false, m_panning = false, m_dragging = false;
    double m_wheel = 0;
};

} // namespace vkh
