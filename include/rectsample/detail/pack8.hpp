// rectsample/detail/pack8.hpp - eight floats in an AVX register, as a scalar type for value_traits.
//
// Internal, the AVX2 sibling of pack4.hpp: when the user's build targets AVX2 (e.g.
// -march=x86-64-v3), the batch entry points (sr.hpp's sample(u*, out*, n)) run the same
// templated code on eight samples at once. Nothing here is used otherwise.
#pragma once

#include "../value.hpp"
#include "pack4.hpp"

#include <cmath>

#if defined(__AVX2__)
#include <immintrin.h>
#define RECTSAMPLE_HAS_PACK8 1

namespace rectsample {
namespace detail {

struct mask8 {
    __m256 m;
    mask8() = default;  // uninitialised, like bool: no zeroing stores in the hot loops
    explicit mask8(__m256 v) : m(v) {}
    explicit mask8(bool b) : m(_mm256_castsi256_ps(_mm256_set1_epi32(b ? -1 : 0))) {}
    friend mask8 operator&&(const mask8& a, const mask8& b) { return mask8(_mm256_and_ps(a.m, b.m)); }
    friend mask8 operator||(const mask8& a, const mask8& b) { return mask8(_mm256_or_ps(a.m, b.m)); }
    friend mask8 operator!(const mask8& a) { return mask8(_mm256_xor_ps(a.m, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))); }
    bool operator[](int i) const { return ((_mm256_movemask_ps(m) >> i) & 1) != 0; }
    int bits() const { return _mm256_movemask_ps(m); }
};

struct f8 {
    __m256 v;
    f8() = default;  // uninitialised, like float: no zeroing stores in the hot loops
    f8(float x) : v(_mm256_set1_ps(x)) {}  // NOLINT: broadcast, like a scalar
    explicit f8(__m256 x) : v(x) {}
    static f8 load(const float* p) { return f8(_mm256_loadu_ps(p)); }
    void store(float* p) const { _mm256_storeu_ps(p, v); }
    float operator[](int i) const {
        alignas(32) float t[8];
        _mm256_store_ps(t, v);
        return t[i];
    }
    friend f8 operator+(const f8& a, const f8& b) { return f8(_mm256_add_ps(a.v, b.v)); }
    friend f8 operator-(const f8& a, const f8& b) { return f8(_mm256_sub_ps(a.v, b.v)); }
    friend f8 operator*(const f8& a, const f8& b) { return f8(_mm256_mul_ps(a.v, b.v)); }
    friend f8 operator/(const f8& a, const f8& b) { return f8(_mm256_div_ps(a.v, b.v)); }
    friend f8 operator-(const f8& a) { return f8(_mm256_xor_ps(a.v, _mm256_set1_ps(-0.0f))); }
    friend mask8 operator<(const f8& a, const f8& b) { return mask8(_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)); }
    friend mask8 operator>(const f8& a, const f8& b) { return mask8(_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)); }
    friend mask8 operator<=(const f8& a, const f8& b) { return mask8(_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)); }
    friend mask8 operator>=(const f8& a, const f8& b) { return mask8(_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)); }
    friend mask8 operator==(const f8& a, const f8& b) { return mask8(_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ)); }
    // value.hpp's vmin, vmax and clamp in one instruction each, same results (NaN included):
    // vmin(a, b) = b < a ? b : a = min(b, a), vmax(a, b) = a < b ? b : a = max(b, a). Hidden
    // friends (found by ADL only), so that they hide nothing for scalar calls.
    friend f8 vmin(const f8& a, const f8& b) { return f8(_mm256_min_ps(b.v, a.v)); }
    friend f8 vmax(const f8& a, const f8& b) { return f8(_mm256_max_ps(b.v, a.v)); }
    friend f8 clamp(const f8& x, const f8& lo, const f8& hi) { return f8(_mm256_min_ps(_mm256_max_ps(x.v, lo.v), hi.v)); }
    friend f8 sqrt(const f8& a) { return f8(_mm256_sqrt_ps(a.v)); }
    friend f8 abs(const f8& a) { return f8(_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)); }
    friend mask8 isfinite(const f8& a) {  // x * 0 is 0 unless x is NaN or infinite
        return mask8(_mm256_cmp_ps(_mm256_mul_ps(a.v, _mm256_setzero_ps()), _mm256_setzero_ps(), _CMP_EQ_OQ));
    }
    template <class F> friend f8 lanewise(const f8& a, F&& f) {
        alignas(32) float t[8];
        _mm256_store_ps(t, a.v);
        for (float& x : t) x = f(x);
        return f8(_mm256_load_ps(t));
    }
    friend f8 sin(const f8& a) { return lanewise(a, [](float x) { return std::sin(x); }); }
    friend f8 cos(const f8& a) { return lanewise(a, [](float x) { return std::cos(x); }); }
    friend f8 acos(const f8& a) { return lanewise(a, [](float x) { return std::acos(x); }); }
};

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

template <>
struct value_traits<detail::f8> {
    using scalar = float;
    using mask = detail::mask8;
    using wide = detail::f8;
    static constexpr std::size_t width = 8;
    static detail::f8 select(const mask& m, const detail::f8& a, const detail::f8& b) {
        return detail::f8(_mm256_blendv_ps(b.v, a.v, m.m));
    }
    static bool any(const mask& m) { return _mm256_movemask_ps(m.m) != 0; }
    static bool all(const mask& m) { return _mm256_movemask_ps(m.m) == 0xff; }
    static wide widen(const detail::f8& v) { return v; }
    static detail::f8 narrow(const wide& v) { return v; }
};

}  // namespace rectsample
#endif
