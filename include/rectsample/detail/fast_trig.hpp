// rectsample/detail/fast_trig.hpp - the few trigonometric kernels the SR sampler needs.
//
// Three kernels, on reduced ranges the callers guarantee, so no range reduction:
//   sincos_quadrant(w): sin and cos of w in [0, pi/2];
//   atan2_upper(s, c): the angle in [0, pi] of a point (c, s) with s >= 0;
//   inv_twice_atan01(t, 1/t): 1 / (2 atan t) for t in [0, 1] (a solid angle's reciprocal).
// For float lanes (float, or a packet of floats) they are short polynomials, branch-free
// (select), fitted here by iteratively reweighted least squares (near-minimax):
//   sin(w) = w P(w^2), deg 4 in w^2: max relative error 4.3e-9 on [0, pi/2] (fit);
//   cos(w) = Q(w^2), deg 5: max absolute error 2.2e-10 on [0, pi/2] (fit);
//   atan(t) = t R(t^2), deg 7: max relative error 8.9e-8 on [0, 1] (fit);
//   t / atan(t) = Q(t^2), deg 7: max relative error 1.9e-8 on [0, 1] (fit, Lawson).
// All evaluated by Estrin's scheme (short dependency chains; x86-64-v2 has no FMA).
// Evaluated in float (Estrin), measured against long double over 1e7 points each (docs/methods/
// sr.md): sin <= 2.1e-7 relative (3.5 ulp), cos <= 1.1e-7 absolute, atan2 <= 3.2e-7 absolute and
// relative, 1 / (2 atan t) <= 2.9e-7 relative (2e7 points); the sampler needs ~1e-5 (Omega scales u).
// Double and long double lanes call the standard library.
#pragma once

#include "../value.hpp"

#include <type_traits>
#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#endif

// Forced inlining of the per-sample helpers (value.hpp's RECTSAMPLE_INLINE).
#ifndef RECTSAMPLE_SR_INLINE
#define RECTSAMPLE_SR_INLINE RECTSAMPLE_INLINE
#endif

