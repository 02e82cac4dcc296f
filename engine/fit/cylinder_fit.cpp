#include "engine/fit/cylinder_fit.h"

#include "texelgen/cardinal_spline.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

namespace vkh::fit {

namespace {

constexpr int kAxisSamples = 33; // mean points along a lock (32 stretches)
constexpr double kSupport = 8.0; // strands a mean step needs to be followed fully

double quantile(std::vector<double> v, double q) {
    if (v.empty())
        return 0.0;
    const size_t k = std::min(v.size() - 1, size_t(std::floor(q * double(v.size() - 1) + 0.5)));
    std::nth_element(v.begin(), v.begin() + long(k), v.end());
    return v[k];
}

std::vector<glm::dvec3> strandPoints(const StrandModel& m, const std::vector<size_t>& first,
                                     uint32_t s) {
    std::vector<glm::dvec3> p(m.counts[s]);
    for (uint32_t k = 0; k < m.counts[s]; ++k)
        p[k] = glm::dvec3(m.points[first[s] + k]);
    return p;
}

// The points of a polyline at arc lengths 0, step, 2·step, … up to `limit`
// samples or its length, whichever ends first.
void pointsAtLengths(const std::vector<glm::dvec3>& p, double step, int limit,
                     std::vector<glm::dvec3>& out) {
    out.clear();
    double along = 0.0; // arc length at p[seg]
    size_t seg = 0;
    for (int j = 0; j < limit; ++j) {
        const double s = step * j;
        while (seg + 1 < p.size() && along + glm::length(p[seg + 1] - p[seg]) < s) {
            along += glm::length(p[seg + 1] - p[seg]);
            ++seg;
        }
        if (seg + 1 >= p.size()) {
            if (j == 0)
                out.push_back(p[0]);
            return;
        }
        const double d = glm::length(p[seg + 1] - p[seg]);
        out.push_back(glm::mix(p[seg], p[seg + 1], d > 0.0 ? (s - along) / d : 0.0));
    }
}

// The largest distance from any of `targets` to the spline (sampled densely).
double splineDeviation(const texelgen::CardinalSpline& s, const std::vector<glm::dvec3>& targets) {
    std::vector<glm::dvec3> dense;
    const int n = s.segmentCount() * 24;
    for (int k = 0; k <= n; ++k)
        dense.push_back(s.position(s.maxParameter() * k / n));
    double worst = 0.0;
    for (const glm::dvec3& t : targets) {
        double d = std::numeric_limits<double>::infinity();
        for (size_t k = 0; k + 1 < dense.size(); ++k) {
            const glm::dvec3 e = dense[k + 1] - dense[k];
            const double len2 = glm::dot(e, e);
            const double w =
                len2 > 0.0 ? std::clamp(glm::dot(t - dense[k], e) / len2, 0.0, 1.0) : 0.0;
            d = std::min(d, glm::length(t - (dense[k] + w * e)));
        }
        worst = std::max(worst, d);
    }
    return worst;
}

} // namespace

AxisTable::AxisTable(const GeneralizedCylinder& g, int samples) : m_g(g) {
    for (int i = 0; i < samples; ++i) {
        m_u.push_back(double(i) / (samples - 1));
        m_frames.push_back(g.frameAt(m_u.back()));
    }
}

glm::dvec3 AxisTable::locate(const glm::dvec3& p, int& hint) const {
    const GeneralizedCylinder& g = m_g;
    const std::vector<Frame>& frames = m_frames;
    const std::vector<double>& us = m_u;
    const int n = int(frames.size());
    int lo = 0, hi = n - 1;
    if (hint >= 0)
        lo = std::max(0, hint - 24), hi = std::min(n - 1, hint + 24);
    int best = lo;
    double bestD = std::numeric_limits<double>::infinity();
    for (int i = lo; i <= hi; ++i) {
        const glm::dvec3 d = p - frames[size_t(i)].origin;
        const double e = glm::dot(d, d);
        if (e < bestD)
            bestD = e, best = i;
    }
    hint = best;
    const Frame& f0 = frames[size_t(best)];
    double u =
        us[size_t(best)] + glm::dot(p - f0.origin, f0.tangent) / std::max(g.length(), 1e-300);
    // Between the neighbouring samples, except past the ends.
    if (best > 0)
        u = std::max(u, us[size_t(best - 1)]);
    if (best < n - 1)
        u = std::min(u, us[size_t(best + 1)]);
    const Frame f = g.frameAt(std::clamp(u, 0.0, 1.0));
    glm::dvec3 d = p - f.origin;
    d -= glm::dot(d, f.tangent) * f.tangent;
    return {u, glm::dot(d, f.normal), glm::dot(d, f.binormal)};
}

glm::dvec3 AxisTable::toTexture(const glm::dvec3& p, int& hint, double* rhoOut) const {
    const glm::dvec3 l = locate(p, hint);
    const double u = l.x;
    const ClusterShape& s = m_g.shape();
    const double r = m_g.radiusAt(u);
    // The contour's (x − bend·y²/2, y) undone; bend and twist together are
    // not supported (the fit makes one or the other).
    const double x = (l.y + 0.5 * s.bend * l.z * l.z) / r, y = l.z / (r * s.aspect);
    const double rho = std::sqrt(x * x + y * y);
    if (rhoOut)
        *rhoOut = rho;
    // surfacePoint's contour angle is the texture's plus the twist at u.
    const glm::dvec2 st =
        contourTexCoord(std::atan2(y, x) - s.twist * std::clamp(u, 0.0, 1.0), rho);
    return {st, u};
}

// A 2×2 covariance's ellipse: its long axis's angle and the variances
// along its long and short axes.
struct Ellipse {
    double angle, big, small;
};
Ellipse ellipseOf(double xx, double yy, double xy) {
    const double mid = 0.5 * (xx + yy), half = std::hypot(0.5 * (xx - yy), xy);
    return {0.5 * std::atan2(2.0 * xy, xx - yy), mid + half, mid - half};
}

// How the cross-section turns along the lock (radians, root to tip): the
// long axis of the offsets' ellipse in each stretch of the length, unwrapped
// (an axis, so modulo π), fitted by a line through the stretches whose
// cross-section is elongated (weighted by how much, and by their points).
// A round lock has no long axis to follow, and a turn under kMinTwist is
// noise: 0 for both.
double fitTwist(const std::vector<glm::dvec3>& offsets, int stretches) {
    constexpr double kPi = 3.14159265358979323846, kMinTwist = 0.25, kMinElongation = 0.3;
    struct Stretch {
        double xx = 0, yy = 0, xy = 0, u = 0, n = 0;
    };
    std::vector<Stretch> st(size_t(std::max(stretches, 1)));
    for (const glm::dvec3& l : offsets) {
        Stretch& b = st[std::min(st.size() - 1, size_t(std::max(0.0, l.x) * double(st.size())))];
        b.xx += l.y * l.y, b.yy += l.z * l.z, b.xy += l.y * l.z, b.u += l.x, b.n += 1.0;
    }
    std::vector<double> us, angles, weights;
    for (const Stretch& b : st) {
        if (b.n < 8.0)
            continue;
        const Ellipse e = ellipseOf(b.xx / b.n, b.yy / b.n, b.xy / b.n);
        const double mid = 0.5 * (e.big + e.small), half = 0.5 * (e.big - e.small);
        const double elongation = mid > 0.0 ? half / mid : 0.0; // 0 round … 1 a line
        if (elongation < kMinElongation)
            continue;
        double a = e.angle;
        if (!angles.empty()) // the nearer of a + kπ to the stretch before
            a += kPi * std::round((angles.back() - a) / kPi);
        us.push_back(b.u / b.n), angles.push_back(a), weights.push_back(elongation * b.n);
    }
    if (angles.size() < 3)
        return 0.0;
    double sw = 0, su = 0, sa = 0, suu = 0, sua = 0;
    for (size_t i = 0; i < angles.size(); ++i) {
        const double w = weights[i];
        sw += w, su += w * us[i], sa += w * angles[i], suu += w * us[i] * us[i],
            sua += w * us[i] * angles[i];
    }
    const double det = sw * suu - su * su;
    if (!(det > 1e-12 * sw * sw))
        return 0.0;
    const double slope = (sw * sua - su * sa) / det;
    return std::fabs(slope) < kMinTwist ? 0.0 : slope;
}

FittedCluster fitCluster(const StrandModel& model, const std::vector<size_t>& firstPoints,
                         std::vector<uint32_t> members, const ClusterFitOptions& o,
                         const Obstacle* obstacle) {
    FittedCluster out;
    out.strands = std::move(members);
    std::vector<std::vector<glm::dvec3>> lines;
    std::vector<double> lengths;
    for (uint32_t s : out.strands) {
        lines.push_back(strandPoints(model, firstPoints, s));
        double len = 0.0;
        for (size_t k = 1; k < lines.back().size(); ++k)
            len += glm::length(lines.back()[k] - lines.back()[k - 1]);
        lengths.push_back(len);
    }
    // 1. The mean at equal arc lengths, out to the length quantile.
    const double length = std::max(quantile(lengths, o.lengthQuantile), 1e-12);
    const double step = length / (kAxisSamples - 1);
    // The root is the roots' mean; each next point adds the mean step of
    // the strands that reach it — not their mean position, which jumps
    // sideways wherever a strand ends and leaves the average.
    std::vector<glm::dvec3> sum(kAxisSamples, glm::dvec3(0.0));
    std::vector<double> count(kAxisSamples, 0.0);
    std::vector<std::vector<glm::dvec3>> samples(lines.size());
    for (size_t i = 0; i < lines.size(); ++i) {
        pointsAtLengths(lines[i], step, kAxisSamples, samples[i]);
        for (size_t j = 0; j < samples[i].size(); ++j)
            sum[j] += j == 0 ? samples[i][0] : samples[i][j] - samples[i][j - 1], count[j] += 1.0;
    }
    // Where only a few strands reach (a lock's longest tips), their mean
    // step is one strand's own wave or curl, and an axis that followed it
    // looped, its cross-sections folding into a flat card; there the step
    // keeps the lock's last direction, leaning towards those strands by
    // their share of kSupport.
    const double support = std::min(kSupport, double(lines.size()));
    std::vector<glm::dvec3> mean;
    glm::dvec3 last(0.0);
    for (int j = 0; j < kAxisSamples; ++j) {
        const double n = count[size_t(j)];
        if (!(n > 0.0))
            continue;
        if (j == 0) {
            mean.push_back(sum[0] / n);
            continue;
        }
        glm::dvec3 d = sum[size_t(j)] / n;
        if (n < support && mean.size() >= 2)
            d = (sum[size_t(j)] + (support - n) * last) / support;
        mean.push_back(mean.back() + d);
        last = d;
    }
    if (mean.size() < 2) // every strand a point: a stub along +y of the lock's size
        mean = {mean.front(), mean.front() + glm::dvec3(0.0, -1e-3, 0.0)};
    // The strands' spread about it, for the tolerance.
    double spread2 = 0.0, spreadN = 0.0;
    for (const auto& s : samples)
        for (size_t j = 0; j < s.size() && j < mean.size(); ++j)
            spread2 += glm::dot(s[j] - mean[j], s[j] - mean[j]), spreadN += 1.0;
    const double spread = std::sqrt(spread2 / std::max(spreadN, 1.0));
    const double tol = std::max(o.axisError * spread, 1e-6 * length);
    // Roots upstream of the roots' mean (a lock leaving a parting sideways
    // has its roots spread along its run): the axis starts back where the
    // first of them begin, so that their hair is inside the cluster rather
    // than squeezed onto its first cross-section, which left a bare band of
    // scalp along partings. Back along the axis's first step, no further
    // than the lock's spread, and (with a head) only where that point keeps
    // to the scalp: a lock whose roots string along a hairline would start
    // in the air.
    if (o.rootsUpstream > 0.0 && glm::length(mean[1] - mean[0]) > 0.0) {
        const glm::dvec3 dir = glm::normalize(mean[1] - mean[0]);
        std::vector<double> back;
        for (const auto& line : lines)
            back.push_back(glm::dot(line.front() - mean[0], dir));
        const double reach = std::min(-quantile(back, 1.0 - o.rootsUpstream), spread);
        const glm::dvec3 start = mean[0] - reach * dir;
        const bool onScalp =
            !obstacle || std::fabs(obstacle->closest(start).distance) <=
                             std::fabs(obstacle->closest(mean[0]).distance) + 0.25 * reach;
        if (reach > 0.5 * step && onScalp)
            mean.insert(mean.begin(), start);
    }

    // 2. The fewest control points (on the mean, evenly) that follow it.
    ClusterShape& shape = out.shape;
    shape.tension = 0.0;
    shape.frames = FrameMethod::kRotationMinimizing;
    const int most = std::min<int>(o.maxControlPoints, int(mean.size()));
    for (int p = 2; p <= most; ++p) {
        shape.trajectory.clear();
        for (int i = 0; i < p; ++i)
            shape.trajectory.push_back(
                mean[size_t(std::lround(double(i) * double(mean.size() - 1) / (p - 1)))]);
        texelgen::CardinalSpline spline(shape.trajectory, 0.0);
        out.axisDeviation = splineDeviation(spline, mean);
        if (out.axisDeviation <= tol)
            break;
    }

    // 3. The cross-section, from the offsets in the rotation-minimizing
    // frame; twice: the first pass moves the control points to the middle of
    // the strands' extent across (a lock on a head is one-sided about its
    // mean, and a contour centred on the mean stands off the hair), the
    // second fits the contour about the moved axis.
    shape.rootRadius = shape.tipRadius = std::max(spread, 1e-3 * length);
    for (int fitPass = 0; fitPass < 2; ++fitPass) {
        shape.startNormal = glm::dvec3(0.0);
        shape.bend = 0.0;
        shape.radiusProfile.clear();
        std::vector<glm::dvec3> offsets; // (u, x, y)
        const GeneralizedCylinder base(shape);
        const AxisTable table(base);
        for (const auto& line : lines) {
            int hint = -1;
            for (const glm::dvec3& q : line) {
                const glm::dvec3 l = table.locate(q, hint);
                if (l.x < 0.0 || l.x > 1.0)
                    continue;
                offsets.push_back(l);
            }
        }
        if (fitPass == 0) {
            // Each control point to the middle of the offsets' 5–95% range
            // near it, along both axes of its frame.
            const size_t n = shape.trajectory.size();
            std::vector<std::vector<double>> xs(n), ys(n);
            for (const glm::dvec3& l : offsets) {
                const size_t i = std::min(n - 1, size_t(std::lround(l.x * double(n - 1))));
                xs[i].push_back(l.y), ys[i].push_back(l.z);
            }
            for (size_t i = 0; i < n; ++i) {
                if (xs[i].size() < 8)
                    continue;
                const double cx = 0.5 * (quantile(xs[i], 0.05) + quantile(xs[i], 0.95));
                const double cy = 0.5 * (quantile(ys[i], 0.05) + quantile(ys[i], 0.95));
                const Frame f = base.frameAt(double(i) / double(n - 1));
                // By no more than the lock's spread: near a lock's ends few
                // strands may span a wide range (roots strung along a
                // hairline), and the whole move stood its start off the head.
                const double move = std::hypot(cx, cy), share = std::min(1.0, spread / move);
                if (move > 0.0)
                    shape.trajectory[i] += share * (cx * f.normal + cy * f.binormal);
            }
            continue;
        }
        const Frame root = base.frameAt(0.0);
        const double twist = fitTwist(offsets, o.profileStretches);
        shape.twist = twist;
        // The cross-section's covariance with each offset turned back by
        // the twist at its u, so that a twisted ribbon reads as the ribbon
        // it is, not as a round lock.
        double cxx = 0.0, cyy = 0.0, cxy = 0.0, n = 0.0;
        for (const glm::dvec3& l : offsets) {
            const double a = -twist * l.x, ca = std::cos(a), sa = std::sin(a);
            const double x = ca * l.y - sa * l.z, y = sa * l.y + ca * l.z;
            cxx += x * x, cyy += y * y, cxy += x * y, n += 1.0;
        }
        double phi = 0.0, aspect = 1.0, big = 0.0;
        if (n > 0.0) {
            const Ellipse e = ellipseOf(cxx / n, cyy / n, cxy / n);
            big = e.big;
            const double small = e.small;
            phi = e.angle + 0.5 * 3.14159265358979323846; // the normal along the short axis
            aspect = small > 0.0 ? std::sqrt(big / small) : o.maxAspect;
            aspect = std::clamp(aspect, 1.0, o.maxAspect);
        }
        shape.startNormal = std::cos(phi) * root.normal + std::sin(phi) * root.binormal;
        // The rotated, twisted frame turns every offset by −(phi + twist·u).
        for (glm::dvec3& l : offsets) {
            const double a = phi + twist * l.x, c = std::cos(a), s = std::sin(a);
            l = {l.x, c * l.y + s * l.z, -s * l.y + c * l.z};
        }
        // A lock lying on a head is a curved sheet: its short-axis offset
        // grows as the square of the long-axis one, x ≈ a + k·y². The
        // contour bends by −2k (x − bend·y²/2), so it wraps round the head
        // instead of standing off it at its edges; the aspect is then the
        // unbent spread's.
        // (Bend and twist do not go together: a twisted lock keeps its
        // ellipse.)
        if (aspect > 1.5 && twist == 0.0) {
            double sy2 = 0, sy4 = 0, sx = 0, sxy2 = 0, m = 0;
            for (const glm::dvec3& l : offsets) {
                const double y2 = l.z * l.z;
                sy2 += y2, sy4 += y2 * y2, sx += l.y, sxy2 += l.y * y2, m += 1.0;
            }
            const double det = m * sy4 - sy2 * sy2;
            if (det > 0.0) {
                const double k = (m * sxy2 - sy2 * sx) / det;
                // No more than a half turn across the lock's width.
                const double wide = std::sqrt(std::max(big, 0.0)) * 2.0;
                shape.bend =
                    std::clamp(-2.0 * k, -1.0 / std::max(wide, 1e-12), 1.0 / std::max(wide, 1e-12));
                double ux = 0, uy = 0;
                for (glm::dvec3& l : offsets) {
                    l.y += 0.5 * shape.bend * l.z * l.z;
                    ux += l.y * l.y, uy += l.z * l.z;
                }
                aspect = ux > 0.0 ? std::clamp(std::sqrt(uy / ux), 1.0, o.maxAspect) : o.maxAspect;
            }
        }
        shape.aspect = aspect;
        std::vector<std::vector<double>> radii(size_t(o.profileStretches));
        for (const glm::dvec3& l : offsets) {
            const double x = l.y, y = l.z;
            const size_t b =
                std::min(size_t(o.profileStretches - 1), size_t(l.x * o.profileStretches));
            radii[b].push_back(std::hypot(x, y / aspect));
        }
        std::vector<double> r(radii.size(), -1.0);
        double largest = 0.0;
        for (size_t b = 0; b < radii.size(); ++b)
            if (radii[b].size() >= 8)
                r[b] = quantile(std::move(radii[b]), o.radiusQuantile),
                largest = std::max(largest, r[b]);
        // Stretches with too few points take their neighbour's radius.
        for (int pass = 0; pass < 2; ++pass)
            for (size_t b = 0; b < r.size(); ++b) {
                const size_t nb = pass == 0 ? b : r.size() - 1 - b;
                if (r[nb] < 0.0) {
                    const size_t from =
                        pass == 0 ? (nb > 0 ? nb - 1 : nb) : std::min(nb + 1, r.size() - 1);
                    r[nb] = r[from];
                }
            }
        const double floor = std::max(0.05 * largest, 1e-3 * length);
        shape.radiusProfile.clear();
        for (size_t b = 0; b < r.size(); ++b) {
            const double rb = std::max(r[b] < 0.0 ? spread : r[b], floor);
            if (b == 0)
                shape.radiusProfile.push_back({0.0, rb});
            shape.radiusProfile.push_back({(double(b) + 0.5) / double(r.size()), rb});
            if (b + 1 == r.size())
                shape.radiusProfile.push_back({1.0, rb});
        }
        shape.rootRadius = shape.radiusProfile.front().y;
        shape.tipRadius = shape.radiusProfile.back().y;
        double total = 0.0;
        for (size_t b = 1; b + 1 < shape.radiusProfile.size(); ++b)
            total += shape.radiusProfile[b].y;
        out.meanRadius = total / double(r.size());
    }

    // 4. The axis out of the head. Only the axis: a lock lying on a head
    // is about as thick as it is wide, and pushing its whole contour out
    // (growth's clearObstacle) lifts the hair off the scalp by its radius —
    // the silhouette's IoU with the strands fell from 0.97 to 0.70 on the
    // Blender groom (docs/fitting.md). The contour's empty side may dip into
    // the scalp; the strands, and so the density, stay where they were.
    if (obstacle) {
        const double gap = o.gap > 0.0 ? o.gap : 0.05 * shape.rootRadius;
        for (int iter = 0; iter < 8; ++iter) {
            bool moved = false;
            const GeneralizedCylinder g(shape);
            const size_t n = shape.trajectory.size();
            for (size_t i = 0; i < n; ++i) {
                // The axis at and halfway after each control point.
                for (double half : {0.0, 0.5}) {
                    if (half > 0.0 && i + 1 == n)
                        break;
                    const double u = (double(i) + half) / double(n - 1);
                    const glm::dvec3 p = g.frameAt(u).origin;
                    const SurfacePoint sp = obstacle->closest(p);
                    if (sp.distance >= 0.75 * gap)
                        continue;
                    const glm::dvec3 push = (gap - sp.distance) * sp.normal;
                    shape.trajectory[i] += (half > 0.0 ? 0.5 : 1.0) * push;
                    if (half > 0.0)
                        shape.trajectory[i + 1] += 0.5 * push;
                    moved = out.pushedOut = true;
                }
            }
            if (!moved)
                break;
        }
    }
    out.length = GeneralizedCylinder(shape).length();
    return out;
}

MappedLock mapIntoCluster(const StrandModel& model, const std::vector<size_t>& firstPoints,
                          const FittedCluster& cluster) {
    MappedLock out;
    const GeneralizedCylinder g(cluster.shape);
    const AxisTable table(g);
    constexpr double kInside = 0.995; // pulled-in points stop just inside the contour
    constexpr double kTop = 0.9999;   // the cube's far faces belong to no cell
    for (uint32_t s : cluster.strands) {
        const size_t a = firstPoints[s];
        const double width =
            model.thickness.empty() ? model.defaultThickness : double(model.thickness[a]);
        std::vector<glm::dvec3> line;
        auto flush = [&] {
            if (line.size() >= 2) {
                out.lines.push_back(std::move(line));
                out.widths.push_back(width);
            }
            line.clear();
        };
        const size_t linesBefore = out.lines.size();
        int hint = -1;
        for (uint32_t k = 0; k < model.counts[s]; ++k) {
            double rho = 0.0;
            glm::dvec3 t = table.toTexture(glm::dvec3(model.points[a + k]), hint, &rho);
            if (t.z > 1.0) { // past the tip
                ++out.pointsCut;
                flush();
                continue;
            }
            if (rho > kInside) {
                t.x = 0.5 + (t.x - 0.5) * kInside / rho;
                t.y = 0.5 + (t.y - 0.5) * kInside / rho;
                if (rho > 1.0)
                    ++out.pointsPulledIn;
            }
            if (rho <= 1.0)
                ++out.pointsInside;
            t.z = std::clamp(t.z, 0.0, kTop);
            line.push_back(t);
        }
        flush();
        if (out.lines.size() == linesBefore)
            ++out.strandsDropped;
    }
    return out;
}

} // namespace vkh::fit
