#pragma once
// Generalized cylinders as hair clusters (thesis §5.2–5.3, 5.6): a contour
// (circle or ellipse, radius varying root to tip, optional twist) swept along
// a cardinal-spline trajectory, with the cylindrical 3D texture mapping of
// eq. 5.9. No Vulkan: this is the geometry cluster_slice.comp slices, and its
// CPU reference.
//
// Frames: the Frenet frame (eq. 5.6) is undefined where the curve is straight
// (t'' ∥ t') and flips by 180° at inflections, which would twist a cluster's
// texture; the default is a rotation-minimizing frame by the double-reflection
// method (Wang, Jüttler, Zheng, Liu 2008, "Computation of rotation minimizing
// frames"), started from the Frenet normal where that exists and from the
// axis least aligned with the tangent otherwise. It is exact to fourth order
// in the sample spacing and never flips.
//
//   ClusterShape c; c.trajectory = {{0,0,0}, {0,-0.2,0.05}, {0,-0.4,0}};
//   GeneralizedCylinder g(c);
//   Frame f = g.frameAt(0.5);                      // u in [0, 1] along the length
//   glm::dvec3 p = g.surfacePoint(0.5, theta);     // eq. 5.4
//   glm::dvec2 st = cylinderTexCoord(theta);       // eq. 5.9
#include "texelgen/cardinal_spline.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace vkh {

enum class FrameMethod { kFrenet, kRotationMinimizing };

struct ClusterShape {
    std::vector<glm::dvec3> trajectory; // control points, root first
    double tension = 0.0;
    double rootRadius = 0.02;
    double tipRadius = 0.02; // radius varies linearly in arc length
    double aspect = 1.0;     // ellipse: radius along the binormal / along the normal
    double twist = 0.0;      // radians the contour turns from root to tip
    // Curvature (1/length) of the contour's wide axis, bending it towards
    // −normal: a contour point (x, y) along (normal, binormal) moves to
    // (x − bend·y²/2, y), so a wide cluster wraps round the head it lies on.
    double bend = 0.0;
    FrameMethod frames = FrameMethod::kRotationMinimizing;
    // Optional radius profile: (u, radius) pairs, u ascending in [0, 1],
    // linear between them; when given it replaces rootRadius → tipRadius
    // (a ponytail narrows at its tie and widens below).
    std::vector<glm::dvec2> radiusProfile;
    // Optional: the root frame's normal (texture +x, the axis the radius is
    // measured along), made perpendicular to the tangent. Growth sets it to the
    // head's normal so a flattened cluster (aspect > 1) lies flat on the head.
    // Zero: the Frenet normal or any perpendicular.
    glm::dvec3 startNormal{0.0};
};

struct Frame {
    glm::dvec3 origin;
    glm::dvec3 tangent;  // e1
    glm::dvec3 normal;   // e2
    glm::dvec3 binormal; // e3 = e1 × e2
};

class GeneralizedCylinder {
  public:
    explicit GeneralizedCylinder(ClusterShape shape, int samplesPerSegment = 32);

    const ClusterShape& shape() const { return m_shape; }
    double length() const { return m_length; }
    // u in [0, 1] is the fraction of arc length from the root.
    Frame frameAt(double u) const;
    double radiusAt(double u) const;
    // Contour point at angle theta (eq. 5.4, with the ellipse and twist).
    glm::dvec3 surfacePoint(double u, double theta) const;
    // The same, given f = frameAt(u): a ring of points needs one frame.
    glm::dvec3 surfacePoint(const Frame& f, double u, double theta) const;
    // The spline parameter at arc-length fraction u.
    double splineParameter(double u) const;

  private:
    size_t locate(double u, double& f) const;
    ClusterShape m_shape;
    texelgen::CardinalSpline m_spline;
    std::vector<double> m_param; // spline parameter of each sample
    std::vector<double> m_arc;   // arc length at each sample
    std::vector<Frame> m_frames; // frame at each sample
    double m_length = 0.0;
};

// Eq. 5.9: the contour angle (radians, any value; taken modulo 2π) to (s, t)
// on the boundary of the texture's square cross-section, counter-clockwise,
// θ = 0 at (1, ½).
glm::dvec2 cylinderTexCoord(double theta);
// The same scaled towards the square's centre: the texture's (s, t) of the
// contour point at angle theta drawn in to `fraction` of the way from the
// axis (0 the centre, 1 the contour), whose Chebyshev radius |2(st − ½)|∞ is
// then `fraction` (the strand export maps it back, strand_export.cpp).
glm::dvec2 contourTexCoord(double theta, double fraction);

// One slice across a stretch of cluster between two contours (§5.4): a chord
// of each contour perpendicular to the eye direction, at contour angle ±phi
// from the point nearest the eye. With K = clusterSliceCount(step) slices at
// phi = (k + ½)·π/K, the slabs [k·π/K, (k+1)·π/K] cover the contour once.
struct ClusterSlice {
    double phi;           // angle from the nearest point on the contour
    glm::dvec3 corner[4]; // u0 −phi, u0 +phi, u1 +phi, u1 −phi
    glm::dvec3 tex[4];    // (s, t, r) per corner, r = arc length / repeat
};

int clusterSliceCount(double stepRadians);

// Slices between contours at u0 and u1, about `stepRadians` apart in contour
// angle (the thesis used 4–5°; rounded so π is a whole number of steps),
// nearest first.
std::vector<ClusterSlice> sliceStretch(const GeneralizedCylinder& g, double u0, double u1,
                                       glm::dvec3 eye, double stepRadians, double repeatLength,
                                       double textureOffset = 0.0);

} // namespace vkh
