#include "engine/geometry/mesh_lod.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <meshoptimizer.h>

namespace vkh {
namespace {
constexpr size_t kMinTriangles = 64;
constexpr int kMaxLevels = 8;
} // namespace

void boundingSphere(const std::vector<glm::vec3>& positions, glm::vec3& center, float& radius) {
    center = glm::vec3(0.0f), radius = 0.0f;
    if (positions.empty())
        return;
    glm::vec3 lo = positions[0], hi = positions[0];
    for (const glm::vec3& p : positions)
        lo = glm::min(lo, p), hi = glm::max(hi, p);
    center = 0.5f * (lo + hi);
    for (const glm::vec3& p : positions)
        radius = std::max(radius, glm::length(p - center));
}

MeshLodChain buildMeshLods(const std::vector<glm::vec3>& positions,
                           const std::vector<uint32_t>& indices) {
    MeshLodChain c;
    if (positions.empty() || indices.empty())
        return c;
    boundingSphere(positions, c.center, c.radius);

    const float* xyz = &positions[0].x;
    // meshoptimizer reports errors relative to the mesh's extent.
    float scale = meshopt_simplifyScale(xyz, positions.size(), sizeof(glm::vec3));
    std::vector<uint32_t> level(indices.size());
    meshopt_optimizeVertexCache(level.data(), indices.data(), indices.size(), positions.size());
    c.levels.push_back({0u, uint32_t(level.size()), 0.0f});
    c.indices = level;

    size_t previous = indices.size();
    std::vector<uint32_t> simplified(indices.size());
    for (int l = 1; l < kMaxLevels; ++l) {
        size_t target = (previous / 2) / 3 * 3;
        if (target / 3 < kMinTriangles)
            break;
        float error = 0.0f;
        // Always from the full mesh, so each level's error is against the original.
        size_t n = meshopt_simplify(simplified.data(), indices.data(), indices.size(), xyz,
                                    positions.size(), sizeof(glm::vec3), target, 1.0f, 0, &error);
        if (n == 0 || n > previous * 4 / 5 || n / 3 < kMinTriangles)
            break;
        level.resize(n);
        meshopt_optimizeVertexCache(level.data(), simplified.data(), n, positions.size());
        // meshoptimizer's error estimate runs below the true deviation (by up
        // to 1.8× on a sphere, tests/mesh_lod_test.cpp): doubled, it bounds it.
        c.levels.push_back({uint32_t(c.indices.size()), uint32_t(n), 2.0f * error * scale});
        c.indices.insert(c.indices.end(), level.begin(), level.end());
        previous = n;
    }
    return c;
}

size_t selectMeshLod(const MeshLodChain& lods, const Camera& camera, uint32_t imageHeight,
                     float maxPixels) {
    if (maxPixels <= 0.0f || lods.levels.size() < 2 || imageHeight == 0)
        return 0;
    float distance =
        std::max(glm::length(camera.eye - lods.center) - lods.radius, camera.nearPlane);
    float tanHalf = std::tan(glm::radians(camera.fovYDegrees) * 0.5f);
    float worldPerPixel = 2.0f * distance * tanHalf / float(imageHeight);
    size_t chosen = 0;
    for (size_t l = 1; l < lods.levels.size(); ++l)
        if (lods.levels[l].error <= maxPixels * worldPerPixel)
            chosen = l;
    return chosen;
}

} // namespace vkh
