// rectsample/stratify.hpp - jittered n x m strata over [0,1)^2, and a driver for any sampler.
#pragma once

#include "light_sample.hpp"

namespace rectsample {

/// Point of stratum (i, j) of an nx x ny grid, jittered by xi in [0,1)^2; result in [0,1)^2.
template <class T>
vec2<T> stratum(int i, int j, int nx, int ny, const vec2<T>& xi) {
    const T top = lit<T>(one_minus_epsilon<T>());
    const T fx = lit<T>(static_cast<long double>(i)), fy = lit<T>(static_cast<long double>(j));
    const T sx = lit<T>(static_cast<long double>(nx)), sy = lit<T>(static_cast<long double>(ny));
    return {clamp((fx + xi.x) / sx, lit<T>(0), top), clamp((fy + xi.y) / sy, lit<T>(0), top)};
}

/// Draw one sample per stratum of an nx x ny grid from `sampler` (anything with sample(vec2)),
/// calling f(sample, weight) with weight = 1 / (nx * ny) and `next()` giving jitter pairs.
/// Methods that stratify natively (as.hpp) provide their own loop.
template <class Sampler, class Next, class F>
void sample_stratified(const Sampler& sampler, int nx, int ny, Next&& next, F&& f) {
    using T = typename Sampler::scalar;
    const T weight = lit<T>(1) / lit<T>(static_cast<long double>(nx * ny));
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) f(sampler.sample(stratum(i, j, nx, ny, next())), weight);
}

}  // namespace rectsample
