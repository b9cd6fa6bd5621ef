// rectsample/detail/pack_twin.hpp - two packets evaluated in lockstep, as one scalar type.
//
// Internal. The batch entry points are latency-bound: one packet's chain of dependent square
// roots and divisions leaves the core idle. twin<P> runs every operation on two packets P
// side by side, so the core always has an independent instruction of the other half ready
// (2 x pack4 for SSE builds, 2 x pack8 for AVX2 builds). Same code, same results per lane.
#pragma once

#include "../value.hpp"

#include <cstddef>
#include <type_traits>

namespace rectsample {
namespace detail {

template <class M>
struct twin_mask {
    M a, b;
    twin_mask() = default;
    twin_mask(const M& x, const M& y) : a(x), b(y) {}
    explicit twin_mask(bool v) : a(v), b(v) {}
    friend twin_mask operator&&(const twin_mask& x, const twin_mask& y) { return {x.a && y.a, x.b && y.b}; }
    friend twin_mask operator||(const twin_mask& x, const twin_mask& y) { return {x.a || y.a, x.b || y.b}; }
    friend twin_mask operator!(const twin_mask& x) { return {!x.a, !x.b}; }
    int bits() const;
};

template <class P>
struct twin {
    using half_mask = typename value_traits<P>::mask;
    using mask = twin_mask<half_mask>;
    static constexpr std::size_t half = value_traits<P>::width;
    P a, b;
    twin() = default;
    twin(float x) : a(x), b(x) {}  // NOLINT: broadcast, like a scalar
    twin(const P& x, const P& y) : a(x), b(y) {}
    static twin load(const float* p) { return {P::load(p), P::load(p + half)}; }
    void store(float* p) const {
        a.store(p);
        b.store(p + half);
    }
    friend twin operator+(const twin& x, const twin& y) { return {x.a + y.a, x.b + y.b}; }
    friend twin operator-(const twin& x, const twin& y) { return {x.a - y.a, x.b - y.b}; }
    friend twin operator*(const twin& x, const twin& y) { return {x.a * y.a, x.b * y.b}; }
    friend twin operator/(const twin& x, const twin& y) { return {x.a / y.a, x.b / y.b}; }
    friend twin operator-(const twin& x) { return {-x.a, -x.b}; }
    friend mask operator<(const twin& x, const twin& y) { return {x.a < y.a, x.b < y.b}; }
    friend mask operator>(const twin& x, const twin& y) { return {x.a > y.a, x.b > y.b}; }
    friend mask operator<=(const twin& x, const twin& y) { return {x.a <= y.a, x.b <= y.b}; }
    friend mask operator>=(const twin& x, const twin& y) { return {x.a >= y.a, x.b >= y.b}; }
    friend mask operator==(const twin& x, const twin& y) { return {x.a == y.a, x.b == y.b}; }
    friend twin vmin(const twin& x, const twin& y) { return {vmin(x.a, y.a), vmin(x.b, y.b)}; }
    friend twin vmax(const twin& x, const twin& y) { return {vmax(x.a, y.a), vmax(x.b, y.b)}; }
    friend twin clamp(const twin& x, const twin& lo, const twin& hi) { return {clamp(x.a, lo.a, hi.a), clamp(x.b, lo.b, hi.b)}; }
    friend twin sqrt(const twin& x) { return {sqrt(x.a), sqrt(x.b)}; }
    friend twin abs(const twin& x) { return {abs(x.a), abs(x.b)}; }
    friend mask isfinite(const twin& x) { return {isfinite(x.a), isfinite(x.b)}; }
    friend twin sin(const twin& x) { return {sin(x.a), sin(x.b)}; }
    friend twin cos(const twin& x) { return {cos(x.a), cos(x.b)}; }
    friend twin acos(const twin& x) { return {acos(x.a), acos(x.b)}; }
};

template <class M>
int twin_mask<M>::bits() const {  // lane i of the first half is bit i, of the second bit (half width + i)
    return a.bits() | (b.bits() << static_cast<int>(sizeof(M) / sizeof(float)));
}

/// pack4.hpp's load_pairs and store_records, on each half.
template <class P>
void load_pairs(const float* p, twin<P>& x, twin<P>& y) {
    load_pairs(p, x.a, y.a);
    load_pairs(p + 2 * twin<P>::half, x.b, y.b);
}
template <class P>
void store_records(float* o, const twin<P>* f, const typename twin<P>::mask& valid) {
    P a[10], b[10];
    for (int c = 0; c < 10; ++c) {
        a[c] = f[c].a;
        b[c] = f[c].b;
    }
    store_records(o, a, valid.a);
    store_records(o + 11 * twin<P>::half, b, valid.b);
}

/// power_of_two.hpp's inverse_power_of_two, lane by lane (each half by its own packet's overload).
template <class P> twin<P> inverse_power_of_two(const twin<P>& m) { return {inverse_power_of_two(m.a), inverse_power_of_two(m.b)}; }

}  // namespace detail

template <class P>
struct value_traits<detail::twin<P>> {
    using T = detail::twin<P>;
    using H = value_traits<P>;
    using scalar = float;
    using mask = typename T::mask;
    using wide = T;
    static constexpr std::size_t width = 2 * H::width;
    static T select(const mask& m, const T& x, const T& y) { return {H::select(m.a, x.a, y.a), H::select(m.b, x.b, y.b)}; }
    static bool any(const mask& m) { return H::any(m.a) || H::any(m.b); }
    static bool all(const mask& m) { return H::all(m.a) && H::all(m.b); }
    static wide widen(const T& v) { return v; }
    static T narrow(const wide& v) { return v; }
};

}  // namespace rectsample
