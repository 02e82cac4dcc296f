#include "engine/grooming/drape_shell.h"

#include "common/rng.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace vkh {

namespace {

struct Corner {
    glm::dvec3 base, top;
    glm::dvec2 st; // texture (s, t)
};

struct CellFrame {
    glm::dvec3 n, x, y; // head normal; texture x, y along the head (x × y = n)
};

gpu::SliceVertex vertex(glm::dvec3 p, glm::dvec2 st, double r, const CellFrame& f,
                        glm::dvec3 slabNormal, double slabCells, const ShellTexture& tex,
                        uint32_t tiling) {
    gpu::SliceVertex v{};
    v.world = glm::vec4(glm::vec3(p), float(slabCells));
    v.tex = glm::vec4(float(st.x), float(st.y), float(r), float(tex.material));
    v.frameN = glm::vec4(glm::vec3(f.x), float(gpu::packRingWord(tiling, 1, 0, 0)));
    v.frameB = glm::vec4(glm::vec3(f.y), float(tex.texture));
    v.slabNormal = glm::vec4(glm::vec3(slabNormal), float(1.0 + r)); // 1 + height: tips fade
    return v;
}

// Two triangles a, b, c and a, c, d.
void quad(std::vector<gpu::SliceVertex>& out, const gpu::SliceVertex (&q)[4]) {
    for (int k : {0, 1, 2, 0, 2, 3})
        out.push_back(q[k]);
}

} // namespace

ShellGeometry buildShell(const DrapeGrid& g, const ShellSettings& s, const ShellTexture& tex,
                         const std::function<bool(glm::dvec3)>& keep) {
    ShellGeometry out;
    if (g.nx < 2 || g.nz < 2)
        return out;
    const uint32_t cx = g.nx - 1, cz = g.nz - 1;
    auto rests = [&](uint32_t i, uint32_t j) {
        const size_t p = g.index(i, j);
        return g.touching[p] && (!keep || keep(g.positions[p]));
    };
    std::vector<uint8_t> kept(size_t(cx) * cz, 0);
    for (uint32_t j = 0; j < cz; ++j)
        for (uint32_t i = 0; i < cx; ++i)
            kept[size_t(j) * cx + i] =
                rests(i, j) && rests(i + 1, j) && rests(i, j + 1) && rests(i + 1, j + 1);
    auto isKept = [&](int64_t i, int64_t j) {
        return i >= 0 && j >= 0 && i < int64_t(cx) && j < int64_t(cz) &&
               kept[size_t(j) * cx + size_t(i)];
    };
    // Per-corner height (jittered per grid point, so neighbouring cells meet).
    Pcg32 rng(s.seed, 0x5e1u);
    std::vector<double> height(g.positions.size());
    for (double& h : height)
        h = s.height * (1.0 - s.heightJitter * rng.uniform());
    auto corner = [&](uint32_t i, uint32_t j) {
        const size_t p = g.index(i, j);
        const glm::dvec3 n = g.normals[p];
        const glm::dvec3 lean = s.lean - glm::dot(s.lean, n) * n;
        return Corner{g.positions[p],
                      g.positions[p] + height[p] * (n + lean),
                      {double(i) / s.tileCells, double(j) / s.tileCells}};
    };
    const double shellCells = double(tex.nz) / s.layers;  // texture cells a shell stands for
    const double finCells = double(tex.nx) / s.tileCells; // texture cells a grid cell spans
    for (uint32_t j = 0; j < cz; ++j)
        for (uint32_t i = 0; i < cx; ++i) {
            if (!kept[size_t(j) * cx + i])
                continue;
            ++out.cells;
            const Corner c[4] = {corner(i, j), corner(i + 1, j), corner(i + 1, j + 1),
                                 corner(i, j + 1)};
            CellFrame f;
            f.n = glm::normalize(g.normals[g.index(i, j)] + g.normals[g.index(i + 1, j)] +
                                 g.normals[g.index(i + 1, j + 1)] + g.normals[g.index(i, j + 1)]);
            glm::dvec3 along = (c[1].base - c[0].base) + (c[2].base - c[3].base);
            along -= glm::dot(along, f.n) * f.n;
            f.x = glm::normalize(along);
            f.y = glm::cross(f.n, f.x);
            const glm::dvec3 base = 0.25 * (c[0].base + c[1].base + c[2].base + c[3].base);
            const glm::dvec3 top = 0.25 * (c[0].top + c[1].top + c[2].top + c[3].top);
            const double area =
                0.5 * (glm::length(glm::cross(c[1].base - c[0].base, c[3].base - c[0].base)) +
                       glm::length(glm::cross(c[1].base - c[2].base, c[3].base - c[2].base)));
            out.cellShapes.push_back({base, top, std::sqrt(area / 3.14159265358979)});
            for (uint32_t k = 0; k < s.layers; ++k) {
                const double r = (k + 0.5) / s.layers;
                gpu::SliceVertex q[4];
                for (int v = 0; v < 4; ++v)
                    q[v] = vertex(glm::mix(c[v].base, c[v].top, r), c[v].st, r, f, f.n, shellCells,
                                  tex, VKH_TILING_SHELL);
                quad(out.vertices, q);
                ++out.shellQuads;
            }
            // Fins on the cell's edges: its own first two, and the others
            // where no kept neighbour has them, so each edge stands once.
            auto fin = [&](int a, int b) {
                glm::dvec3 edge = c[b].base - c[a].base;
                glm::dvec3 fn = glm::cross(edge, f.n);
                if (glm::dot(fn, fn) < 1e-24)
                    return;
                fn = glm::normalize(fn);
                gpu::SliceVertex q[4] = {
                    vertex(c[a].base, c[a].st, 0.0, f, fn, finCells, tex, VKH_TILING_FIN),
                    vertex(c[b].base, c[b].st, 0.0, f, fn, finCells, tex, VKH_TILING_FIN),
                    vertex(c[b].top, c[b].st, 1.0, f, fn, finCells, tex, VKH_TILING_FIN),
                    vertex(c[a].top, c[a].st, 1.0, f, fn, finCells, tex, VKH_TILING_FIN)};
                quad(out.vertices, q);
                ++out.finQuads;
            };
            fin(0, 1); // j edge
            fin(3, 0); // i edge
            if (!isKept(int64_t(i) + 1, j))
                fin(1, 2);
            if (!isKept(i, int64_t(j) + 1))
                fin(2, 3);
        }
    return out;
}

} // namespace vkh
