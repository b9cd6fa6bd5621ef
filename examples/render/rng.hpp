// rectsample-render: the renderer's random numbers. Each pixel draws from its own stream of
// the library's PCG32 (rectsample/testing/rng.hpp), seeded from (seed, pixel, stream) only, so
// that an image does not depend on threads or scheduling; mix64 also hashes rays (alpha blend).
#pragma once

#include "scene.hpp"

#include <rectsample/testing/rng.hpp>

#include <cstdint>

namespace rsr {

/// The splitmix64 finaliser: a bijective 64-bit mix.
inline std::uint64_t mix64(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/// The random sequence of one pixel: uniform floats in [0, 1) with 24 random bits.
class pixel_rng {
public:
    pixel_rng(std::uint64_t seed, std::uint64_t pixel, std::uint64_t stream) : g_(seeded(seed, pixel, stream)) {}
    float uniform() { return g_.next_float(); }
    v2 uniform2() {
        const float a = uniform();
        return {a, uniform()};
    }

private:
    /// PCG32 with increment 2x + 1 and state `start` advanced once, x = mix64(stream * K ^ pixel),
    /// start = mix64(seed ^ mix64(pixel + K' stream)). pcg32(seed', x) sets state = inc + seed'
    /// before its one advance, so seed' = start - inc.
    static rectsample::testing::pcg32 seeded(std::uint64_t seed, std::uint64_t pixel, std::uint64_t stream) {
        const std::uint64_t x = mix64(stream * 0x632be59bd9b4e019ull ^ pixel);
        const std::uint64_t inc = (x << 1) | 1u;
        const std::uint64_t start = mix64(seed ^ mix64(pixel + 0x1234567ull * stream));
        return rectsample::testing::pcg32(start - inc, x);
    }
    rectsample::testing::pcg32 g_;
};

}  // namespace rsr
