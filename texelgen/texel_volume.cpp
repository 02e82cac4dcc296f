#include "texelgen/texel_volume.h"

#include "common/check.h"
#include "common/parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace vkh::texelgen {

bool principalDirection(const double t[6], double dir[3], double& coherence) {
    const double xx = t[0], yy = t[1], zz = t[2], xy = t[3], xz = t[4], yz = t[5];
    double trace = xx + yy + zz;
    if (!(trace > 0.0))
        return false;
    // Power iteration by repeated squaring: A = T/trace squared three times is
    // A^8, whose columns point along the principal axis up to (λ2/λ1)^8; two
    // more products give the equivalent of 24 plain iterations for the cost of
    // a handful. Renormalising by the trace keeps the numbers in range.
    const double inv = 1.0 / trace;
    double m[6] = {xx * inv, yy * inv, zz * inv, xy * inv, xz * inv, yz * inv};
    for (int sq = 0; sq < 3; ++sq) {
        const double a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5];
        double n[6] = {a * a + d * d + e * e, d * d + b * b + f * f, e * e + f * f + c * c,
                       a * d + d * b + e * f, a * e + d * f + e * c, d * e + b * f + f * c};
        double tr = n[0] + n[1] + n[2];
        if (!(tr > 0.0))
            break;
        const double r = 1.0 / tr;
        for (int i = 0; i < 6; ++i)
            m[i] = n[i] * r;
    }
    // Start from the column with the largest diagonal: never orthogonal to the
    // principal axis of a positive semi-definite matrix.
    double v[3];
    if (m[0] >= m[1] && m[0] >= m[2]) {
        v[0] = m[0], v[1] = m[3], v[2] = m[4];
    } else if (m[1] >= m[2]) {
        v[0] = m[3], v[1] = m[1], v[2] = m[5];
    } else {
        v[0] = m[4], v[1] = m[5], v[2] = m[2];
    }
    for (int it = 0; it < 2; ++it) {
        double w0 = m[0] * v[0] + m[3] * v[1] + m[4] * v[2];
        double w1 = m[3] * v[0] + m[1] * v[1] + m[5] * v[2];
        double w2 = m[4] * v[0] + m[5] * v[1] + m[2] * v[2];
        double len = std::sqrt(w0 * w0 + w1 * w1 + w2 * w2);
        if (!(len > 0.0))
            break;
        const double r = 1.0 / len;
        v[0] = w0 * r, v[1] = w1 * r, v[2] = w2 * r;
    }
    double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 0.0))
        return false;
    for (double& c : v)
        c /= len;
    // Rayleigh quotient for the eigenvalue, robust even if not fully converged.
    double lambda = v[0] * (xx * v[0] + xy * v[1] + xz * v[2]) +
                    v[1] * (xy * v[0] + yy * v[1] + yz * v[2]) +
                    v[2] * (xz * v[0] + yz * v[1] + zz * v[2]);
    // Canonical sign: z >= 0, ties broken on y then x.
    constexpr double kTie = 1e-9;
    bool flip = v[2] < -kTie || (std::fabs(v[2]) <= kTie &&
                                 (v[1] < -kTie || (std::fabs(v[1]) <= kTie && v[0] < 0.0)));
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
    const float gf[3] = {float(g[0]), float(g[1]), float(g[2])};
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
        // Eight floats a cell (density, six tensor terms, padding) so the
        // inner update is two SSE or one AVX operation.
        std::vector<float> acc(size_t(sliceCells) * 8);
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
                    const float wxy =
                        float(wz * norm1d(x, dims.nx) * norm1d(y, dims.ny) * v.opacity);
                    const float tx = v.tangent[0], ty = v.tangent[1], tz = v.tangent[2];
                    const float tt[8] = {1.0f,    tx * tx, ty * ty, tz * tz,
                                         tx * ty, tx * tz, ty * tz, 0.0f};
                    for (int dy = dzLo; dy <= dzHi; ++dy) {
                        int yy = int(y) + dy;
                        if (yy < 0 || yy >= int(dims.ny))
                            continue;
                        for (int dx = dzLo; dx <= dzHi; ++dx) {
                            int xx = int(x) + dx;
                            if (xx < 0 || xx >= int(dims.nx))
                                continue;
                            const float w = wxy * gf[dy + 1] * gf[dx + 1];
                            float* a = &acc[(size_t(yy) * dims.nx + size_t(xx)) * 8];
                            for (int c = 0; c < 8; ++c)
                                a[c] += w * tt[c];
                        }
                    }
                }
            }
            double total = 0.0;
            for (uint32_t i = 0; i < sliceCells; ++i) {
                const float* af = &acc[size_t(i) * 8];
                if (!(af[0] > 0.0f))
                    continue;
                const double a[7] = {af[0], af[1], af[2], af[3], af[4], af[5], af[6]};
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
    runOnThreads(n, worker);
    if (stats) {
        stats->depositedDensity = deposited;
        stats->totalDensityExact = 0.0;
        for (double t : exactTotals)
            stats->totalDensityExact += t;
    }
    return tex;
}

} // namespace vkh::texelgen
