// rectsample/simd.hpp - value_traits for std::experimental::simd (Parallelism TS v2).
//
// Include this to instantiate any sampler on std::experimental::native_simd<float> (or
// any simd<T, Abi>): one lane per shading point, lanes may sit in different regimes.
#pragma once

#include "value.hpp"

#include <experimental/simd>

namespace rectsample {

template <class T, class Abi>
struct value_traits<std::experimental::simd<T, Abi>> {
    using type = std::experimental::simd<T, Abi>;
    using scalar = T;
    using mask = typename type::mask_type;
    using wide = std::conditional_t<std::is_same<T, float>::value,
                                    std::experimental::rebind_simd_t<double, type>, type>;
    static constexpr std::size_t width = type::size();
    static type select(const mask& m, const type& a, const type& b) {
        type r = b;
        std::experimental::where(m, r) = a;
        return r;
    }
    static bool any(const mask& m) { return std::experimental::any_of(m); }
    static bool all(const mask& m) { return std::experimental::all_of(m); }
    static wide widen(const type& v) { return std::experimental::static_simd_cast<wide>(v); }
    static type narrow(const wide& v) { return std::experimental::static_simd_cast<type>(v); }
};

/// Lane i of a packet-valued vector.
template <class T, class Abi>
T lane(const std::experimental::simd<T, Abi>& v, std::size_t i) { return v[i]; }

}  // namespace rectsample
