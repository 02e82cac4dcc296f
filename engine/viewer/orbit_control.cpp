#include "engine/viewer/orbit_control.h"

#include <GLFW/glfw3.h>
#include <cmath>
#include <glm/geometric.hpp>

namespace vkh {

OrbitControl::OrbitControl(GLFWwindow* window) : m_window(window) {
    glfwSetWindowUserPointer(window, this);
    glfwSetScrollCallback(window, onScroll);
}

void OrbitControl::onScroll(GLFWwindow* w, double, double dy) {
    static_cast<OrbitControl*>(glfwGetWindowUserPointer(w))->m_wheel += dy;
}

void OrbitControl::update(Camera& c, bool uiMouse, glm::vec2* headDrag) {
    double x, y;
    glfwGetCursorPos(m_window, &x, &y);
    bool left = !uiMouse && glfwGetMouseButton(m_window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool ctrl = glfwGetKey(m_window, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS ||
                      glfwGetKey(m_window, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
    if (headDrag && left && ctrl) {
        if (m_dragging)
            *headDrag += glm::vec2(float(x - m_lastX), float(y - m_lastY));
        m_dragging = true;
        left = false; // not an orbit
    } else {
        m_dragging = false;
    }
    const bool right =
        !uiMouse && (glfwGetMouseButton(m_window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
                     glfwGetMouseButton(m_window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS);
    if (uiMouse)
        m_wheel = 0.0;
    const glm::vec3 off = c.eye - c.target;
    const float dist = glm::length(off);
    if (left && m_orbiting) {
        float az = std::atan2(off.x, off.z) - float(x - m_lastX) * 0.01f;
        float el = std::asin(glm::clamp(off.y / dist, -1.0f, 1.0f)) + float(y - m_lastY) * 0.01f;
        el = glm::clamp(el, -1.5f, 1.5f);
        c.eye = c.target + dist * glm::vec3(std::cos(el) * std::sin(az), std::sin(el),
                                            std::cos(el) * std::cos(az));
    }
    if (right && m_panning) {
        glm::vec3 f = glm::normalize(-off), r = glm::normalize(glm::cross(f, c.up));
        glm::vec3 u = glm::cross(r, f);
        glm::vec3 move = (-float(x - m_lastX) * r + float(y - m_lastY) * u) * dist * 0.002f;
        c.eye += move;
        c.target += move;
    }
    if (m_wheel != 0.0) {
        c.eye = c.target + off * float(std::pow(0.9, m_wheel));
        m_wheel = 0.0;
    }
    m_orbiting = left, m_panning = right, m_lastX = x, m_lastY = y;
}

void OrbitControl::spin(Camera& c, float degrees) {
    const glm::vec3 rel = c.eye - c.target;
    const float ang = degrees * 3.14159265f / 180.0f;
    const float ca = std::cos(ang), sa = std::sin(ang);
    c.eye = c.target + glm::vec3(ca * rel.x + sa * rel.z, rel.y, -sa * rel.x + ca * rel.z);
}

} // namespace vkh
