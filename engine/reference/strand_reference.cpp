#include "engine/reference/strand_reference.h"

#include "common/budget.h"
#include "shared/strand_points.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

namespace vkh {

namespace {

double cross2(glm::dvec2 a, glm::dvec2 b) {
    return a.x * b.y - a.y * b.x;
}

} // namespace

RgbaImage renderStrandOpacity(const std::vector<glm::uvec4>& points, const RenderSettings& s) {
    RgbaImage img(s.width, s.height);
    std::vector<double> clear(size_t(s.width) * s.height, 1.0); // Π(1 − α)
    const Camera cam = frameCamera(s);
    const glm::mat4 vp = cam.projection(float(s.width) / float(s.height)) * cam.view();
    const glm::dvec2 size(s.width, s.height);
    auto toScreen = [&](glm::vec3 p, double& w) {
        const glm::vec4 c = vp * glm::vec4(p, 1.0f);
        w = c.w;
        return (glm::dvec2(c.x, c.y) / double(c.w) * 0.5 + 0.5) * size;
    };
    for (size_t i = 0; i + 1 < points.size(); ++i) {
        if (gpu::strandPointEnds(points[i]))
            continue;
        const glm::vec3 p0 = gpu::strandPointPosition(points[i]),
                        p1 = gpu::strandPointPosition(points[i + 1]);
        double w0 = 0, w1 = 0;
        const glm::dvec2 s0 = toScreen(p0, w0), s1 = toScreen(p1, w1);
        if (w0 <= 1e-6 || w1 <= 1e-6)
            continue;
        const glm::dvec2 d = s1 - s0;
        if (glm::dot(d, d) < 1e-18)
            continue;
        const glm::dvec2 n = glm::normalize(glm::dvec2(-d.y, d.x));
        // Projected width at each end: the strand's width across the view.
        const glm::vec3 t = glm::normalize(p1 - p0);
        double drawn[2], cover[2];
        const glm::vec3 ends[2] = {p0, p1};
        const float widths[2] = {gpu::strandPointWidth(points[i]),
                                 gpu::strandPointWidth(points[i + 1])};
        for (int e = 0; e < 2; ++e) {
            glm::vec3 perp = glm::cross(t, s.camera.eye - ends[e]);
            perp = glm::length(perp) > 1e-20f ? glm::normalize(perp) : glm::vec3(1, 0, 0);
            double wa = 0, wb = 0;
            const double px =
                glm::length(toScreen(ends[e] + perp * widths[e], wb) - toScreen(ends[e], wa));
            drawn[e] = std::max(px, 1.0);
            cover[e] = std::clamp(px / drawn[e], 0.0, 1.0);
        }
        const glm::dvec2 q[4] = {s0 - n * (0.5 * drawn[0]), s1 - n * (0.5 * drawn[1]),
                                 s1 + n * (0.5 * drawn[1]), s0 + n * (0.5 * drawn[0])};
        glm::dvec2 lo = q[0], hi = q[0];
        for (const auto& c : q)
            lo = glm::min(lo, c), hi = glm::max(hi, c);
        const int x0 = clampedTo<int>(std::floor(lo.x), 0, int(s.width)),
                  x1 = clampedTo<int>(hi.x, -1, int(s.width) - 1);
        const int y0 = clampedTo<int>(std::floor(lo.y), 0, int(s.height)),
                  y1 = clampedTo<int>(hi.y, -1, int(s.height) - 1);
        const double len2 = glm::dot(d, d);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const glm::dvec2 c(x + 0.5, y + 0.5);
                bool inside = true;
                for (int k = 0; k < 4 && inside; ++k)
                    inside = cross2(q[(k + 1) % 4] - q[k], c - q[k]) >= 0.0;
                if (!inside) {
                    inside = true; // the other winding
                    for (int k = 0; k < 4 && inside; ++k)
                        inside = cross2(q[(k + 1) % 4] - q[k], c - q[k]) <= 0.0;
                }
                if (!inside)
                    continue;
                const double along = std::clamp(glm::dot(c - s0, d) / len2, 0.0, 1.0);
                clear[size_t(y) * s.width + x] *= 1.0 - (cover[0] + (cover[1] - cover[0]) * along);
            }
    }
    for (size_t k = 0; k < clear.size(); ++k)
        img.pixels[k].a = float(1.0 - clear[k]);
    return img;
}

} // namespace vkh
