#pragma once
// From a settled drape (cloth_drape.h) to a hair volume (thesis §4.2–4.3):
// every grid cell whose four corners rest on the head (and, if given, on its
// hair region) is extruded along the head's normal to a height — constant,
// or varied per cell for a "punky" style, and leaning along a comb
// direction — and the fuzzy texture fills it, strands rising from the head.
// Texture (s, t) come from the grid itself, i/tile and j/tile, so they are
// continuous from cell to cell (tiles are mirrored, as along clusters);
// r runs 0 → 1 up the height.
//
// Drawn through the same per-pixel lists as clusters, as concentric shells
// (Lengyel et al. 2001): `layers` quads per cell parallel to the head, plus
// fins, quads standing on the cells' edges, for where the shells are seen
// edge-on. Each fragment weighs its own family by the view (docs/rendering.md,
// "Short hair: shells and fins"), so shells and fins share the optical depth
// and nothing is planned per frame: the geometry is built once.
//
//   ShellSettings s;  s.height = 0.02;
//   ShellGeometry g = buildShell(grid, s, {material, texture, nx, nz}, onRegion);
//   renderer.setShells(g.vertices);
#include "engine/grooming/cloth_drape.h"
#include "shared/shared_types.h"

#include <functional>
#include <glm/vec3.hpp>
#include <vector>

namespace vkh {

struct ShellSettings {
    double height = 0.015;     // world
    double heightJitter = 0.0; // 0 … 1: each cell's height varies by up to this fraction
    glm::dvec3 lean{0.0};      // tips move along this (its part along the head), per unit height
    uint64_t seed = 1;         // for the jitter
    uint32_t layers = 10;      // shells a cell
    double tileCells = 6.0;    // grid cells a texture tile spans
};

struct ShellTexture {
    uint32_t material = 0, texture = 0; // indices as clusters use them
    uint32_t nx = 64, nz = 64;          // the texture's resolution across and up
};

// A kept cell as light through hair sees it: a short upright cylinder.
struct ShellCell {
    glm::dvec3 base, top; // centres of the cell's bottom and top
    double radius;        // of a disk with the cell's area
};

struct ShellGeometry {
    std::vector<gpu::SliceVertex> vertices; // triangles, six vertices a quad
    std::vector<ShellCell> cellShapes;      // one per kept cell
    uint32_t cells = 0;                     // cells kept
    uint32_t shellQuads = 0, finQuads = 0;
};

// `keep(p)`: whether a resting corner lies on the hair's region (nullptr: all).
ShellGeometry buildShell(const DrapeGrid& grid, const ShellSettings& s, const ShellTexture& tex,
                         const std::function<bool(glm::dvec3)>& keep = nullptr);

} // namespace vkh
