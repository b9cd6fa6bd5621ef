// rectsample/testing/adapters.hpp - how a sampler plugs into the checks, the stress tool and
// the benchmarks: a small adapter type. rectsample's own methods are adapted here, from the
// registry (methods.hpp): adapter<M> for each entry M.
//
//   struct my_adapter {
//       static constexpr const char* name = "mine";
//       static constexpr bool has_inverse = false;  // invert(direction) exists
//       static constexpr bool unbiased = true;      // sample()'s pdf is exact (all of rectsample's are)
//       // A sampler computing in Compute, configured as the Target-precision sampler is
//       // (thresholds etc.): make<float, float> is what users run; make<long double, float>
//       // is the reference whose Jacobian is "the density actually sampled".
//       template <class Compute, class Target = Compute>
//       auto make(const rect<Compute>& light, const vec3<Compute>& p, const vec3<Compute>& n) const;
//   };
//
// The sampler returned needs sample(vec2) -> light_sample and pdf(vec3); invert(vec3) when
// has_inverse. An adapter may also provide its method's own estimator,
//   template <class T, class G, class Next>
//   double estimate(light, p, n, nx, ny, g, next) const;   // of the integral of g over the light
// (stratified methods, AA's weights); tools::estimate uses it. docs/testing.md has a complete
// example for a user's own sampler.
#pragma once

#include "../methods.hpp"
#include "../stratify.hpp"

#include <string_view>
#include <type_traits>
#include <utility>

namespace rectsample::testing {

/// Adapters may offer pdf(light, p, n, wi) without building a sampler (the setup pdf by direction
/// needs: sr_sampler<T>::pdf, as_progressive_sampler<T>::pdf); the pdf benchmark then measures that,
/// as a renderer's MIS would call it, and the fuzz target checks it against the sampler's pdf.
template <class A, class T, class = void> struct has_direct_pdf : std::false_type {};
template <class A, class T>
struct has_direct_pdf<A, T, std::void_t<decltype(std::declval<const A&>().pdf(
                                std::declval<const rect<T>&>(), std::declval<const vec3<T>&>(),
                                std::declval<const vec3<T>&>(), std::declval<const vec3<T>&>()))>> : std::true_type {};

/// A registry entry (methods.hpp) as the harness sees it: the sampler computing in Compute with
/// the thresholds of Target; pdf(light, p, n, wi) where the sampler has a sampler-free pdf by
/// direction; the method's own estimator where it draws its own cells (strata::native, weighted).
template <class M>
struct adapter {
    static constexpr const char* name = M::name;
    static constexpr bool has_inverse = true;
    static constexpr bool unbiased = true;  // of sample()'s exact pdf; aa's own estimate() is biased by design
    template <class Compute, class Target = Compute>
    auto make(const rect<Compute>& light, const vec3<Compute>& p, const vec3<Compute>& n, int nx = 4, int ny = 4) const {
        return M::template make<Compute, Target>(light, p, n, nx, ny);
    }
    /// The pdf by direction without a sampler, for the methods whose sampler has one (sr_sampler,
    /// as_progressive_sampler): what a renderer's MIS weight calls for a BSDF-sampled direction.
    template <class T, class S = typename M::template sampler<T>,
              class = decltype(S::pdf(std::declval<const rect<T>&>(), std::declval<const vec3<T>&>(),
                                      std::declval<const vec3<T>&>()))>
    T pdf(const rect<T>& light, const vec3<T>& p, const vec3<T>&, const vec3<T>& wi) const {
        return S::pdf(light, p, wi);
    }

    /// The method's own estimator of the integral of g(wi) over the light with nx x ny samples
    /// (only for methods that draw their own cells).
    template <class T, class G, class Next, methods::strata K = M::kind, class = std::enable_if_t<K != methods::strata::jittered>>
    double estimate(const rect<T>& light, const vec3<T>& p, const vec3<T>& n, int nx, int ny, G&& g, Next&& next) const {
        const auto s = make<T>(light, p, n, nx, ny);
        double e = 0;
        if constexpr (K == methods::strata::native) {
            s.sample_all(next, [&](const light_sample<T>& ls, T w) {
                if (ls.valid) e += static_cast<double>(w * g(ls.wi) / ls.pdf);
            });
        } else {
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    const auto a = s.sample(i, j, next());
                    if (a.ls.valid) e += static_cast<double>(a.weight * g(a.ls.wi));
                }
        }
        return e;
    }
};

using area_adapter = adapter<methods::area>;
using aa_adapter = adapter<methods::aa>;
using aa_memo_adapter = adapter<methods::aa_memo>;
using as_adapter = adapter<methods::as>;
using as_progressive_adapter = adapter<methods::as_progressive>;
using sr_adapter = adapter<methods::sr>;
using sr_nofix_adapter = adapter<methods::sr_nofix>;
using sr_cos_adapter = adapter<methods::sr_cos>;

/// f(adapter<M>{}) for the registered method called `name`; false if there is none.
template <class F>
bool with_method(std::string_view name, F&& f) {
    return methods::with_name(name, [&](auto m) { f(adapter<decltype(m)>{}); });
}

}  // namespace rectsample::testing
