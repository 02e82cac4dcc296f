#pragma once
// Hair that moves, step 1 of issue #24: the clusters simulated as guide
// curves. Each cluster's axis control points are a chain of particles,
// stepped by position-based dynamics at a fixed step (Müller et al. 2007):
// gravity, wind and damping move them; per iteration the groomed shape pulls
// them back (a goal that weakens from root to tip, as TressFX's global shape
// constraint does), each segment is restored to its rest length root to tip
// (follow the leader, so the chain is inextensible), and no point stays
// within `gap` of the obstacle. The first two control points (the root and
// its direction) are pinned to the head, which moves rigidly. The fuzzy
// texture rides on the moved axes: nothing else changes. No Vulkan, no
// randomness: the same clusters and head motion give the same positions,
// bit for bit.
//
//   ClusterDynamics sim(prepared.clusters, prepared.meshDistance.get(), {});
//   for (int f = 0; f < frames; ++f) {
//       sim.step(headToWorldAt(f * sim.settings().step));
//       renderer.setClusters(buildClusterRings(sim.clusters(), ...));
//   }
#include "engine/geometry/mesh_distance.h"
#include "engine/grooming/groom.h"
#include "engine/motion/keyframes.h"

#include <glm/mat4x4.hpp>
#include <vector>

namespace vkh {

struct DynamicsSettings {
    double step = 1.0 / 60.0; // seconds a step (fixed)
    int iterations = 8;       // constraint passes a step
    glm::dvec3 gravity{0.0, -9.81, 0.0};
    glm::dvec3 wind{0.0};          // an acceleration, m/s², on every free point
    double damping = kHairDamping; // velocity lost per second: v ← v·exp(−damping·step)
    double stiffness =
        kHairStiffness; // the groomed shape's pull at the root per pass, fading to 0 at the tip
    double gap = 0.002; // clearance kept between a control point and the obstacle
};

class ClusterDynamics {
  public:
    // `clusters`: the groomed hair in the head's frame (its rest shape);
    // `head`: the obstacle in that frame (it moves with the head; nullptr:
    // none). Both must outlive the simulation. The hair starts at rest,
    // carried rigidly to where the head starts (`headToWorld`).
    ClusterDynamics(const std::vector<SceneCluster>& clusters, const Obstacle* head,
                    DynamicsSettings settings = {},
                    const glm::dmat4& headToWorld = glm::dmat4(1.0));

    // One step; the head is at `headToWorld` (rigid) at its end.
    void step(const glm::dmat4& headToWorld);

    const DynamicsSettings& settings() const { return m_settings; }
    // The clusters as they are now (world space): the given ones with their
    // trajectories moved and their root frames turned with the head.
    std::vector<SceneCluster> clusters() const;
    const std::vector<std::vector<glm::dvec3>>& positions() const { return m_pos; }

    // Measures (docs/BENCHMARKS.md, tests): the largest |length − rest| /
    // rest of any segment; the least signed distance of a control point to
    // the obstacle (+∞ without one); the fastest point's speed, m/s.
    double lengthError() const;
    double leastClearance() const;
    double topSpeed() const;

  private:
    void collide(size_t cluster, size_t point, glm::dvec3& p, bool nearBoundaryToo);
    void keepAbovePlane(size_t cluster, size_t point, glm::dvec3& p) const;

    const std::vector<SceneCluster>& m_clusters;
    const Obstacle* m_head;
    DynamicsSettings m_settings;
    glm::dmat4 m_headToWorld{1.0}, m_worldToHead{1.0};
    std::vector<std::vector<glm::dvec3>> m_rest, m_pos, m_prev; // rest: head frame
    std::vector<std::vector<double>> m_length;                  // rest length of segment i → i+1
    std::vector<std::vector<double>> m_goal;                    // shape pull of each point
    // Collisions (cluster_dynamics.cpp, collide): where each point was last
    // checked against the head (head frame), its signed distance and its
    // distance to an open boundary then, and the surface's tangent plane there while it is near.
    struct PointState {
        glm::dvec3 checked{0.0};
        double clear = -1.0; // not known
        double boundary = 0.0;
        bool contact = false;
        glm::dvec3 surface{0.0}, normal{0.0, 1.0, 0.0};
    };
    std::vector<std::vector<PointState>> m_state;
};

} // namespace vkh
