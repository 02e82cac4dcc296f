#pragma once
// Real roots of cubic polynomials c3·u³ + c2·u² + c1·u + c0, used to find where
// a spline segment crosses a cell wall (thesis eq. 3.9).
//
// Method (exact to double precision, no stepping along the curve): the
// derivative's roots (a quadratic, solved in the cancellation-free form) cut the
// interval into monotone pieces; each piece holds at most one root, bracketed
// by a sign change and polished by safeguarded Newton/bisection to the last bit.
// A critical point where |f| is within the rounding bound of evaluating f is a
// double (touching) root. Leading coefficients that vanish degrade gracefully
// to the quadratic, linear and constant cases.
//
//   double r[3];
//   int n = cubicRootsInInterval({c0, c1, c2, c3}, 0.0, 1.0, r);  // sorted
#include <array>

namespace vkh::texelgen {

// Coefficients in increasing degree: {c0, c1, c2, c3}.
using Cubic = std::array<double, 4>;

double evalCubic(const Cubic& c, double u);

// Roots in [lo, hi], ascending, duplicates merged. Returns their count (0..3).
// An identically zero polynomial has no isolated roots and returns 0.
int cubicRootsInInterval(const Cubic& c, double lo, double hi, double out[3]);

// All real roots, ascending (multiple roots reported once). Returns 0..3.
int cubicRealRoots(const Cubic& c, double out[3]);

} // namespace vkh::texelgen
