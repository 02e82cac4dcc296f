#include "engine/frame/render_settings.h"

#include "common/check.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace vkh {

VolumePlacement VolumePlacement::standing(float size) {
    glm::mat4 m(0.0f);
    m[0] = glm::vec4(size, 0, 0, 0);  // texture x → world x
    m[1] = glm::vec4(0, 0, -size, 0); // texture y → world −z
    m[2] = glm::vec4(0, size, 0, 0);  // texture z → world +y
    m[3] = glm::vec4(-0.5f * size, -0.5f * size, 0.5f * size, 1.0f);
    return {m};
}

Camera frameCamera(const RenderSettings& s) {
    return s.camera.clippedTo(s.boundsMin, s.boundsMax);
}

SubPixel subPixelSample(uint32_t n, uint32_t k) {
    VKH_ASSERT(n >= 1);
    VKH_ASSERT_LT(k, n * n);
    // Cells in the order of their bit-reversed Morton code: 2 × 2 cells
    // before any of their quarters, so that every prefix of 4^m samples is
    // one a quadrant at each level. A grid that is not a power of two takes
    // the power of two above it and skips the cells outside.
    uint32_t bits = 0;
    while ((1u << bits) < n)
        ++bits;
    uint32_t seen = 0;
    for (uint32_t code = 0; code < (1u << (2 * bits)); ++code) {
        uint32_t rev = 0;
        for (uint32_t b = 0; b < 2 * bits; ++b)
            rev |= ((code >> b) & 1u) << (2 * bits - 1 - b);
        uint32_t x = 0, y = 0;
        for (uint32_t b = 0; b < bits; ++b) {
            x |= ((rev >> (2 * b)) & 1u) << b;
            y |= ((rev >> (2 * b + 1)) & 1u) << b;
        }
        if (x >= n || y >= n || seen++ != k)
            continue;
        return {glm::vec2((float(x) + 0.5f) / float(n) - 0.5f, (float(y) + 0.5f) / float(n) - 0.5f),
                n};
    }
    VKH_ASSERT(false); // unreachable: the loop meets every cell
    return {};
}

gpu::FrameUniforms makeFrameUniforms(const RenderSettings& s, const VolumePlacement& v,
                                     std::array<uint32_t, 3> res, uint32_t nodeCapacity,
                                     const SubPixel& sub) {
    gpu::FrameUniforms u{};
    const Camera c = frameCamera(s);
    float aspect = float(s.width) / float(s.height);
    // A sample off the pixel's centre: the image moves the other way, by the
    // offset in normalized device coordinates (2 per frame width; +y is down
    // the image, as Vulkan's framebuffer).
    const glm::mat4 shift =
        glm::translate(glm::mat4(1.0f), glm::vec3(-2.0f * sub.offset.x / float(s.width),
                                                  -2.0f * sub.offset.y / float(s.height), 0.0f));
    u.viewProj = shift * c.projection(aspect) * c.view();
    u.invViewProj = glm::inverse(u.viewProj);
    u.texToWorld = v.texToWorld;
    u.worldToTex = glm::inverse(v.texToWorld);
    glm::vec3 fwd = c.forward();
    u.eye = glm::vec4(c.eye, c.nearPlane);

    // Slice spacing: one slab per cell crossed along the view direction.
    // A unit step along f in texture space crosses nx|fx| + ny|fy| + nz|fz| walls.
    glm::vec3 fTexRaw = glm::mat3(u.worldToTex) * fwd;
    float texPerWorld = glm::length(fTexRaw);
    glm::vec3 fTex = fTexRaw / texPerWorld;
    float crossings = float(res[0]) * std::fabs(fTex.x) + float(res[1]) * std::fabs(fTex.y) +
                      float(res[2]) * std::fabs(fTex.z);
    float spacingTex = s.sliceSpacing / std::max(crossings, 1.0f);
    float spacingWorld = spacingTex / texPerWorld;
    u.forward = glm::vec4(fwd, spacingWorld);

    for (size_t i = 0; i < VKH_MAX_MATERIALS; ++i) {
        const Shading& m = i == 0 || i > s.materials.size() ? s.shading : s.materials[i - 1];
        u.materialColor[i] = glm::vec4(m.hairColor, m.densityScale);
        u.materialShading[i] = glm::vec4(m.ambient, m.kd, m.ks, m.exponent);
        u.materialLobes[i] = glm::vec4(float(int(m.model)), glm::radians(m.lobeShiftDegrees),
                                       glm::radians(m.lobeWidthDegrees), m.transmission);
    }
    uint32_t nl = uint32_t(std::min<size_t>(s.lights.size(), VKH_MAX_LIGHTS));
    for (uint32_t i = 0; i < nl; ++i) {
        const Light& l = s.lights[i];
        u.lightVec[i] =
            glm::vec4(l.point ? l.vector : glm::normalize(l.vector), l.point ? 1.0f : 0.0f);
        u.lightColor[i] = glm::vec4(l.color, l.specular);
    }
    glm::vec4 bg = s.background;
    u.background = glm::vec4(glm::vec3(bg) * bg.a, bg.a);
    u.counts = glm::uvec4(nl, nodeCapacity, s.width, s.height);
    float cell = std::cbrt(1.0f / (float(res[0]) * float(res[1]) * float(res[2])));
    u.volume = glm::vec4(cell, s.alphaCutoff, 1.0f / texPerWorld, float(s.maxSlices));
    float dmin = 1e30f, dmax = -1e30f;
    for (int i = 0; i < 8; ++i) {
        glm::vec3 corner(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1));
        glm::vec3 w = glm::vec3(v.texToWorld * glm::vec4(corner, 1.0f));
        float d = glm::dot(w - c.eye, fwd);
        dmin = std::min(dmin, d);
        dmax = std::max(dmax, d);
    }
    u.boxRange = glm::vec4(dmin, dmax, 0.0f, 0.0f);
    u.flags = glm::uvec4((s.reverseSliceOrder ? VKH_FRAME_NEAR_TO_FAR : 0u) |
                             (s.fullListStats ? VKH_FRAME_FULL_STATS : 0u),
                         0u, 0u, 0u);
    u.shadowLights = glm::ivec4(-1, -1, -1, -1);
    u.strandLod = glm::vec4(std::max(s.strandLodPixels, 0.0f), 1.0f / float(std::max(sub.grid, 1u)),
                            0.0f, 0.0f);
    return u;
}

} // namespace vkh
