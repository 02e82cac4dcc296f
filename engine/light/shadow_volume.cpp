#include "engine/light/shadow_volume.h"

#include "common/parallel.h"
#include "engine/geometry/generalized_cylinder.h"
#include "engine/light/density_pyramid.h"
#include "shared/cluster_fades.h"
#include "shared/strand_points.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>
#include <thread>

namespace vkh {
namespace {

constexpr double kPi = std::numbers::pi;

int threadCount(int t) {
    return t > 0 ? t : int(std::max(1u, std::thread::hardware_concurrency()));
}

// Optical depth of a march from p along unit d, stepping one voxel, until it
// leaves the grid, reaches `reach`, or (with solids) enters a mesh (1e9).
// With `blocked`, it marches on through meshes (hair only) and says there
// whether it entered one: both of one light's answers from one march, the
// same to the bit as two.
double opticalDepth(const ShadowVolume& v, glm::dvec3 p, glm::dvec3 d, double reach, bool solids,
                    bool* blocked = nullptr) {
    const double step = v.voxel;
    double tau = 0.0;
    if (blocked)
        *blocked = false;
    // From a voxel on: a voxel's own density would shadow the surface strands it
    // holds (the bias deep shadow maps need too).
    for (double s = 1.0 * step; s <= reach; s += step) {
        glm::dvec3 q = p + d * s;
        glm::dvec3 g = (q - v.origin) / v.voxel;
        if (g.x < 0 || g.y < 0 || g.z < 0 || g.x >= v.nx || g.y >= v.ny || g.z >= v.nz)
            break;
        if ((solids || blocked) && v.solid[v.index(uint32_t(g.x), uint32_t(g.y), uint32_t(g.z))]) {
            if (!blocked)
                return 1e9;
            *blocked = true;
        }
        tau += v.sigmaAt(q) * step;
    }
    return tau;
}

// Cubic voxels over [lo, hi] with two voxels of margin, `resolution` along
// the longest side; nothing in them, fully lit.
void allocateGrid(ShadowVolume& v, glm::dvec3 lo, glm::dvec3 hi, uint32_t resolution) {
    const uint32_t res = std::max(8u, resolution);
    glm::dvec3 extent = hi - lo;
    v.voxel = std::max({extent.x, extent.y, extent.z, 1e-9}) / double(res - 4);
    v.origin = lo - 2.0 * v.voxel;
    v.nx = std::min(res, uint32_t(std::ceil(extent.x / v.voxel)) + 4);
    v.ny = std::min(res, uint32_t(std::ceil(extent.y / v.voxel)) + 4);
    v.nz = std::min(res, uint32_t(std::ceil(extent.z / v.voxel)) + 4);
    const size_t n = size_t(v.nx) * v.ny * v.nz;
    v.sigma.assign(n, 0.0f);
    v.solid.assign(n, 0);
    v.light.assign(n, glm::vec4(1.0f));
}

// `amount` at world point p into acc, trilinearly over the voxel centres
// around it (what falls outside the grid is dropped).
void splat(const ShadowVolume& v, glm::dvec3 p, double amount, std::vector<double>& acc) {
    const glm::dvec3 q = (p - v.origin) / v.voxel - 0.5;
    const glm::dvec3 fl = glm::floor(q), w = q - fl;
    for (int c = 0; c < 8; ++c) {
        const int64_t x = int64_t(fl.x) + (c & 1), y = int64_t(fl.y) + ((c >> 1) & 1),
                      z = int64_t(fl.z) + (c >> 2);
        if (x < 0 || y < 0 || z < 0 || x >= v.nx || y >= v.ny || z >= v.nz)
            continue;
        const double wt =
            (c & 1 ? w.x : 1 - w.x) * ((c >> 1) & 1 ? w.y : 1 - w.y) * (c >> 2 ? w.z : 1 - w.z);
        acc[v.index(uint32_t(x), uint32_t(y), uint32_t(z))] += wt * amount;
    }
}

// Each strand segment's projected area (width × length) into acc, split into
// pieces at most half a voxel long, each trilinearly: acc / voxel volume is
// then σ. Segments do not join a strand's last point to the next's first.
void splatStrands(const ShadowVolume& v, const std::vector<glm::uvec4>& points,
                  std::vector<double>& acc) {
    for (size_t i = 0; i + 1 < points.size(); ++i) {
        if (gpu::strandPointEnds(points[i]))
            continue;
        const glm::dvec3 a(gpu::strandPointPosition(points[i])),
            b(gpu::strandPointPosition(points[i + 1]));
        const double len = glm::length(b - a);
        const double wa = gpu::strandPointWidth(points[i]),
                     wb = gpu::strandPointWidth(points[i + 1]);
        if (!(len > 0.0) || !std::isfinite(len))
            continue;
        const int pieces = std::max(1, int(std::min(1e6, std::ceil(len / (0.5 * v.voxel)))));
        for (int k = 0; k < pieces; ++k) {
            const double f = (k + 0.5) / pieces;
            const double area = std::max(0.0, wa + f * (wb - wa)) * len / pieces;
            splat(v, a + f * (b - a), area, acc);
        }
    }
}

} // namespace

// Solids, transmittance to the shadowed lights and ambient visibility of a
// grid whose σ is filled.
static void lightVolume(ShadowVolume& v, const std::vector<const Obstacle*>& obstacles,
                        const std::vector<Light>& lights, const ShadowOptions& options) {
    const size_t n = v.light.size();
    // Solids: blocks of 4³ voxels settled by one query at their centre when
    // the surface is farther than the block's half-diagonal.
    const int kBlock = 4;
    const uint32_t bx = (v.nx + kBlock - 1) / kBlock, by = (v.ny + kBlock - 1) / kBlock,
                   bz = (v.nz + kBlock - 1) / kBlock;
    auto distanceAt = [&](glm::dvec3 p) {
        double d = 1e30;
        for (const Obstacle* o : obstacles)
            d = std::min(d, o->closest(p).distance);
        return d;
    };
    const int threads = threadCount(options.threads);
    if (!obstacles.empty()) {
        std::atomic<size_t> next{0};
        runOnThreads(threads, [&] {
            for (size_t b; (b = next++) < size_t(bx) * by * bz;) {
                uint32_t i0 = uint32_t(b % bx) * kBlock, j0 = uint32_t(b / bx % by) * kBlock,
                         k0 = uint32_t(b / (size_t(bx) * by)) * kBlock;
                glm::dvec3 centre = v.origin + v.voxel * (glm::dvec3(i0, j0, k0) + 0.5 * kBlock);
                double d = distanceAt(centre);
                const bool settled = std::fabs(d) > 0.5 * std::sqrt(3.0) * kBlock * v.voxel;
                for (uint32_t k = k0; k < std::min(k0 + kBlock, v.nz); ++k)
                    for (uint32_t j = j0; j < std::min(j0 + kBlock, v.ny); ++j)
                        for (uint32_t i = i0; i < std::min(i0 + kBlock, v.nx); ++i) {
                            bool inside =
                                settled
                                    ? d < 0.0
                                    : distanceAt(v.origin + v.voxel * (glm::dvec3(i, j, k) + 0.5)) <
                                          0.0;
                            v.solid[v.index(i, j, k)] = inside;
                        }
            }
        });
    }

    // Transmittance and ambient visibility, where something can ask for it:
    // voxels with hair in or beside them, or next to a mesh surface.
    std::vector<glm::dvec3> dirs;
    for (int li : shadowedLights(lights))
        if (li >= 0)
            dirs.push_back(glm::normalize(glm::dvec3(lights[size_t(li)].vector)));
    std::vector<glm::dvec3> around;
    for (int a = 0; a < 6; ++a) {
        double phi = 2.0 * kPi * a / 6.0;
        around.push_back(glm::normalize(glm::dvec3(std::cos(phi), 0.5, std::sin(phi))));
    }
    around.push_back({0, 1, 0});
    around.push_back(glm::normalize(glm::dvec3(0.3, 1, -0.3)));
    const double far = v.voxel * double(v.nx + v.ny + v.nz);
    auto needed = [&](uint32_t i, uint32_t j, uint32_t k) {
        for (int dk = -1; dk <= 1; ++dk)
            for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) {
                    int64_t x = int64_t(i) + di, y = int64_t(j) + dj, z = int64_t(k) + dk;
                    if (x < 0 || y < 0 || z < 0 || x >= v.nx || y >= v.ny || z >= v.nz)
                        continue;
                    size_t q = v.index(uint32_t(x), uint32_t(y), uint32_t(z));
                    if (v.sigma[q] > 0.0f || v.solid[q] != v.solid[v.index(i, j, k)])
                        return true;
                }
        return false;
    };
    std::atomic<size_t> next{0};
    runOnThreads(threads, [&] {
        for (size_t q; (q = next++) < n;) {
            uint32_t i = uint32_t(q % v.nx), j = uint32_t(q / v.nx % v.ny),
                     k = uint32_t(q / (size_t(v.nx) * v.ny));
            if (!needed(i, j, k))
                continue;
            glm::dvec3 p = v.origin + v.voxel * (glm::dvec3(i, j, k) + 0.5);
            glm::vec4 out(1.0f);
            // Light 0: through hair and meshes (x), through hair only (w).
            if (!dirs.empty()) {
                bool blocked = false;
                const double hair = opticalDepth(v, p, dirs[0], far, false, &blocked);
                out.x = float(std::exp(-(blocked ? 1e9 : hair)));
                out.w = float(std::exp(-hair));
            }
            for (size_t l = 1; l < dirs.size(); ++l)
                out[int(l)] = float(std::exp(-opticalDepth(v, p, dirs[l], far, true)));
            double vis = 0.0;
            for (glm::dvec3 d : around)
                vis += std::exp(-opticalDepth(v, p, d, options.ambientReach, false));
            out.z = float(vis / double(around.size()));
            v.light[q] = out;
        }
    });
}

