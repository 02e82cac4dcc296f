#pragma once
// A mesh node moved by keyframes (issue #24, step 2): translation and
// rotation at given times, between them linear or smooth (Catmull-Rom, so
// the motion passes exactly through every key and has no kink at one, and
// starts and ends at rest), held before the first key and after the last. The motion is rigid and
// applies on top of the node's own transform, in world space: the node turns about `pivot` (the
// neck, for a head) and then moves by the key's translation. Rotation is degrees about x (a nod),
// then y (a turn), then z (a tilt), each about the pivot's world axes. No Vulkan.
//
//   NodeMotion m;                                  // parsed from a scene's node
//   m.keys = {{0.0}, {1.0, {}, {0, 30, 0}}};
//   glm::dmat4 headToWorld = m.at(0.5);            // half way, eased
#include "engine/geometry/gltf_mesh.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <vector>

namespace vkh {

struct MotionKey {
    double time = 0.0;         // seconds
    glm::dvec3 translate{0.0}; // world units
    glm::dvec3 rotate{0.0};    // degrees about x, y, z
};

enum class Interpolation { Linear, Smooth };

// The hair's response unless a scene says otherwise (DynamicsSettings'
// defaults too).
constexpr double kHairDamping = 2.0, kHairStiffness = 0.15;

// The fewest and most frames a second an animation renders at.
constexpr double kMinFps = 1.0, kMaxFps = 240.0;
// The longest animation a scene may hold, seconds (a bound on the steps a
// render simulates before its first frame).
constexpr double kMaxMotionSeconds = 3600.0;

struct NodeMotion {
    std::string node;      // the mesh node that moves
    glm::dvec3 pivot{0.0}; // world space
    Interpolation interpolation = Interpolation::Smooth;
    double fps = 24.0; // frames a second a render writes
    // The hair's response (DynamicsSettings): a wind as an acceleration
    // (m/s², world), velocity lost a second, the groomed shape's pull.
    glm::dvec3 wind{0.0};
    double damping = kHairDamping, stiffness = kHairStiffness;
    std::vector<MotionKey> keys; // at least one, times strictly increasing
    // Or the node's glTF file's own animation (`animation`: its name),
    // filled in when the scene's meshes load (scene_setup.cpp), with the
    // node's transform that carries the file into the scene; `pivot` then
    // only places the viewer's drag.
    std::string animation;
    std::optional<MeshAnimation> gltf;
    glm::dmat4 fileToScene{1.0};

    double start() const {
        return gltf ? gltf->times.front() : keys.empty() ? 0.0 : keys.front().time;
    }
    double end() const { return gltf ? gltf->times.back() : keys.empty() ? 0.0 : keys.back().time; }
    // The pose at time t (a key's exactly at its time; keys only).
    MotionKey pose(double t) const;
    // The node's rigid motion at time t: world ← rest pose.
    glm::dmat4 at(double t) const;
    // Frames from start() to end() at fps, both ends included.
    int frameCount() const;
};

// The rigid transform of a pose about `pivot`.
glm::dmat4 poseTransform(const MotionKey& pose, const glm::dvec3& pivot);

} // namespace vkh
