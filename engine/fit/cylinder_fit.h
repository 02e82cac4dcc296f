#pragma once
// One lock of strands as a generalized cylinder, and its strands mapped into
// the cylinder's texture space — the inverse of what `vkhair export` does
// (engine/scene/strand_export.h) with the texture once along the cluster
// (tiling "once", r = u of eq. 5.9).
//
// The fit:
// 1. Axis: the strands' mean point at equal arc lengths from the root, over
//    the strands that reach each length, out to the `lengthQuantile` of their
//    lengths (by default the longest: a lock's longest strands are often
//    the ones that show, a fringe's ringlets over the eyes; shorter ones
//    end inside; where under 8 strands reach, the axis keeps its last
//    direction, leaning towards them by their share, so as not to take one
//    strand's curl),
//    started back along its first step behind `rootsUpstream` of the roots
//    (by at most the strands' RMS spread; with an obstacle, only where that
//    point keeps to it), so that roots strung along the lock's run are in it.
// 2. Trajectory: a Catmull–Rom spline through as few points of that mean as
//    keep every mean point within `axisError` × the strands' RMS spread about it.
// 3. Cross-section: the control points moved (by at most that spread) to
//    the middle of the strands' extent across; the strand points' offsets
//    from the axis in its rotation-minimizing frame; their covariance gives
//    the ellipse (the root normal along its short axis, `aspect` the ratio
//    of the axes) and a radius profile along the length holds
//    `radiusQuantile` of the points in each stretch. A flat lock whose
//    cross-section turns along its length (a twisted ribbon) gets the
//    contour's twist: the long axis of each stretch's ellipse, fitted by a
//    line root to tip, the ellipse then measured with the twist undone (a
//    twist under 0.25 rad, or a round lock, is left 0: however its strands
//    turn about the axis is in the texture they are mapped into). A twisted
//    lock is not bent.
// 4. With an obstacle (the head): control points pushed out until the axis
//    keeps `gap` from it (the axis only: see the .cpp for why not the contour).
//
// The mapping: a point goes to the arc-length fraction u of its nearest axis
// point (the texture's z), and across by its elliptical radius ρ and angle θ
// to ½ + ρ·(cylinderTexCoord(θ) − ½) — the contour to the square's boundary.
// Points outside the contour are pulled onto it (counted), points beyond the
// tip are cut (counted).
//
//   FittedCluster c = fitCluster(model, firstPoints, members, {}, &head);
//   MappedLock m = mapIntoCluster(model, firstPoints, c);
#include "engine/geometry/generalized_cylinder.h"
#include "engine/geometry/mesh_distance.h"
#include "interchange/strand_files.h"

#include <vector>

namespace vkh::fit {

struct ClusterFitOptions {
    double axisError = 0.25;      // trajectory tolerance, × the strands' RMS spread
    int maxControlPoints = 24;    // the most the trajectory may take
    double lengthQuantile = 1.0;  // of the strands' lengths: the cluster's length
    double radiusQuantile = 0.95; // of the points inside the contour, per stretch
    int profileStretches = 8;     // the radius profile's stretches along the length
    double maxAspect = 20.0;
    double gap = 0.0; // with an obstacle: clearance, model units (0: 5% of the root radius)
    // The share of roots the axis starts behind (0: at the roots' mean).
    double rootsUpstream = 0.95;
};

struct FittedCluster {
    ClusterShape shape;
    std::vector<uint32_t> strands; // the model's strands it holds
    double length = 0.0;           // of its axis
    double meanRadius = 0.0;       // the profile's mean (normal axis)
    double axisDeviation = 0.0;    // largest distance of the strands' mean from the trajectory
    bool pushedOut = false;        // the obstacle moved its axis
};

FittedCluster fitCluster(const StrandModel& model, const std::vector<size_t>& firstPoints,
                         std::vector<uint32_t> members, const ClusterFitOptions& options,
                         const Obstacle* obstacle = nullptr);

// A lock's strands in its cluster's texture space, [0, 1]³ (x along the
// root normal, y along the binormal, z = u), each with the model's width.
struct MappedLock {
    std::vector<std::vector<glm::dvec3>> lines;
    std::vector<double> widths; // model units, per line
    size_t pointsInside = 0, pointsPulledIn = 0, pointsCut = 0;
    size_t strandsDropped = 0; // under two points left inside the cluster's length
};

MappedLock mapIntoCluster(const StrandModel& model, const std::vector<size_t>& firstPoints,
                          const FittedCluster& cluster);

// A cylinder's axis sampled for nearest-point searches (`g` must outlive
// it). `hint` is the sample to search near (−1: all of them), updated to the
// one found, so a strand's points each search a few samples.
class AxisTable {
  public:
    explicit AxisTable(const GeneralizedCylinder& g, int samples = 256);
    // (u, x, y): the arc-length fraction of p's nearest axis point (outside
    // [0, 1] past the ends) and p's offset along that frame's normal and
    // binormal.
    glm::dvec3 locate(const glm::dvec3& p, int& hint) const;
    // p in the cylinder's texture space (the mapping above, without the
    // pulling in or the cut); `rho` its elliptical radius.
    glm::dvec3 toTexture(const glm::dvec3& p, int& hint, double* rho = nullptr) const;

  private:
    const GeneralizedCylinder& m_g;
    std::vector<Frame> m_frames;
    std::vector<double> m_u;
};

} // namespace vkh::fit
