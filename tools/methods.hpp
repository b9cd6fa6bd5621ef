// tools/methods.hpp - the registry's methods (rectsample/methods.hpp) by name, for
// rectsample-stress, rectsample-bench and rectsample-estimate, and each method's own estimator.
#pragma once

#include <rectsample/stratify.hpp>
#include <rectsample/testing/adapters.hpp>

#include <cmath>
#include <type_traits>
#include <string>
#include <string_view>
#include <vector>

namespace rectsample::tools {

/// Call f(adapter) for the registered method called `name` (rectsample/methods.hpp); false if there is none.
template <class F>
bool with_method(std::string_view name, F&& f) {
    return testing::with_method(name, f);
}

inline std::vector<std::string> method_names() { return methods::names(); }

namespace detail {
template <class A, class = void> struct has_estimator : std::false_type {};
template <class A>
struct has_estimator<A, std::void_t<decltype(std::declval<const A&>().estimate(
                            std::declval<const rect<float>&>(), std::declval<const vec3<float>&>(),
                            std::declval<const vec3<float>&>(), 1, 1, std::declval<float (*)(const vec3<float>&)>(),
                            std::declval<vec2<float> (*)()>()))>> : std::true_type {};
}  // namespace detail

/// Each method's own estimator of the integral of g(wi) over the light's solid angle with n
/// samples on an nx x ny grid (strata_grid): the method's native strata and weights where it has
/// them (AS, AA), jittered strata driving sample() otherwise. `next()` returns a vec2<T> in
/// [0,1)^2. False if the method is unknown.
template <class T, class G, class Next>
bool estimate(std::string_view name, const rect<T>& light, const vec3<T>& p, const vec3<T>& n, int count, G&& g,
              Next&& next, double& result) {
    result = 0;
    const strata_grid grid = strata_grid::for_count(count < 1 ? 1 : count);
    const int nx = grid.nx, ny = grid.ny;
    return with_method(name, [&](const auto& adapter) {
        using A = std::decay_t<decltype(adapter)>;
        if constexpr (detail::has_estimator<A>::value) {
            result = adapter.estimate(light, p, n, nx, ny, g, next);
        } else {
            const auto s = adapter.template make<T>(light, p, n);
            sample_stratified(s, nx, ny, next, [&](const light_sample<T>& ls, T w) {
                if (ls.valid) result += static_cast<double>(w * g(ls.wi) / ls.pdf);
            });
        }
    });
}

}  // namespace rectsample::tools
