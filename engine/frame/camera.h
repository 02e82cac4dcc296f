#pragma once
// A pinhole camera with Vulkan conventions (depth 0..1, y down in clip space,
// right-handed world, +Y up). Built from eye/target/up or by orbiting a target.
// Its near and far planes follow what it sees unless fixed: any model, in
// millimetres or in metres, framed the same way gives the same picture.
//
//   Camera c = Camera::orbit({0, 0, 0}, 30.0f, 20.0f, 2.2f);   // degrees, distance
//   Camera drawn = c.clippedTo(boundsMin, boundsMax);         // near, far from the bounds
//   glm::mat4 vp = drawn.projection(aspect) * drawn.view();
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace vkh {

struct Camera {
    glm::vec3 eye{0.0f, 0.0f, 2.5f};
    glm::vec3 target{0.0f, 0.0f, 0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovYDegrees = 40.0f;
    // Used as they are when fixedClip (a scene's "near" and "far"), or when
    // nothing bounds the frame; otherwise clippedTo replaces them.
    float nearPlane = 0.01f;
    float farPlane = 100.0f;
    bool fixedClip = false;

    // Azimuth about +Y from +Z towards +X, elevation above the XZ plane.
    static Camera orbit(glm::vec3 target, float azimuthDeg, float elevationDeg, float distance);
    glm::vec3 forward() const;
    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;
    // This camera with near and far planes that just hold the world box
    // [lo, hi] (1% to spare), the near plane at least far / 10⁴ (the eye
    // inside the box); itself when fixedClip or the box is empty (lo > hi).
    Camera clippedTo(glm::vec3 lo, glm::vec3 hi) const;
    // The nearest and farthest depth along forward() of the world box [lo, hi]
    // (its corners bound it); negative where the box is behind the eye.
    glm::vec2 depthRange(glm::vec3 lo, glm::vec3 hi) const;
    // Pixels a world length spans across the view at depth 1, in an image
    // `imageHeight` pixels high (divide by the depth for any other).
    double pixelsPerUnit(uint32_t imageHeight) const;
    bool operator==(const Camera&) const = default;
};

} // namespace vkh
