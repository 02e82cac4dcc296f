#include "engine/cluster_growth.h"

#include "common/rng.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <numbers>

namespace vkh {
namespace {

struct Root {
    glm::dvec3 position, normal;
};

Root sampleSurface(const MeshPrimitive& m, const std::vector<double>& cdf, Pcg32& rng) {
    double x = rng.uniform() * cdf.back();
    size_t t = size_t(std::upper_bound(cdf.begin(), cdf.end(), x) - cdf.begin());
    t = std::min(t, cdf.size() - 1);
    double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    double a = 1.0 - r1, b = r1 * (1.0 - r2), c = r1 * r2; // uniform in the triangle
    uint32_t i0 = m.indices[3 * t], i1 = m.indices[3 * t + 1], i2 = m.indices[3 * t + 2];
    glm::dvec3 p = a * glm::dvec3(m.positions[i0]) + b * glm::dvec3(m.positions[i1]) +
                   c * glm::dvec3(m.positions[i2]);
    glm::dvec3 n = a * glm::dvec3(m.normals[i0]) + b * glm::dvec3(m.normals[i1]) +
                   c * glm::dvec3(m.normals[i2]);
    return {p, glm::normalize(n)};
}

Root sampleSphere(glm::dvec3 centre, double radius, Pcg32& rng) {
    double z = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * std::numbers::pi);
    double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    glm::dvec3 n(r * std::cos(phi), z, r * std::sin(phi)); // y up
    return {centre + radius * n, n};
}

} // namespace

MeshPrimitive transformed(const MeshPrimitive& p, const glm::mat4& m) {
    MeshPrimitive out = p;
    glm::mat3 nm = glm::inverseTranspose(glm::mat3(m));
    for (auto& v : out.positions)
        v = glm::vec3(m * glm::vec4(v, 1.0f));
    for (auto& n : out.normals)
        n = glm::normalize(nm * n);
    return out;
}

std::vector<SceneCluster> growClusters(const GrowRule& rule, const MeshPrimitive* region) {
    Pcg32 rng(rule.seed, 0x9a0u);
    std::vector<double> cdf;
    if (region) {
        double sum = 0.0;
        for (size_t t = 0; t + 2 < region->indices.size(); t += 3) {
            glm::dvec3 a(region->positions[region->indices[t]]);
            glm::dvec3 b(region->positions[region->indices[t + 1]]);
            glm::dvec3 c(region->positions[region->indices[t + 2]]);
            sum += 0.5 * glm::length(glm::cross(b - a, c - a));
            cdf.push_back(sum);
        }
    }
    auto sample = [&] {
        return region ? sampleSurface(*region, cdf, rng)
                      : sampleSphere(glm::dvec3(rule.sphereCenter), rule.sphereRadius, rng);
    };
    std::vector<Root> roots;
    for (uint32_t i = 0; i < rule.count; ++i) {
        Root best = sample();
        double bestD = -1.0;
        for (int k = 0; k < 32 && !roots.empty(); ++k) {
            Root cand = k == 0 ? best : sample();
            double d = 1e30;
            for (const Root& r : roots)
                d = std::min(d, glm::length(r.position - cand.position));
            if (d > bestD)
                bestD = d, best = cand;
        }
        roots.push_back(best);
    }

    const glm::dvec3 down(0.0, -1.0, 0.0);
    const glm::dvec3 comb(rule.comb);
    const int kPoints = 7;
    std::vector<SceneCluster> out;
    for (size_t i = 0; i < roots.size(); ++i) {
        const Root& r = roots[i];
        glm::dvec3 side = glm::cross(r.normal, down);
        if (glm::length(side) < 1e-6)
            side = glm::cross(r.normal, glm::dvec3(1, 0, 0));
        side = glm::normalize(side);
        double phase = rng.uniform(0.0, 2.0 * std::numbers::pi);
        SceneCluster c;
        c.node = rule.node;
        c.attributes = rule.attributes;
        c.shape.rootRadius = rule.rootRadius;
        c.shape.tipRadius = rule.tipRadius;
        c.shape.tension = 0.0;
        glm::dvec3 p = r.position;
        c.shape.trajectory.push_back(p);
        const double step = rule.length / (kPoints - 1);
        for (int k = 1; k < kPoints; ++k) {
            double f = double(k) / (kPoints - 1);
            glm::dvec3 dir = glm::normalize(
                glm::mix(r.normal, down, std::min(1.0, rule.gravity * std::sqrt(f) * 1.2)) +
                comb * f);
            p += dir * step;
            glm::dvec3 wave = side * (rule.curl * rule.length *
                                      std::sin(phase + 2.0 * std::numbers::pi * 1.5 * f) * f);
            c.shape.trajectory.push_back(p + wave);
        }
        out.push_back(std::move(c));
    }
    return out;
}

} // namespace vkh
