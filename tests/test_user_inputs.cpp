// tests/test_user_inputs.cpp - exact against the light the user passed (docs/api.md, "The
// light"): float corner, edges and point as a renderer sends them, judged against long-double
// references computed from those very inputs. Regression tests for each defect of the float
// path, and the precision categories of the stress bank for every registered method.
#include <catch2/catch.hpp>

#include <rectsample/analytic.hpp>
#include <rectsample/area.hpp>
#include <rectsample/methods.hpp>
#include <rectsample/sr.hpp>
#include <rectsample/sr_cosine.hpp>
#include <rectsample/testing/adapters.hpp>
#include <rectsample/testing/checks.hpp>

#include <cmath>
#include <iostream>
#include <random>
#include <string>

using namespace rectsample;
using LD = long double;

namespace {
/// Omega of the float sampler against the long-double solid angle of the float inputs.
template <class T>
LD omega_error(const vec3<T>& corner, const vec3<T>& ex, const vec3<T>& ey, const vec3<T>& p) {
    const rect<T> light = make_rect<T>(corner, ex, ey).value;
    const rect<LD> ref = make_rect<LD>(vec_cast<LD>(corner), vec_cast<LD>(ex), vec_cast<LD>(ey)).value;
    const LD exact = solid_angle(ref, vec_cast<LD>(p));
    const LD got = static_cast<LD>(sr_sampler<T>(light, p).solid_angle());
    const LD got_pdf = 1 / static_cast<LD>(sr_sampler<T>(light, p).sample(vec2<T>{T(0.3), T(0.7)}).pdf);
    return std::max(std::abs(got / exact - 1), std::abs(got_pdf / exact - 1));
}
/// A uniformly random unit normal n and an orthonormal pair (e1, e2) in its plane.
struct frame {
    vec3<double> n, e1, e2;
};
frame random_frame(std::mt19937_64& g) {
    std::uniform_real_distribution<double> U(0, 1);
    const double z = 2 * U(g) - 1, ph = 6.283185307179586 * U(g), r = std::sqrt(1 - z * z);
    frame f;
    f.n = {r * std::cos(ph), r * std::sin(ph), z};
    const vec3<double> t = std::abs(f.n.x) < 0.9 ? vec3<double>{1, 0, 0} : vec3<double>{0, 1, 0};
    f.e1 = normalize(cross(t, f.n));
    f.e2 = cross(f.n, f.e1);
    return f;
}
}  // namespace

// Issue: SR's merged Van Oosterom-Strackee denominators split the light along its diagonal and
// cancel for a foot near it at a small height (float: -1.9% over the centre of a unit light at
// h = 1e-6, -79% at 1e-8; a 1e6-wide light at (d, d) from a corner: -59% at h = 1e-4, d = 1000).
TEST_CASE("sr: Omega for a foot on the light's diagonal at small heights (float and double)", "[sr][inputs]") {
    int cases = 0;
    for (double h : {1e-4, 1e-6, 1e-8, 1e-10}) {
        for (double off : {0.0, 1e-6, 1e-4}) {  // over the centre of a unit light, and just off it
            INFO("unit light, h = " << h << ", offset " << off);
            REQUIRE(omega_error<float>({-0.5f, -0.5f, 0}, {1, 0, 0}, {0, 1, 0}, {float(off), float(off), float(h)}) <= 1e-5L);
            REQUIRE(omega_error<double>({-0.5, -0.5, 0}, {1, 0, 0}, {0, 1, 0}, {off, off, h}) <= 1e-12L);
            cases += 2;
        }
        for (double d : {1.0, 10.0, 1000.0}) {  // a 1e6-wide light, the point at (d, d) from its corner
            INFO("1e6-wide light, h = " << h << ", d = " << d);
            REQUIRE(omega_error<float>({0, 0, 0}, {1e6f, 0, 0}, {0, 1e6f, 0}, {float(d), float(d), float(h)}) <= 1e-5L);
            REQUIRE(omega_error<double>({0, 0, 0}, {1e6, 0, 0}, {0, 1e6, 0}, {d, d, h}) <= 1e-12L);
            cases += 2;
        }
    }
    // double at h / d = 1e-13 and 1e-40 over the centre (the same cancellation at double's scale)
    REQUIRE(omega_error<double>({-0.5, -0.5, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1e-13}) <= 1e-12L);
    REQUIRE(omega_error<double>({-0.5, -0.5, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1e-40}) <= 1e-12L);
    // random orientations, the point over either diagonal at h = 10^U(-7, -2)
    std::mt19937_64 g(19);
    std::uniform_real_distribution<double> U(0, 1);
    LD worst = 0;
    for (int i = 0; i < 2000; ++i) {
        const frame rf = random_frame(g);
        const vec3<double> &n = rf.n, &e1 = rf.e1, &e2 = rf.e2;
        const double a = 0.5 + U(g), b = i % 2 ? a : 0.5 + U(g), s = U(g) - 0.5, h = std::pow(10.0, -7 + 5 * U(g));
        const vec3<double> c{U(g) - 0.5, U(g) - 0.5, U(g) - 0.5};
        const vec3<double> foot = c + e1 * (s * a) + e2 * ((i % 4 < 2 ? s : -s) * b);
        const vec3<float> cf = vec_cast<float>(c - e1 * (0.5 * a) - e2 * (0.5 * b));
        const vec3<float> pf = vec_cast<float>(foot + n * h);
        const rect<LD> ref = make_rect<LD>(vec_cast<LD>(cf), vec_cast<LD>(vec_cast<float>(e1 * a)), vec_cast<LD>(vec_cast<float>(e2 * b))).value;
        if (!make_local_frame(ref, vec_cast<LD>(pf)).valid) continue;  // rounded behind the light
        worst = std::max(worst, omega_error<float>(cf, vec_cast<float>(e1 * a), vec_cast<float>(e2 * b), pf));
        ++cases;
    }
    std::cout << "[inputs] sr diagonal: " << cases << " configurations, worst float |Omega / exact - 1| over random ones "
              << static_cast<double>(worst) << "\n";
    REQUIRE(worst <= 1e-5L);
}

