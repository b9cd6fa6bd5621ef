// rectsample-render: the clocks the renderer times itself with: the wall clock and a cheap
// per-thread tick counter (the TSC on x86-64), converted to seconds against the wall clock.
#pragma once

#include <chrono>
#include <cstdint>

#if defined(__x86_64__) || defined(_M_X64)
#include <x86intrin.h>
#define RSR_HAVE_TSC 1
#endif

namespace rsr {

using clock_type = std::chrono::steady_clock;

inline std::uint64_t ticks() {
#ifdef RSR_HAVE_TSC
    return __rdtsc();
#else
    return static_cast<std::uint64_t>(clock_type::now().time_since_epoch().count());
#endif
}

}  // namespace rsr
