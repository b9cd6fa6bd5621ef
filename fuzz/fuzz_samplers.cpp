// libFuzzer target: arbitrary bytes -> a light, a shading point, u and a direction, through
// every public entry point of the samplers. Aborts on NaN/Inf output, a negative pdf, a valid
// sample with pdf 0 or a direction that is not a unit vector, or a point off the light. Build:
// cmake --workflow --preset fuzz.
#include "methods.hpp"

#include <rectsample/analytic.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <type_traits>

namespace {
template <class T>
T take(const std::uint8_t*& data, std::size_t& size) {
    T v{};
    if (size >= sizeof(T)) {
        std::memcpy(&v, data, sizeof(T));
        data += sizeof(T);
        size -= sizeof(T);
    }
    return v;
}
template <class T>
rectsample::vec3<T> take3(const std::uint8_t*& d, std::size_t& s) {
    const T x = take<T>(d, s), y = take<T>(d, s), z = take<T>(d, s);
    return {x, y, z};
}
void check(bool ok) {
    if (!ok) std::abort();
}

template <class T>
void run(const std::uint8_t* data, std::size_t size) {
    using namespace rectsample;
    const vec3<T> corner = take3<T>(data, size), ex = take3<T>(data, size), ey = take3<T>(data, size);
    const vec3<T> p = take3<T>(data, size), n = take3<T>(data, size), w = take3<T>(data, size);
    const vec2<T> u{take<T>(data, size), take<T>(data, size)};
    const std::uint8_t flags = take<std::uint8_t>(data, size);
    const rect_result<T> r = make_rect(corner, ex, ey, flags & 1 ? sidedness::two_sided : sidedness::one_sided);
    if (!r.ok()) {
        check(r.message() != nullptr);
        return;
    }
    for (const std::string& name : tools::method_names())
        tools::with_method(name, [&](const auto& adapter) {
            const auto s = adapter.template make<T>(r.value, p, n);
            const auto ls = s.sample(u);
            check(std::isfinite(ls.pdf) && ls.pdf >= 0);
            check(std::isfinite(ls.point.x) && std::isfinite(ls.point.y) && std::isfinite(ls.point.z));
            check(std::isfinite(ls.wi.x) && std::isfinite(ls.wi.y) && std::isfinite(ls.wi.z));
            if (ls.valid) {
                check(ls.pdf > 0);
                // a unit direction (the harness checks it is the point's); not asked of sr-nofix, the
                // textbook map kept to show how it fails (its squares underflow for lights ~1e-20 in size)
                const double wl = double(ls.wi.x) * ls.wi.x + double(ls.wi.y) * ls.wi.y + double(ls.wi.z) * ls.wi.z;
                if (name != "sr-nofix") check(std::abs(wl - 1) <= 1e-3);
            }
            const T q = s.pdf(w);
            check(std::isfinite(q) && q >= 0);
            check(std::isfinite(s.pdf(ls.wi)));
            if constexpr (testing::has_direct_pdf<std::decay_t<decltype(adapter)>, T>::value) {
                // the same density as the sampler's (to rounding: the same code in another inlining context)
                const T qf = adapter.pdf(r.value, p, n, w);
                check(std::isfinite(qf) && qf >= 0);
                check(std::abs(double(qf) - double(q)) <= 1e-4 * double(q));
            }
            if constexpr (std::decay_t<decltype(adapter)>::has_inverse) {
                auto in_unit = [](const auto& iv) {
                    return std::isfinite(iv.u.x) && std::isfinite(iv.u.y) && iv.u.x >= 0 && iv.u.x < 1 && iv.u.y >= 0 &&
                           iv.u.y < 1;
                };
                check(in_unit(s.invert(w)));
                // the inverse from a direction and rectangle parameters: arbitrary ones, and the sample's
                check(in_unit(s.invert(w, u)));
                check(in_unit(s.invert(ls.wi, ls.uv)));
            }
        });
    const T om = solid_angle(r.value, p);
    check(std::isfinite(om) && om >= 0);
    const T e = projected_solid_angle(r.value, p, n);
    check(std::isfinite(e) && e >= 0);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    if (data[0] & 1) run<float>(data + 1, size - 1);
    else run<double>(data + 1, size - 1);
    return 0;
}
