#include "engine/reference/cpu_reference.h"

#include "common/parallel.h"
#include "shared/kajiya_kay.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <thread>

namespace vkh {
namespace {

// Trilinear sampling matching Vulkan's: texel centres at (i + 0.5)/n,
// CLAMP_TO_BORDER with transparent black.
struct Sampler {
    const texelgen::FuzzyTexture& t;
    std::vector<float> density;
    explicit Sampler(const texelgen::FuzzyTexture& tex) : t(tex), density(tex.cells()) {
        for (size_t i = 0; i < density.size(); ++i)
            density[i] = texelgen::halfToFloat(tex.density[i]);
    }
    template <class Fetch> auto trilinear(glm::vec3 c, Fetch fetch) const {
        glm::vec3 x = c * glm::vec3(float(t.nx), float(t.ny), float(t.nz)) - 0.5f;
        glm::vec3 f0 = glm::floor(x);
        glm::vec3 f = x - f0;
        glm::ivec3 i0(f0);
        decltype(fetch(0, 0, 0)) acc{};
        for (int dz = 0; dz < 2; ++dz)
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    int xi = i0.x + dx, yi = i0.y + dy, zi = i0.z + dz;
                    if (xi < 0 || yi < 0 || zi < 0 || xi >= int(t.nx) || yi >= int(t.ny) ||
                        zi >= int(t.nz))
                        continue;
                    float w = (dx ? f.x : 1 - f.x) * (dy ? f.y : 1 - f.y) * (dz ? f.z : 1 - f.z);
                    acc += w * fetch(xi, yi, zi);
                }
        return acc;
    }
    float rho(glm::vec3 c) const {
        return trilinear(c, [&](int x, int y, int z) {
            return density[t.index(uint32_t(x), uint32_t(y), uint32_t(z))];
        });
    }
    // Scaled by the coherence, as the GPU's atlas holds it: the filtered
    // vector's length is the coherence there.
    glm::vec3 tangent(glm::vec3 c) const {
        return trilinear(c, [&](int x, int y, int z) {
            const auto& q = t.tangent[t.index(uint32_t(x), uint32_t(y), uint32_t(z))];
            return std::max(0.0f, q[3] / 127.0f) * glm::vec3(std::max(q[0] / 127.0f, -1.0f),
                                                             std::max(q[1] / 127.0f, -1.0f),
                                                             std::max(q[2] / 127.0f, -1.0f));
        });
    }
};

} // namespace

RgbaImage renderReference(const texelgen::FuzzyTexture& tex, const RenderSettings& s,
                          const VolumePlacement& placement, ReferenceSampling sampling,
                          float stepCells, int threads, const ShadowVolume* shadows) {
    const bool shadowed = shadows && !shadows->empty() && s.shadows;
    const std::array<int, 2> shadowLight = shadowedLights(s.lights);
    const gpu::FrameUniforms u = makeFrameUniforms(s, placement, {tex.nx, tex.ny, tex.nz}, 0);
    Sampler smp(tex);
    RgbaImage img(s.width, s.height);
    const glm::vec3 eye(u.eye), fwd(u.forward);
    const float spacing = sampling == ReferenceSampling::kSlicePlanes
                              ? u.forward.w
                              : u.forward.w * stepCells / s.sliceSpacing;
    const float dmin = u.boxRange.x, dmax = u.boxRange.y;
    const uint32_t slices = uint32_t(
        std::clamp(std::ceil((dmax - dmin) / spacing), 0.0f,
                   sampling == ReferenceSampling::kSlicePlanes ? float(s.maxSlices) : 1e9f));
    const glm::mat3 texRot(u.texToWorld);
    const float cellWorld = u.volume.z * u.volume.x;
    auto pixel = [&](uint32_t px, uint32_t py) {
        glm::vec2 ndc = (glm::vec2(float(px), float(py)) + 0.5f) /
                            glm::vec2(float(s.width), float(s.height)) * 2.0f -
                        1.0f;
        glm::vec4 far = u.invViewProj * glm::vec4(ndc, 1.0f, 1.0f);
        glm::vec3 ray = glm::normalize(glm::vec3(far) / far.w - eye);
        float cosRay = std::max(glm::dot(ray, fwd), 1e-3f);
        float pathCells = spacing / cosRay / cellWorld;
        glm::vec4 acc(0.0f);
        for (uint32_t i = 0; i < slices && acc.a < 0.9999f; ++i) {
            float d = dmin + (float(i) + 0.5f) * spacing;
            if (d <= u.eye.w)
                continue;
            glm::vec3 p = eye + ray * (d / cosRay);
            glm::vec3 c = glm::vec3(u.worldToTex * glm::vec4(p, 1.0f));
            if (c.x < 0 || c.y < 0 || c.z < 0 || c.x > 1 || c.y > 1 || c.z > 1)
                continue;
            float alpha = 1.0f - std::exp(-u.materialColor[0].w * smp.rho(c) * pathCells);
            if (!(alpha > u.volume.y))
                continue;
            const glm::vec3 tt = smp.tangent(c);
            // In thirds, as the GPU's nodes carry it.
            const float coherence = std::round(std::min(1.0f, glm::length(tt)) * 3.0f) / 3.0f;
            const glm::vec4 lobes = gpu::coherentLobes(u.materialLobes[0], coherence);
            const glm::vec4 shading =
                gpu::coherentShading(u.materialShading[0], u.materialLobes[0], coherence);
            glm::vec3 t = texRot * tt;
            float len = glm::length(t);
            t = len > 1e-6f ? t / len : glm::vec3(0, 1, 0);
            glm::vec3 e = glm::normalize(eye - p);
            const glm::vec4 vis = shadowed ? shadows->lightAt(glm::dvec3(p)) : glm::vec4(1.0f);
            glm::vec3 rgb = glm::vec3(u.materialColor[0]) * u.materialShading[0].x * vis.z;
            for (uint32_t l = 0; l < u.counts.x; ++l) {
                glm::vec4 lv = u.lightVec[l];
                glm::vec3 ld = lv.w > 0.5f ? glm::normalize(glm::vec3(lv) - p) : glm::vec3(lv);
                const float through = int(l) == shadowLight[0]   ? vis.x
                                      : int(l) == shadowLight[1] ? vis.y
                                                                 : 1.0f;
                rgb += glm::vec3(u.lightColor[l]) * through *
                       gpu::hairResponse(t, ld, e, glm::vec3(u.materialColor[0]),
                                         gpu::withSpecular(shading, u.lightColor[l].w), lobes);
            }
            acc += (1.0f - acc.a) * glm::vec4(rgb * alpha, alpha);
        }
        img.at(px, py) = acc + (1.0f - acc.a) * u.background;
    };
    int n = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
    std::atomic<uint32_t> row{0};
    auto worker = [&] {
        for (uint32_t y; (y = row.fetch_add(1)) < s.height;)
            for (uint32_t x = 0; x < s.width; ++x)
                pixel(x, y);
    };
    runOnThreads(n, worker);
    return img;
}