glm::mat4 ShadowVolume::worldToGrid() const {
    glm::dvec3 size = voxel * glm::dvec3(nx, ny, nz);
    glm::mat4 m = glm::scale(glm::mat4(1.0f), glm::vec3(1.0 / size));
    return glm::translate(m, glm::vec3(-origin));
}

double ShadowVolume::hairVolume() const {
    double sum = 0.0;
    for (float s : sigma)
        sum += double(s);
    return sum * voxel * voxel * voxel;
}

double ShadowVolume::sigmaAt(glm::dvec3 p) const {
    glm::dvec3 g = (p - origin) / voxel - 0.5;
    glm::dvec3 f = glm::floor(g);
    glm::dvec3 w = g - f;
    double out = 0.0;
    for (int c = 0; c < 8; ++c) {
        int64_t i = int64_t(f.x) + (c & 1), j = int64_t(f.y) + ((c >> 1) & 1),
                k = int64_t(f.z) + (c >> 2);
        if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz)
            continue;
        double wt =
            (c & 1 ? w.x : 1 - w.x) * ((c >> 1) & 1 ? w.y : 1 - w.y) * (c >> 2 ? w.z : 1 - w.z);
        out += wt * sigma[index(uint32_t(i), uint32_t(j), uint32_t(k))];
    }
    return out;
}

