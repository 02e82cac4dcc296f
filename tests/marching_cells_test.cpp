#include "common/rng.h"
#include "texelgen/marching_cells.h"
#include "texelgen/recipe.h"
#include "texelgen/texel_volume.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <map>
#include <numbers>
#include <set>

using namespace vkh;
using namespace vkh::texelgen;

namespace {
using Cell = std::array<uint32_t, 3>;

// Cell sequence (consecutive duplicates merged) from dense sampling.
std::vector<Cell> sampledSequence(const CardinalSpline& s, GridDims dims, int perSegment) {
    std::vector<Cell> seq;
    bool lastInside = false;
    for (int k = 0; k < s.segmentCount(); ++k)
        for (int i = 0; i < perSegment; ++i) {
            // Offset samples so none lands on a segment end exactly.
            double u = (i + 0.5) / perSegment;
            glm::dvec3 p = s.segment(k).position(u);
            Cell c;
            bool inside = true;
            for (int a = 0; a < 3; ++a) {
                double f = std::floor(p[a] * dims[a]);
                inside = inside && f >= 0 && f < dims[a];
                c[size_t(a)] = inside ? uint32_t(f) : 0;
            }
            if (inside && (!lastInside || seq.empty() || seq.back() != c))
                seq.push_back(c);
            lastInside = inside;
        }
    return seq;
}

// Visits shorter than `minLength` in parameter are left out: sampling at that
// spacing cannot see them (a curve clipping a cell's corner), though they are real.
std::vector<Cell> marchedSequence(const CardinalSpline& s, GridDims dims, double minLength = 0.0) {
    std::vector<Cell> seq;
    double lastEnd = -1.0;
    for (const auto& r : marchCells(s, dims)) {
        if (r.u1 - r.u0 < minLength)
            continue;
        // Two visits of one cell joined only by left-out slivers are one visit.
        bool joined = !seq.empty() && seq.back() == r.cell && r.u0 - lastEnd < 2.0 * minLength;
        if (!joined)
            seq.push_back(r.cell);
        lastEnd = r.u1;
    }
    return seq;
}

// The curly preset's helix, moved inside the cube.
std::vector<glm::dvec3> helixPoints() {
    SeedStrand seed;
    seed.preset = "curly";
    EXPECT_TRUE(resolvePreset(seed));
    std::vector<glm::dvec3> pts;
    for (auto p : seed.points)
        pts.push_back(p + glm::dvec3(0.6, 0.45, 0.0));
    return pts;
}

void expectMatchesSampling(const CardinalSpline& s, GridDims dims, const char* what) {
    const int perSegment = 20000;
    auto marched = marchedSequence(s, dims, 2.0 / perSegment);
    auto sampled = sampledSequence(s, dims, perSegment);
    ASSERT_FALSE(marched.empty()) << what;
    EXPECT_EQ(marched, sampled) << what << ": " << marched.size() << " vs " << sampled.size();
    // And the set of cells equals the brute-force test of every cell.
    std::set<Cell> a;
    for (const auto& r : marchCells(s, dims))
        a.insert(r.cell);
    auto brute = bruteForceCells(s, dims);
    std::set<Cell> b(brute.begin(), brute.end());
    EXPECT_EQ(a, b) << what;
}
} // namespace

TEST(MarchingCells, StraightAxisAligned) {
    expectMatchesSampling(CardinalSpline({{0.3, 0.6, 0.0}, {0.3, 0.6, 1.0}}, 0.0), {16, 16, 16},
                          "vertical");
    auto runs = marchCells(CardinalSpline({{0.3, 0.6, 0.0}, {0.3, 0.6, 1.0}}, 0.0), {16, 16, 16});
    EXPECT_EQ(runs.size(), 16u); // z = 1 belongs to no cell
}

TEST(MarchingCells, StraightDiagonal) {
    expectMatchesSampling(CardinalSpline({{0.05, 0.1, 0.02}, {0.93, 0.81, 0.97}}, 0.0),
                          {16, 12, 20}, "diagonal");
}

TEST(MarchingCells, LyingInAWallPlane) {
    // x = 0.5 is a wall at n = 4: the coordinate cubic is identically zero.
    expectMatchesSampling(CardinalSpline({{0.5, 0.1, 0.1}, {0.5, 0.9, 0.8}}, 0.0), {4, 4, 4},
                          "in-plane");
}

