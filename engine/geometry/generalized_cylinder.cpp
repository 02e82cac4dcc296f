#include "engine/geometry/generalized_cylinder.h"

#include "common/check.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace vkh {
namespace {

constexpr double kPi = std::numbers::pi;

glm::dvec3 anyPerpendicular(glm::dvec3 t) {
    glm::dvec3 a =
        std::fabs(t.x) <= std::fabs(t.y) && std::fabs(t.x) <= std::fabs(t.z)
            ? glm::dvec3(1, 0, 0)
            : (std::fabs(t.y) <= std::fabs(t.z) ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1));
    return glm::normalize(a - glm::dot(a, t) * t);
}

// Frenet normal (towards the centre of curvature), if the curve bends here.
bool frenetNormal(glm::dvec3 d1, glm::dvec3 d2, glm::dvec3& n) {
    glm::dvec3 e1 = glm::normalize(d1);
    glm::dvec3 b = glm::cross(e1, d2);
    double len = glm::length(b);
    if (len < 1e-9 * std::max(1.0, glm::length(d2)))
        return false;
    n = glm::cross(b / len, e1);
    return true;
}

} // namespace

GeneralizedCylinder::GeneralizedCylinder(ClusterShape shape, int samplesPerSegment)
    : m_shape(std::move(shape)), m_spline(m_shape.trajectory, m_shape.tension) {
    const int n = std::max(2, samplesPerSegment * m_spline.segmentCount()) + 1;
    const double maxU = m_spline.maxParameter();
    glm::dvec3 prev = m_spline.position(0.0);
    double arc = 0.0;
    for (int i = 0; i < n; ++i) {
        double p = maxU * i / (n - 1);
        glm::dvec3 x = m_spline.position(p);
        arc += glm::length(x - prev);
        prev = x;
        m_param.push_back(p);
        m_arc.push_back(arc);
        Frame f;
        f.origin = x;
        f.tangent = m_spline.unitTangent(p);
        glm::dvec3 nrm;
        if (m_shape.frames == FrameMethod::kFrenet) {
            if (!frenetNormal(m_spline.derivative(p), m_spline.secondDerivative(p), nrm))
                // Undefined on straight stretches: keep the last normal, made
                // perpendicular again (or any perpendicular at the start).
                nrm = m_frames.empty() ? anyPerpendicular(f.tangent) : m_frames.back().normal;
        } else if (m_frames.empty()) {
            glm::dvec3 given =
                m_shape.startNormal - glm::dot(m_shape.startNormal, f.tangent) * f.tangent;
            if (glm::length(given) > 1e-9)
                nrm = given;
            else if (!frenetNormal(m_spline.derivative(p), m_spline.secondDerivative(p), nrm))
                nrm = anyPerpendicular(f.tangent);
        } else {
            // Double reflection: reflect the previous frame in the bisecting
            // plane of the chord, then in the plane that takes the reflected
            // tangent onto the new one.
            const Frame& a = m_frames.back();
            glm::dvec3 v1 = x - a.origin;
            double c1 = glm::dot(v1, v1);
            glm::dvec3 rL = a.normal, tL = a.tangent;
            if (c1 > 0.0) {
                rL = a.normal - (2.0 / c1) * glm::dot(v1, a.normal) * v1;
                tL = a.tangent - (2.0 / c1) * glm::dot(v1, a.tangent) * v1;
            }
            glm::dvec3 v2 = f.tangent - tL;
            double c2 = glm::dot(v2, v2);
            nrm = c2 > 0.0 ? rL - (2.0 / c2) * glm::dot(v2, rL) * v2 : rL;
        }
        nrm = glm::normalize(nrm - glm::dot(nrm, f.tangent) * f.tangent);
        f.normal = nrm;
        f.binormal = glm::cross(f.tangent, f.normal);
        m_frames.push_back(f);
    }
    m_length = arc;
}

// The sample interval holding arc-length fraction u, and u's place in it.
size_t GeneralizedCylinder::locate(double u, double& f) const {
    double target = std::clamp(u, 0.0, 1.0) * m_length;
    auto it = std::lower_bound(m_arc.begin(), m_arc.end(), target);
    size_t i = std::clamp<size_t>(size_t(it - m_arc.begin()), 1, m_arc.size() - 1);
    double a0 = m_arc[i - 1], a1 = m_arc[i];
    f = a1 > a0 ? (target - a0) / (a1 - a0) : 0.0;
    return i;
}

double GeneralizedCylinder::splineParameter(double u) const {
    double f;
    size_t i = locate(u, f);
    return m_param[i - 1] + f * (m_param[i] - m_param[i - 1]);
}

Frame GeneralizedCylinder::frameAt(double u) const {
    double f;
    size_t i = locate(u, f);
    double p = m_param[i - 1] + f * (m_param[i] - m_param[i - 1]);
    Frame out;
    out.origin = m_spline.position(p);
    out.tangent = m_spline.unitTangent(p);
    // Blend the neighbouring sample normals and make the result perpendicular
    // to the exact tangent: continuous in u, orthonormal to rounding.
    glm::dvec3 n = (1.0 - f) * m_frames[i - 1].normal + f * m_frames[i].normal;
    n -= glm::dot(n, out.tangent) * out.tangent;
    double len = glm::length(n);
    out.normal = len > 1e-12 ? n / len : anyPerpendicular(out.tangent);
    out.binormal = glm::cross(out.tangent, out.normal);
    return out;
}

