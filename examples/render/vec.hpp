// rectsample-render: the renderer's vector types (the library's, in float) and the few
// component-wise helpers it adds.
#pragma once

#include <rectsample/rect.hpp>

#include <algorithm>
#include <cmath>

namespace rsr {

using v3 = rectsample::vec3<float>;
using v2 = rectsample::vec2<float>;

inline v3 mul(const v3& a, const v3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline v3 vmin3(const v3& a, const v3& b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
inline v3 vmax3(const v3& a, const v3& b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
inline float max_comp(const v3& a) { return std::max(a.x, std::max(a.y, a.z)); }
inline bool is_black(const v3& a) { return !(a.x > 0.f) && !(a.y > 0.f) && !(a.z > 0.f); }
inline bool finite3(const v3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace rsr
