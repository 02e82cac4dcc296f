#pragma once
// Turns cell visits into a fuzzy texture (thesis §3.4.2–3.4.3).
//
// Each visit adds its opacity to its cell's density and o·t·tᵀ to the cell's
// direction tensor. The tensor is why opposite tangents do not cancel: hair has
// no direction, and t·tᵀ = (-t)·(-t)ᵀ, whereas a plain sum of tangents, or
// flipping into a hemisphere, makes two nearly parallel strands that straddle
// the hemisphere's rim cancel. The stored tangent is the tensor's principal
// eigenvector (power iteration), with sign fixed to z >= 0 (then y, then x);
// its coherence λ1/trace, mapped from [1/3, 1] to [0, 1], goes in w.
//
// Antialiasing: with kGaussian each visit is splatted into the 3×3×3 cells
// around it with weights exp(-r²/2σ²) (eq. 3.10, r in cells), normalised over
// the neighbours inside the grid, so every visit deposits exactly its opacity
// and total density is preserved, borders included. kNone keeps raw cells.
//
// Determinism: output slice z sums its visits in a fixed order (source slices
// z-1, z, z+1, each in strand order), whatever the thread count.
//
//   FuzzyTexture t = buildTexture(dims, visitsPerStrand, {FilterKind::kGaussian, 0.7}, 2);
#include "texelgen/fuzzy_texture.h"
#include "texelgen/marching_cells.h"
#include "texelgen/recipe.h"

#include <vector>

namespace vkh::texelgen {

struct FilterSettings {
    FilterKind kind = FilterKind::kGaussian;
    double sigma = 0.7;
};

struct VolumeStats {
    double totalDensityExact = 0.0; // before rounding to half floats
    double depositedDensity = 0.0;  // Σ visit opacity (what the filter must preserve)
};

FuzzyTexture buildTexture(GridDims dims, const std::vector<std::vector<CellVisit>>& visits,
                          FilterSettings filter, int threads, VolumeStats* stats = nullptr,
                          void (*onSlice)(void*) = nullptr, void* onSliceUser = nullptr);

// Principal direction of a symmetric 3×3 tensor {xx, yy, zz, xy, xz, yz};
// returns false for a zero tensor.
bool principalDirection(const double t[6], double dir[3], double& coherence);

} // namespace vkh::texelgen
