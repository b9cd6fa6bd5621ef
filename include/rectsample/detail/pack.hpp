// rectsample/detail/pack.hpp - N floats in one SSE (N = 4) or AVX (N = 8) register, as a scalar
// type for value_traits: one body for both widths, the instruction chosen per width.
//
// Internal: lets the batch entry points run the very same templated code on four or eight
// samples at once (sr.hpp's sample(u*, out*, n)) without <experimental/simd>. Only what the
// samplers use. pack4.hpp and pack8.hpp name the widths (and hold what differs between them:
// loads and stores of records, the exponent arithmetic); pack8 exists only in AVX2 builds.
#pragma once

#include "../value.hpp"

#include <cmath>
#include <cstddef>

#if defined(__SSE2__) || defined(_M_X64)
#include <immintrin.h>

namespace rectsample {
namespace detail {

/// The register of N float lanes.
template <int N> struct fpack_register;
template <> struct fpack_register<4> { using type = __m128; };
template <> struct fpack_register<8> { using type = __m256; };

/// The comparison result of N lanes: all ones or all zeros per lane.
template <int N>
struct fmask {
    using reg = typename fpack_register<N>::type;
    reg m;
    fmask() = default;  // uninitialised, like bool: no zeroing stores in the hot loops
    explicit fmask(reg v) : m(v) {}
    explicit fmask(bool b) : m(ones(b)) {}
    friend fmask operator&&(const fmask& a, const fmask& b) {
        if constexpr (N == 4) return fmask(_mm_and_ps(a.m, b.m));
        else return fmask(_mm256_and_ps(a.m, b.m));
    }
    friend fmask operator||(const fmask& a, const fmask& b) {
        if constexpr (N == 4) return fmask(_mm_or_ps(a.m, b.m));
        else return fmask(_mm256_or_ps(a.m, b.m));
    }
    friend fmask operator!(const fmask& a) {
        if constexpr (N == 4) return fmask(_mm_xor_ps(a.m, ones(true)));
        else return fmask(_mm256_xor_ps(a.m, ones(true)));
    }
    bool operator[](int i) const { return ((bits() >> i) & 1) != 0; }
    /// Lane i is bit i.
    int bits() const {
        if constexpr (N == 4) return _mm_movemask_ps(m);
        else return _mm256_movemask_ps(m);
    }
    static reg ones(bool b) {
        if constexpr (N == 4) return _mm_castsi128_ps(_mm_set1_epi32(b ? -1 : 0));
        else return _mm256_castsi256_ps(_mm256_set1_epi32(b ? -1 : 0));
    }
};

/// N float lanes.
template <int N>
struct fpack {
    using reg = typename fmask<N>::reg;
    using mask = fmask<N>;
    reg v;
    fpack() = default;  // uninitialised, like float: no zeroing stores in the hot loops
    fpack(float x) : v(set1(x)) {}  // NOLINT: broadcast, like a scalar
    explicit fpack(reg x) : v(x) {}
    static fpack load(const float* p) {
        if constexpr (N == 4) return fpack(_mm_loadu_ps(p));
        else return fpack(_mm256_loadu_ps(p));
    }
    void store(float* p) const {
        if constexpr (N == 4) _mm_storeu_ps(p, v);
        else _mm256_storeu_ps(p, v);
    }
    float operator[](int i) const {
        float t[N];
        store(t);
        return t[i];
    }
    friend fpack operator+(const fpack& a, const fpack& b) {
        if constexpr (N == 4) return fpack(_mm_add_ps(a.v, b.v));
        else return fpack(_mm256_add_ps(a.v, b.v));
    }
    friend fpack operator-(const fpack& a, const fpack& b) {
        if constexpr (N == 4) return fpack(_mm_sub_ps(a.v, b.v));
        else return fpack(_mm256_sub_ps(a.v, b.v));
    }
    friend fpack operator*(const fpack& a, const fpack& b) {
        if constexpr (N == 4) return fpack(_mm_mul_ps(a.v, b.v));
        else return fpack(_mm256_mul_ps(a.v, b.v));
    }
    friend fpack operator/(const fpack& a, const fpack& b) {
        if constexpr (N == 4) return fpack(_mm_div_ps(a.v, b.v));
        else return fpack(_mm256_div_ps(a.v, b.v));
    }
    friend fpack operator-(const fpack& a) { return fpack(bit_xor(a.v, set1(-0.0f))); }
    // ordered, quiet comparisons (false for NaN), as for scalars
    friend mask operator<(const fpack& a, const fpack& b) { return compare<_CMP_LT_OQ>(a, b); }
    friend mask operator>(const fpack& a, const fpack& b) { return compare<_CMP_GT_OQ>(a, b); }
    friend mask operator<=(const fpack& a, const fpack& b) { return compare<_CMP_LE_OQ>(a, b); }
    friend mask operator>=(const fpack& a, const fpack& b) { return compare<_CMP_GE_OQ>(a, b); }
    friend mask operator==(const fpack& a, const fpack& b) { return compare<_CMP_EQ_OQ>(a, b); }
    // value.hpp's vmin, vmax and clamp in one instruction each, same results (NaN included):
    // vmin(a, b) = b < a ? b : a = min(b, a), vmax(a, b) = a < b ? b : a = max(b, a). Hidden
    // friends (found by ADL only), so that they hide nothing for scalar calls.
    friend fpack vmin(const fpack& a, const fpack& b) { return fpack(min(b.v, a.v)); }
    friend fpack vmax(const fpack& a, const fpack& b) { return fpack(max(b.v, a.v)); }
    friend fpack clamp(const fpack& x, const fpack& lo, const fpack& hi) { return fpack(min(max(x.v, lo.v), hi.v)); }
    friend fpack sqrt(const fpack& a) {
        if constexpr (N == 4) return fpack(_mm_sqrt_ps(a.v));
        else return fpack(_mm256_sqrt_ps(a.v));
    }
    friend fpack abs(const fpack& a) {
        if constexpr (N == 4) return fpack(_mm_andnot_ps(set1(-0.0f), a.v));
        else return fpack(_mm256_andnot_ps(set1(-0.0f), a.v));
    }
    friend mask isfinite(const fpack& a) { return a * fpack(0.0f) == fpack(0.0f); }  // x * 0 is 0 unless x is NaN or infinite
    /// f applied lane by lane (the few calls no sampler makes on its hot path).
    template <class F> friend fpack lanewise(const fpack& a, F&& f) {
        float t[N];
        a.store(t);
        for (float& x : t) x = f(x);
        return load(t);
    }
    friend fpack sin(const fpack& a) { return lanewise(a, [](float x) { return std::sin(x); }); }
    friend fpack cos(const fpack& a) { return lanewise(a, [](float x) { return std::cos(x); }); }
    friend fpack acos(const fpack& a) { return lanewise(a, [](float x) { return std::acos(x); }); }

