// rectsample/detail/trig.hpp - the trigonometric kernels of the samplers, on reduced ranges.
//
// The callers guarantee the ranges, so there is no range reduction:
//   sincos_quadrant(w): sin and cos of w in [0, pi/2] (a little beyond is fine);
//   atan01(t), atan2_upper(s, c), atan2_full(y, x), atan2_pair, atan2_x4: atan on [0, 1] folded
//     to the angle of a point in the upper half plane, in (-pi, pi], two sharing a division,
//     four in one SSE register;
//   inv_twice_atan01(t, 1/t): 1 / (2 atan t) for t in [0, 1] (a solid angle's reciprocal).
// For float lanes (float, or a packet of floats) they are short polynomials, branch-free
// (select), fitted by iteratively reweighted least squares / Lawson (near-minimax):
//   sin(w) = w P(w^2), deg 4 in w^2: max relative error 4.3e-9 on [0, pi/2];
//   cos(w) = Q(w^2), deg 5: max absolute error 2.2e-10 on [0, pi/2];
//   atan(t) = t R(t^2), deg 7: max relative error 8.9e-8 on [0, 1];
//   t / atan(t) = Q(t^2), deg 7: max relative error 1.9e-8 on [0, 1];
// evaluated by Estrin's scheme (short dependency chains; x86-64-v2 has no FMA). Their float
// error against long double is asserted in tests/test_sr.cpp and tests/test_as.cpp. Double and
// long double lanes call the standard library.
#pragma once

#include "../value.hpp"

