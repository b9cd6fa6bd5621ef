// rectsample/detail/power_of_two.hpp - exact rescaling: a power of two near 1 / m.
//
// Samplers that form products of several lengths (SR's Van Oosterom-Strackee terms, AS's
// densities) work in units of the setup's largest length, so that no product leaves the range
// of the scalar type for lights of any size or distance; a power of two changes no rounding.
#pragma once

#include "../value.hpp"

#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace rectsample {
namespace detail {

/// 2^(emax + 1 - e) for the biased exponent e of m (clamped to emax = the largest finite
/// exponent minus one, so that the result is finite): the power of two near 1/m, from the bits of
/// an IEEE float S with U its unsigned integer of the same width.
template <class S, class U> RECTSAMPLE_INLINE S inverse_power_of_two_bits(const S& m) {
    static_assert(sizeof(S) == sizeof(U) && std::numeric_limits<S>::is_iec559, "an IEEE binary format");
    constexpr int mantissa = std::numeric_limits<S>::digits - 1;           // 23, 52
    constexpr U emask = U(2 * std::numeric_limits<S>::max_exponent - 1);   // 0xff, 0x7ff
    constexpr U emax = emask - 2;                                           // 253, 2045
    U bits;
    std::memcpy(&bits, &m, sizeof bits);
    U e = (bits >> mantissa) & emask;
    e = e > emax ? emax : e;
    const U kb = U(emax + 1 - e) << mantissa;
    S k;
    std::memcpy(&k, &kb, sizeof k);
    return k;
}

/// A power of two near 1/m (m > 0): scaling by it is exact. Scalars use the exponent bits; the
/// packet headers (pack4.hpp, pack8.hpp, pack_twin.hpp) add their own overloads; other lane
/// types fall back to 1/m.
template <class T> RECTSAMPLE_INLINE T inverse_power_of_two(const T& m) {
    if constexpr (std::is_same<T, float>::value) {
        return inverse_power_of_two_bits<float, std::uint32_t>(m);
    } else if constexpr (std::is_same<T, double>::value) {
        return inverse_power_of_two_bits<double, std::uint64_t>(m);
    } else {
        return lit<T>(1) / m;
    }
}

}  // namespace detail
}  // namespace rectsample