namespace rectsample {
namespace detail {

template <class T>
struct sin_cos {
    T s, c;
};

template <class T>
constexpr bool is_float_lane = std::is_same<scalar_t<T>, float>::value;

/// Square root without the errno side path of std::sqrt (sqrtss/sqrtsd directly): the same
/// correctly rounded result, and computations whose result is unused can be removed.
template <class T>
RECTSAMPLE_SR_INLINE T root(const T& x) {
#if defined(__SSE2__) || defined(_M_X64)
    if constexpr (std::is_same<T, float>::value) {
        return _mm_cvtss_f32(_mm_sqrt_ss(_mm_set_ss(x)));
    } else if constexpr (std::is_same<T, double>::value) {
        const __m128d v = _mm_set_sd(x);
        return _mm_cvtsd_f64(_mm_sqrt_sd(v, v));
    } else {
        return sqrt(x);
    }
#else
    return sqrt(x);
#endif
}

/// sin and cos of w, w in [0, pi/2] (callers guarantee the range).
template <class T>
RECTSAMPLE_SR_INLINE sin_cos<T> sincos_quadrant(const T& w) {
    if constexpr (is_float_lane<T>) {
        // Estrin's scheme: short dependency chains (x86-64-v2 has no FMA)
        const T z = w * w, z2 = z * z, z4 = z2 * z2;
        const T s01 = lit<T>(0.9999999957369591L) + lit<T>(-0.16666657998308756L) * z;
        const T s23 = lit<T>(0.008333051213133233L) + lit<T>(-0.0001980908626293841L) * z;
        const T s = s01 + z2 * s23 + z4 * lit<T>(2.6052496442951666e-06L);
        const T c01 = lit<T>(0.9999999997808322L) + lit<T>(-0.4999999935887492L) * z;
        const T c23 = lit<T>(0.04166663627269757L) + lit<T>(-0.0013888361583605454L) * z;
        const T c45 = lit<T>(2.4760170625857932e-05L) + lit<T>(-2.605165790645039e-07L) * z;
        const T c = (c01 + z2 * c23) + z4 * c45;
        return {s * w, c};
    } else {
        return {sin(w), cos(w)};
    }
}

/// atan(t) for t in [0, 1] by its polynomial, folded to the angle in [0, pi] of the point (c, s),
/// s >= 0, whose ratio min(|s|, |c|) / max(|s|, |c|) is t (steep: |s| > |c|). Float lanes only.
template <class T>
RECTSAMPLE_SR_INLINE T atan_fold(const T& t, const mask_t<T>& steep, const T& c) {
    const T z = t * t, z2 = z * z, z4 = z2 * z2;
    const T p01 = lit<T>(0.9999999114438097L) + lit<T>(-0.33332093851154876L) * z;
    const T p23 = lit<T>(0.19971381339427896L) + lit<T>(-0.1402946143862437L) * z;
    const T p45 = lit<T>(0.09942890702557436L) + lit<T>(-0.05990682171103162L) * z;
    const T p67 = lit<T>(0.0245587793795391L) + lit<T>(-0.004780962158604086L) * z;
    T r = (p01 + z2 * p23) + z4 * (p45 + z2 * p67);
    r = r * t;
    const T half_pi = lit<T>(1.57079632679489661923L), pi = lit<T>(3.14159265358979323846L);
    r = select<T>(steep, half_pi - r, r);
    return select<T>(c < lit<T>(0), pi - r, r);
}

/// atan2(s, c) for s >= 0: the angle in [0, pi].
template <class T>
RECTSAMPLE_SR_INLINE T atan2_upper(const T& s, const T& c) {
    if constexpr (is_float_lane<T>) {
        const T as = abs(s), ac = abs(c);
        const mask_t<T> steep = as > ac;
        const T num = select<T>(steep, ac, as), den = select<T>(steep, as, ac);
        return atan_fold(num / select<T>(den > lit<T>(0), den, lit<T>(1)), steep, c);
    } else {
        return atan2(s, c);
    }
}

/// atan2_upper(s, c) given q = s / c and iq = c / s (the same divisions the caller makes for
/// inv_twice_atan01): no division of its own, the same result. Float lanes only.
template <class T>
RECTSAMPLE_SR_INLINE T atan2_upper_quotients(const T& s, const T& c, const T& q, const T& iq) {
    const T as = abs(s), ac = abs(c);
    const mask_t<T> steep = as > ac;
    // |s| / |c| or |c| / |s| (s = c = 0: 0, as atan2_upper)
    const T t = select<T>(steep, abs(iq), select<T>(ac > lit<T>(0), abs(q), lit<T>(0)));
    return atan_fold(t, steep, c);
}

/// 1 / (2 atan(t)) for t in [0, 1], given t and 1 / t: Q(t^2) / (2 t) with Q(z) = t / atan(t)
/// (smooth, from 1 to 4 / pi), degree 7 in z fitted here by Lawson's algorithm (max relative error
/// 1.9e-8; evaluated in float, 2.9e-7 against long double over 2e7 points): the reciprocal of a
/// solid angle 2 atan(t) without computing the angle first, so that no division waits for it.
/// Float lanes only (others divide by the standard atan).
template <class T>
RECTSAMPLE_SR_INLINE T inv_twice_atan01(const T& t, const T& inv_t) {
    if constexpr (is_float_lane<T>) {
        // the coefficients halved (exact): 1 / (2 atan t) = (Q / 2) / t
        const T z = t * t, z2 = z * z, z4 = z2 * z2;
        const T q01 = lit<T>(0.5 * 1.0000000159391726L) + lit<T>(0.5 * 0.3333309812359676L) * z;
        const T q23 = lit<T>(0.5 * -0.08883252006270868L) + lit<T>(0.5 * 0.046042971892956544L) * z;
        const T q45 = lit<T>(0.5 * -0.02779543536495996L) + lit<T>(0.5 * 0.015396835788848538L) * z;
        const T q67 = lit<T>(0.5 * -0.006063499643441564L) + lit<T>(0.5 * 0.001160219210230296L) * z;
        return ((q01 + z2 * q23) + z4 * (q45 + z2 * q67)) * inv_t;
    } else {
        return lit<T>(0.5) / atan(t);
    }
}

}  // namespace detail
}  // namespace rectsample
