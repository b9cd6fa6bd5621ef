// tests/test_sr.cpp - spherical rectangles (sr.hpp) and their cosine warp (sr_cosine.hpp).
#include <catch2/catch.hpp>

#include <rectsample/analytic.hpp>
#include <rectsample/sr.hpp>
#include <rectsample/sr_cosine.hpp>
#include <rectsample/sr_textbook.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#if __has_include(<experimental/simd>)
#include <rectsample/simd.hpp>
#define RECTSAMPLE_TEST_SIMD 1
#endif

using namespace rectsample;
using LD = long double;

namespace {

struct setup {
    rect<double> light;
    vec3<double> p;
};

struct rng {
    std::mt19937_64 g;
    explicit rng(unsigned long long s) : g(s) {}
    double U(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
    vec3<double> dir() {
        const double z = U(-1, 1), ph = U(0, 6.283185307179586), r = std::sqrt(1 - z * z);
        return {r * std::cos(ph), r * std::sin(ph), z};
    }
    void frame(const vec3<double>& n, vec3<double>& e1, vec3<double>& e2) {
        const vec3<double> t = std::abs(n.x) < 0.9 ? vec3<double>{1, 0, 0} : vec3<double>{0, 1, 0};
        e1 = normalize(cross(t, n));
        e2 = cross(n, e1);
    }
    // stress-bank.md "typical"
    setup typical() {
        const vec3<double> n = dir();
        vec3<double> e1, e2;
        frame(n, e1, e2);
        const vec3<double> c{U(-5, 5), U(-5, 5), U(-5, 5)};
        setup s{make_rect_centered(c, e1, e2, U(0.1, 1), U(0.1, 1)).value, {}};
        s.p = c + dir() * U(0.3, 5);
        return s;
    }
    // stress-bank.md "glancing": p at height h (signed) over the plane at (alpha, beta) from the centre
    setup glancing(bool over, double h) {
        const vec3<double> n = dir();
        vec3<double> e1, e2;
        frame(n, e1, e2);
        const double a = U(0.5, 2), b = U(0.5, 2);
        const vec3<double> c{U(-1, 1), U(-1, 1), U(-1, 1)};
        double al, be;
        do {
            al = U(-1.5 * a, 1.5 * a);
            be = U(-1.5 * b, 1.5 * b);
        } while ((std::abs(al) < a / 2 && std::abs(be) < b / 2) != over);
        return {make_rect_centered(c, e1, e2, a / 2, b / 2).value, c + e1 * al + e2 * be + n * h};
    }
    setup tiny() {
        const vec3<double> n = dir();
        vec3<double> e1, e2;
        frame(n, e1, e2);
        const vec3<double> c{U(-1, 1), U(-1, 1), U(-1, 1)};
        return {make_rect_centered(c, e1, e2, 0.5e-4, 0.5e-4).value, c + dir() * 10.0};
    }
    vec2<double> u() { return {U(0, 1), U(0, 1)}; }
};

/// The same configuration with p mirrored to the emitting side if it was behind.
setup in_front(setup s) {
    const double h = dot(s.p - s.light.s, s.light.n);
    if (h < 0) s.p = s.p - s.light.n * (2 * h);
    return s;
}

/// Density actually sampled: 1 / |d wi/du1 x d wi/du2|, central differences in long double.
template <class S>
LD fd_density(const S& s, LD u1, LD u2) {
    const LD d = 1e-8L;
    auto at = [&](LD a, LD b) { return s.sample(vec2<LD>{a, b}).wi; };
    const vec3<LD> du = (at(u1 + d, u2) - at(u1 - d, u2)) / (2 * d);
    const vec3<LD> dv = (at(u1, u2 + d) - at(u1, u2 - d)) / (2 * d);
    return 1 / length(cross(du, dv));
}

template <class F>
LD rel_err(F got, LD want) {
    return std::abs(static_cast<LD>(got) / want - 1);
}

}  // namespace

TEST_CASE("sr: solid angle agrees with Van Oosterom-Strackee in long double", "[sr]") {
    rng r(1);
    int n = 0;
    for (int k = 0; k < 2000; ++k) {
        const setup s = r.typical();
        const LD want = solid_angle(rect_cast<LD>(s.light), vec_cast<LD>(s.p));
        if (!(want > 0)) continue;
        const sr_sampler<double> sd(s.light, s.p);
        REQUIRE(rel_err(sd.solid_angle(), want) <= 1e-12L);
        const rect<float> lf = rect_cast<float>(s.light);
        const vec3<float> pf = vec_cast<float>(s.p);
        const LD want_f = solid_angle(rect_cast<LD>(lf), vec_cast<LD>(pf));
        REQUIRE(rel_err(sr_sampler<float>(lf, pf).solid_angle(), want_f) <= 1e-5L);  // float extents x0, x1: eps |x| / lx
        ++n;
    }
    REQUIRE(n > 900);
}

TEST_CASE("sr: the pdf is 1 / Omega to float precision, with and without the angle", "[sr]") {
    // float lanes take 1 / Omega from detail::inv_twice_atan01 where Omega <= pi/2 (no atan), from
    // 1 / (2 atan2) elsewhere: both against the long-double solid angle, and the kernel itself
    LD worst_kernel = 0;
    int points = 0;
    for (int i = 1; i <= 200000; ++i) {
        const float t = static_cast<float>(i) / 200000.0f;
        for (const float tt : {t, t * 1e-20f}) {
            const LD want = 1.0L / (2.0L * std::atan(static_cast<LD>(tt)));
            worst_kernel = std::max(worst_kernel, rel_err(detail::inv_twice_atan01(tt, 1.0f / tt), want));
            ++points;
        }
    }
    INFO(points << " points, max relative error " << static_cast<double>(worst_kernel));
    REQUIRE(worst_kernel <= 5e-7L);
    rng r(31);
    int small = 0, large = 0;
    for (int k = 0; k < 4000; ++k) {
        const setup s = (k % 2 == 0) ? r.typical() : r.tiny();
        const rect<float> lf = rect_cast<float>(s.light);
        const vec3<float> pf = vec_cast<float>(s.p);
        const sr_sampler<float> sf(lf, pf);
        if (!sf.valid() || sf.taylor_regime() || sf.identity_regime()) continue;
        const LD want = solid_angle(rect_cast<LD>(lf), vec_cast<LD>(pf));
        const light_sample<float> x = sf.sample({0.5f, 0.5f});
        REQUIRE(x.valid);
        INFO("configuration " << k << ": Omega " << static_cast<double>(want));
        REQUIRE(rel_err(x.pdf * want, 1.0L) <= 1e-5L);  // float extents, as for solid_angle()
        REQUIRE(std::abs(sr_sampler<float>::pdf(lf, pf, x.wi) - x.pdf) <= 1e-5f * x.pdf);  // (FMA contraction)
        (want <= 1.5707963267948966L ? small : large)++;
    }
    INFO(small << " configurations with Omega <= pi/2, " << large << " above");
    REQUIRE(small > 500);  // (measured: 922 and 77; tiny lights are mostly in the sec. 3.4 regime)
    REQUIRE(large > 30);
}

TEST_CASE("sr: pdf is the exact density of the map, in every regime (finite differences, long double)", "[sr]") {
    rng r(2);
    // thresholds that put some configurations in each regime: SR, sec. 3.3 identity, sec. 3.4 area
    sr_params p_sr = sr_params::defaults<double>();
    sr_params p_id = p_sr;
    p_id.small_angle = 1e9;  // every configuration below: first component is the identity
    sr_params p_ta = p_sr;
    p_ta.taylor = 1e9;  // every configuration: area sampling
    int n = 0;
    for (const sr_params& prm : {p_sr, p_id, p_ta}) {
        for (int k = 0; k < 200; ++k) {
            const setup s = (k % 3 == 0) ? r.typical() : r.glancing(k % 3 == 1, (k % 2 ? 1 : 1) * std::pow(10.0, r.U(-3, -1)));
            const sr_sampler<LD> ld(rect_cast<LD>(s.light), vec_cast<LD>(s.p), prm);
            if (!ld.valid()) continue;
            for (int j = 0; j < 8; ++j) {
                const vec2<double> u{r.U(0.01, 0.99), r.U(0.01, 0.99)};
                const light_sample<LD> x = ld.sample(vec2<LD>{u.x, u.y});
                REQUIRE(x.valid);
                REQUIRE(rel_err(x.pdf, fd_density(ld, u.x, u.y)) <= 1e-4L);
                REQUIRE(rel_err(ld.pdf(x.wi), x.pdf) <= 1e-9L);
                ++n;
            }
        }
    }
    REQUIRE(n > 2000);
}

TEST_CASE("sr: float and double follow the long-double map with the same thresholds", "[sr]") {
    rng r(3);
    long n = 0, far_f = 0;
    for (int k = 0; k < 1500; ++k) {
        const setup s = (k % 4 == 0) ? r.typical() : (k % 4 == 1) ? r.glancing(false, std::pow(10.0, r.U(-6, -2)))
                                                   : (k % 4 == 2) ? r.glancing(true, std::pow(10.0, r.U(-6, -2)))
                                                                  : r.tiny();
        const rect<float> lf = rect_cast<float>(s.light);
        const vec3<float> pf = vec_cast<float>(s.p);
        const sr_sampler<float> sf(lf, pf);
        const sr_sampler<LD> ref_f(rect_cast<LD>(lf), vec_cast<LD>(pf), sr_params::defaults<float>());
        const sr_sampler<double> sd(s.light, s.p);
        const sr_sampler<LD> ref_d(rect_cast<LD>(s.light), vec_cast<LD>(s.p), sr_params::defaults<double>());
        REQUIRE(bool(sf.valid()) == bool(ref_f.valid()));
        if (!sf.valid()) continue;
        for (int j = 0; j < 10; ++j) {
            const vec2<double> u = r.u();
            const vec2<float> uf{static_cast<float>(u.x), std::min(static_cast<float>(u.y), one_minus_epsilon<float>())};
            const light_sample<float> a = sf.sample(uf);
            const light_sample<LD> ra = ref_f.sample(vec2<LD>{uf.x, uf.y});
            REQUIRE(a.valid);
            REQUIRE(std::isfinite(a.pdf));
            REQUIRE(a.pdf > 0);
            REQUIRE(rel_err(a.pdf, ra.pdf) <= 1e-3L);
            const LD e = std::max(std::abs(a.uv.x - ra.uv.x), std::abs(a.uv.y - ra.uv.y));
            REQUIRE(e <= 1e-2L);
            far_f += e > 1e-3L;
            const light_sample<double> b = sd.sample(u);
            const light_sample<LD> rb = ref_d.sample(vec2<LD>{u.x, u.y});
            REQUIRE(rel_err(b.pdf, rb.pdf) <= 1e-9L);
            REQUIRE(std::max(std::abs(b.uv.x - rb.uv.x), std::abs(b.uv.y - rb.uv.y)) <= 1e-9L);
            ++n;
        }
    }
    REQUIRE(n > 10000);
    REQUIRE(far_f <= n / 10000);  // <= 0.01% of float points more than 1e-3 from the exact map
}

TEST_CASE("sr: invert is the inverse of sample; pdf(sample) == pdf(direction)", "[sr]") {
    rng r(4);
    int n = 0;
    for (int k = 0; k < 1000; ++k) {
        const setup s = (k % 2) ? r.typical() : r.glancing(k % 4 == 0, std::pow(10.0, r.U(-4, -2)));
        const sr_sampler<double> sd(s.light, s.p);
        const sr_sampler<float> sf(rect_cast<float>(s.light), vec_cast<float>(s.p));
        for (int j = 0; j < 8 && sd.valid(); ++j) {
            const vec2<double> u = r.u();
            const light_sample<double> x = sd.sample(u);
            const light_inverse<double> iv = sd.invert(x.wi);
            REQUIRE(iv.valid);
            REQUIRE(std::abs(iv.u.x - u.x) <= 1e-7);
            REQUIRE(std::abs(iv.u.y - u.y) <= 1e-7);
            REQUIRE(rel_err(sd.pdf(x.wi), x.pdf) <= 1e-9L);
            ++n;
        }
        if (k % 2 && sf.valid()) {  // float directions on typical configurations
            const vec2<float> u{static_cast<float>(r.U(0, 1)), static_cast<float>(r.U(0, 1))};
            const light_sample<float> x = sf.sample(u);
            const light_inverse<float> iv = sf.invert(x.wi);
            REQUIRE(iv.valid);
            REQUIRE(std::abs(iv.u.x - u.x) <= 1e-3f);
            REQUIRE(std::abs(iv.u.y - u.y) <= 1e-3f);
            REQUIRE(rel_err(sf.pdf(x.wi), static_cast<LD>(x.pdf)) <= 1e-4L);
        }
    }
    REQUIRE(n > 3000);
}

TEST_CASE("sr, sr-cos: invert(wi, uv) returns a float sample's u where its direction alone cannot", "[sr]") {
    // a float direction fixes the point on a 1e-4 light at distance 10 only to ~6e-3 of its side,
    // and under a grazing point a float uv cannot fix it near the foot: each coordinate is taken
    // from whichever resolves it (rect_view::at_uv)
    rng r(21);
    int n = 0, tiny_by_wi_off = 0;
    for (int k = 0; k < 600; ++k) {
        const setup s = in_front(k % 3 == 0 ? r.tiny() : k % 3 == 1 ? r.glancing(k % 2 == 0, std::pow(10.0, r.U(-5, -2))) : r.typical());
        const rect<float> lf = rect_cast<float>(s.light);
        const vec3<float> pf = vec_cast<float>(s.p);
        const sr_sampler<float> sf(lf, pf);
        const sr_cos_sampler<float> cf(lf, pf, vec_cast<float>(normalize(s.light.s - s.p)));
        for (int j = 0; j < 16 && sf.valid(); ++j) {
            const vec2<float> u{static_cast<float>(r.U(0, 1)), static_cast<float>(r.U(0, 1))};
            const light_sample<float> x = sf.sample(u);
            REQUIRE(x.valid);
            const light_inverse<float> iv = sf.invert(x.wi, x.uv);
            REQUIRE(iv.valid);
            REQUIRE(std::abs(iv.u.x - u.x) <= 1e-3f);
            REQUIRE(std::abs(iv.u.y - u.y) <= 1e-3f);
            if (k % 3 == 0) {
                const light_inverse<float> iw = sf.invert(x.wi);
                tiny_by_wi_off += !(std::abs(iw.u.x - u.x) <= 1e-3f && std::abs(iw.u.y - u.y) <= 1e-3f);
            }
            const light_sample<float> y = cf.sample(u);
            if (y.valid) {
                const light_inverse<float> ic = cf.invert(y.wi, y.uv);
                REQUIRE(ic.valid);
                REQUIRE(std::abs(ic.u.x - u.x) <= 1e-3f);
                REQUIRE(std::abs(ic.u.y - u.y) <= 1e-3f);
            }
            ++n;
        }
    }
    REQUIRE(n > 6000);
    REQUIRE(tiny_by_wi_off > 100);  // what the direction alone could not do (most of the tiny-light samples)
}

TEST_CASE("sr: float invert(wi) of a huge light whose y range straddles the foot", "[sr]") {
    // rectsample-stress, huge, float (2026-12-17): a 1e4 light seen from height 1 near one edge,
    // y0 = -6410, y1 = 3590. The inverse's strip solid angles cancel there (y0 y1 < 0) and took
    // the float corner distances (1 ulp ~ 5e-4): u off by up to 5e-3. Now recomputed in double.
    const rect_result<float> lr = make_rect<float>({0, 0, 0}, {10000, 0, 0}, {0, 10000, 0});
    REQUIRE(lr);
    rect<float> L = lr.value;
    vec3<float> p{9990.5f, 6410.f, 1.f};
    if (dot(p - L.s, L.n) < 0) p.z = -p.z;
    const sr_sampler<float> s(L, p);
    REQUIRE(s.valid());
    rng r(22);
    int n = 0;
    for (int j = 0; j < 4000; ++j) {
        const vec2<float> u{static_cast<float>(r.U(0, 1)), static_cast<float>(r.U(0, 1))};
        const light_sample<float> x = s.sample(u);
        REQUIRE(x.valid);
        for (const light_inverse<float>& iv : {s.invert(x.wi), s.invert(x.wi, x.uv)}) {
            REQUIRE(iv.valid);
            REQUIRE(std::abs(iv.u.x - u.x) <= 1e-3f);
            REQUIRE(std::abs(iv.u.y - u.y) <= 1e-3f);
        }
        ++n;
    }
    REQUIRE(n == 4000);
}

TEST_CASE("sr: invert(wi, uv) of uv off the light or NaN is invalid, u = 0", "[sr]") {
    const rect_result<double> lr = make_rect<double>({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    REQUIRE(lr);
    vec3<double> p{0.3, 0.4, 1.0};
    if (dot(p - lr.value.s, lr.value.n) < 0) p.z = -p.z;
    const sr_sampler<double> s(lr.value, p);
    const light_sample<double> x = s.sample({0.25, 0.75});
    REQUIRE(x.valid);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const vec2<double>& uv : {vec2<double>{1.5, 0.5}, vec2<double>{0.5, -0.1}, vec2<double>{nan, 0.5},
                                   vec2<double>{0.5, std::numeric_limits<double>::infinity()}}) {
        const light_inverse<double> iv = s.invert(x.wi, uv);
        REQUIRE_FALSE(iv.valid);
        REQUIRE(iv.u.x == 0);
        REQUIRE(iv.u.y == 0);
    }
    // within rounding of the edge (a / lx rounded up) it is on the light
    const light_inverse<double> edge = s.invert(x.wi, {1 + 4 * std::numeric_limits<double>::epsilon(), 0.5});
    REQUIRE(edge.valid);
    REQUIRE(edge.u.x > 0.99);
}

TEST_CASE("sr: u on the edges of [0,1)^2 gives points on the light and directions that hit it", "[sr]") {
    rng r(5);
    const float top = one_minus_epsilon<float>();
    for (int k = 0; k < 500; ++k) {
        const setup s = (k % 3 == 0) ? r.typical() : r.glancing(k % 3 == 1, std::pow(10.0, r.U(-6, -2)));
        const rect<float> lf = rect_cast<float>(s.light);
        const sr_sampler<float> sf(lf, vec_cast<float>(s.p));
        if (!sf.valid()) continue;
        for (float a : {0.0f, 0.5f, top})
            for (float b : {0.0f, 0.5f, top}) {
                const light_sample<float> x = sf.sample({a, b});
                REQUIRE(x.valid);
                REQUIRE(x.uv.x >= 0.0f);
                REQUIRE(x.uv.x <= 1.0f);
                REQUIRE(x.uv.y >= 0.0f);
                REQUIRE(x.uv.y <= 1.0f);
                REQUIRE(sf.pdf(x.wi) > 0.0f);
            }
    }
}

TEST_CASE("sr: estimates of the integral of cos theta' agree with the analytic value", "[sr]") {
    rng r(6);
    for (int k = 0; k < 6; ++k) {
        const setup s = (k < 3) ? r.typical() : r.glancing(false, 1e-3);
        const LD exact = cosine_weighted_solid_angle(rect_cast<LD>(s.light), vec_cast<LD>(s.p));
        const sr_sampler<double> sd(s.light, s.p);
        if (!sd.valid()) continue;
        const detail::rect_view<double>& v = sd.view();
        LD sum = 0, sum2 = 0;
        const int n = 20000;
        for (int i = 0; i < n; ++i) {
            const light_sample<double> x = sd.sample(r.u());
            const LD f = x.valid ? -dot(vec_cast<LD>(x.wi), vec_cast<LD>(v.f.nf)) / x.pdf : 0;
            sum += f;
            sum2 += f * f;
        }
        const LD mean = sum / n, se = std::sqrt(std::max<LD>(sum2 / n - mean * mean, 0) / n);
        REQUIRE(std::abs(mean - exact) <= 5 * se + 1e-9L * exact);
    }
}

TEST_CASE("sr: bad input gives valid false, pdf 0 and no NaN", "[sr]") {
    const rect<float> light = make_rect(vec3<float>{0, 0, 0}, vec3<float>{1, 0, 0}, vec3<float>{0, 1, 0}).value;
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const rect<float> zero{};
    struct bad_case {
        rect<float> l;
        vec3<float> p;
    };
    const std::vector<bad_case> cases{{light, {0.5f, 0.5f, -1}}, {light, {0.5f, 0.5f, 0}}, {light, {nan, 0, 1}},
                                      {light, {0, inf, 1}},       {zero, {0, 0, 1}},        {light, {2, 2, -1e-30f}}};
    const auto check_invalid = [](const auto& s) {
        REQUIRE_FALSE(s.valid());
        REQUIRE(s.solid_angle() == 0.0f);
        const light_sample<float> x = s.sample({0.3f, 0.7f});
        REQUIRE_FALSE(x.valid);
        REQUIRE(x.pdf == 0.0f);
        REQUIRE(std::isfinite(x.point.x + x.point.y + x.point.z + x.wi.x + x.wi.y + x.wi.z + x.distance));
        REQUIRE(s.pdf(vec3<float>{0, 0, -1}) == 0.0f);
        REQUIRE_FALSE(s.invert(vec3<float>{0, 0, -1}).valid);
    };
    for (const bad_case& c : cases) {
        check_invalid(sr_sampler<float>(c.l, c.p));
        check_invalid(sr_textbook_sampler<float>(c.l, c.p));
        const sr_cos_sampler<float> sc(c.l, c.p, vec3<float>{0, 0, 1});
        REQUIRE_FALSE(sc.valid());
        REQUIRE(sc.sample({0.3f, 0.7f}).pdf == 0.0f);
    }
    // a valid setup: directions that miss, NaN directions
    const sr_sampler<float> s(light, {0.5f, 0.5f, 1});
    REQUIRE(s.valid());
    REQUIRE(s.pdf(vec3<float>{0, 0, 1}) == 0.0f);
    REQUIRE(s.pdf(vec3<float>{nan, 0, -1}) == 0.0f);
    REQUIRE(s.pdf(normalize(vec3<float>{5, 0, -1})) == 0.0f);
    REQUIRE_FALSE(s.invert(vec3<float>{nan, nan, nan}).valid);
    const light_sample<float> x = s.sample({nan, 0.5f});  // NaN u: clamped, still finite
    REQUIRE(std::isfinite(x.pdf));
    // a receiver normal of zero or NaN
    REQUIRE_FALSE(sr_cos_sampler<float>(light, {0.5f, 0.5f, 1}, vec3<float>{0, 0, 0}).valid());
    REQUIRE_FALSE(sr_cos_sampler<float>(light, {0.5f, 0.5f, 1}, vec3<float>{nan, 0, 1}).valid());
}

TEST_CASE("sr-nofix: the textbook map agrees with sr on typical configurations", "[sr]") {
    rng r(7);
    for (int k = 0; k < 200; ++k) {
        const setup s = r.typical();
        const sr_sampler<double> a(s.light, s.p);
        const sr_textbook_sampler<double> b(s.light, s.p);
        REQUIRE(bool(a.valid()) == bool(b.valid()));
        if (!a.valid()) continue;
        REQUIRE(rel_err(b.solid_angle(), a.solid_angle()) <= 1e-9L);
        const vec2<double> u = r.u();
        const light_sample<double> x = a.sample(u), y = b.sample(u);
        REQUIRE(std::abs(x.uv.x - y.uv.x) <= 1e-6);
        REQUIRE(std::abs(x.uv.y - y.uv.y) <= 1e-6);
        const light_inverse<double> iv = b.invert(y.wi);
        REQUIRE(std::abs(iv.u.x - u.x) <= 1e-6);
        REQUIRE(std::abs(iv.u.y - u.y) <= 1e-6);
    }
}

TEST_CASE("sr-cos: exact pdf, inverse, and the irradiance estimate", "[sr]") {
    rng r(8);
    int n = 0;
    for (int k = 0; k < 300; ++k) {
        const setup s = (k % 2) ? r.typical() : r.glancing(k % 4 == 0, std::pow(10.0, r.U(-3, -1)));
        const vec3<double> nr = r.dir();  // the receiver's horizon often cuts the light
        const sr_cos_sampler<LD> ld(rect_cast<LD>(s.light), vec_cast<LD>(s.p), vec_cast<LD>(nr), sr_params::defaults<double>());
        const sr_cos_sampler<double> sd(s.light, s.p, nr);
        REQUIRE(bool(ld.valid()) == bool(sd.valid()));
        if (!sd.valid()) continue;
        for (int i = 0; i < 4; ++i) REQUIRE(sd.weight(i) > 0.0);
        for (int j = 0; j < 6; ++j) {
            const vec2<double> u{r.U(0.01, 0.99), r.U(0.01, 0.99)};
            const light_sample<LD> x = ld.sample(vec2<LD>{u.x, u.y});
            REQUIRE(rel_err(x.pdf, fd_density(ld, u.x, u.y)) <= 1e-4L);
            const light_sample<double> y = sd.sample(u);
            REQUIRE(y.pdf > 0);
            REQUIRE(rel_err(sd.pdf(y.wi), static_cast<LD>(y.pdf)) <= 1e-8L);
            const light_inverse<double> iv = sd.invert(y.wi);
            REQUIRE(iv.valid);
            REQUIRE(std::abs(iv.u.x - u.x) <= 1e-7);
            REQUIRE(std::abs(iv.u.y - u.y) <= 1e-7);
            ++n;
        }
    }
    REQUIRE(n > 1000);
    // unoccluded irradiance (clamped receiver cosine) against Lambert's formula
    for (int k = 0; k < 6; ++k) {
        const setup s = r.typical();
        const vec3<double> nr = r.dir();
        const LD exact = projected_solid_angle(rect_cast<LD>(s.light), vec_cast<LD>(s.p), vec_cast<LD>(nr));
        const sr_cos_sampler<double> sd(s.light, s.p, nr);
        if (!sd.valid() || !(exact > 1e-6L)) continue;
        LD sum = 0, sum2 = 0;
        const int m = 20000;
        for (int i = 0; i < m; ++i) {
            const light_sample<double> x = sd.sample(r.u());
            const LD f = x.valid ? std::max<LD>(0, dot(vec_cast<LD>(x.wi), vec_cast<LD>(nr))) / x.pdf : 0;
            sum += f;
            sum2 += f * f;
        }
        const LD mean = sum / m, se = std::sqrt(std::max<LD>(sum2 / m - mean * mean, 0) / m);
        REQUIRE(std::abs(mean - exact) <= 5 * se + 1e-9L * exact);
    }
}

#ifdef RECTSAMPLE_TEST_SIMD
TEST_CASE("sr: native_simd<float> lanes equal the scalar sampler, lanes in different regimes", "[sr][simd]") {
    using P = std::experimental::native_simd<float>;
    constexpr std::size_t W = P::size();
    rng r(9);
    for (int round = 0; round < 40; ++round) {
        // per lane: typical (SR), tiny (sec. 3.4 area), glancing-outside at 1e-12 (sec. 3.3 identity),
        // glancing-over, behind (invalid)
        std::vector<setup> s(W);
        for (std::size_t i = 0; i < W; ++i) {
            switch ((i + static_cast<std::size_t>(round)) % 5) {
                case 0: s[i] = in_front(r.typical()); break;
                case 1: s[i] = in_front(r.tiny()); break;
                case 2:  // axis-aligned, so that the height 1e-12 survives the cast to float
                    s[i] = {make_rect(vec3<double>{0, 0, 0}, vec3<double>{1, 0, 0}, vec3<double>{0, 1, 0}).value,
                            vec3<double>{-r.U(0.1, 1), r.U(0, 1), 1e-12}};
                    break;
                case 3: s[i] = r.glancing(true, 1e-2); break;
                default: s[i] = r.glancing(false, -1e-3); break;
            }
        }
        rect<P> lp;
        vec3<P> pp;
        vec2<P> up;
        std::vector<vec2<float>> us(W);
        auto set = [](P& v, std::size_t i, float x) { v[i] = x; };
        for (std::size_t i = 0; i < W; ++i) {
            const rect<float> lf = rect_cast<float>(s[i].light);
            const vec3<float> pf = vec_cast<float>(s[i].p);
            set(lp.s.x, i, lf.s.x), set(lp.s.y, i, lf.s.y), set(lp.s.z, i, lf.s.z);
            set(lp.ux.x, i, lf.ux.x), set(lp.ux.y, i, lf.ux.y), set(lp.ux.z, i, lf.ux.z);
            set(lp.uy.x, i, lf.uy.x), set(lp.uy.y, i, lf.uy.y), set(lp.uy.z, i, lf.uy.z);
            set(lp.n.x, i, lf.n.x), set(lp.n.y, i, lf.n.y), set(lp.n.z, i, lf.n.z);
            set(lp.lx, i, lf.lx), set(lp.ly, i, lf.ly);
            // the frame's residuals (docs/api.md, "The light")
            set(lp.ux_lo.x, i, lf.ux_lo.x), set(lp.ux_lo.y, i, lf.ux_lo.y), set(lp.ux_lo.z, i, lf.ux_lo.z);
            set(lp.uy_lo.x, i, lf.uy_lo.x), set(lp.uy_lo.y, i, lf.uy_lo.y), set(lp.uy_lo.z, i, lf.uy_lo.z);
            set(lp.n_lo.x, i, lf.n_lo.x), set(lp.n_lo.y, i, lf.n_lo.y), set(lp.n_lo.z, i, lf.n_lo.z);
            set(lp.lx_lo, i, lf.lx_lo), set(lp.ly_lo, i, lf.ly_lo);
            set(pp.x, i, pf.x), set(pp.y, i, pf.y), set(pp.z, i, pf.z);
            us[i] = {static_cast<float>(r.U(0, 1)), static_cast<float>(r.U(0, 1))};
            set(up.x, i, us[i].x), set(up.y, i, us[i].y);
        }
        const sr_sampler<P> sp(lp, pp);
        const light_sample<P> xp = sp.sample(up);
        // pdf and inverse of the same directions (the scalar sampler's): glancing hits amplify
        // last-bit differences (FMA contraction differs between the two paths)
        vec3<P> wp;
        vec2<P> uvp;
        for (std::size_t i = 0; i < W; ++i) {
            const light_sample<float> xf = sr_sampler<float>(rect_cast<float>(s[i].light), vec_cast<float>(s[i].p)).sample(us[i]);
            set(wp.x, i, xf.wi.x), set(wp.y, i, xf.wi.y), set(wp.z, i, xf.wi.z);
            set(uvp.x, i, xf.uv.x), set(uvp.y, i, xf.uv.y);
        }
        const P pdfp = sp.pdf(wp);
        const light_inverse<P> ivp = sp.invert(wp);
        const light_inverse<P> iup = sp.invert(wp, uvp);
        const vec3<P> nr{P(0.3f), P(-0.2f), P(0.9f)};
        const sr_cos_sampler<P> cp(lp, pp, nr);
        const light_sample<P> cxp = cp.sample(up);
        bool saw_t = false, saw_i = false, saw_sr = false;
        for (std::size_t i = 0; i < W; ++i) {
            const sr_sampler<float> sf(rect_cast<float>(s[i].light), vec_cast<float>(s[i].p));
            const light_sample<float> xf = sf.sample(us[i]);
            REQUIRE(bool(sp.valid()[i]) == bool(sf.valid()));
            REQUIRE(bool(sp.taylor_regime()[i]) == bool(sf.taylor_regime()));
            REQUIRE(bool(sp.identity_regime()[i]) == bool(sf.identity_regime()));
            saw_t |= bool(sf.taylor_regime());
            saw_i |= bool(sf.identity_regime());
            saw_sr |= sf.valid() && !sf.taylor_regime() && !sf.identity_regime();
            REQUIRE(bool(xp.valid[i]) == bool(xf.valid));
            REQUIRE(std::abs(xp.pdf[i] - xf.pdf) <= 1e-5f * xf.pdf);
            REQUIRE(std::abs(xp.uv.x[i] - xf.uv.x) <= 1e-5f);
            REQUIRE(std::abs(xp.uv.y[i] - xf.uv.y) <= 1e-5f);
            REQUIRE(std::abs(xp.wi.x[i] - xf.wi.x) <= 1e-5f);
            REQUIRE(std::abs(xp.wi.z[i] - xf.wi.z) <= 1e-5f);
            const float pdff = sf.pdf(xf.wi);
            REQUIRE(std::abs(pdfp[i] - pdff) <= 1e-5f * pdff);
            const light_inverse<float> ivf = sf.invert(xf.wi);
            // from the direction and the rectangle parameters: every lane, every kind
            const light_inverse<float> iuf = sf.invert(xf.wi, xf.uv);
            REQUIRE(bool(iup.valid[i]) == bool(iuf.valid));
            REQUIRE(std::abs(iup.u.x[i] - iuf.u.x) <= 1e-3f);
            REQUIRE(std::abs(iup.u.y[i] - iuf.u.y) <= 1e-3f);
            if (xf.valid) {
                REQUIRE(std::abs(iuf.u.x - us[i].x) <= 1e-3f);
                REQUIRE(std::abs(iuf.u.y - us[i].y) <= 1e-3f);
            }
            // A float direction does not pin down where it meets the light to 1e-3 of its size when
            // the light is 1e-4 wide at distance 10 or lies 1e-12 below p (last-bit differences, e.g.
            // FMA contraction, move the hit by more): no inverse comparison for those lanes.
            const std::size_t kind = (i + static_cast<std::size_t>(round)) % 5;
            if (kind != 1 && kind != 2) {
                INFO("lane " << i << " kind " << kind);
                REQUIRE(bool(ivp.valid[i]) == bool(ivf.valid));
                REQUIRE(std::abs(ivp.u.x[i] - ivf.u.x) <= 1e-3f);
                REQUIRE(std::abs(ivp.u.y[i] - ivf.u.y) <= 1e-3f);
            }
            const sr_cos_sampler<float> cf(rect_cast<float>(s[i].light), vec_cast<float>(s[i].p), vec3<float>{0.3f, -0.2f, 0.9f});
            const light_sample<float> cxf = cf.sample(us[i]);
            REQUIRE(std::abs(cxp.pdf[i] - cxf.pdf) <= 1e-5f * cxf.pdf);
        }
        if (W >= 5) {
            REQUIRE(saw_t);
            REQUIRE(saw_i);
            REQUIRE(saw_sr);
        }
    }
}
#endif

TEST_CASE("sr: the batch entry point returns what sample(u) returns", "[sr]") {
    rng r(10);
    for (int k = 0; k < 300; ++k) {
        const setup s = (k % 3 == 0) ? r.typical() : (k % 3 == 1) ? r.tiny() : r.glancing(k % 2 == 0, std::pow(10.0, r.U(-6, -2)));
        const sr_sampler<float> sf(rect_cast<float>(s.light), vec_cast<float>(s.p));
        std::vector<vec2<float>> u(19);
        for (auto& x : u) x = {static_cast<float>(r.U(0, 1)), static_cast<float>(r.U(0, 1))};
        u[0] = {0.0f, one_minus_epsilon<float>()};
        std::vector<light_sample<float>> out(u.size());
        sf.sample(u.data(), out.data(), u.size());
        for (std::size_t i = 0; i < u.size(); ++i) {
            const light_sample<float> one = sf.sample(u[i]);
            REQUIRE(bool(out[i].valid) == bool(one.valid));
            // equal up to FMA contraction of the scalar path (x86-64-v3)
            REQUIRE(std::abs(out[i].pdf - one.pdf) <= 1e-5f * one.pdf);
            REQUIRE(std::abs(out[i].uv.x - one.uv.x) <= 1e-5f);
            REQUIRE(std::abs(out[i].uv.y - one.uv.y) <= 1e-5f);
            REQUIRE(std::abs(out[i].wi.x - one.wi.x) <= 1e-6f);
            REQUIRE(std::abs(out[i].point.y - one.point.y) <= 1e-6f * (1 + std::abs(one.point.y)));
        }
    }
}

TEST_CASE("sr-cos: the batch entry point returns what sample(u) returns", "[sr]") {
    rng r(11);
    for (int k = 0; k < 100; ++k) {
        const setup s = (k % 2) ? r.typical() : r.glancing(true, 1e-3);
        const sr_cos_sampler<float> sc(rect_cast<float>(s.light), vec_cast<float>(s.p), vec_cast<float>(r.dir()));
        std::vector<vec2<float>> u(70);
        for (auto& x : u) x = {static_cast<float>(r.U(0, 1)), static_cast<float>(r.U(0, 1))};
        std::vector<light_sample<float>> out(u.size());
        sc.sample(u.data(), out.data(), u.size());
        for (std::size_t i = 0; i < u.size(); ++i) {
            const light_sample<float> one = sc.sample(u[i]);
            REQUIRE(bool(out[i].valid) == bool(one.valid));
            REQUIRE(std::abs(out[i].pdf - one.pdf) <= 1e-5f * one.pdf);
            REQUIRE(std::abs(out[i].uv.x - one.uv.x) <= 1e-5f);
        }
    }
}

TEST_CASE("sr: the sampler-free pdf by direction equals the sampler's pdf", "[sr]") {
    // sr_sampler<T>::pdf(light, p, wi) runs only the part of the setup pdf() needs: the same code,
    // so the same value, up to a compiler contracting a * b + c differently in the two inlining
    // contexts (this test is built with -march=x86-64-v3, FMA, where the CPU has it). Seen here:
    // 52 float ulps (3e-6) for p just above a large light, where the VOS denominators of Omega
    // are sums of terms of both signs; without FMA the two are identical.
    rng r(12);
    int compared = 0, nonzero = 0;
    for (int k = 0; k < 400; ++k) {
        const setup s = (k % 4 == 0) ? r.typical() : (k % 4 == 1) ? r.tiny()
                      : (k % 4 == 2) ? r.glancing(true, std::pow(10.0, r.U(-6, -2))) : r.glancing(false, 1e-3);
        const rect<float> lf = rect_cast<float>(s.light);
        const vec3<float> pf = vec_cast<float>(s.p);
        const sr_sampler<float> sf(lf, pf);
        const sr_sampler<double> sd(s.light, s.p);
        for (int j = 0; j < 8; ++j) {
            const vec2<float> u{static_cast<float>(r.U(0, 1)), static_cast<float>(r.U(0, 1))};
            // towards the light (sampled) and a random direction (mostly off the light)
            const vec3<float> wf[2] = {sf.sample(u).wi, vec_cast<float>(r.dir())};
            for (const vec3<float>& w : wf) {
                const float a = sr_sampler<float>::pdf(lf, pf, w), b = sf.pdf(w);
                INFO("configuration " << k << ": " << a << " vs " << b);
                REQUIRE(std::abs(a - b) <= 1e-5f * b);  // (0 == 0 off the light)
                const vec3<double> wd = vec_cast<double>(w);
                const double ad = sr_sampler<double>::pdf(s.light, s.p, wd), bd = sd.pdf(wd);
                REQUIRE(std::abs(ad - bd) <= 1e-13 * bd);
                ++compared;
                nonzero += b > 0;
            }
        }
    }
    INFO("compared " << compared << " directions, " << nonzero << " on the light");
    REQUIRE(nonzero > compared / 3);
}

TEST_CASE("sr: pdf by direction of a direction grazing a far light is 0, never negative (fuzzer find)", "[sr]") {
    // libFuzzer (fuzz/fuzz_samplers.cpp, 2026-12-16): a light 1e12 away seen edge-on and a
    // non-unit direction whose cos theta' is ~1e-42; the ray/plane distance h / cos overflows.
    // The float inside test once accepted it and the sec. 3.4 density from the wide hit, which
    // saw the back side, came out negative.
    const rect_result<float> r = make_rect<float>({-0.0001220767298946157f, 733097295872.0f, 909135052800.0f},
                                                  {1.2012463072863522e-11f, -3.2891969855251835e-13f, -0.0001220703125f},
                                                  {1.401298464324817e-45f, -0.0003542378544807434f, 7.672214189563198e-39f});
    if (!r) {
        SUCCEED("degenerate in this build's make_rect: nothing to sample");
        return;
    }
    const vec3<float> p{-2.526182322576015e-32f, 1.401298464324817e-45f, 824734384128.0f};
    const vec3<float> w{1.7055932284498797e-38f, -0.00016212464834097773f, 2.382207389352189e-43f};
    const sr_sampler<float> s(r.value, p);
    const float q = s.pdf(w), qs = sr_sampler<float>::pdf(r.value, p, w);
    REQUIRE(std::isfinite(q));
    REQUIRE(q >= 0);
    REQUIRE(std::isfinite(qs));
    REQUIRE(qs >= 0);
}

TEST_CASE("sr-nofix: a valid sample always has a unit direction and a finite distance (fuzzer find)", "[sr]") {
    // A 6e32 light (found by fuzz/fuzz_samplers.cpp): the textbook map's products overflow to wi = 0
    // and distance = inf; detail::sanitize makes such a sample invalid, in every sampler.
    const auto r = make_rect<float>({3.43617659e+10f, 1.47573944e+20f, 8192.01562f},
                                    {4.3751669e-11f, -6.23577594e+32f, 1.0647663e+18f}, {-2.21452618e+32f, 0, 0});
    REQUIRE(r.ok());
    const vec3<float> p{0, 0, 0};
    const auto check = [](const auto& s) {
        for (float u : {0.0f, 0.3f, 0.7f}) {
            const light_sample<float> ls = s.sample({u, 0.0f});
            if (!ls.valid) continue;
            REQUIRE(std::isfinite(ls.distance));
            REQUIRE(std::abs(length(ls.wi) - 1.0f) < 1e-5f);
        }
    };
    check(sr_sampler<float>(r.value, p));
    check(sr_textbook_sampler<float>(r.value, p));
}

TEST_CASE("sr: the direction and distance are those of the returned point at the limits of float (fuzzer finds)", "[sr]") {
    // Found by fuzz/fuzz_samplers.cpp. (1) A point 1.7e-8 above the corner of a 2 x 3e-6 light, u.x a
    // denormal: the map's 1 / distance lost its precision (|wi| = 1.0009); it is now taken from
    // the point whenever the two disagree. (2) A light 1e8 times longer than wide seen from 1e-24
    // of its length above its plane: the setup's squares underflow (pdf 1e14 too small, |wi| =
    // 1.006): no sample now.
    const auto a = make_rect<float>({9.18340949e-41f, 9.18354962e-41f, 8.54792063e-44f}, {2.33386259e-41f, 1.40129846e-43f, 2.03118896f},
                                    {-3.07022128e-06f, -1.6794985e-08f, -7.03281245e-29f});
    REQUIRE(a.ok());
    const vec3<float> pa{-5.7020719e-29f, -1.68295458e-08f, 2.35670376e-41f};
    const sr_sampler<float> sa(a.value, pa);
    int valid = 0;
    for (float ux : {9.1e-44f, 0.0f, 1e-30f, 0.5f})
        for (float uy : {0.0f, 0.5f, 0.99f, one_minus_epsilon<float>()}) {
            const light_sample<float> ls = sa.sample({ux, uy});
            if (!ls.valid) continue;
            ++valid;
            const vec3<double> d = vec_cast<double>(ls.point) - vec_cast<double>(pa);
            REQUIRE(std::abs(length(ls.wi) - 1.0f) < 1e-5f);
            // (the world point itself is rounded to ~1e-7 of the light's 2.03 extent: the harness's tolerance)
            REQUIRE(std::abs(double(ls.distance) - length(d)) <= 32 * 1.2e-7 * 2.04 + 1e-5 * length(d));
        }
    REQUIRE(valid == 16);
    const auto b = make_rect<float>({-1.57218451e+29f, 2099243.75f, -6.97101664e-18f}, {3.99397811e-28f, 9.18354962e-41f, -3.76866981e+22f},
                                    {2.87202059e+30f, 8.32142108e-17f, 0.6806705f});
    REQUIRE(b.ok());
    const sr_sampler<float> sb(b.value, {3.43318124e-43f, -0.00778222084f, 393705312.f});
    REQUIRE(!sb.valid());
    REQUIRE(!sb.sample({0.5f, 0.5f}).valid);
    REQUIRE(sb.sample({0.5f, 0.5f}).pdf == 0.0f);
}

TEST_CASE("sr: float Omega beside the line of an edge, in every direction", "[sr]") {
    // light [0, 1] x [0, 2] in z = 0 (an exact frame); p beside each of its four edge lines, at
    // distances d and heights h from 1e-7 to 1e-2, inside or outside, at several places along the
    // edge. Before the regrouping of the triangle denominators Omega was off by up to 2.1e-2.
    const auto lf = make_rect<float>({0, 0, 0}, {1, 0, 0}, {0, 2, 0}).value;
    const rect<LD> ll = rect_cast<LD>(lf);
    LD worst = 0;
    int n = 0;
    for (float d : {-1e-2f, -1e-4f, -1e-6f, 1e-7f, 1e-6f, 1e-4f, 1e-2f})
        for (float h : {1e-7f, 1e-6f, 1e-5f, 1e-3f, 1e-2f})
            for (float t : {0.03f, 0.5f, 0.91f})
                for (int edge = 0; edge < 4; ++edge) {
                    vec3<float> p{};
                    if (edge == 0) p = {1 + d, 2 * t, h};  // beside x = 1 (d > 0: outside)
                    if (edge == 1) p = {-d, 2 * t, h};     // beside x = 0
                    if (edge == 2) p = {t, 2 + d, h};      // beside y = 2
                    if (edge == 3) p = {t, -d, h};         // beside y = 0
                    const LD want = solid_angle(ll, vec_cast<LD>(p));
                    if (!(want > 0)) continue;
                    const LD got = sr_sampler<float>(lf, p).solid_angle();
                    INFO("edge " << edge << " d " << d << " h " << h << " t " << t);
                    worst = std::max(worst, rel_err(got, want));
                    REQUIRE(rel_err(got, want) <= 2e-5L);
                    ++n;
                }
    std::cout << "[sr float Omega beside edges] " << n << " points, worst relative error " << static_cast<double>(worst) << "\n";
    REQUIRE(n > 350);
}

TEST_CASE("sr: the strip denominator keeps the strip's angle for a foot inside the strip (float)", "[sr]") {
    // detail::edge_den for X < 0 (the foot beyond the edge, inside the strip): of its two forms,
    // the better-conditioned one. Each form alone loses the angle somewhere (docs/methods/sr.md,
    // "Near the line of an edge": 0.77 rad measured); the choice must stay at rounding.
    std::mt19937_64 g(5);
    std::uniform_real_distribution<double> u01(0, 1);
    auto logu = [&](double lo, double hi) { return static_cast<float>(std::pow(10.0, lo + (hi - lo) * u01(g))); };
    // the denominator in long double directly (|a||b| + a.b + X (ra + rb), here without cancellation
    // to the precision asked: the reference is kept only where both of its own forms agree)
    auto both = [](LD X, LD h, LD y0, LD y1, LD& direct, LD& other) {
        const LD h2 = h * h, Ds = X * X + h2, ra = std::sqrt(Ds + y0 * y0), rb = std::sqrt(Ds + y1 * y1), ly = y1 - y0;
        const LD nn = ra * rb, d = Ds + y0 * y1;
        direct = (d >= 0 ? nn + d : ly * ly * Ds / (nn - d)) + X * (ra + rb);
        other = (h2 + y0 * y0) * (h2 + y1 * y1) / ((ra - X) * (rb - X)) + h2 + y0 * y1;
    };
    LD worst = 0;
    int n = 0;
    for (int i = 0; i < 2000000; ++i) {
        const float X = -logu(-8, 1), h = logu(-8, 1);
        const float y0 = (u01(g) < 0.5 ? -1.0f : 1.0f) * logu(-8, 1), y1 = y0 + logu(-3, 0);
        LD ref = 0, ref2 = 0;
        both(X, h, y0, y1, ref, ref2);
        if (!(std::abs(ref - ref2) <= 1e-12L * std::abs(ref))) continue;  // the reference itself unsure
        const float h2 = h * h, Ds = X * X + h2, ra = std::sqrt(Ds + y0 * y0), rb = std::sqrt(Ds + y1 * y1);
        const float hyy = h2 + y0 * y1, bb = (h2 + y0 * y0) * (h2 + y1 * y1);
        const float got = detail::edge_den(X, Ds, ra, rb, y1 - y0, hyy, bb, y0 * y1);
        const LD N = static_cast<LD>(h) * (static_cast<LD>(y1) - y0);
        const LD err = std::abs(std::atan2(N, static_cast<LD>(got)) - std::atan2(N, ref));  // the strip's half angle
        worst = std::max(worst, err);
        ++n;
    }
    std::cout << "[sr edge_den, foot inside the strip] " << n << " float configurations, worst half-angle error "
              << static_cast<double>(worst) << " rad\n";
    REQUIRE(n > 1000000);
    REQUIRE(worst <= 1e-6L);
}
