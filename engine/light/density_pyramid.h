#pragma once
// A fuzzy texture's density box-filtered to coarser cells, across (x, y) and
// along (z) independently: what the shadow grid splats a cluster with, at
// about the spacing of its splat points, so that clumps of hair as large as
// a voxel shade as clumps (and let light through between them) instead of
// as the texture's mean spread evenly over the cluster.
//
//   DensityPyramid p(texture);                         // texture outlives p
//   double rho = p.sample({0.5, 0.5, 0.25}, 3.0, 1.0); // ρ per cell, over a
//                                                      // 3-texel footprint
// A level is built from the texture the first time it is sampled (a splat
// reads one or two of them per texture), so `sample` is not const and one
// pyramid serves one thread.
#include "texelgen/fuzzy_texture.h"

#include <cstdint>
#include <glm/vec3.hpp>
#include <map>
#include <utility>
#include <vector>

namespace vkh {

class DensityPyramid {
  public:
    explicit DensityPyramid(const texelgen::FuzzyTexture& texture);
    // Moved, not copied: the level read last is remembered by address.
    DensityPyramid(DensityPyramid&&) = default;
    DensityPyramid& operator=(DensityPyramid&&) = default;
    DensityPyramid(const DensityPyramid&) = delete;
    DensityPyramid& operator=(const DensityPyramid&) = delete;

    // Mean density per texture cell around c ([0, 1]³, clamped to the edge
    // cells' centres as a tile is sampled), trilinear in the level whose
    // cells are the largest no wider than `across` texels in x and y and
    // `along` in z (at least one texel each). An empty texture reads 0.
    double sample(glm::dvec3 c, double across, double along);

    // How many levels there are across (1 × 1 the last) and along.
    size_t levelsAcross() const { return m_levelsAcross; }
    size_t levelsAlong() const { return m_levelsAlong; }

  private:
    struct Level {
        uint32_t nx = 0, ny = 0, nz = 0;
        std::vector<float> rho;
        float at(uint32_t x, uint32_t y, uint32_t z) const {
            return rho[x + size_t(nx) * (y + size_t(ny) * z)];
        }
    };
    const Level& level(size_t across, size_t along);

    const texelgen::FuzzyTexture* m_texture;
    size_t m_levelsAcross = 0, m_levelsAlong = 0;
    std::map<std::pair<size_t, size_t>, Level> m_levels; // built so far
    // The level read last (a splat reads one per cluster, point after point).
    std::pair<size_t, size_t> m_lastKey{SIZE_MAX, SIZE_MAX};
    const Level* m_last = nullptr;
};

} // namespace vkh
