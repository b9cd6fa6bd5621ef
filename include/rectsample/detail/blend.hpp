// rectsample/detail/blend.hpp - branch-free choices for conditions a branch predictor cannot learn.
//
// For a plain float or double, select(m, a, b) is `m ? a : b`, which g++ compiles to a jump
// (it keeps x86's scalar floating-point selects as branches). That is right for the regime
// tests (almost always the same way, and the branch skips work), and usually right even for a
// choice that follows the data: a predicted-wrong jump costs ~20 cycles, but a blend puts a
// comparison and a blend on the dependency chain of every call. Where a choice follows the
// configuration and sits early on the chain (SR's mirror test y0 + y1 < 0 in the setup, AS's
// anchor side) the blend wins, elsewhere the jump: so it is used only at those two places
// (benchmarks/dev/ab times such a change). `blend_mask` / `blend_max` make the choice in the
// floating-point registers (SSE compare and blend, or maxss), never a jump; packets and other
// scalars use their own mask and select. The result is the same value either way.
#pragma once

#include "../value.hpp"

#include <type_traits>
#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define RECTSAMPLE_HAS_SSE_BLEND 1
#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif
#endif

namespace rectsample {
namespace detail {

/// The mask of a data-dependent comparison (a < b, a <= b), kept where blend() can use it without a branch.
template <class T, class = void>
struct blend_mask {
    mask_t<T> m;
    static blend_mask less(const T& a, const T& b) { return {a < b}; }
    static blend_mask less_equal(const T& a, const T& b) { return {a <= b}; }
    T operator()(const T& a, const T& b) const { return select<T>(m, a, b); }  ///< m ? a : b
};

#ifdef RECTSAMPLE_HAS_SSE_BLEND
/// The SSE register that holds one S in its low lane.
template <class S> struct sse_lane;
template <> struct sse_lane<float> { using type = __m128; };
template <> struct sse_lane<double> { using type = __m128d; };

/// float and double: the comparison and the blend in the low lane of an SSE register.
template <class S>
struct blend_mask<S, std::enable_if_t<std::is_same<S, float>::value || std::is_same<S, double>::value>> {
    static constexpr bool single = std::is_same<S, float>::value;
    using reg = typename sse_lane<S>::type;
    reg m;
    static blend_mask less(S a, S b) {
        if constexpr (single) return {_mm_cmplt_ss(set(a), set(b))};
        else return {_mm_cmplt_sd(set(a), set(b))};
    }
    static blend_mask less_equal(S a, S b) {
        if constexpr (single) return {_mm_cmple_ss(set(a), set(b))};
        else return {_mm_cmple_sd(set(a), set(b))};
    }
    S operator()(S a, S b) const {  ///< m ? a : b
#if defined(__SSE4_1__)
        if constexpr (single) return _mm_cvtss_f32(_mm_blendv_ps(set(b), set(a), m));
        else return _mm_cvtsd_f64(_mm_blendv_pd(set(b), set(a), m));
#else
        if constexpr (single) return _mm_cvtss_f32(_mm_or_ps(_mm_and_ps(m, set(a)), _mm_andnot_ps(m, set(b))));
        else return _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(m, set(a)), _mm_andnot_pd(m, set(b))));
#endif
    }
    static reg set(S a) {
        if constexpr (single) return _mm_set_ss(a);
        else return _mm_set_sd(a);
    }
};
#endif

/// `a < b ? b : a` (value.hpp's vmax: the same result, NaN and signed zeros included) without a
/// branch: maxss / maxsd for float and double.
template <class T> RECTSAMPLE_INLINE T blend_max(const T& a, const T& b) {
#ifdef RECTSAMPLE_HAS_SSE_BLEND
    if constexpr (std::is_same<T, float>::value) return _mm_cvtss_f32(_mm_max_ss(_mm_set_ss(b), _mm_set_ss(a)));
    else if constexpr (std::is_same<T, double>::value) return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(b), _mm_set_sd(a)));
    else
#endif
    return select<T>(a < b, b, a);
}

}  // namespace detail
}  // namespace rectsample
