// rectsample/value.hpp - the scalar concept: masks, select, literals, reductions.
//
// Every hot path in rectsample is written against `value_traits<T>` so that T can
// be a plain float/double/long double, a SIMD packet (see simd.hpp) or a JIT
// array (see integrations/). Regime choices use `select` on masks, never `if` on
// values; math goes through unqualified calls so ADL finds the packet's overloads.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

// Forced inlining of the per-sample and per-setup paths: GCC's size heuristics otherwise leave
// some of them out of line depending on what else the translation unit instantiates, and the
// same sampler's cost then depends on its neighbours. Define RECTSAMPLE_INLINE to override.
#ifndef RECTSAMPLE_INLINE
#if defined(__GNUC__) || defined(__clang__)
#define RECTSAMPLE_INLINE inline __attribute__((always_inline))
#else
#define RECTSAMPLE_INLINE inline
#endif
#endif
// A rare path kept out of line, so that it weighs on neither the code nor the registers of the
// hot path around it.
#ifndef RECTSAMPLE_COLD
#if defined(__GNUC__) || defined(__clang__)
#define RECTSAMPLE_COLD __attribute__((noinline, cold))
#else
#define RECTSAMPLE_COLD
#endif
#endif

namespace rectsample {

// Math used unqualified in the library; ADL adds the overloads of packet types.
using std::abs;
using std::atan2;
using std::copysign;
using std::cos;
using std::isfinite;
using std::sin;
using std::sqrt;

/// Customisation point for the scalar type: defined here for float, double and long
/// double; specialise it for packets (simd.hpp does for std::experimental::simd).
template <class T, class Enable = void>
struct value_traits {};

template <class T>
struct value_traits<T, std::enable_if_t<std::is_floating_point<T>::value>> {
    using scalar = T;                        ///< the per-lane type
    using mask = bool;                       ///< result of comparisons
    using wide = std::conditional_t<std::is_same<T, float>::value, double, T>;  ///< setup precision
    static constexpr std::size_t width = 1;
    static T select(bool m, const T& a, const T& b) { return m ? a : b; }
    static bool any(bool m) { return m; }
    static bool all(bool m) { return m; }
    static wide widen(const T& v) { return static_cast<wide>(v); }
    static T narrow(const wide& v) { return static_cast<T>(v); }
};

template <class T> using scalar_t = typename value_traits<T>::scalar;
template <class T> using mask_t = typename value_traits<T>::mask;
template <class T> using wide_t = typename value_traits<T>::wide;

/// A constant of type T (works for packets whose broadcast constructor refuses double).
template <class T>
constexpr T lit(long double v) { return T(static_cast<scalar_t<T>>(v)); }

/// Lane-wise `m ? a : b`.
template <class T>
T select(const mask_t<T>& m, const T& a, const T& b) { return value_traits<T>::select(m, a, b); }

/// Reductions over a mask of the scalar type T (dispatch by T, not by the mask type).
template <class T> bool any_of(const mask_t<T>& m) { return value_traits<T>::any(m); }
template <class T> bool all_of(const mask_t<T>& m) { return value_traits<T>::all(m); }
template <class T> bool none_of(const mask_t<T>& m) { return !value_traits<T>::any(m); }

/// Mask and / or evaluating both sides: for bool masks `&&` and `||` short-circuit, which
/// compiles to jumps (mispredicted on data-dependent regime tests, and in the way of scheduling).
template <class M> M mask_and(const M& a, const M& b) {
    if constexpr (std::is_same<M, bool>::value) return static_cast<bool>(static_cast<unsigned>(a) & static_cast<unsigned>(b));
    else return a && b;
}
template <class M> M mask_or(const M& a, const M& b) {
    if constexpr (std::is_same<M, bool>::value) return static_cast<bool>(static_cast<unsigned>(a) | static_cast<unsigned>(b));
    else return a || b;
}

template <class T> T vmin(const T& a, const T& b) { return select<T>(b < a, b, a); }
template <class T> T vmax(const T& a, const T& b) { return select<T>(a < b, b, a); }
/// Clamp to [lo, hi]; a NaN input becomes lo (as the packets' min(max(x, lo), hi) instructions).
template <class T> T clamp(const T& x, const T& lo, const T& hi) { return vmin(vmax(lo, x), hi); }
/// sqrt of max(x, 0): no NaN from rounding below zero.
template <class T> T safe_sqrt(const T& x) { return sqrt(vmax(x, lit<T>(0))); }
/// The largest value below one: where [0,1) samples are clamped.
template <class T> constexpr scalar_t<T> one_minus_epsilon() {
    return scalar_t<T>(1) - std::numeric_limits<scalar_t<T>>::epsilon() / scalar_t<T>(2);
}

}  // namespace rectsample
