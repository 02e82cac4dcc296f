#pragma once
// A 3D fuzzy texture in memory, laid out as the GPU takes it (x fastest, then
// y, then z; one texel per cell of the unit cube):
//  * density: the sum of strand opacities through the cell (thesis ρ), stored
//    as IEEE half floats — VK_FORMAT_R16_SFLOAT, linearly filterable on every
//    Vulkan device;
//  * tangent: VK_FORMAT_R8G8B8A8_SNORM — xyz the cell's principal hair
//    direction (sign-free, canonicalised to z >= 0), w its coherence (0 = the
//    directions in the cell are isotropic, 1 = all parallel); 0 in empty cells.
//
//   FuzzyTexture t = ...;  float rho = t.densityAt(x, y, z);
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vkh::texelgen {

constexpr uint32_t kVkFormatR16Sfloat = 76;     // VK_FORMAT_R16_SFLOAT
constexpr uint32_t kVkFormatR8G8B8A8Snorm = 38; // VK_FORMAT_R8G8B8A8_SNORM

struct FuzzyTexture {
    uint32_t nx = 0, ny = 0, nz = 0;
    std::vector<uint16_t> density;              // half floats
    std::vector<std::array<int8_t, 4>> tangent; // snorm8
    std::string provenance;                     // JSON text: the recipe that made it

    uint64_t cells() const { return uint64_t(nx) * ny * nz; }
    size_t index(uint32_t x, uint32_t y, uint32_t z) const {
        return x + size_t(nx) * (y + size_t(ny) * z);
    }
    float densityAt(uint32_t x, uint32_t y, uint32_t z) const;
};

float halfToFloat(uint16_t h);
uint16_t floatToHalf(float f); // round to nearest even

struct TextureStats {
    uint64_t cells = 0;
    uint64_t nonEmptyCells = 0;
    double totalDensity = 0.0;
    double maxDensity = 0.0;
    double meanDensityNonEmpty = 0.0;
    double meanCoherence = 0.0; // over non-empty cells
};

TextureStats computeStats(const FuzzyTexture& t);

} // namespace vkh::texelgen
