#include "texelgen/texel_volume.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "common/check.h"

namespace vkh::texelgen {

bool principalDirection(const double t[6], double dir[3], double& coherence) {
    const double xx = t[0], yy = t[1], zz = t[2], xy = t[3], xz = t[4], yz = t[5];
    double trace = xx + yy + zz;
    if (!(trace > 0.0))
        return false;
    // Start from the column with the largest diagonal: never orthogonal to the
    // principal axis of a positive semi-definite tensor.
    double v[3];
    if (xx >= yy && xx >= zz) {
        v[0] = xx, v[1] = xy, v[2] = xz;
    } else if (yy >= zz) {
        v[0] = xy, v[1] = yy, v[2] = yz;
    } else {
        v[0] = xz, v[1] = yz, v[2] = zz;
    }
    double lambda = 0.0;
    for (int it = 0; it < 32; ++it) {
        double w0 = xx * v[0] + xy * v[1] + xz * v[2];
        double w1 = xy * v[0] + yy * v[1] + yz * v[2];
        double w2 = xz * v[0] + yz * v[1] + zz * v[2];
        double len = std::sqrt(w0 * w0 + w1 * w1 + w2 * w2);
        if (!(len > 0.0))
            break;
        w0 /= len, w1 /= len, w2 /= len;
        double change = std::fabs(w0 - v[0]) + std::fabs(w1 - v[1]) + std::fabs(w2 - v[2]);
        v[0] = w0, v[1] = w1, v[2] = w2;
        lambda = len;
        if (change < 1e-9)
            break;
    }
    double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 0.0))
        return false;
    for (double& c : v)
        c /= len;
    // Rayleigh quotient for the eigenvalue, robust even if not fully converged.
    lambda = v[0] * (xx * v[0] + xy * v[1] + xz * v[2]) + v[1] * (xy * v[0] + yy * v[1] + yz * v[2]) +
             v[2] * (xz * v[0] + yz * v[1] + zz * v[2]);
    // Canonical sign: z >= 0, ties broken on y then x.
    constexpr double kTie = 1e-9;
    bool flip = v[2] < -kTie || (std::fabs(v[2]) <= kTie && (v[1] < -kTie ||
                                                             (std::fabs(v[1]) <= kTie && v[0] < 0.0)));
    for (int i = 0; i < 3; ++i)
        dir[i] = flip ? -v[i] : v[i];
    coherence = std::clamp((lambda / trace - 1.0 / 3.0) * 1.5, 0.0, 1.0);
    return true;
}

static int8_t toSnorm8(double v) {
    return static_cast<int8_t>(std::lround(std::clamp(v, -1.0, 1.0) * 127.0));
}

