// rectsample/detail/pack4.hpp - four float lanes in an SSE register (pack.hpp's fpack<4>), and
// what is particular to four lanes: loading u pairs, storing sample records, the exponent bits.
//
// Internal: the batch entry points (sr.hpp's sample(u*, out*, n)) run the same templated code
// on four samples at once.
#pragma once

#include "pack.hpp"

#if defined(__SSE2__) || defined(_M_X64)
#define RECTSAMPLE_HAS_PACK4 1

namespace rectsample {
namespace detail {

/// Four (u.x, u.y) pairs (an array of vec2<float>) as two packets.
inline void load_pairs(const float* p, f4& x, f4& y) {
    const __m128 a = _mm_loadu_ps(p), b = _mm_loadu_ps(p + 4);
    x = f4(_mm_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0)));
    y = f4(_mm_shuffle_ps(a, b, _MM_SHUFFLE(3, 1, 3, 1)));
}

/// Four samples, packet fields in, 44-byte records out (point, wi, distance, pdf, uv, then the
/// valid bool and its padding written as one 32-bit 0 or 1): 4 x 4 transposes, layout checked by
/// the caller. Nothing is written outside the four records.
inline void store_records(float* o, const f4* f, const mask4& valid) {
    __m128 a = f[0].v, b = f[1].v, c = f[2].v, d = f[3].v;  // point.xyz, wi.x
    _MM_TRANSPOSE4_PS(a, b, c, d);
    __m128 e = f[4].v, g = f[5].v, h = f[6].v, k = f[7].v;  // wi.yz, distance, pdf
    _MM_TRANSPOSE4_PS(e, g, h, k);
    __m128 p = f[8].v, q = f[9].v;                                       // uv
    __m128 r = _mm_and_ps(valid.m, _mm_castsi128_ps(_mm_set1_epi32(1)));  // bool true = byte 1
    __m128 z = _mm_setzero_ps();
    _MM_TRANSPOSE4_PS(p, q, r, z);
    const __m128 rows[4][3] = {{a, e, p}, {b, g, q}, {c, h, r}, {d, k, z}};
    for (int j = 0; j < 4; ++j) {
        float* rec = o + 11 * j;
        _mm_storeu_ps(rec, rows[j][0]);
        _mm_storeu_ps(rec + 4, rows[j][1]);
        _mm_storel_pi(reinterpret_cast<__m64*>(rec + 8), rows[j][2]);                          // u, v
        _mm_store_ss(rec + 10, _mm_shuffle_ps(rows[j][2], rows[j][2], _MM_SHUFFLE(2, 2, 2, 2)));  // valid
    }
}

/// A power of two near 1/m, exactly as the scalar version computes it (exponent bits).
inline f4 inverse_power_of_two(const f4& m) {
    const __m128i e = _mm_and_si128(_mm_srli_epi32(_mm_castps_si128(m.v), 23), _mm_set1_epi32(0xff));
    const __m128i cap = _mm_set1_epi32(253);
    const __m128i big = _mm_cmpgt_epi32(e, cap);
    const __m128i ec = _mm_or_si128(_mm_and_si128(big, cap), _mm_andnot_si128(big, e));
    return f4(_mm_castsi128_ps(_mm_slli_epi32(_mm_sub_epi32(_mm_set1_epi32(254), ec), 23)));
}

}  // namespace detail
}  // namespace rectsample
#endif
