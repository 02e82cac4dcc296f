#pragma once
// Marching cells (thesis Algorithm 1): follows a strand from its root through
// every cell of an nx×ny×nz grid over the unit cube that it crosses.
//
// Per spline segment, the wall planes x = i/nx (and y, z) that the segment can
// reach are those inside the coordinate's range on the segment (found from the
// derivative's roots); each such plane's crossings are the exact roots of the
// cubic of eq. 3.9 (cubic_solver.h). Between consecutive crossings the curve
// stays in one cell, read off at the piece's midpoint — so no position error
// accumulates from cell to cell. Consecutive pieces in the same cell form one
// visit (a strand inside one cell updates it once); pieces outside the cube
// are skipped, so a strand that leaves and re-enters is followed. Work grows
// with the planes crossed, not with the volume. Cell i on an axis covers
// [i/n, (i+1)/n); the far faces x = 1 etc. belong to no cell.
//
//   std::vector<CellRun> runs = marchCells(spline, {64, 64, 64});
#include "texelgen/cardinal_spline.h"

#include <array>
#include <cstdint>
#include <vector>

namespace vkh::texelgen {

struct GridDims {
    uint32_t nx = 64, ny = 64, nz = 64;
    uint64_t cells() const { return uint64_t(nx) * ny * nz; }
    uint32_t index(uint32_t x, uint32_t y, uint32_t z) const { return x + nx * (y + ny * z); }
    uint32_t operator[](int a) const { return a == 0 ? nx : (a == 1 ? ny : nz); }
};

// One visit: cell coordinates and the global spline parameters where it
// starts and ends.
struct CellRun {
    std::array<uint32_t, 3> cell;
    double u0, u1;
};

std::vector<CellRun> marchCells(const CardinalSpline& s, GridDims dims);

// What a visit adds to its cell (Algorithm 1, UpdateTexelInfo).
struct CellVisit {
    uint32_t cell; // GridDims::index
    float opacity;
    float tangent[3]; // unit tangent at the visit's middle parameter
};

// Appends the visits of one strand; returns the number of wall crossings
// solved. byLength: each visit's opacity is `opacity` times the strand's
// chord through the cell in cell widths (Strand::opacityByLength).
size_t marchStrand(const CardinalSpline& s, GridDims dims, float opacity,
                   std::vector<CellVisit>& out, bool byLength = false);

// The cells a strand touches, found by testing every cell against every
// segment (exact interval arithmetic on the same cubics). Far slower; kept as
// the benchmark's baseline and as an independent check in the tests.
std::vector<std::array<uint32_t, 3>> bruteForceCells(const CardinalSpline& s, GridDims dims);

} // namespace vkh::texelgen
