// rectsample/detail/pack4.hpp - four floats in an SSE register, as a scalar type for value_traits.
//
// Internal: lets the batch entry points run the very same templated code on four samples at
// once (sr.hpp's sample(u*, out*, n)) without <experimental/simd>. Only what the samplers use.
#pragma once

#include "../value.hpp"

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define RECTSAMPLE_HAS_PACK4 1

namespace rectsample {
namespace detail {

struct mask4 {
    __m128 m;
    mask4() : m(_mm_setzero_ps()) {}
    explicit mask4(__m128 v) : m(v) {}
    explicit mask4(bool b) : m(_mm_castsi128_ps(_mm_set1_epi32(b ? -1 : 0))) {}
    friend mask4 operator&&(const mask4& a, const mask4& b) { return mask4(_mm_and_ps(a.m, b.m)); }
    friend mask4 operator||(const mask4& a, const mask4& b) { return mask4(_mm_or_ps(a.m, b.m)); }
    friend mask4 operator!(const mask4& a) { return mask4(_mm_xor_ps(a.m, _mm_castsi128_ps(_mm_set1_epi32(-1)))); }
    bool operator[](int i) const { return ((_mm_movemask_ps(m) >> i) & 1) != 0; }
};

struct f4 {
    __m128 v;
    f4() : v(_mm_setzero_ps()) {}
    f4(float x) : v(_mm_set1_ps(x)) {}  // NOLINT: broadcast, like a scalar
    explicit f4(__m128 x) : v(x) {}
    f4(float a, float b, float c, float d) : v(_mm_setr_ps(a, b, c, d)) {}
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

/// A power of two near 1/m, exactly as the scalar version computes it (exponent bits).
inline f4 inverse_power_of_two_f4(const f4& m) {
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
        return detail::f4(_mm_or_ps(_mm_and_ps(m.m, a.v), _mm_andnot_ps(m.m, b.v)));
    }
    static bool any(const mask& m) { return _mm_movemask_ps(m.m) != 0; }
    static bool all(const mask& m) { return _mm_movemask_ps(m.m) == 0xf; }
    static wide widen(const detail::f4& v) { return v; }
    static detail::f4 narrow(const wide& v) { return v; }
};

}  // namespace rectsample
#endif
