#include "texelgen/fuzzy_texture.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace vkh::texelgen {

float halfToFloat(uint16_t h) {
    uint32_t sign = uint32_t(h & 0x8000u) << 16;
    uint32_t exp = (h >> 10) & 0x1fu;
    uint32_t man = h & 0x3ffu;
    uint32_t bits;
    if (exp == 0) {
        if (man == 0) {
            bits = sign;
        } else { // subnormal: renormalise
            int e = -1;
            do {
                ++e;
                man <<= 1;
            } while ((man & 0x400u) == 0);
            bits = sign | uint32_t(127 - 15 - e) << 23 | (man & 0x3ffu) << 13;
        }
    } else if (exp == 31) {
        bits = sign | 0x7f800000u | man << 13;
    } else {
        bits = sign | (exp + 112u) << 23 | man << 13;
    }
    return std::bit_cast<float>(bits);
}

uint16_t floatToHalf(float f) {
    uint32_t x = std::bit_cast<uint32_t>(f);
    uint32_t sign = (x >> 16) & 0x8000u;
    uint32_t absx = x & 0x7fffffffu;
    if (absx >= 0x7f800000u) // inf or NaN
        return uint16_t(sign | 0x7c00u | (absx > 0x7f800000u ? 0x200u : 0u));
    if (absx >= 0x477ff000u) // rounds to >= 65520: overflow to inf
        return uint16_t(sign | 0x7c00u);
    if (absx < 0x38800000u) { // below the smallest normal half: subnormal or 0
        if (absx < 0x33000000u)
            return uint16_t(sign);
        uint32_t e = absx >> 23;
        uint32_t man = (absx & 0x7fffffu) | 0x800000u;
        uint32_t shift = 126u - e; // 14..24
        uint32_t half = man >> shift;
        uint32_t rem = man & ((1u << shift) - 1u);
        uint32_t mid = 1u << (shift - 1u);
        if (rem > mid || (rem == mid && (half & 1u)))
            ++half;
        return uint16_t(sign | half);
    }
    uint32_t h = ((absx - 0x38000000u) >> 13);
    uint32_t rem = absx & 0x1fffu;
    if (rem > 0x1000u || (rem == 0x1000u && (h & 1u)))
        ++h;
    return uint16_t(sign | h);
}

float FuzzyTexture::densityAt(uint32_t x, uint32_t y, uint32_t z) const {
    return halfToFloat(density[index(x, y, z)]);
}

TextureStats computeStats(const FuzzyTexture& t) {
    TextureStats s;
    s.cells = t.cells();
    double coh = 0.0;
    for (size_t i = 0; i < t.density.size(); ++i) {
        double d = halfToFloat(t.density[i]);
        if (d > 0.0) {
            ++s.nonEmptyCells;
            s.totalDensity += d;
            s.maxDensity = std::max(s.maxDensity, d);
            coh += std::max(0, int(t.tangent[i][3])) / 127.0;
        }
    }
    if (s.nonEmptyCells) {
        s.meanDensityNonEmpty = s.totalDensity / double(s.nonEmptyCells);
        s.meanCoherence = coh / double(s.nonEmptyCells);
    }
    return s;
}

} // namespace vkh::texelgen
