#include "engine/scene/scene_animation.h"

#include "engine/grooming/cluster_growth.h"
#include "engine/scene/cluster_geometry.h"

#include <cmath>
#include <glm/matrix.hpp>

namespace vkh {

namespace {

glm::dvec3 apply(const glm::dmat4& m, const glm::dvec3& p) {
    return glm::dvec3(m * glm::dvec4(p, 1.0));
}

// An obstacle carried rigidly: queries go to `rest` in its own frame.
class MovedObstacle final : public Obstacle {
  public:
    MovedObstacle(const Obstacle& rest, const glm::dmat4& toWorld)
        : m_rest(rest), m_toWorld(toWorld), m_toRest(glm::inverse(toWorld)), m_turn(toWorld) {}
    SurfacePoint closest(glm::dvec3 p) const override { return back(m_rest.closest(in(p))); }
    SurfacePoint closestWithin(glm::dvec3 p, double reach) const override {
        return back(m_rest.closestWithin(in(p), reach));
    }
    SurfacePoint closestNear(glm::dvec3 p, double bound) const override {
        return back(m_rest.closestNear(in(p), bound));
    }
    bool openBoundaryWithin(glm::dvec3 p, double r) const override {
        return m_rest.openBoundaryWithin(in(p), r);
    }
    double openBoundaryDistance(glm::dvec3 p, double atMost) const override {
        return m_rest.openBoundaryDistance(in(p), atMost);
    }
    std::optional<Bounds> bounds() const override {
        const std::optional<Bounds> b = m_rest.bounds();
        if (!b)
            return b;
        Bounds out{glm::dvec3(1e300), glm::dvec3(-1e300)};
        for (int k = 0; k < 8; ++k) {
            const glm::dvec3 c(k & 1 ? b->hi.x : b->lo.x, k & 2 ? b->hi.y : b->lo.y,
                               k & 4 ? b->hi.z : b->lo.z);
            out.lo = glm::min(out.lo, apply(m_toWorld, c));
            out.hi = glm::max(out.hi, apply(m_toWorld, c));
        }
        return out;
    }

  private:
    glm::dvec3 in(const glm::dvec3& p) const { return apply(m_toRest, p); }
    SurfacePoint back(SurfacePoint s) const {
        s.point = apply(m_toWorld, s.point);
        s.normal = m_turn * s.normal;
        return s;
    }
    const Obstacle& m_rest;
    glm::dmat4 m_toWorld, m_toRest;
    glm::dmat3 m_turn;
};

SceneCluster carried(SceneCluster c, const glm::dmat4& m) {
    for (glm::dvec3& p : c.shape.trajectory)
        p = apply(m, p);
    c.shape.startNormal = glm::dmat3(m) * c.shape.startNormal;
    return c;
}

} // namespace

Result<std::unique_ptr<SceneAnimation>> SceneAnimation::create(const PreparedScene& rest) {
    if (!rest.motion)
        return makeError("the scene has no motion (give a mesh node a 'motion': "
                         "docs/scene-format.md, \"motion\")");
    std::unique_ptr<SceneAnimation> a(new SceneAnimation(rest));
    a->m_motion = *rest.motion;
    // At least 60 steps a second, a whole number of them a frame.
    a->m_stepsPerFrame = std::max(1, int(std::ceil(60.0 / a->m_motion.fps - 1e-9)));
    a->m_dynamics.step = 1.0 / (a->m_motion.fps * a->m_stepsPerFrame);
    a->m_dynamics.wind = a->m_motion.wind;
    a->m_dynamics.damping = a->m_motion.damping;
    a->m_dynamics.stiffness = a->m_motion.stiffness;
    auto [first, last] = rest.movingMeshes;
    if (first == 0 && last == rest.meshes.size()) {
        a->m_head = rest.meshDistance; // the node holds every mesh
    } else {
        auto d = MeshDistance::build(
            std::vector<MeshPrimitive>(rest.meshes.begin() + std::ptrdiff_t(first),
                                       rest.meshes.begin() + std::ptrdiff_t(last)));
        if (!d)
            return makeError("motion of '", a->m_motion.node, "': ", d.error().message);
        a->m_head = std::move(*d);
    }
    a->m_frame = rest;
    a->restart();
    return a;
}

void SceneAnimation::restart() {
    m_sim = std::make_unique<ClusterDynamics>(m_rest.clusters, m_head.get(), m_dynamics,
                                              m_motion.at(m_motion.start()));
    m_at = 0;
    makeFrame(m_motion.at(m_motion.start()));
}

const PreparedScene& SceneAnimation::frame(int f) {
    if (f < m_at)
        restart();
    for (; m_at < f; ++m_at) {
        const double t0 = timeOf(m_at);
        for (int k = 1; k <= m_stepsPerFrame; ++k)
            m_sim->step(m_motion.at(t0 + k * m_dynamics.step));
    }
    if (f > 0 || m_at != 0)
        makeFrame(m_motion.at(timeOf(f)));
    return m_frame;
}

const PreparedScene& SceneAnimation::follow(const glm::dmat4& headToWorld, int steps,
                                            bool shadows) {
    for (int k = 0; k < steps; ++k)
        m_sim->step(headToWorld);
    m_at = 1 << 30; // not a frame of the motion: frame() starts over
    makeFrame(headToWorld, shadows);
    return m_frame;
}

void SceneAnimation::makeFrame(const glm::dmat4& m, bool shadows) {
    PreparedScene& out = m_frame;
    auto [first, last] = m_rest.movingMeshes;
    for (size_t i = first; i < last; ++i)
        out.meshes[i] = transformed(m_rest.meshes[i], glm::mat4(m));
    out.clusters = m_sim->clusters();
    out.rings = buildClusterRings(out.clusters, out.clusterMaterials, out.clusterTextures,
                                  textureWidths(out.textures));
    // Short hair lies on the head: carried with it.
    const glm::mat3 turn{glm::dmat3(m)};
    for (size_t i = 0; i < out.shellVertices.size(); ++i) {
        const gpu::SliceVertex& r = m_rest.shellVertices[i];
        gpu::SliceVertex& v = out.shellVertices[i];
        v.world = glm::vec4(glm::vec3(apply(m, glm::dvec3(r.world))), r.world.w);
        v.frameN = glm::vec4(turn * glm::vec3(r.frameN), r.frameN.w);
        v.frameB = glm::vec4(turn * glm::vec3(r.frameB), r.frameB.w);
        v.slabNormal = glm::vec4(turn * glm::vec3(r.slabNormal), r.slabNormal.w);
    }
    for (size_t i = 0; i < out.shellProxies.size(); ++i)
        out.shellProxies[i].cluster = carried(m_rest.shellProxies[i].cluster, m);
    sceneBounds(out, out.settings.boundsMin, out.settings.boundsMax);
    if (shadows && out.settings.shadows && m_rest.meshDistance) {
        ShadowOptions o;
        o.resolution = out.settings.shadowResolution;
        // The meshes block light where they now are (the moving node's
        // carried, the rest as they are).
        const MovedObstacle moved(*m_rest.meshDistance, m);
        const bool allMove = first == 0 && last == m_rest.meshes.size();
        std::shared_ptr<const MeshDistance> rebuilt;
        const Obstacle* blockers = &moved;
        if (!allMove) {
            auto d = MeshDistance::build(out.meshes);
            if (d)
                rebuilt = std::move(*d), blockers = rebuilt.get();
        }
        out.shadows = sceneShadowVolume(out, out.settings.lights, o, nullptr, blockers);
    }
}

} // namespace vkh