// Issue: a float light stored only its rounded normal: heights off by ~6e-8 |p - corner|.
TEST_CASE("float light: heights and foot coordinates are those of the inputs, not of the rounded frame", "[inputs]") {
    std::mt19937_64 g(23);
    std::uniform_real_distribution<double> U(0, 1);
    LD worst_h = 0, worst_x = 0;
    int cases = 0;
    for (int i = 0; i < 5000; ++i) {
        const frame rf = random_frame(g);
        const vec3<double> &n = rf.n, &e1 = rf.e1, &e2 = rf.e2;
        const vec3<float> cf = vec_cast<float>(vec3<double>{U(g) - 0.5, U(g) - 0.5, U(g) - 0.5} * 4.0);
        const vec3<float> ex = vec_cast<float>(e1 * (0.5 + U(g))), ey = vec_cast<float>(e2 * (0.5 + U(g)));
        const vec3<float> pf = vec_cast<float>(vec_cast<double>(cf) + e1 * (3 * U(g) - 1) + e2 * (3 * U(g) - 1) + n * std::pow(10.0, -6 + 4 * U(g)));
        const rect<float> lf = make_rect<float>(cf, ex, ey).value;
        const rect<LD> ref = make_rect<LD>(vec_cast<LD>(cf), vec_cast<LD>(ex), vec_cast<LD>(ey)).value;
        const local_frame<float> f = make_local_frame(lf, pf);
        const local_frame<LD> fr = make_local_frame(ref, vec_cast<LD>(pf));
        if (!fr.valid) continue;
        REQUIRE(f.valid);
        const LD d = length(vec_cast<LD>(pf) - ref.s) + ref.lx + ref.ly;  // the scale of the foot coordinates
        worst_h = std::max(worst_h, std::abs(static_cast<LD>(f.h) - fr.h) / fr.h);
        worst_x = std::max({worst_x, std::abs(static_cast<LD>(f.x0) - fr.x0) / d, std::abs(static_cast<LD>(f.y1) - fr.y1) / d});
        ++cases;
    }
    std::cout << "[inputs] float frame: " << cases << " points 1e-6..1e-2 above rotated lights: worst relative height error "
              << static_cast<double>(worst_h) << ", foot coordinates " << static_cast<double>(worst_x) << " of the distance and size\n";
    REQUIRE(cases > 4000);
    REQUIRE(worst_h <= 1e-6L);  // the rounding of h itself to float (was up to ~6e-2 at h = 1e-6 d)
    REQUIRE(worst_x <= 1.2e-7L);  // their rounding to float
}

