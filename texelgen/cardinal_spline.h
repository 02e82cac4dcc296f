#pragma once
// Cardinal splines with tension t (thesis eq. 3.3–3.6): an interpolating cubic
// through control points p0..p(n-1), n >= 2, with tangents
// P'(k) = (1 - t)/2 · (p(k+1) - p(k-1)). t = 0 is Catmull–Rom; t = 1 gives
// straight segments that stop at every control point; t < 0 loosens the curve.
// Valid tension: [-1, 1] (t > 1 would reverse the tangents and loop backwards).
//
// End segments: the missing neighbours are reflected phantom points,
// p(-1) = 2·p0 - p1 and p(n) = 2·p(n-1) - p(n-2), so the end tangent is
// (1 - t)·(p1 - p0): the curve leaves its root along its first chord, and a
// two-point spline is the straight segment between them.
//
// Parameter: global u in [0, n-1]; segment k covers [k, k+1].
//
//   CardinalSpline s(points, 0.5);
//   glm::dvec3 p = s.position(1.25), d = s.derivative(1.25);
//   double len = s.arcLength();
#include "texelgen/cubic_solver.h"

#include <glm/vec3.hpp>
#include <vector>

namespace vkh::texelgen {

constexpr double kMinTension = -1.0;
constexpr double kMaxTension = 1.0;

// One segment as P(u) = A·u³ + B·u² + C·u + D, u in [0, 1] (eq. 3.7).
struct SplineSegment {
    glm::dvec3 a, b, c, d;
    glm::dvec3 position(double u) const { return ((a * u + b) * u + c) * u + d; }
    glm::dvec3 derivative(double u) const { return (3.0 * a * u + 2.0 * b) * u + c; }
    glm::dvec3 secondDerivative(double u) const { return 6.0 * a * u + 2.0 * b; }
    // Coordinate `axis` minus `offset` as a cubic in u: the plane crossing of eq. 3.9.
    Cubic axisCubic(int axis, double offset) const {
        return {d[axis] - offset, c[axis], b[axis], a[axis]};
    }
};

class CardinalSpline {
  public:
    CardinalSpline() = default;
    CardinalSpline(std::vector<glm::dvec3> points, double tension);

    const std::vector<glm::dvec3>& points() const { return m_points; }
    double tension() const { return m_tension; }
    int segmentCount() const { return static_cast<int>(m_segments.size()); }
    const SplineSegment& segment(int k) const { return m_segments[static_cast<size_t>(k)]; }
    double maxParameter() const { return static_cast<double>(m_segments.size()); }

    glm::dvec3 position(double u) const;
    glm::dvec3 derivative(double u) const;
    glm::dvec3 secondDerivative(double u) const;
    // Unit tangent; where the derivative vanishes (t = 1 at a control point)
    // falls back to the second derivative, then to the segment's chord.
    glm::dvec3 unitTangent(double u) const;

    double segmentArcLength(int k) const;
    double arcLength() const;

  private:
    int locate(double u, double& local) const;
    std::vector<glm::dvec3> m_points;
    double m_tension = 0.0;
    std::vector<SplineSegment> m_segments;
};

} // namespace vkh::texelgen
