// Every public function fed NaN, Inf, denormals and degenerate rectangles: a clear result,
// never NaN, never UB (this suite runs under the asan preset: ASan + UBSan, no recovery).
#include <catch2/catch.hpp>

#include <rectsample/analytic.hpp>
#include <rectsample/area.hpp>
#include <rectsample/stratify.hpp>

#include <cmath>
#include <limits>
#include <vector>

using namespace rectsample;

namespace {
template <class T> std::vector<T> nasty() {
    using L = std::numeric_limits<T>;
    return {T(0), -T(0), L::quiet_NaN(), L::infinity(), -L::infinity(), L::denorm_min(), L::min(), L::max(),
            -L::max(), L::epsilon(), T(1), T(-1), T(1e-30), T(1e30)};
}
template <class T> bool finite(const light_sample<T>& s) {
    return std::isfinite(s.pdf) && std::isfinite(s.distance) && std::isfinite(s.point.x) && std::isfinite(s.point.y) &&
           std::isfinite(s.point.z) && std::isfinite(s.wi.x) && std::isfinite(s.wi.y) && std::isfinite(s.wi.z) &&
           std::isfinite(s.uv.x) && std::isfinite(s.uv.y);
}

template <class T> void exercise() {
    const auto vals = nasty<T>();
    int cases = 0;
    const rect<T> good = make_rect<T>({-1, -1, 1}, {0, 2, 0}, {2, 0, 0}).value;
    // a rectangle built by hand with zero / NaN extents (bypassing the builders)
    rect<T> zero = good;
    zero.lx = 0;
    rect<T> nanr = good;
    nanr.ly = std::numeric_limits<T>::quiet_NaN();
    for (T v : vals) {
        // builders refuse, never produce a NaN frame
        for (int k = 0; k < 3; ++k) {
            vec3<T> c{0, 0, 0}, ex{1, 0, 0}, ey{0, 1, 0};
            (k == 0 ? c : k == 1 ? ex : ey).y = v;
            const auto r = make_rect(c, ex, ey);
            if (r.ok()) {
                REQUIRE(std::isfinite(r.value.n.x + r.value.n.y + r.value.n.z + r.value.lx + r.value.ly));
                REQUIRE(r.value.lx > 0);
                REQUIRE(r.value.ly > 0);
            } else {
                REQUIRE(std::string(r.message()).size() > 5);
            }
            const auto q = make_rect_from_corners(c, c + ex, c + ex + ey, ey + vec3<T>{v, 0, 0});
            if (q.ok()) REQUIRE(std::isfinite(q.value.lx * q.value.ly));
            const auto z = make_rect_centered(c, ex, ey, v, T(1));
            if (z.ok()) REQUIRE(std::isfinite(z.value.area()));
            ++cases;
        }
        for (const rect<T>& light : {good, zero, nanr})
            for (int k = 0; k < 3; ++k) {
                vec3<T> p{T(0.1), T(0.2), T(0)};
                (k == 0 ? p.x : k == 1 ? p.y : p.z) = v;
                const area_sampler<T> s(light, p);
                for (T u : vals) {
                    const auto ls = s.sample({u, T(0.5)});
                    REQUIRE(finite(ls));
                    if (!ls.valid) REQUIRE(ls.pdf == 0);
                    const vec3<T> dirs[] = {vec3<T>{v, 0, 1}, vec3<T>{0, 0, 1}, ls.wi, vec3<T>{u, u, u}};
                    for (const auto& d : dirs) {
                        const T q = s.pdf(d);
                        REQUIRE(std::isfinite(q));
                        REQUIRE(q >= 0);
                        const auto iu = s.invert(d);
                        REQUIRE(std::isfinite(iu.u.x));
                        REQUIRE(std::isfinite(iu.u.y));
                        REQUIRE(iu.u.x >= 0);
                        REQUIRE(iu.u.x < 1);
                    }
                    ++cases;
                }
                const T om = solid_angle(light, p);
                REQUIRE(std::isfinite(om));
                REQUIRE(om >= 0);
                const T ps = projected_solid_angle(light, p, vec3<T>{v, 0, 1});
                REQUIRE(std::isfinite(ps));
                REQUIRE(ps >= 0);
                REQUIRE(std::isfinite(cosine_weighted_solid_angle(light, p)));
                REQUIRE(stratum(0, 0, 1, 1, vec2<T>{v, v}).x <= T(1));
            }
    }
    INFO("cases: " << cases);
    REQUIRE(cases > 500);
}
}  // namespace

TEST_CASE("bad input never yields NaN (float)", "[bad-input]") { exercise<float>(); }
TEST_CASE("bad input never yields NaN (double)", "[bad-input]") { exercise<double>(); }

TEST_CASE("points on, behind or inside the plane of a one-sided light: no sample", "[bad-input]") {
    const rect<double> r = make_rect<double>({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}).value;  // emits +z
    for (double z : {0.0, -1e-300, -1.0, -1e300}) {
        const area_sampler<double> s(r, {0.2, 0.3, z});
        REQUIRE_FALSE(s.valid());
        const auto ls = s.sample({0.5, 0.5});
        REQUIRE_FALSE(ls.valid);
        REQUIRE(ls.pdf == 0);
        REQUIRE(s.pdf({0, 0, 1}) == 0);
        REQUIRE(s.pdf({0, 0, -1}) == 0);
        REQUIRE(solid_angle(r, vec3<double>{0.2, 0.3, z}) == 0);
    }
}

TEST_CASE("edges far from unit length get an orthonormal frame (fuzzer find)", "[bad-input]") {
    // libFuzzer (fuzz/fuzz_samplers.cpp, 2026-12-16): an edge of length 3e-161 whose other
    // components are denormal; |edge|^2 itself is denormal, and normalising through it left
    // |ux| = 0.99923, so every sampler returned directions 0.1% too short.
    const auto r = make_rect<double>({-5.80251978e-50, -5.80204262e-50, -5.80251978e-50},
                                     {9.87103844e-310, 1.03753786e-321, -3.36105434e-161}, {-3.80273936e-45, 0, 0});
    REQUIRE(r.ok());
    REQUIRE(length(r.value.ux) == Approx(1.0).epsilon(1e-15));
    REQUIRE(length(r.value.uy) == Approx(1.0).epsilon(1e-15));
    REQUIRE(length(r.value.n) == Approx(1.0).epsilon(1e-15));
    REQUIRE(r.value.lx == Approx(3.36105434e-161).epsilon(1e-12));
    REQUIRE(r.value.ly == Approx(3.80273936e-45).epsilon(1e-12));
    const area_sampler<double> s(r.value, {0, 0, 0});
    const light_sample<double> ls = s.sample({0.25, 0.75});
    REQUIRE(ls.valid);
    REQUIRE(length(ls.wi) == Approx(1.0).epsilon(1e-14));
    // and the same at 1e+150 (squares overflow)
    const auto big = make_rect<double>({0, 0, 0}, {3e150, 1e140, 0}, {0, 0, 2e150});
    REQUIRE(big.ok());
    REQUIRE(length(big.value.ux) == Approx(1.0).epsilon(1e-15));
    REQUIRE(big.value.lx == Approx(3e150).epsilon(1e-12));
}
