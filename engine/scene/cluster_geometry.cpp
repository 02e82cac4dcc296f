#include "engine/scene/cluster_geometry.h"

#include "common/budget.h"
#include "common/check.h"

#include <algorithm>
#include <cmath>

namespace vkh {

static_assert(int(HairAttributes::Tiling::kOnce) == VKH_TILING_ONCE);
static_assert(int(HairAttributes::Tiling::kRepeat) == VKH_TILING_REPEAT);
static_assert(int(HairAttributes::Tiling::kMirror) == VKH_TILING_MIRROR);

ClusterRings buildClusterRings(const std::vector<SceneCluster>& clusters,
                               const std::vector<uint32_t>& materials, uint32_t textureWidth) {
    return buildClusterRings(clusters, materials, std::vector<uint32_t>(clusters.size(), 0u),
                             {textureWidth});
}

ClusterRings buildClusterRings(const std::vector<SceneCluster>& clusters,
                               const std::vector<uint32_t>& materials,
                               const std::vector<uint32_t>& textures,
                               const std::vector<uint32_t>& widths) {
    VKH_ASSERT_EQ(materials.size(), clusters.size());
    VKH_ASSERT_EQ(textures.size(), clusters.size());
    ClusterRings out;
    for (size_t ci = 0; ci < clusters.size(); ++ci) {
        const SceneCluster& c = clusters[ci];
        GeneralizedCylinder g(c.shape);
        // Contours about half a radius apart: fine enough that chords of
        // neighbouring contours follow the trajectory's bends. The widest
        // radius of an ellipse sets the scale (a flattened cluster is as
        // wide as a round one of that radius).
        double meanRadius =
            0.5 * (c.shape.rootRadius + c.shape.tipRadius) * std::max(1.0, c.shape.aspect);
        int n = clampedTo<int>(std::ceil(g.length() / (0.5 * meanRadius)), 8, 512);
        uint32_t first = uint32_t(out.rings.size());
        for (int i = 0; i <= n; ++i) {
            double u = double(i) / n;
            Frame f = g.frameAt(u);
            double tw = c.shape.twist * u;
            glm::dvec3 nrm = std::cos(tw) * f.normal + std::sin(tw) * f.binormal;
            glm::dvec3 bin = -std::sin(tw) * f.normal + std::cos(tw) * f.binormal;
            gpu::ClusterRing r{};
            const bool once = c.attributes.tiling == HairAttributes::Tiling::kOnce;
            r.origin = glm::vec4(glm::vec3(f.origin),
                                 float(once ? u
                                            : u * g.length() / c.attributes.repeatLength +
                                                  c.attributes.textureOffset));
            r.normal = glm::vec4(glm::vec3(nrm), float(g.radiusAt(u)));
            r.binormal = glm::vec4(glm::vec3(bin), float(c.shape.aspect));
            VKH_ASSERT_LT(size_t(textures[ci]), widths.size());
            const int across = c.attributes.acrossTiles();
            // The root and tip fades in 1/VKH_FADE_SCALE of the length (8 bits each).
            const int fade = int(
                std::lround(std::clamp(clusterRootFade(c), 0.0, kMaxRootFade) * VKH_FADE_SCALE));
            const int tip =
                int(std::lround(std::clamp(clusterTipFade(c), 0.0, kMaxTipFade) * VKH_FADE_SCALE));
            r.params =
                glm::vec4(float(materials[ci]), float(widths[textures[ci]]),
                          float(gpu::packRingWord(uint32_t(c.attributes.tiling), uint32_t(across),
                                                  uint32_t(fade), uint32_t(tip))),
                          float(textures[ci]));
            // The world length one texture unit spans along the axis: the
            // renderer maps a texel's tangent through the texture's real
            // proportions with it (ClusterRing::shape.z).
            const double along = once ? g.length() : c.attributes.repeatLength;
            r.shape = glm::vec4(float(c.shape.bend), float(u), float(along), 0.0f);
            out.rings.push_back(r);
            if (i > 0)
                out.stretchFirstRing.push_back(first + uint32_t(i) - 1);
        }
    }
    return out;
}

} // namespace vkh
