// tools/methods.hpp - the project's registry of selectable methods, by name, for
// rectsample-stress, rectsample-bench, rectsample-estimate and the study. One line per method.
#pragma once

#include <rectsample/stratify.hpp>
#include <rectsample/testing/adapters.hpp>

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

namespace rectsample::tools {

/// Call f(adapter) for the method called `name`; false if there is none.
template <class F>
bool with_method(std::string_view name, F&& f) {
    using namespace rectsample::testing;
    if (name == "area") return f(area_adapter{}), true;
    return false;
}

inline std::vector<std::string> method_names() { return {"area"}; }

/// Each method's own estimator of the integral of g(wi) over the light's solid angle with n
/// samples: stratified sqrt(n) x sqrt(n) when n is a square (independent otherwise), and with
/// the method's native strata / weights where it has them. `next()` returns a vec2<T> in [0,1)^2.
/// False if the method is unknown.
template <class T, class G, class Next>
bool estimate(std::string_view name, const rect<T>& light, const vec3<T>& p, const vec3<T>& n, int count, G&& g,
              Next&& next, double& result) {
    result = 0;
    const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(count))));
    const bool square = side * side == count;
    return with_method(name, [&](const auto& adapter) {
        const auto s = adapter.template make<T>(light, p, n);
        auto add = [&](const light_sample<T>& ls, T w) {
            if (ls.valid) result += static_cast<double>(w * g(ls.wi) / ls.pdf);
        };
        if (square) sample_stratified(s, side, side, next, add);
        else
            for (int k = 0; k < count; ++k) add(s.sample(next()), T(1) / static_cast<T>(count));
    });
}

}  // namespace rectsample::tools
