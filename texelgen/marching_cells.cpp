#include "texelgen/marching_cells.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace vkh::texelgen {
namespace {

// Range of one coordinate over a segment, u in [0, 1].
void coordinateRange(const SplineSegment& seg, int axis, double& lo, double& hi) {
    Cubic c = seg.axisCubic(axis, 0.0);
    lo = std::min(c[0], evalCubic(c, 1.0));
    hi = std::max(c[0], evalCubic(c, 1.0));
    Cubic d{c[1], 2.0 * c[2], 3.0 * c[3], 0.0};
    double r[3];
    int n = cubicRootsInInterval(d, 0.0, 1.0, r);
    for (int i = 0; i < n; ++i) {
        double v = evalCubic(c, r[i]);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
}

bool cellOf(glm::dvec3 p, GridDims dims, std::array<uint32_t, 3>& cell) {
    for (int a = 0; a < 3; ++a) {
        double f = std::floor(p[a] * dims[a]);
        if (!(f >= 0.0 && f < double(dims[a])))
            return false;
        cell[static_cast<size_t>(a)] = static_cast<uint32_t>(f);
    }
    return true;
}

// Parameter pieces shorter than this are crossings of several walls at one
// point (a corner or an edge): they hold no curve and are dropped.
constexpr double kMinPiece = 1e-12;

} // namespace

// Calls emit(cell, u0, u1) for each visit, in order along the strand.
template <class Emit> static size_t marchImpl(const CardinalSpline& s, GridDims dims, Emit&& emit) {
    size_t solved = 0;
    bool open = false;
    std::array<uint32_t, 3> cur{};
    double runStart = 0.0, runEnd = 0.0;
    std::vector<double> cuts;
    for (int k = 0; k < s.segmentCount(); ++k) {
        const SplineSegment& seg = s.segment(k);
        cuts.clear();
        cuts.push_back(0.0);
        for (int a = 0; a < 3; ++a) {
            double lo, hi;
            coordinateRange(seg, a, lo, hi);
            const double n = dims[a];
            // Walls i/n with i in [0, n] that the coordinate's range reaches.
            double first = std::max(0.0, std::ceil(lo * n));
            double last = std::min(n, std::floor(hi * n));
            for (double i = first; i <= last; i += 1.0) {
                double r[3];
                int m = cubicRootsInInterval(seg.axisCubic(a, i / n), 0.0, 1.0, r);
                ++solved;
                cuts.insert(cuts.end(), r, r + m);
            }
        }
        cuts.push_back(1.0);
        std::sort(cuts.begin(), cuts.end());
        for (size_t i = 0; i + 1 < cuts.size(); ++i) {
            double u0 = cuts[i], u1 = cuts[i + 1];
            if (u1 - u0 <= kMinPiece)
                continue;
            std::array<uint32_t, 3> cell;
            bool inside = cellOf(seg.position(0.5 * (u0 + u1)), dims, cell);
            double g0 = k + u0, g1 = k + u1;
            if (open && inside && cell == cur) {
                runEnd = g1;
                continue;
            }
            if (open)
                emit(cur, runStart, runEnd);
            open = inside;
            cur = cell;
            runStart = g0;
            runEnd = g1;
        }
    }
    if (open)
        emit(cur, runStart, runEnd);
    return solved;
}

std::vector<CellRun> marchCells(const CardinalSpline& s, GridDims dims) {
    std::vector<CellRun> runs;
    marchImpl(s, dims, [&](const std::array<uint32_t, 3>& c, double u0, double u1) {
        runs.push_back({c, u0, u1});
    });
    return runs;
}

size_t marchStrand(const CardinalSpline& s, GridDims dims, float opacity,
                   std::vector<CellVisit>& out, bool byLength) {
    const glm::dvec3 cells(dims.nx, dims.ny, dims.nz);
    return marchImpl(s, dims, [&](const std::array<uint32_t, 3>& c, double u0, double u1) {
        glm::dvec3 t = s.unitTangent(0.5 * (u0 + u1));
        // A run inside one cell is short: its chord is its length.
        const float k =
            byLength ? float(glm::length((s.position(u1) - s.position(u0)) * cells)) : 1.0f;
        out.push_back(
            {dims.index(c[0], c[1], c[2]), opacity * k, {float(t.x), float(t.y), float(t.z)}});
    });
}

std::vector<std::array<uint32_t, 3>> bruteForceCells(const CardinalSpline& s, GridDims dims) {
    std::vector<std::array<uint32_t, 3>> cells;
    // u-intervals of a segment where lo <= coordinate < hi, from the crossings.
    auto inside = [](const SplineSegment& seg, int a, double lo, double hi,
                     std::vector<std::pair<double, double>>& iv) {
        iv.clear();
        double cuts[8];
        int n = 0;
        cuts[n++] = 0.0;
        double r[3];
        int m = cubicRootsInInterval(seg.axisCubic(a, lo), 0.0, 1.0, r);
        for (int i = 0; i < m; ++i)
            cuts[n++] = r[i];
        m = cubicRootsInInterval(seg.axisCubic(a, hi), 0.0, 1.0, r);
        for (int i = 0; i < m; ++i)
            cuts[n++] = r[i];
        cuts[n++] = 1.0;
        // Insertion sort: at most 8 values (std::sort trips GCC 12's -Warray-bounds here).
        for (int i = 1; i < n; ++i)
            for (int j = i; j > 0 && cuts[j - 1] > cuts[j]; --j)
                std::swap(cuts[j - 1], cuts[j]);
        for (int i = 0; i + 1 < n; ++i) {
            if (cuts[i + 1] - cuts[i] <= kMinPiece)
                continue;
            double v = seg.position(0.5 * (cuts[i] + cuts[i + 1]))[a];
            if (v >= lo && v < hi)
                iv.push_back({cuts[i], cuts[i + 1]});
        }
    };
    std::vector<std::pair<double, double>> ix, iy, iz;
    for (uint32_t z = 0; z < dims.nz; ++z)
        for (uint32_t y = 0; y < dims.ny; ++y)
            for (uint32_t x = 0; x < dims.nx; ++x) {
                bool hit = false;
                for (int k = 0; k < s.segmentCount() && !hit; ++k) {
                    const SplineSegment& seg = s.segment(k);
                    inside(seg, 0, double(x) / dims.nx, double(x + 1) / dims.nx, ix);
                    if (ix.empty())
                        continue;
                    inside(seg, 1, double(y) / dims.ny, double(y + 1) / dims.ny, iy);
                    if (iy.empty())
                        continue;
                    inside(seg, 2, double(z) / dims.nz, double(z + 1) / dims.nz, iz);
                    for (auto a : ix)
                        for (auto b : iy)
                            for (auto c : iz) {
                                double lo = std::max({a.first, b.first, c.first});
                                double hi = std::min({a.second, b.second, c.second});
                                hit = hit || hi - lo > kMinPiece;
                            }
                }
                if (hit)
                    cells.push_back({x, y, z});
            }
    return cells;
}

} // namespace vkh::texelgen