// Issue: pdf(wi) in float at grazing directions (area, aa: up to 77% off): the cosine at the light
// came from a float dot product with the rounded normal.
TEST_CASE("area: float pdf(wi) at grazing directions is the exact density at that direction", "[inputs]") {
    const vec3<float> cf{0.3f, -0.2f, 0.1f};
    const vec3<double> n = normalize(vec3<double>{0.3, -0.5, 0.8}), e1 = normalize(cross(vec3<double>{1, 0, 0}, n)), e2 = cross(n, e1);
    const vec3<float> ex = vec_cast<float>(e1 * 1.3), ey = vec_cast<float>(e2 * 0.9);
    const rect<float> lf = make_rect<float>(cf, ex, ey).value;
    const rect<LD> ref = make_rect<LD>(vec_cast<LD>(cf), vec_cast<LD>(ex), vec_cast<LD>(ey)).value;
    std::mt19937_64 g(29);
    std::uniform_real_distribution<double> U(0, 1);
    LD worst = 0;
    int cases = 0;
    for (int i = 0; i < 4000; ++i) {
        // a point 2..4 sizes beside the light, 10^U(-5,-2) of that above its plane: grazing directions
        const double dist = 2 + 2 * U(g), phi = 6.283185307179586 * U(g);
        const vec3<double> centre = vec_cast<double>(cf) + e1 * 0.65 + e2 * 0.45;
        const vec3<float> pf = vec_cast<float>(centre + e1 * (dist * std::cos(phi)) + e2 * (dist * std::sin(phi)) + n * (dist * std::pow(10.0, -5 + 3 * U(g))));
        const local_frame<LD> fr = make_local_frame(ref, vec_cast<LD>(pf));
        if (!fr.valid) continue;
        // a direction towards a point well inside the light, rounded to float
        const vec3<LD> q = ref.s + ref.ux * (ref.lx * LD(0.2 + 0.6 * U(g))) + ref.uy * (ref.ly * LD(0.2 + 0.6 * U(g)));
        const vec3<float> wi = vec_cast<float>(normalize(q - vec_cast<LD>(pf)));
        const vec3<LD> w = vec_cast<LD>(wi);
        const LD cosl = -dot(w, fr.nf), tt = fr.h / cosl;
        const LD a = tt * dot(w, ref.ux) - fr.x0, b = tt * dot(w, ref.uy) - fr.y0;
        if (!(a > 0.1L * ref.lx && a < 0.9L * ref.lx && b > 0.1L * ref.ly && b < 0.9L * ref.ly)) continue;  // hit well inside
        const LD exact = tt * tt / (ref.lx * ref.ly * cosl);
        const LD got = static_cast<LD>(area_sampler<float>(lf, pf).pdf(wi));
        worst = std::max(worst, std::abs(got / exact - 1));
        ++cases;
    }
    std::cout << "[inputs] area float pdf(wi) at grazing directions: " << cases << " directions, worst relative error "
              << static_cast<double>(worst) << "\n";
    REQUIRE(cases > 2000);
    REQUIRE(worst <= 1e-4L);
}

// The precision categories of the stress bank (over-interior, vast) for every registered method
// but sr-nofix, float and double: the targets (docs/testing.md).
TEST_CASE("every method: exact against the user's inputs in the precision categories", "[inputs][properties]") {
    testing::stress_options opt;
    opt.configs = 200;
    opt.samples = 200;
    opt.bias_configs = 24;
    opt.bias_samples = 2048;
    long long tested = 0;
    methods::for_each([&](auto m) {
        using M = decltype(m);
        if (std::string(M::name) == "sr-nofix") return;
        const testing::adapter<M> ad;
        for (testing::category c : testing::precision_categories) {
            for (int fl = 0; fl < 2; ++fl) {
                const testing::stress_report r = fl ? testing::run_stress<float>(ad, c, opt) : testing::run_stress<double>(ad, c, opt);
                INFO(M::name << " " << r.precision << "\n" << testing::format_table(&r, 1));
                REQUIRE(r.hard_failures() == 0);
                REQUIRE(r.invalid_visible == 0);
                REQUIRE(r.bias_flags_solid_angle + r.bias_flags_cosine + r.bias_flags_irradiance == 0);
                const double share = fl ? 1e-4 : 0;  // float: at most 0.01% of the samples
                REQUIRE(static_cast<double>(r.pdf_off_1e2) <= share * static_cast<double>(r.valid_samples));
                REQUIRE(static_cast<double>(r.pdf_wi_off_1e2) <= share * static_cast<double>(r.pdf_wi_tested));
                tested += r.samples;
            }
        }
    });
    std::cout << "[inputs] precision categories: " << tested << " samples over every method but sr-nofix\n";
    REQUIRE(tested > 0);
}
