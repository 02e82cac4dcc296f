#include "engine/frame/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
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

double Camera::pixelsPerUnit(uint32_t imageHeight) const {
    return 0.5 * imageHeight / std::tan(0.5 * glm::radians(double(fovYDegrees)));
}

glm::vec2 Camera::depthRange(glm::vec3 lo, glm::vec3 hi) const {
    const glm::vec3 f = forward();
    glm::vec2 r(INFINITY, -INFINITY);
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 p(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
        const float d = glm::dot(p - eye, f);
        r = glm::vec2(std::min(r.x, d), std::max(r.y, d));
    }
    return r;
}

Camera Camera::clippedTo(glm::vec3 lo, glm::vec3 hi) const {
    if (fixedClip || !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z))
        return *this;
    const glm::vec2 range = depthRange(lo, hi);
    const float dmin = range.x, dmax = range.y;
    Camera c = *this;
    if (!(dmax > 0.0f) || !std::isfinite(dmax))
        return c; // all behind the eye: nothing to see, keep the planes
    // A margin of 1% of the depth range and of the far distance keeps the
    // box's nearest and farthest points off the planes.
    const float margin = 0.01f * std::max(dmax - dmin, dmax);
    c.farPlane = dmax + margin;
    c.nearPlane = std::max(dmin - margin, c.farPlane * 1e-4f);
    return c;
}

} // namespace vkh