    static reg set1(float x) {
        if constexpr (N == 4) return _mm_set1_ps(x);
        else return _mm256_set1_ps(x);
    }

private:
    static reg bit_xor(reg a, reg b) {
        if constexpr (N == 4) return _mm_xor_ps(a, b);
        else return _mm256_xor_ps(a, b);
    }
    static reg min(reg a, reg b) {
        if constexpr (N == 4) return _mm_min_ps(a, b);
        else return _mm256_min_ps(a, b);
    }
    static reg max(reg a, reg b) {
        if constexpr (N == 4) return _mm_max_ps(a, b);
        else return _mm256_max_ps(a, b);
    }
    template <int Predicate> static mask compare(const fpack& a, const fpack& b) {
        if constexpr (N == 8) return mask(_mm256_cmp_ps(a.v, b.v, Predicate));
        else if constexpr (Predicate == _CMP_LT_OQ) return mask(_mm_cmplt_ps(a.v, b.v));
        else if constexpr (Predicate == _CMP_GT_OQ) return mask(_mm_cmpgt_ps(a.v, b.v));
        else if constexpr (Predicate == _CMP_LE_OQ) return mask(_mm_cmple_ps(a.v, b.v));
        else if constexpr (Predicate == _CMP_GE_OQ) return mask(_mm_cmpge_ps(a.v, b.v));
        else return mask(_mm_cmpeq_ps(a.v, b.v));
    }
};

using mask4 = fmask<4>;
using f4 = fpack<4>;  ///< SSE (pack4.hpp)
using mask8 = fmask<8>;
using f8 = fpack<8>;  ///< AVX2 builds only (pack8.hpp)

}  // namespace detail

template <int N>
struct value_traits<detail::fpack<N>> {
    using T = detail::fpack<N>;
    using scalar = float;
    using mask = detail::fmask<N>;
    using wide = T;
    static constexpr std::size_t width = N;
    static T select(const mask& m, const T& a, const T& b) {
        if constexpr (N == 8) return T(_mm256_blendv_ps(b.v, a.v, m.m));
#ifdef __SSE4_1__
        else return T(_mm_blendv_ps(b.v, a.v, m.m));
#else
        else return T(_mm_or_ps(_mm_and_ps(m.m, a.v), _mm_andnot_ps(m.m, b.v)));
#endif
    }
    static bool any(const mask& m) { return m.bits() != 0; }
    static bool all(const mask& m) { return m.bits() == (1 << N) - 1; }
    static wide widen(const T& v) { return v; }
    static T narrow(const wide& v) { return v; }
};

}  // namespace rectsample
#endif
