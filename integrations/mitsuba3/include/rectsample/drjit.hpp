// rectsample/drjit.hpp - value_traits for Dr.Jit's JIT arrays (LLVM/CUDA, with or without AD).
//
// Part of integrations/mitsuba3, not of the library: include it after Dr.Jit and before (or
// after) the samplers, and instantiate any sampler on e.g. dr::DiffArray<JitBackend::LLVM, float>
// (Mitsuba's `Float` in the llvm_ad_* variants). One lane per shading point.
//
// The reductions `any`/`all` answer conservatively without looking at the data: the library
// uses `if (any_of(m))` only to skip work whose result is then blended in with `select`, so
// `any = true` is always correct. It is also required: a JIT array cannot be read while
// Mitsuba traces a symbolic loop or a vectorised virtual call (the path integrator, dr::dispatch),
// and reading it elsewhere would force a kernel launch per sampler call.
#pragma once

#include <drjit/array.h>
#include <drjit/jit.h>
#include <rectsample/value.hpp>

#include <cstddef>
#include <type_traits>

namespace rectsample {

template <class T>
struct value_traits<T, std::enable_if_t<drjit::is_jit_v<T> && drjit::depth_v<T> == 1 &&
                                        std::is_floating_point<drjit::scalar_t<T>>::value>> {
    using scalar = drjit::scalar_t<T>;
    using mask = drjit::mask_t<T>;
    /// setup precision: double lanes for float lanes, as the library does for float
    using wide = std::conditional_t<std::is_same<scalar, float>::value, drjit::float64_array_t<T>, T>;
    static constexpr std::size_t width = 0;  ///< dynamic
    static T select(const mask& m, const T& a, const T& b) { return drjit::select(m, a, b); }
    static bool any(const mask&) { return true; }   // see the file comment
    static bool all(const mask&) { return false; }  // (unused by the samplers; conservative)
    static wide widen(const T& v) { return wide(v); }
    static T narrow(const wide& v) { return T(v); }
};

}  // namespace rectsample
