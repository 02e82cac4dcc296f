#pragma once
// A scene whose head moves (issue #24): its frames, each a PreparedScene the
// renderer draws as it draws a still. The moving node's meshes are carried
// by its motion (scene.motion, engine/motion/keyframes.h); every cluster is
// simulated as a guide curve pinned to that node (ClusterDynamics), against
// the node's meshes; drapes (short hair, which lies on the head) and their
// shadow proxies are carried rigidly; light through hair is rebuilt each
// frame. The simulation steps at a fixed step, a whole number of steps a
// frame (at least 60 a second), from the motion's first key: frame f lies at
// start + f / fps. Frames go forward; asking for an earlier one starts over.
// No Vulkan. The same scene gives the same frames, bit for bit.
//
//   auto anim = SceneAnimation::create(prepared);    // prepared.motion set
//   for (int f = 0; f < anim->frameCount(); ++f) {
//       const PreparedScene& frame = anim->frame(f);
//       renderer.setScene(frame);  ...
//   }
#include "common/result.h"
#include "engine/motion/cluster_dynamics.h"
#include "engine/scene/scene_setup.h"

#include <memory>

namespace vkh {

class SceneAnimation {
  public:
    // `rest` (its motion set) must outlive the animation. shadows: rebuild
    // light through hair each frame (ShadowOptions at `shadowResolution`).
    static Result<std::unique_ptr<SceneAnimation>> create(const PreparedScene& rest);

    int frameCount() const { return m_motion.frameCount(); }
    double fps() const { return m_motion.fps; }
    double timeOf(int frame) const { return m_motion.start() + frame / m_motion.fps; }
    int stepsPerFrame() const { return m_stepsPerFrame; }
    const NodeMotion& motion() const { return m_motion; }

    // The scene at `frame` (0 ≤ frame < frameCount()), simulated up to it.
    const PreparedScene& frame(int frame);
    // Live (the viewer): `steps` steps with the head at `headToWorld`, and
    // the scene there, its light through hair rebuilt only if `shadows`
    // (else the last frame's kept). frame() starts over after it.
    const PreparedScene& follow(const glm::dmat4& headToWorld, int steps, bool shadows);
    // The simulation back at rest, where the motion starts.
    void restart();
    double stepSeconds() const { return m_dynamics.step; }
    const ClusterDynamics& dynamics() const { return *m_sim; }

  private:
    SceneAnimation(const PreparedScene& rest) : m_rest(rest) {}
    void makeFrame(const glm::dmat4& headToWorld, bool shadows = true);

    const PreparedScene& m_rest;
    NodeMotion m_motion;
    int m_stepsPerFrame = 1;
    DynamicsSettings m_dynamics;
    std::shared_ptr<const MeshDistance> m_head; // the moving node's meshes, rest pose
    std::unique_ptr<ClusterDynamics> m_sim;
    int m_at = -1; // the frame m_frame holds
    PreparedScene m_frame;
};

} // namespace vkh
