// rectsample/methods.hpp - the registry: every method rectsample ships, by name, one line each.
//
// The tools (rectsample-stress, -bench, -estimate), the test harness's adapters, the renderer,
// the Mitsuba 3 plugin and (through `rectsample-render --list-methods`) the study all read this
// list: a new method is its header, one line below, and its tests.
//
// An entry names the sampler template, how it is built from (light, p, receiver normal n, an
// nx x ny strata grid) and which precision's thresholds it uses, how an estimator draws its n
// samples, and whether it runs on packets and JIT arrays (simd.hpp, integrations/mitsuba3).
#pragma once

#include "aa.hpp"
#include "area.hpp"
#include "as.hpp"
#include "sr.hpp"
#include "sr_cosine.hpp"
#include "sr_textbook.hpp"

#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace rectsample::methods {

/// How an estimator with n = nx * ny samples draws them.
enum class strata {
    jittered,  ///< sample(u) on jittered strata of [0,1)^2 (stratify.hpp's sample_stratified)
    native,    ///< the sampler's own cells: sample_all(next, f(sample, weight)) (as.hpp)
    weighted,  ///< sample(i, j, xi) -> {ls, weight}: cells with the method's own estimator weight (aa.hpp)
};

// --- the thresholds of the precision Target (a sampler computing in long double can be built
//     with float's, so that it is the exact map the float sampler evaluates) --------------------
struct sr_defaults { template <class Target> static sr_params get() { return sr_params::defaults<Target>(); } };
struct as_defaults { template <class Target> static as_params get() { return as_params::defaults<Target>(); } };
struct aa_defaults { template <class Target> static aa_params get() { return aa_params::defaults<Target>(); } };
struct aa_literal { template <class Target> static aa_params get() { return aa_params::literal<Target>(); } };

// --- how a sampler is built --------------------------------------------------------------------
/// S(light, p)
struct from_point {
    static constexpr bool uses_normal = false;
    template <template <class> class S, class Target, class C>
    static S<C> make(const rect<C>& l, const vec3<C>& p, const vec3<C>&, int, int) { return S<C>(l, p); }
};
/// S(light, p, params)
template <class P> struct from_point_with {
    static constexpr bool uses_normal = false;
    template <template <class> class S, class Target, class C>
    static S<C> make(const rect<C>& l, const vec3<C>& p, const vec3<C>&, int, int) { return S<C>(l, p, P::template get<Target>()); }
};
/// S(light, p, receiver normal, params)
template <class P> struct from_normal_with {
    static constexpr bool uses_normal = true;
    template <template <class> class S, class Target, class C>
    static S<C> make(const rect<C>& l, const vec3<C>& p, const vec3<C>& n, int, int) { return S<C>(l, p, n, P::template get<Target>()); }
};
/// S(light, p, nx, ny, params): samplers with cells of their own
template <class P> struct from_grid_with {
    static constexpr bool uses_normal = false;
    template <template <class> class S, class Target, class C>
    static S<C> make(const rect<C>& l, const vec3<C>& p, const vec3<C>&, int nx, int ny) { return S<C>(l, p, nx, ny, P::template get<Target>()); }
};

/// One registry entry. `packets`: the sampler runs on SIMD packets and JIT arrays (one shading
/// point per lane); `square_grid`: its cells need n = m * m samples.
template <template <class> class S, class Make, strata Kind = strata::jittered, bool Packets = true, bool Square = false>
struct entry {
    template <class T> using sampler = S<T>;
    static constexpr strata kind = Kind;
    static constexpr bool packets = Packets;
    static constexpr bool square_grid = Square;
    static constexpr bool uses_normal = Make::uses_normal;  ///< make() reads the receiver's normal
    /// The sampler computing in C, configured with the thresholds of Target; n is the receiver's
    /// normal (used by the methods that weight by the receiver's cosine), nx x ny the strata.
    template <class C, class Target = scalar_t<C>>
    static S<C> make(const rect<C>& light, const vec3<C>& p, const vec3<C>& n, int nx = 4, int ny = 4) {
        return Make::template make<S, Target>(light, p, n, nx, ny);
    }
};

// --- the methods: one line each ----------------------------------------------------------------
struct area : entry<area_sampler, from_point> { static constexpr const char* name = "area"; };
struct aa : entry<aa_sampler, from_grid_with<aa_defaults>, strata::weighted, false, true> { static constexpr const char* name = "aa"; };
struct aa_memo : entry<aa_sampler, from_grid_with<aa_literal>, strata::weighted, false, true> { static constexpr const char* name = "aa-memo"; };
struct as : entry<as_sampler, from_grid_with<as_defaults>, strata::native, false> { static constexpr const char* name = "as"; };
struct as_progressive : entry<as_progressive_sampler, from_point_with<as_defaults>> { static constexpr const char* name = "as-progressive"; };
struct sr : entry<sr_sampler, from_point_with<sr_defaults>> { static constexpr const char* name = "sr"; };
struct sr_nofix : entry<sr_textbook_sampler, from_point, strata::jittered, false> { static constexpr const char* name = "sr-nofix"; };
struct sr_cos : entry<sr_cos_sampler, from_normal_with<sr_defaults>> { static constexpr const char* name = "sr-cos"; };

template <class... M> struct list {};
/// Every method, in the order the tools list them.
using all = list<area, aa, aa_memo, as, as_progressive, sr, sr_nofix, sr_cos>;

namespace detail {
template <class F, class... M> void for_each(list<M...>, F&& f) { (f(M{}), ...); }
template <class F, class... M> bool with_name(list<M...>, std::string_view name, F&& f) {
    return ((name == M::name ? (f(M{}), true) : false) || ...);
}
}  // namespace detail

/// f(M{}) for every entry M, in order.
template <class F> void for_each(F&& f) { detail::for_each(all{}, f); }
/// f(M{}) for the entry called `name`; false if there is none.
template <class F> bool with_name(std::string_view name, F&& f) { return detail::with_name(all{}, name, f); }
/// Every method's name, in order.
inline std::vector<std::string> names() {
    std::vector<std::string> r;
    for_each([&](auto m) { r.emplace_back(decltype(m)::name); });
    return r;
}

}  // namespace rectsample::methods
