#include "engine/light/density_pyramid.h"

#include <algorithm>
#include <cmath>

namespace vkh {
namespace {

// Levels of an axis n texels long: halved (rounding up) until 1.
size_t levelCount(uint32_t n) {
    size_t count = 1;
    for (; n > 1; n = (n + 1) / 2)
        ++count;
    return count;
}

} // namespace

DensityPyramid::DensityPyramid(const texelgen::FuzzyTexture& texture) : m_texture(&texture) {
    if (texture.cells()) {
        m_levelsAcross = levelCount(std::max(texture.nx, texture.ny));
        m_levelsAlong = levelCount(texture.nz);
    }
}

// Level (a, b) straight from the texture, in one pass: cells 2^a texels
// across and 2^b along, each the mean of the texels under it (a short last
// cell the mean of those it has), never a mean of means.
const DensityPyramid::Level& DensityPyramid::level(size_t a, size_t b) {
    if (m_last && m_lastKey == std::pair{a, b})
        return *m_last;
    m_lastKey = {a, b};
    auto found = m_levels.find({a, b});
    if (found != m_levels.end())
        return *(m_last = &found->second);
    const texelgen::FuzzyTexture& t = *m_texture;
    const uint32_t sxy = 1u << a, sz = 1u << b;
    Level L;
    L.nx = (t.nx + sxy - 1) / sxy, L.ny = (t.ny + sxy - 1) / sxy, L.nz = (t.nz + sz - 1) / sz;
    L.rho.assign(size_t(L.nx) * L.ny * L.nz, 0.0f);
    std::vector<double> sum(L.rho.size(), 0.0);
    std::vector<uint32_t> count(L.rho.size(), 0);
    for (uint32_t z = 0; z < t.nz; ++z)
        for (uint32_t y = 0; y < t.ny; ++y)
            for (uint32_t x = 0; x < t.nx; ++x) {
                const size_t i = x / sxy + size_t(L.nx) * (y / sxy + size_t(L.ny) * (z / sz));
                sum[i] += t.densityAt(x, y, z);
                ++count[i];
            }
    for (size_t i = 0; i < L.rho.size(); ++i)
        L.rho[i] = float(sum[i] / count[i]);
    m_last = &m_levels.emplace(std::pair{a, b}, std::move(L)).first->second;
    return *m_last;
}

double DensityPyramid::sample(glm::dvec3 c, double across, double along) {
    if (m_texture->cells() == 0)
        return 0.0;
    auto pick = [](double texels, size_t count) {
        const double l = texels > 1.0 ? std::floor(std::log2(texels)) : 0.0;
        return size_t(std::clamp(l, 0.0, double(count - 1)));
    };
    const Level& L = level(pick(across, levelsAcross()), pick(along, levelsAlong()));
    // Cell centres at (i + ½)/n of the level's own cells; clamped to the
    // first and last.
    auto axis = [](double x, uint32_t n, uint32_t& i0, uint32_t& i1, double& w) {
        const double g = std::clamp(x * n - 0.5, 0.0, double(n - 1));
        i0 = uint32_t(g);
        i1 = std::min(n - 1, i0 + 1);
        w = g - i0;
    };
    uint32_t x0, x1, y0, y1, z0, z1;
    double wx, wy, wz;
    axis(c.x, L.nx, x0, x1, wx);
    axis(c.y, L.ny, y0, y1, wy);
    axis(c.z, L.nz, z0, z1, wz);
    auto lerp = [](double p, double q, double w) { return p + w * (q - p); };
    return lerp(lerp(lerp(L.at(x0, y0, z0), L.at(x1, y0, z0), wx),
                     lerp(L.at(x0, y1, z0), L.at(x1, y1, z0), wx), wy),
                lerp(lerp(L.at(x0, y0, z1), L.at(x1, y0, z1), wx),
                     lerp(L.at(x0, y1, z1), L.at(x1, y1, z1), wx), wy),
                wz);
}

} // namespace vkh
