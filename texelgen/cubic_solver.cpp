#include "texelgen/cubic_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vkh::texelgen {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Horner value and a bound on its rounding error (Higham, "Accuracy and
// Stability", eq. 5.3, with a safety factor): |f| below the bound is zero.
double evalWithBound(const Cubic& c, double u, double& bound) {
    double au = std::fabs(u);
    bound =
        8.0 * kEps *
        (((std::fabs(c[3]) * au + std::fabs(c[2])) * au + std::fabs(c[1])) * au + std::fabs(c[0]));
    return ((c[3] * u + c[2]) * u + c[1]) * u + c[0];
}

// Real roots of a·x² + b·x + c without catastrophic cancellation.
int quadraticRoots(double a, double b, double c, double out[2]) {
    if (a == 0.0) {
        if (b == 0.0)
            return 0;
        out[0] = -c / b;
        return 1;
    }
    double disc = b * b - 4.0 * a * c;
    if (disc < 0.0) {
        // Within rounding of zero counts as a double root.
        if (disc > -8.0 * kEps * (b * b + std::fabs(4.0 * a * c))) {
            out[0] = -b / (2.0 * a);
            return 1;
        }
        return 0;
    }
    double sq = std::sqrt(disc);
    double q = -0.5 * (b + std::copysign(sq, b));
    double r0 = q / a;
    double r1 = q != 0.0 ? c / q : r0;
    if (r0 > r1)
        std::swap(r0, r1);
    out[0] = r0;
    if (r1 == r0)
        return 1;
    out[1] = r1;
    return 2;
}

// f is monotone on [a, b] and changes sign: find the root to the last bit.
double polishBracketed(const Cubic& c, double a, double b, double fa) {
    double x = 0.5 * (a + b);
    for (int it = 0; it < 200; ++it) {
        double bound;
        double fx = evalWithBound(c, x, bound);
        if (fx == 0.0)
            return x;
        if ((fx < 0.0) == (fa < 0.0)) {
            a = x;
            fa = fx;
        } else {
            b = x;
        }
        double d = (3.0 * c[3] * x + 2.0 * c[2]) * x + c[1];
        double nx = d != 0.0 ? x - fx / d : 0.5 * (a + b);
        // Newton only while it stays strictly inside the bracket.
        if (!(nx > a && nx < b))
            nx = 0.5 * (a + b);
        double mid = a + 0.5 * (b - a); // equals an end once a and b are adjacent doubles
        if (nx == x || b - a <= 2.0 * kEps * std::max(std::fabs(a), std::fabs(b)) || mid == a ||
            mid == b) {
            return nx;
        }
        x = nx;
    }
    return x;
}

} // namespace

double evalCubic(const Cubic& c, double u) {
    return ((c[3] * u + c[2]) * u + c[1]) * u + c[0];
}

int cubicRootsInInterval(const Cubic& c, double lo, double hi, double out[3]) {
    if (!(lo <= hi))
        return 0;
    // Breakpoints: the interval ends and the critical points inside it.
    double crit[2];
    int nc = quadraticRoots(3.0 * c[3], 2.0 * c[2], c[1], crit);
    double pts[4];
    int np = 0;
    pts[np++] = lo;
    for (int i = 0; i < nc; ++i)
        if (crit[i] > lo && crit[i] < hi)
            pts[np++] = crit[i];
    pts[np++] = hi;

    int n = 0;
    auto push = [&](double r) {
        if (n > 0 && r <= out[n - 1])
            return; // merged duplicate (a root shared by two pieces)
        if (n < 3)
            out[n++] = r;
    };
    double bound0;
    double f0 = evalWithBound(c, pts[0], bound0);
    bool zero0 = std::fabs(f0) <= bound0;
    if (zero0 && (c[3] != 0.0 || c[2] != 0.0 || c[1] != 0.0 || c[0] != 0.0))
        push(pts[0]);
    for (int i = 1; i < np; ++i) {
        double bound1;
        double f1 = evalWithBound(c, pts[i], bound1);
        bool zero1 = std::fabs(f1) <= bound1;
        bool identicallyZero = c[3] == 0.0 && c[2] == 0.0 && c[1] == 0.0 && c[0] == 0.0;
        if (identicallyZero)
            return 0;
        if (!zero0 && !zero1 && ((f0 < 0.0) != (f1 < 0.0))) {
            push(polishBracketed(c, pts[i - 1], pts[i], f0));
        }
        if (zero1)
            push(pts[i]);
        f0 = f1;
        zero0 = zero1;
    }
    return n;
}

int cubicRealRoots(const Cubic& c, double out[3]) {
    // Cauchy's bound on the leading non-zero coefficient gives an interval that
    // holds every real root; the interval solver does the rest.
    int deg = 3;
    while (deg > 0 && c[static_cast<size_t>(deg)] == 0.0)
        --deg;
    if (deg == 0)
        return 0;
    double lead = std::fabs(c[static_cast<size_t>(deg)]);
    double m = 0.0;
    for (int i = 0; i < deg; ++i)
        m = std::max(m, std::fabs(c[static_cast<size_t>(i)]) / lead);
    double r = 1.0 + m;
    if (!std::isfinite(r))
        r = std::numeric_limits<double>::max();
    return cubicRootsInInterval(c, -r, r, out);
}

} // namespace vkh::texelgen
