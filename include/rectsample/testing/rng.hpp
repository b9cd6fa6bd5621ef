// rectsample/testing/rng.hpp - a small, portable, seedable generator (PCG32, O'Neill 2014),
// so that every randomized check draws the same numbers on every platform.
#pragma once

#include <cstdint>
#include <limits>

namespace rectsample::testing {

class pcg32 {
public:
    explicit pcg32(std::uint64_t seed = 0x853c49e6748fea9bULL, std::uint64_t stream = 0xda3e39cb94b95bdbULL) {
        inc_ = (stream << 1u) | 1u;
        next_u32();
        state_ += seed;
        next_u32();
    }
    std::uint32_t next_u32() {
        const std::uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto rot = static_cast<std::uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    /// Uniform double in [0, 1) with 53 random bits.
    double next_double() {
        const std::uint64_t hi = next_u32(), lo = next_u32();
        return static_cast<double>(((hi << 32u) | lo) >> 11u) * (1.0 / 9007199254740992.0);
    }
    /// Uniform float in [0, 1) with 24 random bits.
    float next_float() { return static_cast<float>(next_u32() >> 8u) * (1.0f / 16777216.0f); }
    double uniform(double lo, double hi) { return lo + (hi - lo) * next_double(); }
    /// Uniform integer in [0, n).
    std::uint32_t below(std::uint32_t n) {
        return static_cast<std::uint32_t>((static_cast<std::uint64_t>(next_u32()) * n) >> 32u);
    }

private:
    std::uint64_t state_ = 0, inc_ = 0;
};

/// Uniform [0,1) draw in precision T.
template <class T> T uniform01(pcg32& g) {
    if constexpr (std::numeric_limits<T>::digits <= 24) return static_cast<T>(g.next_float());
    else return static_cast<T>(g.next_double());
}

}  // namespace rectsample::testing