ImageDiff compareImages(const RgbaImage& a, const RgbaImage& b, double threshold) {
    ImageDiff d;
    if (a.width != b.width || a.height != b.height) {
        d.rmse = d.maxError = d.failFraction = 1.0;
        return d;
    }
    double sum = 0.0;
    size_t fails = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        double worst = 0.0;
        for (int c = 0; c < 4; ++c) {
            double e = std::fabs(double(a.pixels[i][c]) - double(b.pixels[i][c]));
            sum += e * e;
            worst = std::max(worst, e);
        }
        d.maxError = std::max(d.maxError, worst);
        fails += worst > threshold;
    }
    d.rmse = std::sqrt(sum / double(a.pixels.size() * 4));
    d.failFraction = double(fails) / double(a.pixels.size());
    return d;
}

Likeness compareLikeness(const RgbaImage& a, const RgbaImage& b, double alphaThreshold,
                         int dilate) {
    Likeness l;
    if (a.width != b.width || a.height != b.height || a.pixels.empty())
        return l;
    const int w = int(a.width), h = int(a.height);
    auto mask = [&](const RgbaImage& img) {
        std::vector<uint8_t> m(img.pixels.size());
        for (size_t i = 0; i < m.size(); ++i)
            m[i] = img.pixels[i].a > alphaThreshold;
        return m;
    };
    auto grow = [&](const std::vector<uint8_t>& m) {
        std::vector<uint8_t> g(m.size(), 0);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                if (!m[size_t(y) * size_t(w) + size_t(x)])
                    continue;
                for (int dy = -dilate; dy <= dilate; ++dy)
                    for (int dx = -dilate; dx <= dilate; ++dx) {
                        const int X = x + dx, Y = y + dy;
                        if (X >= 0 && Y >= 0 && X < w && Y < h)
                            g[size_t(Y) * size_t(w) + size_t(X)] = 1;
                    }
            }
        return g;
    };
    const std::vector<uint8_t> ma = mask(a), mb = mask(b), ga = grow(ma), gb = grow(mb);
    // A pixel of either silhouette counts as shared when the other's dilated
    // mask holds it.
    size_t shared = 0, either = 0;
    double sum = 0.0;
    for (size_t i = 0; i < ma.size(); ++i) {
        if (!ma[i] && !mb[i])
            continue;
        ++either;
        l.coveredA += ma[i], l.coveredB += mb[i];
        shared += (ma[i] && gb[i]) || (mb[i] && ga[i]);
        for (int c = 0; c < 3; ++c) {
            const double e = double(a.pixels[i][c]) - double(b.pixels[i][c]);
            sum += e * e;
        }
    }
    l.union_ = either;
    l.iou = either ? double(shared) / double(either) : 1.0;
    l.rms = either ? std::sqrt(sum / double(either * 3)) : 0.0;
    return l;
}

RegionRms compareOverHair(const RgbaImage& a, const RgbaImage& b, const RgbaImage& bare,
                          double threshold) {
    RegionRms r;
    if (a.width != b.width || a.height != b.height || a.width != bare.width ||
        a.height != bare.height || a.pixels.empty())
        return r;
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        double da = 0.0, db = 0.0;
        for (int c = 0; c < 3; ++c) {
            da = std::max(da, std::abs(double(a.pixels[i][c]) - double(bare.pixels[i][c])));
            db = std::max(db, std::abs(double(b.pixels[i][c]) - double(bare.pixels[i][c])));
        }
        if (da <= threshold && db <= threshold)
            continue;
        ++n;
        for (int c = 0; c < 3; ++c) {
            const double e = double(a.pixels[i][c]) - double(b.pixels[i][c]);
            sum += e * e;
            r.bias[c] += e;
        }
    }
    r.pixels = n;
    r.rms = n ? std::sqrt(sum / double(n * 3)) : 0.0;
    for (double& m : r.bias)
        m = n ? m / double(n) : 0.0;
    return r;
}

RgbaImage diffImage(const RgbaImage& a, const RgbaImage& b, float gain) {
    RgbaImage out(a.width, a.height);
    for (size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i) {
        glm::vec4 e = glm::abs(a.pixels[i] - b.pixels[i]) * gain;
        float m = std::min(1.0f, std::max({e.r, e.g, e.b, e.a}));
        out.pixels[i] = glm::vec4(m, m, m, 1.0f);
    }
    return out;
}

} // namespace vkh
