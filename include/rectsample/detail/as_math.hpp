// rectsample/detail/as_math.hpp - the trigonometry AS needs: atan2 and sin/cos on [0, pi/2].
//
// For float lanes (float, simd<float>): branch-free minimax polynomials (fitted here by
// Lawson's algorithm; max error atan 1.0e-7 relative, sin 5e-9 and cos 6e-8 absolute on
// [0, pi/2]): a handful of multiply-adds instead of a libm call, and identical in every
// lane. For double and long double: the standard library (the references the harness
// differentiates are built in long double, so they are exact to their precision).
#pragma once

#include "../value.hpp"

#include <cstring>
#include <type_traits>

#define RECTSAMPLE_AS_INLINE RECTSAMPLE_INLINE  // value.hpp

namespace rectsample {
namespace detail {

template <class T>
constexpr bool as_is_float_v = std::is_same<scalar_t<T>, float>::value;

/// Lane-wise m ? a : b (the library's select; named here so AS's hot paths can be tuned in one place).
template <class T>
RECTSAMPLE_AS_INLINE T as_sel(const mask_t<T>& m, const T& a, const T& b) {
    return select<T>(m, a, b);
}
/// Mask and / or without short-circuit jumps (value.hpp's mask_and / mask_or).
template <class M>
RECTSAMPLE_AS_INLINE M as_and(const M& a, const M& b) {
    return mask_and(a, b);
}
template <class M>
RECTSAMPLE_AS_INLINE M as_or(const M& a, const M& b) {
    return mask_or(a, b);
}
// min / max / clamp written as the patterns compilers turn into minss / maxss for scalars
// (through a generic select they become jumps); packets use select.
template <class T>
RECTSAMPLE_AS_INLINE T as_min(const T& a, const T& b) {
    if constexpr (std::is_floating_point<T>::value)
        return b < a ? b : a;
    else
        return select<T>(b < a, b, a);
}
template <class T>
RECTSAMPLE_AS_INLINE T as_max(const T& a, const T& b) {
    if constexpr (std::is_floating_point<T>::value)
        return a < b ? b : a;
    else
        return select<T>(a < b, b, a);
}
/// Clamp to [lo, hi]; NaN becomes lo.
template <class T>
RECTSAMPLE_AS_INLINE T as_clamp(const T& x, const T& lo, const T& hi) {
    return as_min(as_max(lo, x), hi);
}

/// atan(a) for a in [0, 1]: a * P(a^2), degree 7 in a^2 (minimax relative, 1.0e-7),
/// evaluated by Estrin's scheme (depth 3 instead of Horner's 7: this sits on the setup's
/// critical path).
template <class T>
RECTSAMPLE_AS_INLINE T as_atan01(const T& a) {
    const T z = a * a, z2 = z * z, z4 = z2 * z2;
    const T p01 = lit<T>(0.9999999009856563L) + lit<T>(-0.3333199068722336L) * z;
    const T p23 = lit<T>(0.1996972279991808L) + lit<T>(-0.14019473452884804L) * z;
    const T p45 = lit<T>(0.09914269064953551L) + lit<T>(-0.05948600864173287L) * z;
    const T p67 = lit<T>(0.02425209728724637L) + lit<T>(-0.004693181145385266L) * z;
    const T q = (p01 + p23 * z2) + (p45 + p67 * z2) * z4;
    return a * q;
}

/// Octant reduction of atan2: min(|x|,|y|) and max(|x|,|y|), and the fold back.
template <class T>
struct as_octant {
    T mn, mx;
    mask_t<T> steep, xneg, yneg;
    as_octant(const T& y, const T& x) {
        const T ax = abs(x), ay = abs(y);
        steep = ay > ax;
        xneg = x < lit<T>(0);
        yneg = y < lit<T>(0);
        mn = as_sel<T>(steep, ax, ay);
        mx = as_sel<T>(steep, ay, ax);
        mx = as_sel<T>(mx > lit<T>(0), mx, lit<T>(1));
    }
    T fold(const T& r0) const {
        T r = as_sel<T>(steep, lit<T>(1.57079632679489661923L) - r0, r0);
        r = as_sel<T>(xneg, lit<T>(3.14159265358979323846L) - r, r);
        return as_sel<T>(yneg, -r, r);
    }
};

/// atan2(y, x) in (-pi, pi]; 0 for (0, 0).
template <class T>
RECTSAMPLE_AS_INLINE T as_atan2(const T& y, const T& x) {
    if constexpr (as_is_float_v<T>) {
        const as_octant<T> o(y, x);
        return o.fold(as_atan01(o.mn / o.mx));
    } else {
        return atan2(y, x);
    }
}

/// Two atan2 sharing one division (float lanes); the products of the two larger magnitudes
/// must not overflow (callers pass a length and a squared length).
template <class T>
RECTSAMPLE_AS_INLINE void as_atan2_pair(const T& y1, const T& x1, const T& y2, const T& x2, T& r1, T& r2) {
    if constexpr (as_is_float_v<T>) {
        const as_octant<T> o1(y1, x1), o2(y2, x2);
        const T inv = lit<T>(1) / (o1.mx * o2.mx);
        r1 = o1.fold(as_atan01(o1.mn * o2.mx * inv));
        r2 = o2.fold(as_atan01(o2.mn * o1.mx * inv));
    } else {
        r1 = atan2(y1, x1);
        r2 = atan2(y2, x2);
    }
}

#if defined(__GNUC__) || defined(__clang__)
#define RECTSAMPLE_AS_VEC4 1
/// Four float atan2 at once (GCC/Clang vector extensions; SSE on x86-64): the scalar float
/// setup needs four independent angles, and doing them in one register quarters the work.
RECTSAMPLE_AS_INLINE void as_atan2_x4(const float (&y)[4], const float (&x)[4], float (&r)[4]) {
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
    const v4f p01 = 0.9999999009856563f + -0.3333199068722336f * z;
    const v4f p23 = 0.1996972279991808f + -0.14019473452884804f * z;
    const v4f p45 = 0.09914269064953551f + -0.05948600864173287f * z;
    const v4f p67 = 0.02425209728724637f + -0.004693181145385266f * z;
    v4f t = a * ((p01 + p23 * z2) + (p45 + p67 * z2) * z4);
    const v4f half_pi = 1.57079632679489661923f - zero, pi = 3.14159265358979323846f - zero;
    t = (v4f)((steep & (v4i)(half_pi - t)) | (~steep & (v4i)t));
    const v4i xneg = vx < zero;
    t = (v4f)((xneg & (v4i)(pi - t)) | (~xneg & (v4i)t));
    t = (v4f)((v4i)t ^ ((v4i)vy & sign));  // copysign(t, y); t >= 0
    std::memcpy(r, &t, sizeof t);
}
#endif

/// sin and cos of an angle in [0, pi/2] (a little beyond is fine: the fit covers [0, 1.01 pi/2]).
template <class T>
RECTSAMPLE_AS_INLINE void as_sincos(const T& t, T& s, T& c) {
    if constexpr (as_is_float_v<T>) {
        const T z = t * t, z2 = z * z;
        const T ps = (lit<T>(-0.16666656312738284L) + lit<T>(0.00833299812410012L) * z) +
                     (lit<T>(-0.00019805234171400103L) + lit<T>(2.5970110494127562e-06L) * z) * z2;
        s = t + t * z * ps;
        const T pc = (lit<T>(-0.4999992675865062L) + lit<T>(0.041663827442972125L) * z) +
                     (lit<T>(-0.0013854617221950108L) + lit<T>(2.3163085121725855e-05L) * z) * z2;
        c = lit<T>(1) + z * pc;
    } else {
        s = sin(t);
        c = cos(t);
    }
}

}  // namespace detail
}  // namespace rectsample
