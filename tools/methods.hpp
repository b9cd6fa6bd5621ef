// tools/methods.hpp - the project's registry of selectable methods, by name, for
// rectsample-stress, rectsample-bench and rectsample-estimate. One line per method.
#pragma once

#include <rectsample/testing/adapters.hpp>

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

}  // namespace rectsample::tools
