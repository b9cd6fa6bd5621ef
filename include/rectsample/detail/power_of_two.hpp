// rectsample/detail/power_of_two.hpp - exact rescaling: a power of two near 1 / m.
//
// Samplers that form products of several lengths (SR's Van Oosterom-Strackee terms, AS's
// densities) work in units of the setup's largest length, so that no product leaves the range
// of the scalar type for lights of any size or distance; a power of two changes no rounding.
#pragma once

#include "../value.hpp"
#include "pack4.hpp"
#include "pack8.hpp"
#include "pack_twin.hpp"

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace rectsample {
namespace detail {

/// A power of two near 1/m (m > 0): scaling by it is exact. Scalars use the exponent bits;
/// packets fall back to 1/m.
template <class T> RECTSAMPLE_INLINE T inverse_power_of_two(const T& m) {
    if constexpr (std::is_same<T, float>::value) {
        std::uint32_t bits;
        std::memcpy(&bits, &m, sizeof bits);
        std::uint32_t e = (bits >> 23) & 0xffu;
        e = e > 253u ? 253u : e;
        const std::uint32_t kb = (254u - e) << 23;
        float k;
        std::memcpy(&k, &kb, sizeof k);
        return k;
    } else if constexpr (std::is_same<T, double>::value) {
        std::uint64_t bits;
        std::memcpy(&bits, &m, sizeof bits);
        std::uint64_t e = (bits >> 52) & 0x7ffu;
        e = e > 2045u ? 2045u : e;
        const std::uint64_t kb = (2046u - e) << 52;
        double k;
        std::memcpy(&k, &kb, sizeof k);
        return k;
    }
#ifdef RECTSAMPLE_HAS_PACK4
    else if constexpr (std::is_same<T, f4>::value) {
        return inverse_power_of_two_f4(m);
    }
#endif
#ifdef RECTSAMPLE_HAS_PACK8
    else if constexpr (std::is_same<T, f8>::value) {
        return inverse_power_of_two_f8(m);
    }
#endif
    else if constexpr (is_twin<T>::value) {
        return T{inverse_power_of_two(m.a), inverse_power_of_two(m.b)};
    }
    else {
        return lit<T>(1) / m;
    }
}

}  // namespace detail
}  // namespace rectsample