double GeneralizedCylinder::radiusAt(double u) const {
    u = std::clamp(u, 0.0, 1.0);
    const auto& prof = m_shape.radiusProfile;
    if (!prof.empty()) {
        if (u <= prof.front().x)
            return prof.front().y;
        for (size_t i = 1; i < prof.size(); ++i)
            if (u <= prof[i].x) {
                double w = prof[i].x > prof[i - 1].x
                               ? (u - prof[i - 1].x) / (prof[i].x - prof[i - 1].x)
                               : 1.0;
                return prof[i - 1].y + w * (prof[i].y - prof[i - 1].y);
            }
        return prof.back().y;
    }
    return m_shape.rootRadius + (m_shape.tipRadius - m_shape.rootRadius) * u;
}

glm::dvec3 GeneralizedCylinder::surfacePoint(double u, double theta) const {
    return surfacePoint(frameAt(u), u, theta);
}

glm::dvec3 GeneralizedCylinder::surfacePoint(const Frame& f, double u, double theta) const {
    double a = theta + m_shape.twist * std::clamp(u, 0.0, 1.0);
    double r = radiusAt(u);
    if (m_shape.bend == 0.0)
        return f.origin + r * std::cos(a) * f.normal +
               r * m_shape.aspect * std::sin(a) * f.binormal;
    // Bent: the contour lies in the twisted frame, as the rings carry it, and
    // its wide axis curves towards −normal.
    double tw = a - theta;
    glm::dvec3 n = std::cos(tw) * f.normal + std::sin(tw) * f.binormal;
    glm::dvec3 b = -std::sin(tw) * f.normal + std::cos(tw) * f.binormal;
    double x = r * std::cos(theta), y = r * m_shape.aspect * std::sin(theta);
    return f.origin + (x - 0.5 * m_shape.bend * y * y) * n + y * b;
}

glm::dvec2 cylinderTexCoord(double theta) {
    double th = std::fmod(theta, 2.0 * kPi);
    if (th < 0.0)
        th += 2.0 * kPi;
    const double q = kPi / 2.0;
    if (th >= 7.0 * kPi / 4.0)
        return {1.0, (th - 7.0 * kPi / 4.0) / q};
    if (th <= kPi / 4.0)
        return {1.0, (th + kPi / 4.0) / q};
    if (th <= 3.0 * kPi / 4.0)
        return {1.0 - (th - kPi / 4.0) / q, 1.0};
    if (th <= 5.0 * kPi / 4.0)
        return {0.0, 1.0 - (th - 3.0 * kPi / 4.0) / q};
    return {(th - 5.0 * kPi / 4.0) / q, 0.0};
}

glm::dvec2 contourTexCoord(double theta, double fraction) {
    return 0.5 + fraction * (cylinderTexCoord(theta) - 0.5);
}

std::vector<ClusterSlice> sliceStretch(const GeneralizedCylinder& g, double u0, double u1,
                                       glm::dvec3 eye, double stepRadians, double repeatLength,
                                       double textureOffset) {
    VKH_ASSERT(stepRadians > 0.0 && repeatLength > 0.0);
    std::vector<ClusterSlice> out;
    // Angle of the contour point nearest the eye on each contour (material
    // angle), so that neighbouring stretches meet exactly at the contour
    // they share; the second unwrapped to within π of the first.
    auto nearestAt = [&](double u) {
        Frame f = g.frameAt(u);
        glm::dvec3 toEye = eye - f.origin;
        double ex = glm::dot(toEye, f.normal), ey = glm::dot(toEye, f.binormal);
        return std::atan2(ey / g.shape().aspect, ex) - g.shape().twist * u;
    };
    double nearest[2] = {nearestAt(u0), nearestAt(u1)};
    nearest[1] = nearest[0] + std::remainder(nearest[1] - nearest[0], 2.0 * kPi);
    const int steps = clusterSliceCount(stepRadians);
    const double step = kPi / steps;
    for (int k = 0; k < steps; ++k) {
        ClusterSlice s;
        s.phi = (k + 0.5) * step;
        double us[2] = {u0, u1};
        double angles[4][2] = {{0, -1}, {0, +1}, {1, +1}, {1, -1}};
        for (int c = 0; c < 4; ++c) {
            double u = us[int(angles[c][0])];
            double theta = nearest[int(angles[c][0])] + angles[c][1] * s.phi;
            s.corner[c] = g.surfacePoint(u, theta);
            glm::dvec2 st = cylinderTexCoord(theta); // the material angle: texture twists too
            s.tex[c] = {st.x, st.y, u * g.length() / repeatLength + textureOffset};
        }
        out.push_back(s);
    }
    return out;
}

int clusterSliceCount(double stepRadians) {
    return std::max(2, int(std::ceil(kPi / stepRadians - 1e-9)));
}

} // namespace vkh