TEST(MarchingCells, ThroughCellCorners) {
    // Passes exactly through the grid corners (0.25,0.25,0.25), (0.5,...), ...
    CardinalSpline s({{0.1, 0.1, 0.1}, {0.9, 0.9, 0.9}}, 0.0);
    expectMatchesSampling(s, {4, 4, 4}, "corners");
    auto seq = marchedSequence(s, {4, 4, 4});
    std::vector<Cell> expected{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
    EXPECT_EQ(seq, expected);
}

TEST(MarchingCells, HelicalStrand) {
    std::vector<glm::dvec3> pts = helixPoints();
    expectMatchesSampling(CardinalSpline(pts, 0.5), {24, 24, 24}, "helix");
}

TEST(MarchingCells, LeavesAndReentersTheCube) {
    // A wave around x = 0.9 with amplitude 0.2 exits through x = 1 and returns.
    std::vector<glm::dvec3> pts;
    for (int i = 0; i <= 16; ++i) {
        double z = i / 16.0;
        pts.push_back({0.9 + 0.2 * std::sin(2 * std::numbers::pi * 2 * z), 0.5, z});
    }
    CardinalSpline s(pts, 0.3);
    expectMatchesSampling(s, {16, 16, 16}, "re-entering");
    // Count the separate stretches inside the cube: the curve comes back.
    auto runs = marchCells(s, {16, 16, 16});
    int gaps = 0;
    for (size_t i = 1; i < runs.size(); ++i)
        gaps += runs[i].u0 > runs[i - 1].u1 + 1e-9;
    EXPECT_GE(gaps, 2);
}

TEST(MarchingCells, RandomSplinesMatchSamplingAndBruteForce) {
    Pcg32 rng(12, 3);
    for (int trial = 0; trial < 12; ++trial) {
        std::vector<glm::dvec3> pts;
        for (int i = 0; i < 5; ++i)
            pts.push_back({rng.uniform(-0.1, 1.1), rng.uniform(-0.1, 1.1), rng.uniform(-0.1, 1.1)});
        expectMatchesSampling(CardinalSpline(pts, rng.uniform(-0.5, 1.0)), {7, 9, 8}, "random");
    }
}

TEST(MarchingCells, StrandInsideOneCellUpdatesItOnce) {
    std::vector<CellVisit> visits;
    CardinalSpline s({{0.51, 0.52, 0.53}, {0.55, 0.56, 0.57}, {0.52, 0.58, 0.6}}, 0.0);
    marchStrand(s, {2, 2, 2}, 0.3f, visits);
    ASSERT_EQ(visits.size(), 1u);
    EXPECT_EQ(visits[0].cell, GridDims({2, 2, 2}).index(1, 1, 1));
    EXPECT_FLOAT_EQ(visits[0].opacity, 0.3f);
}

TEST(MarchingCells, CostGrowsWithCellsCrossedNotVolume) {
    CardinalSpline s({{0.05, 0.1, 0.02}, {0.93, 0.81, 0.97}}, 0.0);
    std::vector<CellVisit> v;
    size_t small = marchStrand(s, {16, 16, 16}, 1.0f, v);
    size_t big = marchStrand(s, {256, 256, 256}, 1.0f, v);
    // 16× the resolution, 4096× the cells: the work grows about 16×.
    EXPECT_NEAR(double(big) / double(small), 16.0, 3.0);
}

TEST(MarchingCells, TangentsMatchTheDerivative) {
    // A single helix, no filtering: every cell visited once stores the
    // normalised derivative at its visit (up to sign and snorm8 rounding).
    std::vector<glm::dvec3> pts = helixPoints();
    CardinalSpline s(pts, 0.5);
    GridDims dims{32, 32, 32};
    std::vector<std::vector<CellVisit>> visits(1);
    marchStrand(s, dims, 0.5f, visits[0]);
    auto tex = buildTexture(dims, visits, {FilterKind::kNone, 0.7}, 1);
    std::map<uint32_t, int> count;
    for (const auto& v : visits[0])
        ++count[v.cell];
    int checked = 0;
    for (const auto& r : marchCells(s, dims)) {
        uint32_t idx = dims.index(r.cell[0], r.cell[1], r.cell[2]);
        if (count[idx] != 1)
            continue;
        glm::dvec3 d = glm::normalize(s.derivative(0.5 * (r.u0 + r.u1)));
        const auto& t = tex.tangent[idx];
        glm::dvec3 got = glm::normalize(glm::dvec3{t[0] / 127.0, t[1] / 127.0, t[2] / 127.0});
        EXPECT_GT(std::fabs(glm::dot(got, d)), 0.999) << idx;
        EXPECT_GE(t[2], 0);   // canonical hemisphere
        EXPECT_EQ(t[3], 127); // one direction: fully coherent
        EXPECT_NEAR(tex.densityAt(r.cell[0], r.cell[1], r.cell[2]), 0.5, 1e-3);
        ++checked;
    }
    EXPECT_GT(checked, 50);
}

TEST(MarchingCells, OpacityByLengthAddsThePathLengthInCellWidths) {
    // Straight strands in an 8×8×32 grid: along z one cell a step, so both
    // ways agree; a diagonal one through x and z (an independent count: its
    // length in cell widths is √(8² + 32²) = 32.98) enters about 40 cells —
    // counted by visits it weighs 40 × the opacity, by length 32.98 ×.
    const GridDims dims{8, 8, 32};
    auto total = [&](glm::dvec3 a, glm::dvec3 b, bool byLength) {
        CardinalSpline s({a, b}, 0.0);
        std::vector<CellVisit> v;
        marchStrand(s, dims, 0.5f, v, byLength);
        double sum = 0.0;
        for (const CellVisit& c : v)
            sum += c.opacity;
        return std::make_pair(sum, v.size());
    };
    const auto [alongVisits, alongCells] = total({0.51, 0.52, 0.0}, {0.51, 0.52, 1.0}, false);
    const auto [alongLength, alongCells2] = total({0.51, 0.52, 0.0}, {0.51, 0.52, 1.0}, true);
    EXPECT_EQ(alongCells, 32u);
    EXPECT_EQ(alongCells2, 32u);
    EXPECT_NEAR(alongVisits, 16.0, 1e-5);
    EXPECT_NEAR(alongLength, 16.0, 1e-4);
    const auto [diagVisits, diagCells] = total({0.03, 0.52, 0.0}, {0.97, 0.52, 1.0}, false);
    const auto [diagLength, diagCells2] = total({0.03, 0.52, 0.0}, {0.97, 0.52, 1.0}, true);
    EXPECT_EQ(diagCells, diagCells2);
    EXPECT_NEAR(diagVisits, 0.5 * double(diagCells), 1e-5);
    EXPECT_NEAR(diagLength, 0.5 * std::sqrt(0.94 * 8.0 * 0.94 * 8.0 + 32.0 * 32.0), 1e-3);
    EXPECT_EQ(diagCells, 38u);
}
