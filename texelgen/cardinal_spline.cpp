#include "texelgen/cardinal_spline.h"

#include "common/check.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace vkh::texelgen {

CardinalSpline::CardinalSpline(std::vector<glm::dvec3> points, double tension)
    : m_points(std::move(points)), m_tension(tension) {
    VKH_ASSERT_LE(size_t(2), m_points.size());
    const size_t n = m_points.size();
    const double s = 0.5 * (1.0 - tension); // eq. 3.6
    m_segments.reserve(n - 1);
    for (size_t k = 0; k + 1 < n; ++k) {
        glm::dvec3 p1 = m_points[k];
        glm::dvec3 p2 = m_points[k + 1];
        glm::dvec3 p0 = k > 0 ? m_points[k - 1] : 2.0 * p1 - p2;
        glm::dvec3 p3 = k + 2 < n ? m_points[k + 2] : 2.0 * p2 - p1;
        // Rows of the cardinal matrix M_C (eq. 3.5) times the four knots,
        // regrouped into differences so that equal coordinates (a strand lying
        // in a wall plane) give exactly zero coefficients instead of rounding noise.
        SplineSegment seg;
        seg.a = s * (p3 - p0) + (2.0 - s) * (p1 - p2);
        seg.b = s * ((p0 - p2) + (p0 - p3) + (p1 - p2)) + 3.0 * (p2 - p1);
        seg.c = s * (p2 - p0);
        seg.d = p1;
        m_segments.push_back(seg);
    }
}

int CardinalSpline::locate(double u, double& local) const {
    const double maxU = maxParameter();
    u = std::clamp(u, 0.0, maxU);
    int k = std::min(static_cast<int>(std::floor(u)), segmentCount() - 1);
    local = u - k;
    return k;
}

glm::dvec3 CardinalSpline::position(double u) const {
    double l;
    int k = locate(u, l);
    return m_segments[static_cast<size_t>(k)].position(l);
}

glm::dvec3 CardinalSpline::derivative(double u) const {
    double l;
    int k = locate(u, l);
    return m_segments[static_cast<size_t>(k)].derivative(l);
}

glm::dvec3 CardinalSpline::secondDerivative(double u) const {
    double l;
    int k = locate(u, l);
    return m_segments[static_cast<size_t>(k)].secondDerivative(l);
}

glm::dvec3 CardinalSpline::unitTangent(double u) const {
    double l;
    int k = locate(u, l);
    const SplineSegment& s = m_segments[static_cast<size_t>(k)];
    glm::dvec3 chord = m_points[static_cast<size_t>(k) + 1] - m_points[static_cast<size_t>(k)];
    double scale = std::max(glm::length(chord), 1e-300);
    glm::dvec3 d = s.derivative(l);
    if (glm::length(d) > 1e-9 * scale)
        return glm::normalize(d);
    // At a stop (zero speed) the curve leaves along the second derivative,
    // pointing away from the knot on either side.
    glm::dvec3 dd = s.secondDerivative(l);
    if (glm::length(dd) > 1e-9 * scale)
        return glm::normalize(l < 0.5 ? dd : -dd);
    if (glm::length(chord) > 0.0)
        return chord / glm::length(chord);
    return {0.0, 0.0, 1.0};
}

namespace {
// 5-point Gauss–Legendre on [a, b].
double gaussSpeed(const SplineSegment& s, double a, double b) {
    static const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                0.9061798459386640};
    static const double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                0.4786286704993665, 0.2369268850561891};
    double h = 0.5 * (b - a), m = 0.5 * (a + b), sum = 0.0;
    for (int i = 0; i < 5; ++i)
        sum += w[i] * glm::length(s.derivative(m + h * x[i]));
    return sum * h;
}
double adaptiveLength(const SplineSegment& s, double a, double b, double whole, int depth) {
    double m = 0.5 * (a + b);
    double left = gaussSpeed(s, a, m), right = gaussSpeed(s, m, b);
    if (depth >= 20 || std::fabs(left + right - whole) <= 1e-12 * std::max(1.0, whole))
        return left + right;
    return adaptiveLength(s, a, m, left, depth + 1) + adaptiveLength(s, m, b, right, depth + 1);
}
} // namespace

double CardinalSpline::segmentArcLength(int k) const {
    const SplineSegment& s = m_segments[static_cast<size_t>(k)];
    return adaptiveLength(s, 0.0, 1.0, gaussSpeed(s, 0.0, 1.0), 0);
}

double CardinalSpline::arcLength() const {
    double sum = 0.0;
    for (int k = 0; k < segmentCount(); ++k)
        sum += segmentArcLength(k);
    return sum;
}

} // namespace vkh::texelgen
