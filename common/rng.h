#pragma once
// A small, fully specified random generator (PCG32, O'Neill 2014), so that the
// same seed gives the same numbers on every compiler and standard library —
// std::uniform_real_distribution does not promise that.
//
//   Pcg32 rng(seed, /*stream*/ 3);
//   double x = rng.uniform();          // [0, 1)
//   uint32_t i = rng.below(10);        // [0, 10)
#include <cstdint>

namespace vkh {

class Pcg32 {
  public:
    Pcg32(uint64_t seed, uint64_t stream) {
        m_inc = (stream << 1u) | 1u;
        m_state = 0;
        next();
        m_state += seed;
        next();
    }
    uint32_t next() {
        uint64_t old = m_state;
        m_state = old * 6364136223846793005ULL + m_inc;
        auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        auto rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((-rot) & 31u));
    }
    // 53 random bits, exactly representable: [0, 1).
    double uniform() {
        uint64_t hi = next() >> 5; // 27 bits
        uint64_t lo = next() >> 6; // 26 bits
        return static_cast<double>((hi << 26) | lo) * (1.0 / 9007199254740992.0);
    }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    // Unbiased integer in [0, n), n > 0 (Lemire's rejection).
    uint32_t below(uint32_t n) {
        uint32_t threshold = (0u - n) % n;
        for (;;) {
            uint32_t r = next();
            if (r >= threshold)
                return r % n;
        }
    }

  private:
    uint64_t m_state;
    uint64_t m_inc;
};

} // namespace vkh
