#include "engine/motion/cluster_dynamics.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <limits>

namespace vkh {

namespace {

// Points 0 and 1 (the root and its direction) move with the head.
constexpr size_t kPinned = 2;
// A point's distance to the head not known (ClusterDynamics::collide).
constexpr double kUnknown = -1.0;
// How far beyond twice its distance to the head an open boundary is looked
// for from a checked point (ClusterDynamics::collide): a boundary farther
// than that cannot come within the next check's reach until the point has
// moved 2.5 cm.
constexpr double kBoundaryReach = 0.05;
// A point within this of the head keeps the surface's tangent plane there
// for the passes before the step's last (ClusterDynamics::step): 1 cm, more
// than a step moves a point at the speeds hair reaches.
constexpr double kContactReach = 0.01;

glm::dvec3 apply(const glm::dmat4& m, const glm::dvec3& p) {
    return glm::dvec3(m * glm::dvec4(p, 1.0));
}

} // namespace

ClusterDynamics::ClusterDynamics(const std::vector<SceneCluster>& clusters, const Obstacle* head,
                                 DynamicsSettings settings, const glm::dmat4& headToWorld)
    : m_clusters(clusters), m_head(head), m_settings(settings), m_headToWorld(headToWorld),
      m_worldToHead(glm::inverse(headToWorld)) {
    for (const SceneCluster& c : clusters) {
        const std::vector<glm::dvec3>& t = c.shape.trajectory;
        m_rest.push_back(t);
        std::vector<glm::dvec3> carried = t;
        for (glm::dvec3& p : carried)
            p = apply(headToWorld, p);
        m_pos.push_back(carried);
        m_prev.push_back(carried);
        std::vector<double> len, goal;
        double total = 0.0;
        for (size_t i = 0; i + 1 < t.size(); ++i)
            len.push_back(glm::length(t[i + 1] - t[i])), total += len.back();
        // The shape's pull: full at the root, fading with the square of the
        // arc length to nothing at the tip, so a tip swings and a root holds.
        double s = 0.0;
        for (size_t i = 0; i < t.size(); ++i) {
            const double u = total > 0.0 ? s / total : 0.0;
            goal.push_back(settings.stiffness * (1.0 - u) * (1.0 - u));
            if (i < len.size())
                s += len[i];
        }
        m_length.push_back(std::move(len));
        m_goal.push_back(std::move(goal));
        // Not yet checked.
        std::vector<PointState> state(t.size());
        for (size_t i = 0; i < t.size(); ++i)
            state[i].checked = t[i];
        m_state.push_back(std::move(state));
    }
}

void ClusterDynamics::collide(size_t c, size_t i, glm::dvec3& p, bool nearBoundaryToo) {
    if (!m_head)
        return;
    // Where the point was last checked (head frame) and its distances then:
    // both the surface's and the open boundary's are 1-Lipschitz, so while
    // it has moved less than its distance less the gap it is still clear,
    // and no query is needed. Else a query within the way it moved plus the
    // gap is exact wherever the point can be inside or near (a point that
    // went deeper than a fixed reach would read as far away, and stay
    // inside).
    // A distance not known (kUnknown: at the start, and after a push, whose
    // landing point a concave surface may hold nearer than the gap) takes
    // the whole query.
    // Near an open boundary (a neck cut) the sign may flip without the
    // surface being crossed, so the bound holds only away from one, unless
    // `nearBoundaryToo` (the passes between a step's first and last, whose
    // last pass is exact: ClusterDynamics::step).
    PointState& st = m_state[c][i];
    const glm::dvec3 local = apply(m_worldToHead, p);
    double known = st.clear;
    const double moved = glm::length(local - st.checked);
    if (known != kUnknown && !nearBoundaryToo &&
        st.boundary - moved <= known + moved + m_settings.gap)
        known = kUnknown;
    if (known != kUnknown && known - moved >= m_settings.gap)
        return;
    const SurfacePoint s = known == kUnknown
                               ? m_head->closest(local)
                               : m_head->closestWithin(local, m_settings.gap + moved + known);
    st.checked = local;
    st.boundary = m_head->openBoundaryDistance(local, 2.0 * std::fabs(s.distance) + kBoundaryReach);
    st.clear = s.distance;
    // The surface's tangent plane here stands for it in the passes to come
    // (ClusterDynamics::step), while the point is near enough to reach it.
    st.contact = s.distance < kContactReach;
    st.surface = s.point, st.normal = s.normal;
    if (s.distance < m_settings.gap) {
        p = apply(m_headToWorld, s.point + s.normal * m_settings.gap);
        st.clear = kUnknown;
    }
}

void ClusterDynamics::keepAbovePlane(size_t c, size_t i, glm::dvec3& p) const {
    const PointState& st = m_state[c][i];
    if (!st.contact)
        return;
    const glm::dvec3 local = apply(m_worldToHead, p);
    const double d = glm::dot(local - st.surface, st.normal);
    if (d < m_settings.gap)
        p = apply(m_headToWorld, local + st.normal * (m_settings.gap - d));
}

void ClusterDynamics::step(const glm::dmat4& headToWorld) {
    const DynamicsSettings& st = m_settings;
    const double dt = st.step, keep = std::exp(-st.damping * dt);
    m_headToWorld = headToWorld;
    m_worldToHead = glm::inverse(headToWorld);
    const glm::dvec3 accel = st.gravity + st.wind;
    for (size_t c = 0; c < m_pos.size(); ++c) {
        std::vector<glm::dvec3>& p = m_pos[c];
        std::vector<glm::dvec3>& prev = m_prev[c];
        const std::vector<glm::dvec3>& rest = m_rest[c];
        // Verlet: the velocity the last step left, damped, plus the forces.
        for (size_t i = 0; i < p.size(); ++i) {
            const glm::dvec3 v = (p[i] - prev[i]) * keep;
            prev[i] = p[i];
            p[i] = i < kPinned ? apply(headToWorld, rest[i]) : p[i] + v + accel * dt * dt;
        }
        // Each pass: the groomed shape's pull, then each segment back to
        // its rest length root to tip (moving only the point farther from
        // the root: inextensible), then out of the head — last, so that no
        // pass ends inside it; the lengths give a little where the head
        // pushes (docs/BENCHMARKS.md, "Hair that moves"). The first and the
        // last pass check against the mesh itself, so a step ends clear of
        // it; in the passes between, a point near the head keeps above the
        // tangent plane its last check found (no query: the queries of
        // points lying on the head were most of a step's cost), and the
        // others are checked, trusting the distance's bound even near the
        // neck cut (mostly no query).
        auto restoreLengths = [&] {
            for (size_t i = kPinned; i < p.size(); ++i) {
                const glm::dvec3 d = p[i] - p[i - 1];
                const double l = glm::length(d);
                if (l > 1e-12)
                    p[i] = p[i - 1] + d * (m_length[c][i - 1] / l);
            }
        };
        for (int it = 0; it < st.iterations; ++it) {
            for (size_t i = kPinned; i < p.size(); ++i)
                p[i] += m_goal[c][i] * (apply(headToWorld, rest[i]) - p[i]);
            restoreLengths();
            const bool exact = it == 0 || it + 1 == st.iterations;
            for (size_t i = kPinned; i < p.size(); ++i)
                if (exact)
                    collide(c, i, p[i], false);
                else if (m_state[c][i].contact)
                    keepAbovePlane(c, i, p[i]);
                else
                    collide(c, i, p[i], true);
        }
        // What the last pass's pushes took from the lengths, given back
        // along the chain last of all, so a step ends inextensible: a push
        // of a centimetre (hair at the shoulders' rim, where the open neck's
        // sign flips) no longer leaves one segment stretched by it. Each
        // point is first kept above the plane that pass found, and the
        // lengths move a point that lay clear by less than its push.
        for (size_t i = kPinned; i < p.size(); ++i)
            keepAbovePlane(c, i, p[i]);
        restoreLengths();
    }
}

std::vector<SceneCluster> ClusterDynamics::clusters() const {
    std::vector<SceneCluster> out = m_clusters;
    const glm::dmat3 turn(m_headToWorld);
    for (size_t c = 0; c < out.size(); ++c) {
        out[c].shape.trajectory = m_pos[c];
        out[c].shape.startNormal = turn * out[c].shape.startNormal;
    }
    return out;
}

double ClusterDynamics::lengthError() const {
    double worst = 0.0;
    for (size_t c = 0; c < m_pos.size(); ++c)
        for (size_t i = 0; i + 1 < m_pos[c].size(); ++i)
            if (m_length[c][i] > 0.0)
                worst = std::max(
                    worst, std::fabs(glm::length(m_pos[c][i + 1] - m_pos[c][i]) - m_length[c][i]) /
                               m_length[c][i]);
    return worst;
}

double ClusterDynamics::leastClearance() const {
    double least = std::numeric_limits<double>::infinity();
    if (!m_head)
        return least;
    for (const auto& chain : m_pos)
        for (size_t i = kPinned; i < chain.size(); ++i)
            least = std::min(least, m_head->closest(apply(m_worldToHead, chain[i])).distance);
    return least;
}

double ClusterDynamics::topSpeed() const {
    double top = 0.0;
    for (size_t c = 0; c < m_pos.size(); ++c)
        for (size_t i = 0; i < m_pos[c].size(); ++i)
            top = std::max(top, glm::length(m_pos[c][i] - m_prev[c][i]) / m_settings.step);
    return top;
}

} // namespace vkh
