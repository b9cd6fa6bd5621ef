// Scale invariance: a scene's units are its author's choice. Every sampler, in float and double,
// gives the same pdf (to rounding) for the same configuration expressed in units 1e-15 .. 1e15
// times apart (double: 1e-150 .. 1e150), and valid samples throughout. Before 2026-12-17 the
// products of several lengths (area's d^3, the AS / AA densities) left the range of float:
// as-progressive was valid only between 1e-8 and 1e7, area's pdf lost digits below 1e-13.
#include <catch2/catch.hpp>

#include <rectsample/aa.hpp>
#include <rectsample/area.hpp>
#include <rectsample/as.hpp>
#include <rectsample/sr.hpp>
#include <rectsample/sr_cosine.hpp>

#include <cmath>
#include <string>

using namespace rectsample;

namespace {
template <class T> struct config {
    vec3<T> s, ex, ey, p, n;
};
// a light above a receiver: centred, off to a side, and seen at 20 degrees above its plane
template <class T> vec3<T> v(double x, double y, double z) { return {static_cast<T>(x), static_cast<T>(y), static_cast<T>(z)}; }
template <class T> config<T> configuration(int c) {
    const vec3<T> up = v<T>(0, 1, 0);
    switch (c) {
        case 0: return {v<T>(-0.5, 2, -0.5), v<T>(1, 0, 0), v<T>(0, 0, 1), v<T>(0.1, 0, 0.2), up};
        case 1: return {v<T>(1.5, 1, -0.25), v<T>(0.5, 0, 0), v<T>(0, 0, 2), v<T>(-0.3, 0, 0.4), up};
        default: return {v<T>(-1, 0.7, 2), v<T>(2, 0, 0), v<T>(0, 0, 1), v<T>(0, 0, 0), up};
    }
}

template <class T, class Make> void check_scales(const char* name, Make make, double lo, double hi, double step) {
    int compared = 0;
    for (int c = 0; c < 3; ++c) {
        const config<T> cf = configuration<T>(c);
        const auto unit_rect = make_rect<T>(cf.s, cf.ex, cf.ey, sidedness::one_sided);
        REQUIRE(unit_rect.ok());
        const auto unit = make(unit_rect.value, cf.p, cf.n);
        for (double e = lo; e <= hi + 1e-9; e += step) {
            const T k = static_cast<T>(std::pow(10.0L, static_cast<long double>(e)));
            const auto r = make_rect<T>(cf.s * k, cf.ex * k, cf.ey * k, sidedness::one_sided);
            REQUIRE(r.ok());
            const auto scaled = make(r.value, cf.p * k, cf.n);
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j) {
                    const vec2<T> u{(T(i) + T(0.5)) / 4, (T(j) + T(0.25)) / 4};
                    const light_sample<T> a = unit.sample(u), b = scaled.sample(u);
                    INFO(name << ", configuration " << c << ", scale 1e" << e << ", u " << u.x << " " << u.y);
                    REQUIRE(a.valid);
                    REQUIRE(b.valid);
                    const T tol = std::is_same<T, float>::value ? T(1e-5) : T(1e-12);
                    REQUIRE(std::abs(b.pdf - a.pdf) <= tol * a.pdf);
                    REQUIRE(std::abs(scaled.pdf(b.wi) - b.pdf) <= T(10) * tol * b.pdf);
                    REQUIRE(std::abs(b.distance / k - a.distance) <= tol * a.distance);
                    ++compared;
                }
        }
    }
    INFO(name << ": " << compared << " samples compared");
    REQUIRE(compared >= 3 * 16 * 20);
}

template <class T> void all_samplers(double lo, double hi, double step) {
    check_scales<T>("area", [](const rect<T>& l, const vec3<T>& p, const vec3<T>&) { return area_sampler<T>(l, p); }, lo, hi, step);
    check_scales<T>("sr", [](const rect<T>& l, const vec3<T>& p, const vec3<T>&) { return sr_sampler<T>(l, p); }, lo, hi, step);
    check_scales<T>("sr-cos", [](const rect<T>& l, const vec3<T>& p, const vec3<T>& n) { return sr_cos_sampler<T>(l, p, n); }, lo, hi, step);
    check_scales<T>("as", [](const rect<T>& l, const vec3<T>& p, const vec3<T>&) { return as_sampler<T>(l, p, 4, 4); }, lo, hi, step);
    check_scales<T>("as-progressive", [](const rect<T>& l, const vec3<T>& p, const vec3<T>&) { return as_progressive_sampler<T>(l, p); }, lo, hi, step);
    check_scales<T>("aa", [](const rect<T>& l, const vec3<T>& p, const vec3<T>&) { return aa_sampler<T>(l, p, 4); }, lo, hi, step);
}
}  // namespace

TEST_CASE("every sampler is scale-invariant over 30 decades in float", "[core][scale]") { all_samplers<float>(-15, 15, 1); }

TEST_CASE("every sampler is scale-invariant over 300 decades in double", "[core][scale]") { all_samplers<double>(-150, 150, 10); }