#include <cstring>
#include <type_traits>
#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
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
RECTSAMPLE_INLINE T root(const T& x) {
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
RECTSAMPLE_INLINE sin_cos<T> sincos_quadrant(const T& w) {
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

/// Coefficients of atan(t) = t R(t^2) on [0, 1], R of degree 7 (near-minimax, max relative error
/// 8.9e-8), lowest first: the one fit every float atan here evaluates.
constexpr long double atan01_coeff[8] = {0.9999999114438097L,  -0.33332093851154876L, 0.19971381339427896L,
                                         -0.1402946143862437L, 0.09942890702557436L,  -0.05990682171103162L,
                                         0.0245587793795391L,  -0.004780962158604086L};

/// atan(t) for t in [0, 1] (float lanes), Estrin's scheme.
template <class T>
RECTSAMPLE_INLINE T atan01(const T& t) {
    const long double* k = atan01_coeff;
    const T z = t * t, z2 = z * z, z4 = z2 * z2;
    const T p01 = lit<T>(k[0]) + lit<T>(k[1]) * z, p23 = lit<T>(k[2]) + lit<T>(k[3]) * z;
    const T p45 = lit<T>(k[4]) + lit<T>(k[5]) * z, p67 = lit<T>(k[6]) + lit<T>(k[7]) * z;
    return ((p01 + z2 * p23) + z4 * (p45 + z2 * p67)) * t;
}

/// atan(t) folded to the angle in [0, pi] of the point (c, s), s >= 0, whose ratio
/// min(|s|, |c|) / max(|s|, |c|) is t (steep: |s| > |c|). Float lanes only.
template <class T>
RECTSAMPLE_INLINE T atan_fold(const T& t, const mask_t<T>& steep, const T& c) {
    T r = atan01(t);
    const T half_pi = lit<T>(1.57079632679489661923L), pi = lit<T>(3.14159265358979323846L);
    r = select<T>(steep, half_pi - r, r);
    return select<T>(c < lit<T>(0), pi - r, r);
}

/// atan2(s, c) for s >= 0: the angle in [0, pi].
template <class T>
RECTSAMPLE_INLINE T atan2_upper(const T& s, const T& c) {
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
RECTSAMPLE_INLINE T atan2_upper_quotients(const T& s, const T& c, const T& q, const T& iq) {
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
RECTSAMPLE_INLINE T inv_twice_atan01(const T& t, const T& inv_t) {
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

/// Octant reduction of atan2: min(|x|,|y|) and max(|x|,|y|), and the fold back.
template <class T>
struct octant {
    T mn, mx;
    mask_t<T> steep, xneg, yneg;
    octant(const T& y, const T& x) {
        const T ax = abs(x), ay = abs(y);
        steep = ay > ax;
        xneg = x < lit<T>(0);
        yneg = y < lit<T>(0);
        mn = select<T>(steep, ax, ay);
        mx = select<T>(steep, ay, ax);
        mx = select<T>(mx > lit<T>(0), mx, lit<T>(1));
    }
    T fold(const T& r0) const {
        T r = select<T>(steep, lit<T>(1.57079632679489661923L) - r0, r0);
        r = select<T>(xneg, lit<T>(3.14159265358979323846L) - r, r);
        return select<T>(yneg, -r, r);
    }
};

/// atan2(y, x) in (-pi, pi]; 0 for (0, 0).
template <class T>
RECTSAMPLE_INLINE T atan2_full(const T& y, const T& x) {
    if constexpr (is_float_lane<T>) {
        const octant<T> o(y, x);
        return o.fold(atan01(o.mn / o.mx));
    } else {
        return atan2(y, x);
    }
}

/// Two atan2 sharing one division (float lanes); the products of the two larger magnitudes
/// must not overflow (callers pass a length and a squared length).
template <class T>
RECTSAMPLE_INLINE void atan2_pair(const T& y1, const T& x1, const T& y2, const T& x2, T& r1, T& r2) {
    if constexpr (is_float_lane<T>) {
        const octant<T> o1(y1, x1), o2(y2, x2);
        const T inv = lit<T>(1) / (o1.mx * o2.mx);
        r1 = o1.fold(atan01(o1.mn * o2.mx * inv));
        r2 = o2.fold(atan01(o2.mn * o1.mx * inv));
    } else {
        r1 = atan2(y1, x1);
        r2 = atan2(y2, x2);
    }
}

#if defined(__GNUC__) || defined(__clang__)
#define RECTSAMPLE_HAS_ATAN2_X4 1
/// Four float atan2 at once (GCC/Clang vector extensions; SSE on x86-64): the scalar float
/// setup needs four independent angles, and doing them in one register quarters the work.
RECTSAMPLE_INLINE void atan2_x4(const float (&y)[4], const float (&x)[4], float (&r)[4]) {
    typedef float v4f __attribute__((vector_size(16)));
    typedef int v4i __attribute__((vector_size(16)));
    v4f vy, vx;
    std::memcpy(&vy, y, sizeof vy);
    std::memcpy(&vx, x, sizeof vx);
    const v4i sign = {int(0x80000000u), int(0x80000000u), int(0x80000000u), int(0x80000000u)};
    const v4f ax = (v4f)((v4i)vx & ~sign), ay = (v4f)((v4i)vy & ~sign);
    const v4i steep = ay > ax;
    const v4f mn = (v4f)((steep & (v4i)ax) | (~steep & (v4i)ay));
    v4f mx = (v4f)((steep & (v4i)ay) | (~steep & (v4i)ax));
    const v4f zero = {0.f, 0.f, 0.f, 0.f}, one = {1.f, 1.f, 1.f, 1.f};
    const v4i pos = mx > zero;
    mx = (v4f)((pos & (v4i)mx) | (~pos & (v4i)one));
    const v4f a = mn / mx;
    const v4f z = a * a, z2 = z * z, z4 = z2 * z2;
    const auto k = [](int i) { return static_cast<float>(atan01_coeff[i]); };
    const v4f p01 = k(0) + k(1) * z, p23 = k(2) + k(3) * z, p45 = k(4) + k(5) * z, p67 = k(6) + k(7) * z;
    v4f t = ((p01 + z2 * p23) + z4 * (p45 + z2 * p67)) * a;  // atan01, four lanes
    const v4f half_pi = 1.57079632679489661923f - zero, pi = 3.14159265358979323846f - zero;
    t = (v4f)((steep & (v4i)(half_pi - t)) | (~steep & (v4i)t));
    const v4i xneg = vx < zero;
    t = (v4f)((xneg & (v4i)(pi - t)) | (~xneg & (v4i)t));
    t = (v4f)((v4i)t ^ ((v4i)vy & sign));  // copysign(t, y); t >= 0
    std::memcpy(r, &t, sizeof t);
}
#endif

}  // namespace detail
}  // namespace rectsample
