#pragma once
// A pinhole camera with Vulkan conventions (depth 0..1, y down in clip space,
// right-handed world, +Y up). Built from eye/target/up or by orbiting a target.
//
//   Camera c = Camera::orbit({0, 0, 0}, 30.0f, 20.0f, 2.2f);   // degrees, distance
//   glm::mat4 vp = c.projection(aspect) * c.view();
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace vkh {

struct Camera {
    glm::vec3 eye{0.0f, 0.0f, 2.5f};
    glm::vec3 target{0.0f, 0.0f, 0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovYDegrees = 40.0f;
    float nearPlane = 0.01f;
    float farPlane = 100.0f;

    // Azimuth about +Y from +Z towards +X, elevation above the XZ plane.
    static Camera orbit(glm::vec3 target, float azimuthDeg, float elevationDeg, float distance);
    glm::vec3 forward() const;
    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;
    bool operator==(const Camera&) const = default;
};

} // namespace vkh