double meanTextureDensity(const texelgen::FuzzyTexture& t) {
    const texelgen::TextureStats st = texelgen::computeStats(t);
    return st.cells ? st.totalDensity / double(st.cells) : 0.0;
}

double clusterSigma(const SceneCluster& c, double r, double meanDensity, double nxTex,
                    double densityScale) {
    return densityScale * meanDensity * nxTex / (2.0 * r * std::sqrt(c.shape.aspect));
}

double fadedTextureDensity(const texelgen::FuzzyTexture& t) {
    if (!t.cells())
        return 0.0;
    double sum = 0.0;
    for (uint32_t z = 0; z < t.nz; ++z)
        for (uint32_t y = 0; y < t.ny; ++y)
            for (uint32_t x = 0; x < t.nx; ++x) {
                const double dx = std::fabs((x + 0.5) / t.nx - 0.5);
                const double dy = std::fabs((y + 0.5) / t.ny - 0.5);
                sum += double(t.densityAt(x, y, z)) * gpu::edgeFade(float(2.0 * std::max(dx, dy)));
            }
    return sum / double(t.cells());
}

double clusterHairVolume(const SceneCluster& c, double fadedDensity, double nxTex) {
    const GeneralizedCylinder g(c.shape);
    const float rootFade = float(clusterRootFade(c)), tipFade = float(clusterTipFade(c));
    constexpr int kSteps = 512;
    double sum = 0.0;
    for (int i = 0; i < kSteps; ++i) {
        const double u = (i + 0.5) / kSteps, r = g.radiusAt(u);
        if (r > 0.0)
            sum += clusterSigma(c, r, fadedDensity, nxTex) * kPi * r * r * c.shape.aspect *
                   gpu::lengthFade(float(u), rootFade, tipFade);
    }
    return sum * g.length() / kSteps;
}

