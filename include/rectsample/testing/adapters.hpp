// rectsample/testing/adapters.hpp - how a sampler plugs into the checks, the stress tool and
// the benchmarks: a small adapter type. rectsample's own methods are adapted here.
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

#include "../aa.hpp"
#include "../area.hpp"
#include "../as.hpp"
#include "../sr.hpp"
#include "../sr_cosine.hpp"
#include "../stratify.hpp"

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

/// The baseline: uniform area sampling.
struct area_adapter {
    static constexpr const char* name = "area";
    static constexpr bool has_inverse = true;
    static constexpr bool unbiased = true;
    template <class Compute, class Target = Compute>
    area_sampler<Compute> make(const rect<Compute>& light, const vec3<Compute>& p, const vec3<Compute>&) const {
        return area_sampler<Compute>(light, p);
    }
};

/// Spherical rectangles (Urena et al. 2013) with the memo's fixes (or without: "sr-nofix").
template <bool Fixes>
struct sr_adapter_t {
    static constexpr const char* name = Fixes ? "sr" : "sr-nofix";
    static constexpr bool has_inverse = true;
    static constexpr bool unbiased = true;
    template <class Compute, class Target = Compute>
    sr_sampler<Compute> make(const rect<Compute>& light, const vec3<Compute>& p, const vec3<Compute>&) const {
        return sr_sampler<Compute>(light, p, Fixes ? sr_params::defaults<Target>() : sr_params::nofix());
    }
    template <class T>
    T pdf(const rect<T>& light, const vec3<T>& p, const vec3<T>&, const vec3<T>& wi) const {
        return sr_sampler<T>::pdf(light, p, wi, Fixes ? sr_params::defaults<scalar_t<T>>() : sr_params::nofix());
    }
};
using sr_adapter = sr_adapter_t<true>;
using sr_nofix_adapter = sr_adapter_t<false>;

/// SR composed with the bilinear warp by the receiver's clamped cosines (Hart et al. 2020).
struct sr_cos_adapter {
    static constexpr const char* name = "sr-cos";
    static constexpr bool has_inverse = true;
    static constexpr bool unbiased = true;
    template <class Compute, class Target = Compute>
    sr_cos_sampler<Compute> make(const rect<Compute>& light, const vec3<Compute>& p, const vec3<Compute>& n) const {
        return sr_cos_sampler<Compute>(light, p, n, sr_params::defaults<Target>());
    }
};

/// Angular stratification, progressive form (memo eq. 1).
struct as_progressive_adapter {
    static constexpr const char* name = "as-progressive";
    static constexpr bool has_inverse = true;
    static constexpr bool unbiased = true;
    template <class Compute, class Target = Compute>
    as_progressive_sampler<Compute> make(const rect<Compute>& light, const vec3<Compute>& p, const vec3<Compute>&) const {
        return as_progressive_sampler<Compute>(light, p, as_params::defaults<Target>());
    }
    template <class T>
    T pdf(const rect<T>& light, const vec3<T>& p, const vec3<T>&, const vec3<T>& wi) const {
        return as_progressive_sampler<T>::pdf(light, p, wi, as_params::defaults<scalar_t<T>>());
    }
};

/// Angular stratification, stratified form (memo Algorithm 1). The generic checks see it
/// through its u-form over 4 x 4 cells; its own estimator marches nx x ny cells.
struct as_adapter {
    static constexpr const char* name = "as";
    static constexpr bool has_inverse = true;
    static constexpr bool unbiased = true;
    template <class Compute, class Target = Compute>
    as_sampler<Compute> make(const rect<Compute>& light, const vec3<Compute>& p, const vec3<Compute>&, int nx = 4,
                             int ny = 4) const {
        return as_sampler<Compute>(light, p, nx, ny, as_params::defaults<Target>());
    }
    template <class T, class G, class Next>
    double estimate(const rect<T>& light, const vec3<T>& p, const vec3<T>& n, int nx, int ny, G&& g, Next&& next) const {
        double e = 0;
        make<T>(light, p, n, nx, ny).sample_all(next, [&](const light_sample<T>& ls, T w) {
            if (ls.valid) e += static_cast<double>(w * g(ls.wi) / ls.pdf);
        });
        return e;
    }
};

/// Angular approximation (memo sec. 3.1), consistent form or the memo's literal one. Its
/// sample() / pdf() are the exact (uniform area) density of its jittered points; its own
/// estimator uses the approximate cell weights, biased by design.
template <bool Memo>
struct aa_adapter_t {
    static constexpr const char* name = Memo ? "aa-memo" : "aa";
    static constexpr bool has_inverse = true;
    static constexpr bool unbiased = true;  // of the generic (exact pdf) form; estimate() is biased
    template <class Target>
    static aa_params params() {
        return Memo ? aa_params::literal<Target>() : aa_params::defaults<Target>();
    }
    template <class Compute, class Target = Compute>
    aa_sampler<Compute> make(const rect<Compute>& light, const vec3<Compute>& p, const vec3<Compute>&, int nx = 4,
                             int ny = 4) const {
        return aa_sampler<Compute>(light, p, nx, ny, params<Target>());
    }
    template <class T, class G, class Next>
    double estimate(const rect<T>& light, const vec3<T>& p, const vec3<T>& n, int nx, int ny, G&& g, Next&& next) const {
        const aa_sampler<T> s = make<T>(light, p, n, nx, ny);
        double e = 0;
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const aa_sample<T> a = s.sample(i, j, next());
                if (a.ls.valid) e += static_cast<double>(a.weight * g(a.ls.wi));
            }
        return e;
    }
};
using aa_adapter = aa_adapter_t<false>;
using aa_memo_adapter = aa_adapter_t<true>;

}  // namespace rectsample::testing
