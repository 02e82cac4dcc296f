#include "engine/motion/keyframes.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

namespace vkh {

namespace {

// Catmull-Rom through p1 at u = 0 and p2 at u = 1, with the tangents of a
// non-uniform spacing (the keys' times), so a slow stretch beside a quick
// one does not overshoot.
glm::dvec3 catmullRom(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                      const glm::dvec3& p3, double t0, double t1, double t2, double t3, double u) {
    const double h = t2 - t1;
    const glm::dvec3 m1 = (p2 - p0) / std::max(t2 - t0, 1e-12) * h;
    const glm::dvec3 m2 = (p3 - p1) / std::max(t3 - t1, 1e-12) * h;
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * p1 + (u3 - 2 * u2 + u) * m1 + (-2 * u3 + 3 * u2) * p2 +
           (u3 - u2) * m2;
}

} // namespace

MotionKey NodeMotion::pose(double t) const {
    if (keys.empty())
        return {};
    if (t <= keys.front().time)
        return {t, keys.front().translate, keys.front().rotate};
    if (t >= keys.back().time)
        return {t, keys.back().translate, keys.back().rotate};
    // The span [k, k + 1] holding t.
    const size_t k =
        size_t(std::upper_bound(keys.begin(), keys.end(), t,
                                [](double x, const MotionKey& key) { return x < key.time; }) -
               keys.begin()) -
        1;
    const MotionKey& a = keys[k];
    const MotionKey& b = keys[k + 1];
    const double u = (t - a.time) / (b.time - a.time);
    MotionKey out{t};
    if (interpolation == Interpolation::Linear) {
        out.translate = glm::mix(a.translate, b.translate, u);
        out.rotate = glm::mix(a.rotate, b.rotate, u);
        return out;
    }
    // At the first and last key the motion starts and stops still (a zero
    // tangent: the neighbour taken as the key across the span).
    const MotionKey& p = k > 0 ? keys[k - 1] : b;
    const MotionKey& q = k + 2 < keys.size() ? keys[k + 2] : a;
    const double tp = k > 0 ? p.time : a.time - (b.time - a.time);
    const double tq = k + 2 < keys.size() ? q.time : b.time + (b.time - a.time);
    out.translate =
        catmullRom(p.translate, a.translate, b.translate, q.translate, tp, a.time, b.time, tq, u);
    out.rotate = catmullRom(p.rotate, a.rotate, b.rotate, q.rotate, tp, a.time, b.time, tq, u);
    return out;
}

glm::dmat4 poseTransform(const MotionKey& pose, const glm::dvec3& pivot) {
    // x first, then y, then z, each about the world axes through the pivot.
    glm::dmat4 r(1.0);
    r = glm::rotate(glm::dmat4(1.0), glm::radians(pose.rotate.z), glm::dvec3(0, 0, 1)) *
        glm::rotate(glm::dmat4(1.0), glm::radians(pose.rotate.y), glm::dvec3(0, 1, 0)) *
        glm::rotate(glm::dmat4(1.0), glm::radians(pose.rotate.x), glm::dvec3(1, 0, 0));
    return glm::translate(glm::dmat4(1.0), pivot + pose.translate) * r *
           glm::translate(glm::dmat4(1.0), -pivot);
}

glm::dmat4 NodeMotion::at(double t) const {
    if (gltf)
        return fileToScene * gltf->motionAt(t) * glm::inverse(fileToScene);
    return poseTransform(pose(t), pivot);
}

int NodeMotion::frameCount() const {
    return int(std::floor((end() - start()) * fps + 1e-9)) + 1;
}

} // namespace vkh
