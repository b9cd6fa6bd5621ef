// rectsample/detail/as_math.hpp - the trigonometry AS needs: atan2 and sin/cos on [0, pi/2].
//
// For float lanes (float, simd<float>): branch-free minimax polynomials (fitted here by
// Lawson's algorithm; max error atan 1.0e-7 relative, sin 5e-9 and cos 6e-8 absolute on
// [0, pi/2]): a handful of multiply-adds instead of a libm call, and identical in every
// lane. For double and long double: the standard library (the references the harness
// differentiates are built in long double, so they are exact to their precision).
#pragma once

#include "../value.hpp"

#include <type_traits>

namespace rectsample {
namespace detail {

template <class T>
constexpr bool as_is_float_v = std::is_same<scalar_t<T>, float>::value;

/// atan2(y, x) in (-pi, pi]; 0 for (0, 0).
template <class T>
T as_atan2(const T& y, const T& x) {
    if constexpr (as_is_float_v<T>) {
        const T ax = abs(x), ay = abs(y);
        const mask_t<T> steep = ay > ax;
        const T mx = select<T>(steep, ay, ax), mn = select<T>(steep, ax, ay);
        const T a = mn / select<T>(mx > lit<T>(0), mx, lit<T>(1));
        const T z = a * a;
        // atan(a) = a * P(a^2) on [0, 1], degree 7 in a^2 (minimax relative, 1.0e-7)
        T q = lit<T>(-0.004693181145385266L);
        q = q * z + lit<T>(0.02425209728724637L);
        q = q * z + lit<T>(-0.05948600864173287L);
        q = q * z + lit<T>(0.09914269064953551L);
        q = q * z + lit<T>(-0.14019473452884804L);
        q = q * z + lit<T>(0.1996972279991808L);
        q = q * z + lit<T>(-0.3333199068722336L);
        q = q * z + lit<T>(0.9999999009856563L);
        T r = a * q;
        r = select<T>(steep, lit<T>(1.57079632679489661923L) - r, r);
        r = select<T>(x < lit<T>(0), lit<T>(3.14159265358979323846L) - r, r);
        return select<T>(y < lit<T>(0), -r, r);
    } else {
        return atan2(y, x);
    }
}

/// sin and cos of an angle in [0, pi/2] (a little beyond is fine: the fit covers [0, 1.01 pi/2]).
template <class T>
void as_sincos(const T& t, T& s, T& c) {
    if constexpr (as_is_float_v<T>) {
        const T z = t * t;
        T ps = lit<T>(2.5970110494127562e-06L);
        ps = ps * z + lit<T>(-0.00019805234171400103L);
        ps = ps * z + lit<T>(0.00833299812410012L);
        ps = ps * z + lit<T>(-0.16666656312738284L);
        s = t + t * z * ps;
        T pc = lit<T>(2.3163085121725855e-05L);
        pc = pc * z + lit<T>(-0.0013854617221950108L);
        pc = pc * z + lit<T>(0.041663827442972125L);
        pc = pc * z + lit<T>(-0.4999992675865062L);
        c = lit<T>(1) + z * pc;
    } else {
        s = sin(t);
        c = cos(t);
    }
}

}  // namespace detail
}  // namespace rectsample
