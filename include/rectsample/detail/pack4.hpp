// rectsample/detail/pack4.hpp - four floats in an SSE register, as a scalar type for value_traits.
//
// Internal: lets the batch entry points run the very same templated code on four samples at
// once (sr.hpp's sample(u*, out*, n)) without <experimental/simd>. Only what the samplers use.
#pragma once

#include "../value.hpp"

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#include <xmmintrin.h>
#ifdef __SSE4_1__
#include <smmintrin.h>
#endif
#define RECTSAMPLE_HAS_PACK4 1

namespace rectsample {
namespace detail {

struct mask4 {
    __m128 m;
    mask4() = default;  // uninitialised, like bool: no zeroing stores in the hot loops
    explicit mask4(__m128 v) : m(v) {}
    explicit mask4(bool b) : m(_mm_castsi128_ps(_mm_set1_epi32(b ? -1 : 0))) {}
    friend mask4 operator&&(const mask4& a, const mask4& b) { return mask4(_mm_and_ps(a.m, b.m)); }
    friend mask4 operator||(const mask4& a, const mask4& b) { return mask4(_mm_or_ps(a.m, b.m)); }
    friend mask4 operator!(const mask4& a) { return mask4(_mm_xor_ps(a.m, _mm_castsi128_ps(_mm_set1_epi32(-1)))); }
    bool operator[](int i) const { return ((_mm_movemask_ps(m) >> i) & 1) != 0; }
    int bits() const { return _mm_movemask_ps(m); }
};

struct f4 {
    __m128 v;
    f4() = default;  // uninitialised, like float: no zeroing stores in the hot loops
    f4(float x) : v(_mm_set1_ps(x)) {}  // NOLINT: broadcast, like a scalar
    explicit f4(__m128 x) : v(x) {}
    f4(float a, float b, float c, float d) : v(_mm_setr_ps(a, b, c, d)) {}
    static f4 load(const float* p) { return f4(_mm_loadu_ps(p)); }
    void store(float* p) const { _mm_storeu_ps(p, v); }
    float operator[](int i) const {
        alignas(16) float t[4];
        _mm_store_ps(t, v);
        return t[i];
    }
    friend f4 operator+(const f4& a, const f4& b) { return f4(_mm_add_ps(a.v, b.v)); }
    friend f4 operator-(const f4& a, const f4& b) { return f4(_mm_sub_ps(a.v, b.v)); }
    friend f4 operator*(const f4& a, const f4& b) { return f4(_mm_mul_ps(a.v, b.v)); }
    friend f4 operator/(const f4& a, const f4& b) { return f4(_mm_div_ps(a.v, b.v)); }
    friend f4 operator-(const f4& a) { return f4(_mm_xor_ps(a.v, _mm_set1_ps(-0.0f))); }
    friend mask4 operator<(const f4& a, const f4& b) { return mask4(_mm_cmplt_ps(a.v, b.v)); }
    friend mask4 operator>(const f4& a, const f4& b) { return mask4(_mm_cmpgt_ps(a.v, b.v)); }
    friend mask4 operator<=(const f4& a, const f4& b) { return mask4(_mm_cmple_ps(a.v, b.v)); }
    friend mask4 operator>=(const f4& a, const f4& b) { return mask4(_mm_cmpge_ps(a.v, b.v)); }
    friend mask4 operator==(const f4& a, const f4& b) { return mask4(_mm_cmpeq_ps(a.v, b.v)); }
    // value.hpp's vmin, vmax and clamp in one instruction each, same results (NaN included):
    // vmin(a, b) = b < a ? b : a = min(b, a), vmax(a, b) = a < b ? b : a = max(b, a). Hidden
    // friends (found by ADL only), so that they hide nothing for scalar calls.
    friend f4 vmin(const f4& a, const f4& b) { return f4(_mm_min_ps(b.v, a.v)); }
    friend f4 vmax(const f4& a, const f4& b) { return f4(_mm_max_ps(b.v, a.v)); }
    friend f4 clamp(const f4& x, const f4& lo, const f4& hi) { return f4(_mm_min_ps(_mm_max_ps(x.v, lo.v), hi.v)); }
    friend f4 sqrt(const f4& a) { return f4(_mm_sqrt_ps(a.v)); }
    friend f4 abs(const f4& a) { return f4(_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)); }
    friend mask4 isfinite(const f4& a) {  // x * 0 is 0 unless x is NaN or infinite
        return mask4(_mm_cmpeq_ps(_mm_mul_ps(a.v, _mm_setzero_ps()), _mm_setzero_ps()));
    }
    template <class F> friend f4 lanewise(const f4& a, F&& f) { return f4(f(a[0]), f(a[1]), f(a[2]), f(a[3])); }
    friend f4 sin(const f4& a) { return lanewise(a, [](float x) { return std::sin(x); }); }
    friend f4 cos(const f4& a) { return lanewise(a, [](float x) { return std::cos(x); }); }
    friend f4 acos(const f4& a) { return lanewise(a, [](float x) { return std::acos(x); }); }
};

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

template <>
struct value_traits<detail::f4> {
    using scalar = float;
    using mask = detail::mask4;
    using wide = detail::f4;
    static constexpr std::size_t width = 4;
    static detail::f4 select(const mask& m, const detail::f4& a, const detail::f4& b) {
#ifdef __SSE4_1__
        return detail::f4(_mm_blendv_ps(b.v, a.v, m.m));
#else
        return detail::f4(_mm_or_ps(_mm_and_ps(m.m, a.v), _mm_andnot_ps(m.m, b.v)));
#endif
    }
    static bool any(const mask& m) { return _mm_movemask_ps(m.m) != 0; }
    static bool all(const mask& m) { return _mm_movemask_ps(m.m) == 0xf; }
    static wide widen(const detail::f4& v) { return v; }
    static detail::f4 narrow(const wide& v) { return v; }
};

}  // namespace rectsample
#endif
