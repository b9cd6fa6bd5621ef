// rectsample/detail/pack8.hpp - eight float lanes in an AVX register (pack.hpp's fpack<8>), and
// what is particular to eight lanes: loading u pairs, storing sample records, the exponent bits.
//
// Internal, the AVX2 sibling of pack4.hpp: when the user's build targets AVX2 (e.g.
// -march=x86-64-v3), the batch entry points (sr.hpp's sample(u*, out*, n)) run the same
// templated code on eight samples at once. Nothing here is used otherwise.
#pragma once

#include "pack4.hpp"

#if defined(__AVX2__)
#define RECTSAMPLE_HAS_PACK8 1

namespace rectsample {
namespace detail {

/// Eight (u.x, u.y) pairs as two packets (pack4.hpp's load_pairs, twice).
inline void load_pairs(const float* p, f8& x, f8& y) {
    const __m256 a = _mm256_loadu_ps(p), b = _mm256_loadu_ps(p + 8);  // x0 y0 .. x3 y3 | x4 y4 .. x7 y7
    const __m256 lo = _mm256_permute2f128_ps(a, b, 0x20);  // x0 y0 x1 y1 | x4 y4 x5 y5
    const __m256 hi = _mm256_permute2f128_ps(a, b, 0x31);  // x2 y2 x3 y3 | x6 y6 x7 y7
    x = f8(_mm256_shuffle_ps(lo, hi, _MM_SHUFFLE(2, 0, 2, 0)));  // x0 x1 x2 x3 | x4 x5 x6 x7
    y = f8(_mm256_shuffle_ps(lo, hi, _MM_SHUFFLE(3, 1, 3, 1)));
}

/// Eight samples to 44-byte records: pack4.hpp's store_records on each half.
inline void store_records(float* o, const f8* f, const mask8& valid) {
    f4 lo[10], hi[10];
    for (int c = 0; c < 10; ++c) {
        lo[c] = f4(_mm256_castps256_ps128(f[c].v));
        hi[c] = f4(_mm256_extractf128_ps(f[c].v, 1));
    }
    store_records(o, lo, mask4(_mm256_castps256_ps128(valid.m)));
    store_records(o + 44, hi, mask4(_mm256_extractf128_ps(valid.m, 1)));
}

/// A power of two near 1/m, exactly as the scalar version computes it (exponent bits).
inline f8 inverse_power_of_two(const f8& m) {
    const __m256i e = _mm256_and_si256(_mm256_srli_epi32(_mm256_castps_si256(m.v), 23), _mm256_set1_epi32(0xff));
    const __m256i ec = _mm256_min_epi32(e, _mm256_set1_epi32(253));
    return f8(_mm256_castsi256_ps(_mm256_slli_epi32(_mm256_sub_epi32(_mm256_set1_epi32(254), ec), 23)));
}

}  // namespace detail
}  // namespace rectsample
#endif
