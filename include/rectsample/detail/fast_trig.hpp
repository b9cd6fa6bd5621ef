// rectsample/detail/fast_trig.hpp - the few trigonometric kernels the SR sampler needs.
//
// Only two kernels, on reduced ranges the callers guarantee, so no range reduction:
//   sincos_quadrant(w): sin and cos of w in [0, pi/2];
//   atan2_upper(s, c): the angle in [0, pi] of a point (c, s) with s >= 0.
// For float lanes (float, or a packet of floats) they are short polynomials, branch-free
// (select), fitted here by iteratively reweighted least squares (near-minimax):
//   sin(w) = w P(w^2), deg 4 in w^2: max relative error 4.3e-9 on [0, pi/2] (fit);
//   cos(w) = Q(w^2), deg 5: max absolute error 2.2e-10 on [0, pi/2] (fit);
//   atan(t) = t R(t^2), deg 8: max relative error 1.4e-8 on [0, 1] (fit).
// Evaluated in float, measured against long double over 1e7 points (scratch/trig_acc.cpp,
// see docs/methods/sr.md): sin <= 1.5 ulp relative, cos <= 1.3e-7 absolute, atan2 <= 2 ulp
// relative + 1.2e-7 absolute. Double and long double lanes call the standard library.
#pragma once

#include "../value.hpp"

#include <type_traits>

namespace rectsample {
namespace detail {

template <class T>
struct sin_cos {
    T s, c;
};

template <class T>
constexpr bool is_float_lane = std::is_same<scalar_t<T>, float>::value;

/// sin and cos of w, w in [0, pi/2] (callers guarantee the range).
template <class T>
sin_cos<T> sincos_quadrant(const T& w) {
    if constexpr (is_float_lane<T>) {
        const T z = w * w;
        const T ps = lit<T>(2.6052496442951666e-06L);
        T s = ps * z + lit<T>(-0.0001980908626293841L);
        s = s * z + lit<T>(0.008333051213133233L);
        s = s * z + lit<T>(-0.16666657998308756L);
        s = s * z + lit<T>(0.9999999957369591L);
        T c = lit<T>(-2.605165790645039e-07L) * z + lit<T>(2.4760170625857932e-05L);
        c = c * z + lit<T>(-0.0013888361583605454L);
        c = c * z + lit<T>(0.04166663627269757L);
        c = c * z + lit<T>(-0.4999999935887492L);
        c = c * z + lit<T>(0.9999999997808322L);
        return {s * w, c};
    } else {
        return {sin(w), cos(w)};
    }
}

/// atan2(s, c) for s >= 0: the angle in [0, pi].
template <class T>
T atan2_upper(const T& s, const T& c) {
    if constexpr (is_float_lane<T>) {
        const T as = abs(s), ac = abs(c);
        const mask_t<T> steep = as > ac;
        const T num = select<T>(steep, ac, as), den = select<T>(steep, as, ac);
        const T t = num / select<T>(den > lit<T>(0), den, lit<T>(1));
        const T z = t * t;
        T r = lit<T>(0.002903794999119004L) * z + lit<T>(-0.016283924985289706L);
        r = r * z + lit<T>(0.04304076843988982L);
        r = r * z + lit<T>(-0.07533786667279012L);
        r = r * z + lit<T>(0.10654725367598868L);
        r = r * z + lit<T>(-0.14207144834864446L);
        r = r * z + lit<T>(0.1999305536962204L);
        r = r * z + lit<T>(-0.33333094010795133L);
        r = r * z + lit<T>(0.9999999863705047L);
        r = r * t;
        const T half_pi = lit<T>(1.57079632679489661923L), pi = lit<T>(3.14159265358979323846L);
        r = select<T>(steep, half_pi - r, r);
        return select<T>(c < lit<T>(0), pi - r, r);
    } else {
        return atan2(s, c);
    }
}

}  // namespace detail
}  // namespace rectsample