FuzzyTexture buildTexture(GridDims dims, const std::vector<std::vector<CellVisit>>& visits,
                          FilterSettings filter, int threads, VolumeStats* stats,
                          void (*onSlice)(void*), void* onSliceUser) {
    FuzzyTexture tex;
    tex.nx = dims.nx, tex.ny = dims.ny, tex.nz = dims.nz;
    tex.density.assign(dims.cells(), 0);
    tex.tangent.assign(dims.cells(), {0, 0, 0, 0});

    // Bucket visits by z slice, stable in strand order (counting sort).
    const uint32_t sliceCells = dims.nx * dims.ny;
    std::vector<size_t> start(dims.nz + 1, 0);
    double deposited = 0.0;
    for (const auto& strand : visits)
        for (const CellVisit& v : strand) {
            ++start[v.cell / sliceCells + 1];
            deposited += v.opacity;
        }
    for (uint32_t z = 0; z < dims.nz; ++z)
        start[z + 1] += start[z];
    std::vector<CellVisit> sorted(start[dims.nz]);
    {
        std::vector<size_t> fill(start.begin(), start.end() - 1);
        for (const auto& strand : visits)
            for (const CellVisit& v : strand)
                sorted[fill[v.cell / sliceCells]++] = v;
    }

    // 1D kernel and, per position, the normaliser over in-grid neighbours.
    const bool gauss = filter.kind == FilterKind::kGaussian;
    double g[3] = {0.0, 1.0, 0.0};
    if (gauss) {
        double e = std::exp(-1.0 / (2.0 * filter.sigma * filter.sigma));
        g[0] = e, g[2] = e;
    }
    auto norm1d = [&](uint32_t i, uint32_t n) {
        double s = g[1];
        if (i > 0)
            s += g[0];
        if (i + 1 < n)
            s += g[2];
        return 1.0 / s;
    };

    std::vector<double> exactTotals(dims.nz, 0.0);
    std::atomic<uint32_t> nextSlice{0};
    auto worker = [&] {
        std::vector<double> acc(size_t(sliceCells) * 7);
        for (;;) {
            uint32_t z = nextSlice.fetch_add(1);
            if (z >= dims.nz)
                break;
            std::fill(acc.begin(), acc.end(), 0.0);
            int dzLo = gauss ? -1 : 0, dzHi = gauss ? 1 : 0;
            // Source slice zs = z - dz contributes with weight g[dz + 1].
            for (int dz = dzLo; dz <= dzHi; ++dz) {
                int zs = int(z) - dz;
                if (zs < 0 || zs >= int(dims.nz))
                    continue;
                double wz = g[dz + 1] * norm1d(uint32_t(zs), dims.nz);
                for (size_t i = start[size_t(zs)]; i < start[size_t(zs) + 1]; ++i) {
                    const CellVisit& v = sorted[i];
                    uint32_t inSlice = v.cell % sliceCells;
                    uint32_t x = inSlice % dims.nx, y = inSlice / dims.nx;
                    double wxy = wz * norm1d(x, dims.nx) * norm1d(y, dims.ny) * v.opacity;
                    const double tx = v.tangent[0], ty = v.tangent[1], tz = v.tangent[2];
                    const double tt[6] = {tx * tx, ty * ty, tz * tz, tx * ty, tx * tz, ty * tz};
                    for (int dy = dzLo; dy <= dzHi; ++dy) {
                        int yy = int(y) + dy;
                        if (yy < 0 || yy >= int(dims.ny))
                            continue;
                        for (int dx = dzLo; dx <= dzHi; ++dx) {
                            int xx = int(x) + dx;
                            if (xx < 0 || xx >= int(dims.nx))
                                continue;
                            double w = wxy * g[dy + 1] * g[dx + 1];
                            double* a = &acc[(size_t(yy) * dims.nx + size_t(xx)) * 7];
                            a[0] += w;
                            for (int c = 0; c < 6; ++c)
                                a[1 + c] += w * tt[c];
                        }
                    }
                }
            }
            double total = 0.0;
            for (uint32_t i = 0; i < sliceCells; ++i) {
                const double* a = &acc[size_t(i) * 7];
                if (!(a[0] > 0.0))
                    continue;
                total += a[0];
                size_t out = size_t(z) * sliceCells + i;
                tex.density[out] = floatToHalf(float(a[0]));
                double dir[3], coh;
                if (principalDirection(a + 1, dir, coh))
                    tex.tangent[out] = {toSnorm8(dir[0]), toSnorm8(dir[1]), toSnorm8(dir[2]),
                                        toSnorm8(coh)};
            }
            exactTotals[z] = total;
            if (onSlice)
                onSlice(onSliceUser);
        }
    };
    int n = std::clamp(threads, 1, int(std::max(1u, dims.nz)));
    std::vector<std::thread> pool;
    for (int i = 1; i < n; ++i)
        pool.emplace_back(worker);
    worker();
    for (auto& t : pool)
        t.join();
    if (stats) {
        stats->depositedDensity = deposited;
        stats->totalDensityExact = 0.0;
        for (double t : exactTotals)
            stats->totalDensityExact += t;
    }
    return tex;
}

} // namespace vkh::texelgen
