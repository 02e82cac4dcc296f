#include "engine/scene/camera.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace vkh {

Camera Camera::orbit(glm::vec3 target, float azimuthDeg, float elevationDeg, float distance) {
    Camera c;
    float az = glm::radians(azimuthDeg), el = glm::radians(elevationDeg);
    c.target = target;
    c.eye = target + distance * glm::vec3(std::cos(el) * std::sin(az), std::sin(el),
                                          std::cos(el) * std::cos(az));
    return c;
}

glm::vec3 Camera::forward() const {
    return glm::normalize(target - eye);
}

glm::mat4 Camera::view() const {
    return glm::lookAtRH(eye, target, up);
}

glm::mat4 Camera::projection(float aspect) const {
    glm::mat4 p = glm::perspectiveRH_ZO(glm::radians(fovYDegrees), aspect, nearPlane, farPlane);
    p[1][1] *= -1.0f; // Vulkan's clip space has y pointing down
    return p;
}

} // namespace vkh
