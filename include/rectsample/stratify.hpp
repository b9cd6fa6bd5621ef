// rectsample/stratify.hpp - jittered n x m strata over [0,1)^2, and a driver for any sampler.
#pragma once

#include "light_sample.hpp"

#include <cstddef>
#include <type_traits>
#include <utility>

namespace rectsample {

/// The grid for n samples: nx x ny = n strata with nx the largest divisor of n not above
/// sqrt(n) (a square where n is one, else the most nearly square factorisation).
struct strata_grid {
    int nx = 1, ny = 1;
    static strata_grid for_count(int n) {
        strata_grid g;
        if (n < 1) return g;
        for (int d = 1; d * d <= n; ++d)
            if (n % d == 0) g.nx = d;
        g.ny = n / g.nx;
        return g;
    }
};

/// Point of stratum (i, j) of an nx x ny grid, jittered by xi in [0,1)^2; result in [0,1)^2.
template <class T>
vec2<T> stratum(int i, int j, int nx, int ny, const vec2<T>& xi) {
    const T top = lit<T>(one_minus_epsilon<T>());
    const T fx = lit<T>(static_cast<long double>(i)), fy = lit<T>(static_cast<long double>(j));
    const T sx = lit<T>(static_cast<long double>(nx)), sy = lit<T>(static_cast<long double>(ny));
    return {clamp((fx + xi.x) / sx, lit<T>(0), top), clamp((fy + xi.y) / sy, lit<T>(0), top)};
}

namespace detail {
template <class S, class = void>
struct has_batch_sample : std::false_type {};
template <class S>
struct has_batch_sample<S, std::void_t<decltype(std::declval<const S&>().sample(
                               std::declval<const vec2<typename S::scalar>*>(),
                               std::declval<light_sample<typename S::scalar>*>(), std::size_t{}))>> : std::true_type {};
}  // namespace detail

/// Draw one sample per stratum of an nx x ny grid from `sampler` (anything with sample(vec2)),
/// calling f(sample, weight) with weight = 1 / (nx * ny) and `next()` giving jitter pairs, row
/// by row. A sampler with a batch entry point sample(const vec2*, light_sample*, n) (sr.hpp,
/// sr_cosine.hpp: SIMD across samples) is called through it, in chunks of 32 strata; the
/// jitter is drawn and f is called in the same order either way. Methods that stratify
/// natively (as.hpp) provide their own loop.
template <class Sampler, class Next, class F>
void sample_stratified(const Sampler& sampler, int nx, int ny, Next&& next, F&& f) {
    using T = typename Sampler::scalar;
    const T weight = lit<T>(1) / lit<T>(static_cast<long double>(nx * ny));
    if constexpr (detail::has_batch_sample<Sampler>::value) {
        constexpr std::size_t chunk = 32;
        vec2<T> u[chunk];
        light_sample<T> out[chunk];
        std::size_t k = 0;
        auto flush = [&] {
            sampler.sample(u, out, k);
            for (std::size_t q = 0; q < k; ++q) f(out[q], weight);
            k = 0;
        };
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                u[k++] = stratum(i, j, nx, ny, next());
                if (k == chunk) flush();
            }
        if (k > 0) flush();
    } else {
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) f(sampler.sample(stratum(i, j, nx, ny, next())), weight);
    }
}

}  // namespace rectsample