ShadowVolume buildShadowVolume(const std::vector<SceneCluster>& clusters,
                               const std::vector<uint32_t>& clusterTextures,
                               const std::vector<uint32_t>& clusterMaterials,
                               const std::vector<texelgen::FuzzyTexture>& textures,
                               const std::vector<Shading>& materials,
                               const std::vector<const Obstacle*>& obstacles,
                               const std::vector<Light>& lights, const ShadowOptions& options,
                               const std::vector<glm::uvec4>& strandPoints) {
    ShadowVolume v;
    if (clusters.empty() && strandPoints.empty())
        return v;
    std::vector<GeneralizedCylinder> cyl;
    glm::dvec3 lo(1e30), hi(-1e30);
    for (const SceneCluster& c : clusters) {
        cyl.emplace_back(c.shape);
        const GeneralizedCylinder& g = cyl.back();
        for (int i = 0; i <= 32; ++i)
            for (int k = 0; k < 8; ++k) {
                glm::dvec3 p = g.surfacePoint(i / 32.0, 2.0 * kPi * k / 8);
                lo = glm::min(lo, p), hi = glm::max(hi, p);
            }
    }
    for (const glm::uvec4& sp : strandPoints) {
        const glm::dvec3 p(gpu::strandPointPosition(sp));
        lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    lo = glm::min(lo, options.receiversMin), hi = glm::max(hi, options.receiversMax);
    allocateGrid(v, lo, hi, options.resolution);
    const size_t n = v.light.size();

    // Splat: points spread over each cross-section every half voxel along
    // the cluster, each carrying σ times its share of the volume,
    // trilinearly into the grid. A cluster's σ at a point follows its
    // texture's density there, box-filtered to the points' spacing: spread
    // evenly at the texture's mean instead, its hair shadowed as a fog,
    // darker than the clumps of strands it stands for, which let light
    // through between them (docs/rendering.md, "Shadows"). Proxies (short
    // hair's shells) keep the mean: their cells are not the cylinder's.
    std::vector<double> meanDensity(textures.size(), -1.0); // read where a proxy needs it
    std::vector<DensityPyramid> pyramids(textures.begin(), textures.end());
    std::vector<double> acc(n, 0.0);
    std::vector<double> ringFade;
    for (size_t ci = 0; ci < clusters.size(); ++ci) {
        const GeneralizedCylinder& g = cyl[ci];
        const ClusterShape& s = clusters[ci].shape;
        const uint32_t tex = clusterTextures[ci];
        const uint32_t mat = clusterMaterials[ci];
        const double scale =
            mat >= 1 && mat <= materials.size() ? materials[mat - 1].densityScale : 1.0;
        const double nxTex = textures[tex].nx;
        const bool faded = ci < options.proxiesFrom;
        const float rootFade = float(clusterRootFade(clusters[ci]));
        const float tipFade = float(clusterTipFade(clusters[ci]));
        const int steps = std::max(2, int(std::ceil(g.length() / (0.5 * v.voxel))));
        const double du = 1.0 / steps;
        const HairAttributes& attr = clusters[ci].attributes;
        const bool once = attr.tiling == HairAttributes::Tiling::kOnce;
        const bool mirror = attr.tiling == HairAttributes::Tiling::kMirror;
        const double tilesPerU = once ? 1.0 : g.length() / attr.repeatLength;
        const int across = attr.acrossTiles();
        // Where the point at fraction f of the contour, material angle th,
        // u along the axis, reads the texture: eq. 5.9 scaled towards the
        // square's centre (as the strand export maps it back), tiled along
        // and across as the append pass tiles it (hair_append.frag).
        auto texCoord = [&](double f, double th, double u) {
            const glm::dvec2 st = contourTexCoord(th, f);
            auto tiled = [](double x, bool mirrored) {
                const double tile = std::floor(x), within = x - tile;
                return mirrored && (int64_t(tile) & 1) ? 1.0 - within : within;
            };
            const double r = once ? u : u * tilesPerU + attr.textureOffset;
            return glm::dvec3(st.x, across > 1 ? tiled(st.y * across, true) : st.y,
                              once ? std::clamp(r, 0.0, 1.0) : tiled(r, mirror));
        };
        const double alongTexels = du * tilesPerU * double(textures[tex].nz);
        if (!faded && meanDensity[tex] < 0.0)
            meanDensity[tex] = meanTextureDensity(textures[tex]);
        for (int i = 0; i < steps; ++i) {
            const double u = (i + 0.5) * du;
            const double r = g.radiusAt(u);
            if (!(r > 0.0))
                continue;
            // Optical depth per length: densityScale · ρ per texture cell,
            // a cell 2r·√aspect / nx across.
            // The density fades out over the tip and in over a grown root as
            // the append pass draws it (shared/cluster_fades.h).
            const double sigma = clusterSigma(clusters[ci], r, 1.0, nxTex, scale) *
                                 (ci < options.sigmaScale.size() ? options.sigmaScale[ci] : 1.0) *
                                 (faded ? gpu::lengthFade(float(u), rootFade, tipFade) : 1.0f);
            const double sliceVolume = kPi * r * r * s.aspect * du * g.length();
            // One frame a step: each point's own (surfacePoint(u, θ)) was a
            // fifth of the splat.
            const Frame frame = g.frameAt(u);
            const glm::dvec3 c = frame.origin;
            // Rings about half a voxel apart, each with points about half a
            // voxel apart along it, weighted by the ring's share of the area.
            const double wide = r * std::max(1.0, s.aspect);
            const int rings = std::max(1, int(std::ceil(wide / (0.5 * v.voxel))));
            // Texels between neighbouring rings (and points along a ring).
            const double acrossTexels = 0.5 * nxTex / rings;
            // The fuzzy edge's mean over each ring's annulus, not its value
            // at the ring: a cluster a few voxels wide has 2–4 rings, and the
            // outermost, at f = 5/6 with 5/9 of the area, would carry the
            // fade's value there for an annulus it mostly fades out across
            // (fig7_9's grid held 4% more hair than its strands).
            ringFade.assign(size_t(rings), 1.0);
            if (faded)
                for (int ring = 0; ring < rings; ++ring) {
                    constexpr int kSub = 16;
                    double sum = 0.0, area = 0.0;
                    for (int k = 0; k < kSub; ++k) {
                        const double fk = (ring + (k + 0.5) / kSub) / rings;
                        sum += fk * gpu::edgeFade(float(fk));
                        area += fk;
                    }
                    ringFade[size_t(ring)] = sum / area;
                }
            for (int ring = 0; ring < rings; ++ring) {
                const double f = (ring + 0.5) / rings;
                const int around =
                    std::max(4, int(std::ceil(2.0 * kPi * f * wide / (0.5 * v.voxel))));
                // The ring at fraction f of the contour is where the texture's
                // square has Chebyshev radius f: its fuzzy edge fades there.
                const double dV = sliceVolume * (double(2 * ring + 1) / double(rings * rings)) /
                                  around * (faded ? ringFade[size_t(ring)] : 1.0);
                for (int a = 0; a < around; ++a) {
                    const double th = 2.0 * kPi * (a + 0.5 * (ring & 1)) / around;
                    const double rho =
                        faded ? pyramids[tex].sample(texCoord(f, th, u), acrossTexels, alongTexels)
                              : meanDensity[tex];
                    splat(v, c + f * (g.surfacePoint(frame, u, th) - c), sigma * rho * dV, acc);
                }
            }
        }
    }
    splatStrands(v, strandPoints, acc);
    const double voxelVolume = v.voxel * v.voxel * v.voxel;
    for (size_t i = 0; i < n; ++i)
        v.sigma[i] = float(acc[i] / voxelVolume);

    lightVolume(v, obstacles, lights, options);
    return v;
}

ShadowVolume buildTextureShadowVolume(const texelgen::FuzzyTexture& tex,
                                      const glm::mat4& texToWorld, float densityScale,
                                      const std::vector<Light>& lights,
                                      const ShadowOptions& options) {
    ShadowVolume v;
    if (tex.cells() == 0)
        return v;
    glm::dvec3 lo(1e30), hi(-1e30);
    for (int c = 0; c < 8; ++c) {
        glm::dvec3 p(texToWorld *
                     glm::vec4(float(c & 1), float((c >> 1) & 1), float(c >> 2), 1.0f));
        lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    allocateGrid(v, lo, hi, options.resolution);
    // σ = densityScale · ρ per texture cell crossed, as the append pass
    // integrates it: ρ (trilinear, zero outside) over the world cell size.
    const glm::mat4 worldToTex = glm::inverse(texToWorld);
    const double cellWorld =
        std::cbrt(std::fabs(glm::determinant(glm::mat3(texToWorld))) / double(tex.cells()));
    auto rho = [&](glm::dvec3 c) {
        glm::dvec3 g = c * glm::dvec3(tex.nx, tex.ny, tex.nz) - 0.5;
        glm::dvec3 f = glm::floor(g), w = g - f;
        double out = 0.0;
        for (int k = 0; k < 8; ++k) {
            int64_t x = int64_t(f.x) + (k & 1), y = int64_t(f.y) + ((k >> 1) & 1),
                    z = int64_t(f.z) + (k >> 2);
            if (x < 0 || y < 0 || z < 0 || x >= tex.nx || y >= tex.ny || z >= tex.nz)
                continue;
            double wt =
                (k & 1 ? w.x : 1 - w.x) * ((k >> 1) & 1 ? w.y : 1 - w.y) * (k >> 2 ? w.z : 1 - w.z);
            out += wt * tex.densityAt(uint32_t(x), uint32_t(y), uint32_t(z));
        }
        return out;
    };
    for (uint32_t k = 0; k < v.nz; ++k)
        for (uint32_t j = 0; j < v.ny; ++j)
            for (uint32_t i = 0; i < v.nx; ++i) {
                glm::dvec3 p = v.origin + v.voxel * (glm::dvec3(i, j, k) + 0.5);
                glm::dvec3 c(worldToTex * glm::vec4(glm::vec3(p), 1.0f));
                v.sigma[v.index(i, j, k)] = float(densityScale * rho(c) / cellWorld);
            }
    lightVolume(v, {}, lights, options);
    return v;
}

glm::vec4 ShadowVolume::lightAt(glm::dvec3 p) const {
    glm::dvec3 g = (p - origin) / voxel - 0.5;
    glm::dvec3 f = glm::floor(g);
    glm::dvec3 w = g - f;
    glm::dvec4 out(0.0);
    for (int c = 0; c < 8; ++c) {
        int64_t i = int64_t(f.x) + (c & 1), j = int64_t(f.y) + ((c >> 1) & 1),
                k = int64_t(f.z) + (c >> 2);
        double wt =
            (c & 1 ? w.x : 1 - w.x) * ((c >> 1) & 1 ? w.y : 1 - w.y) * (c >> 2 ? w.z : 1 - w.z);
        bool inside = i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz;
        out += wt * (inside ? glm::dvec4(light[index(uint32_t(i), uint32_t(j), uint32_t(k))])
                            : glm::dvec4(1.0));
    }
    return glm::vec4(out);
}

std::array<int, 2> shadowedLights(const std::vector<Light>& lights) {
    std::array<int, 2> out{-1, -1};
    for (int i = 0, ch = 0; i < int(lights.size()) && ch < 2; ++i) {
        const Light& l = lights[size_t(i)];
        if (!l.point && l.shadow && glm::length(l.vector) > 0.0f)
            out[size_t(ch++)] = i;
    }
    return out;
}

} // namespace vkh
