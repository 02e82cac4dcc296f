#include "texelgen/poisson_disk.h"

#include "common/check.h"
#include "common/rng.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vkh::texelgen {
namespace {

// Background grid with cells of size d/√2, so each cell holds at most one point
// and a candidate only needs the 5×5 cells around it.
class DiskGrid {
  public:
    explicit DiskGrid(double d) : m_d2(d * d), m_cell(d / std::numbers::sqrt2) {
        m_n = std::max(1, static_cast<int>(std::ceil(1.0 / m_cell)));
        m_slots.assign(static_cast<size_t>(m_n) * static_cast<size_t>(m_n), -1);
    }
    int cellOf(double v) const { return std::clamp(static_cast<int>(v / m_cell), 0, m_n - 1); }
    bool fits(glm::dvec2 p, const std::vector<glm::dvec2>& pts) const {
        int cx = cellOf(p.x), cy = cellOf(p.y);
        for (int y = std::max(0, cy - 2); y <= std::min(m_n - 1, cy + 2); ++y)
            for (int x = std::max(0, cx - 2); x <= std::min(m_n - 1, cx + 2); ++x) {
                int i = m_slots[static_cast<size_t>(y * m_n + x)];
                if (i >= 0) {
                    glm::dvec2 q = pts[static_cast<size_t>(i)];
                    double dx = q.x - p.x, dy = q.y - p.y;
                    if (dx * dx + dy * dy < m_d2)
                        return false;
                }
            }
        return true;
    }
    void add(glm::dvec2 p, std::vector<glm::dvec2>& pts) {
        int slot = cellOf(p.y) * m_n + cellOf(p.x);
        VKH_ASSERT_EQ(m_slots[static_cast<size_t>(slot)], -1);
        m_slots[static_cast<size_t>(slot)] = static_cast<int>(pts.size());
        pts.push_back(p);
    }
    bool occupied(int x, int y) const { return m_slots[static_cast<size_t>(y * m_n + x)] >= 0; }
    int size() const { return m_n; }
    double cell() const { return m_cell; }

  private:
    double m_d2, m_cell;
    int m_n;
    std::vector<int> m_slots;
};

} // namespace

std::vector<glm::dvec2> poissonDisk(const PoissonSettings& s, uint64_t seed) {
    VKH_ASSERT(s.minDistance > 0.0);
    Pcg32 rng(seed, 0x5eed0001u);
    DiskGrid grid(s.minDistance);
    std::vector<glm::dvec2> pts;
    if (s.mode == PoissonMode::kDarts) {
        for (uint32_t i = 0; i < s.darts; ++i) {
            glm::dvec2 p{rng.uniform(), rng.uniform()};
            if (grid.fits(p, pts))
                grid.add(p, pts);
        }
        return pts;
    }
    // Bridson (2007): grow from active points by candidates in the annulus.
    const double d = s.minDistance;
    std::vector<size_t> active;
    grid.add({rng.uniform(), rng.uniform()}, pts);
    active.push_back(0);
    while (!active.empty()) {
        uint32_t pick = rng.below(static_cast<uint32_t>(active.size()));
        glm::dvec2 base = pts[active[pick]];
        bool placed = false;
        for (int k = 0; k < 30; ++k) {
            double ang = rng.uniform(0.0, 2.0 * std::numbers::pi);
            double r = d * std::sqrt(rng.uniform(1.0, 4.0)); // uniform in the annulus area
            glm::dvec2 c{base.x + r * std::cos(ang), base.y + r * std::sin(ang)};
            if (c.x < 0.0 || c.x >= 1.0 || c.y < 0.0 || c.y >= 1.0)
                continue;
            if (grid.fits(c, pts)) {
                active.push_back(pts.size());
                grid.add(c, pts);
                placed = true;
                break;
            }
        }
        if (!placed) {
            active[pick] = active.back();
            active.pop_back();
        }
    }
    // Gap sweep: the annulus sampler can leave slivers near the border.
    for (int y = 0; y < grid.size(); ++y)
        for (int x = 0; x < grid.size(); ++x) {
            for (int k = 0; k < 30 && !grid.occupied(x, y); ++k) {
                glm::dvec2 c{(x + rng.uniform()) * grid.cell(), (y + rng.uniform()) * grid.cell()};
                if (c.x < 1.0 && c.y < 1.0 && grid.fits(c, pts))
                    grid.add(c, pts);
            }
        }
    return pts;
}

} // namespace vkh::texelgen
