// Tests of as.hpp: Angular Stratification, progressive (memo eq. 1) and stratified (Algorithm 1).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <rectsample/analytic.hpp>
#include <rectsample/as.hpp>
#include <rectsample/simd.hpp>
#include <string>

#include "front_side.hpp"

using namespace rectsample;
using LD = long double;

namespace {

using test::scene;

/// The installed stress bank's configurations (front side only: tests/front_side.hpp).
scene draw(const std::string& cat, std::mt19937_64& g) { return test::draw_front(cat, g); }

template <class T>
struct cast_scene {
    rect<T> light;
    vec3<T> p;
};
template <class T>
cast_scene<T> to(const scene& s) {
    const auto r = make_rect(vec_cast<T>(s.light.s), vec_cast<T>(s.light.edge_x()), vec_cast<T>(s.light.edge_y()));
    return {r.value, vec_cast<T>(s.p)};
}

const char* const categories[] = {"typical", "glancing-outside", "glancing-over", "tiny", "huge"};

// Density of the long-double map u -> direction: 1 / |dw/du1 x dw/du2| (central differences,
// Richardson-extrapolated).
template <class S>
LD fd_density(const S& ref, LD ux, LD uy, LD h) {
    auto w = [&](LD a, LD b) { return ref.sample(vec2<LD>{a, b}).wi; };
    auto jac = [&](LD s) {
        const vec3<LD> d1 = (w(ux + s, uy) - w(ux - s, uy)) / (2 * s), d2 = (w(ux, uy + s) - w(ux, uy - s)) / (2 * s);
        return length(cross(d1, d2));
    };
    return 1 / ((4 * jac(h) - jac(2 * h)) / 3);
}

template <class T>
double rel(T a, T b) {
    return std::abs(double(a) / double(b) - 1);
}

}  // namespace

TEST_CASE("trig: float polynomial atan2 and sincos", "[as][math]") {
    std::mt19937_64 g(1);
    std::uniform_real_distribution<double> U(-1, 1);
    double worst_atan = 0, worst_sin = 0, worst_cos = 0;
    for (int i = 0; i < 20000; ++i) {
        const float y = float(U(g) * std::pow(10.0, 4 * U(g))), x = float(U(g) * std::pow(10.0, 4 * U(g)));
        const double ref = std::atan2(double(y), double(x));
        worst_atan =
            std::max(worst_atan, std::abs(double(detail::atan2_full(y, x)) - ref) / std::max(std::abs(ref), 1e-30));
        const float t = float((U(g) + 1) * 0.7853981633974483);
        const detail::sin_cos<float> sc = detail::sincos_quadrant(t);
        const float s = sc.s, c = sc.c;
        worst_sin = std::max(worst_sin, std::abs(double(s) - std::sin(double(t))) / std::sin(double(t) + 1e-30));
        worst_cos = std::max(worst_cos, std::abs(double(c) - std::cos(double(t))));
    }
    REQUIRE(worst_atan <= 4e-7);
    REQUIRE(worst_sin <= 4e-7);
    REQUIRE(worst_cos <= 2e-7);
#ifdef RECTSAMPLE_HAS_ATAN2_X4
    const float ys[4] = {1.f, -2.f, 3e-8f, 0.f}, xs[4] = {-1.f, 1e-3f, 5.f, 0.f};
    float rs[4];
    detail::atan2_x4(ys, xs, rs);
    for (int k = 0; k < 4; ++k) REQUIRE(std::abs(double(rs[k]) - std::atan2(double(ys[k]), double(xs[k]))) <= 4e-7);
#endif
}

TEMPLATE_TEST_CASE("as-progressive: pdf equals the long-double density of the map, every category", "[as][pdf]", float,
                   double) {
    using T = TestType;
    std::mt19937_64 g(2);
    std::uniform_real_distribution<double> U(0.02, 0.98);
    const double tol = std::is_same<T, float>::value ? 1e-3 : 1e-9;
    for (const char* cat : categories) {
        int checked = 0;
        double worst = 0;
        for (int c = 0; c < 60; ++c) {
            const auto s = to<T>(draw(cat, g));
            const as_progressive_sampler<T> S(s.light, s.p);
            const as_progressive_sampler<LD> R(rect_cast<LD>(s.light), vec_cast<LD>(s.p), as_params::defaults<T>());
            REQUIRE(S.valid());
            for (int k = 0; k < 8; ++k) {
                const vec2<T> u{T(U(g)), T(U(g))};
                const light_sample<T> ls = S.sample(u);
                REQUIRE(ls.valid);
                REQUIRE(std::isfinite(ls.pdf));
                REQUIRE(ls.pdf > 0);
                // the long-double closed form is the density of its map (finite differences) ...
                const LD dens = fd_density(R, LD(u.x), LD(u.y), 1e-7L);
                const LD closed = R.sample(vec2<LD>{LD(u.x), LD(u.y)}).pdf;
                REQUIRE(rel(closed, dens) <= 1e-3);
                // ... and T's pdf is that density to T's precision
                worst = std::max(worst, rel(LD(ls.pdf), closed));
                REQUIRE(rel(LD(ls.pdf), closed) <= tol);
                ++checked;
            }
        }
        INFO(cat << " worst " << worst);
        REQUIRE(checked == 480);
    }
}

TEMPLATE_TEST_CASE("as-progressive: round trip and pdf by direction", "[as][inverse]", float, double) {
    using T = TestType;
    std::mt19937_64 g(3);
    std::uniform_real_distribution<double> U(0.01, 0.99);
    const bool is_float = std::is_same<T, float>::value;
    int checked = 0;
    for (int c = 0; c < 300; ++c) {
        const auto s = to<T>(draw("typical", g));
        const as_progressive_sampler<T> S(s.light, s.p);
        for (int k = 0; k < 4; ++k) {
            const vec2<T> u{T(U(g)), T(U(g))};
            const light_sample<T> ls = S.sample(u);
            const light_inverse<T> inv = S.invert(ls.wi);
            REQUIRE(inv.valid);
            const double err = std::max(std::abs(double(inv.u.x - u.x)), std::abs(double(inv.u.y - u.y)));
            REQUIRE(err <= (is_float ? 2e-3 : 1e-9));
            REQUIRE(rel(S.pdf(ls.wi), ls.pdf) <= (is_float ? 1e-3 : 1e-9));
            ++checked;
        }
    }
    REQUIRE(checked == 1200);
}

TEMPLATE_TEST_CASE("as-progressive: the sampler-free pdf by direction equals the sampler's pdf", "[as][pdf]", float,
                   double) {
    // as_progressive_sampler<T>::pdf(light, p, wi) runs only the part of the setup pdf() needs:
    // the same code, so the same value, up to a compiler contracting a * b + c into an FMA
    // differently in the two inlining contexts (this test may be built with FMA).
    using T = TestType;
    const double tol = std::is_same<T, float>::value ? 1e-6 : 1e-14;
    std::mt19937_64 g(21);
    std::uniform_real_distribution<double> U(0, 1);
    int compared = 0, on_light = 0;
    for (int c = 0; c < 1000; ++c) {
        const auto s = to<T>(draw(categories[c % 5], g));
        const as_progressive_sampler<T> S(s.light, s.p);
        for (int k = 0; k < 4; ++k) {
            const double z = 2 * U(g) - 1, a = 6.283185307179586 * U(g), r = std::sqrt(1 - z * z);
            // towards the light (sampled) and a uniformly random direction (mostly off it)
            const vec3<T> ws[2] = {S.sample(vec2<T>{T(U(g)), T(U(g))}).wi,
                                   vec3<T>{T(r * std::cos(a)), T(r * std::sin(a)), T(z)}};
            for (const vec3<T>& w : ws) {
                const T q = as_progressive_sampler<T>::pdf(s.light, s.p, w), qs = S.pdf(w);
                INFO("configuration " << c << " (" << categories[c % 5] << "): " << q << " vs " << qs);
                REQUIRE(std::abs(double(q) - double(qs)) <= tol * double(qs));  // (0 == 0 off the light)
                ++compared;
                on_light += qs > 0;
            }
        }
    }
    INFO("compared " << compared << " directions, " << on_light << " on the light");
    REQUIRE(compared == 8000);
    REQUIRE(on_light > compared / 3);
}

TEST_CASE("as: float invert(wi, uv) returns u where the direction alone cannot (tiny, glancing-outside, huge)", "[as][inverse]") {
    // a float direction fixes the point on a tiny light only to ~6e-3 of its side; the rectangle
    // parameters fix it (rect_view::at_uv). Stratified as (u-form over 4 x 4 cells) as well.
    std::mt19937_64 g(31);
    std::uniform_real_distribution<double> U(0, 1);
    int checked = 0, by_wi_off = 0;
    for (const char* cat : {"tiny", "glancing-outside", "huge", "typical"}) {
        for (int c = 0; c < 150; ++c) {
            const auto s = to<float>(draw(cat, g));
            const as_progressive_sampler<float> S(s.light, s.p);
            const as_sampler<float> A(s.light, s.p, 4, 4);
            for (int k = 0; k < 8 && S.valid(); ++k) {
                const vec2<float> u{float(U(g)), float(U(g))};
                for (int which = 0; which < 2; ++which) {
                    const light_sample<float> ls = which ? A.sample(u) : S.sample(u);
                    if (!ls.valid) continue;
                    const light_inverse<float> iv = which ? A.invert(ls.wi, ls.uv) : S.invert(ls.wi, ls.uv);
                    INFO(cat << " u " << u.x << " " << u.y << " -> " << iv.u.x << " " << iv.u.y);
                    REQUIRE(iv.valid);
                    REQUIRE(std::max(std::abs(double(iv.u.x - u.x)), std::abs(double(iv.u.y - u.y))) <= 1e-3);
                    const light_inverse<float> iw = which ? A.invert(ls.wi) : S.invert(ls.wi);
                    by_wi_off += !(std::max(std::abs(double(iw.u.x - u.x)), std::abs(double(iw.u.y - u.y))) <= 1e-3);
                    ++checked;
                }
            }
        }
    }
    REQUIRE(checked > 3000);
    REQUIRE(by_wi_off > 500);  // what the direction alone could not do
}

TEST_CASE("as-progressive: unbiased against the analytic integrals", "[as][bias]") {
    std::mt19937_64 g(4);
    std::uniform_real_distribution<double> U(0, 1);
    int checked = 0;
    for (const char* cat : categories) {
        for (int c = 0; c < 4; ++c) {
            const scene s = draw(cat, g);
            const as_progressive_sampler<double> S(s.light, s.p);
            const LD exact = cosine_weighted_solid_angle(rect_cast<LD>(s.light), vec_cast<LD>(s.p));
            const local_frame<double> f = make_local_frame(s.light, s.p);
            const int n = 20000;
            double m = 0, q = 0;
            for (int i = 0; i < n; ++i) {
                const light_sample<double> ls = S.sample({U(g), U(g)});
                // cos theta' = h / distance: from a float or double unit direction, -wi.n would
                // carry an absolute error eps, i.e. all of cos theta' at grazing angles
                const double w = ls.valid ? (f.h / ls.distance) / ls.pdf : 0.0;
                m += w;
                q += w * w;
            }
            m /= n;
            const double se = std::sqrt(std::max(q / n - m * m, 0.0) / n);
            INFO(cat << " estimate " << m << " exact " << double(exact) << " se " << se);
            REQUIRE(std::abs(m - double(exact)) <= 4 * se + 1e-9 * double(exact));
            ++checked;
        }
    }
    REQUIRE(checked == 20);
}

TEST_CASE("as-progressive: near the plane the weights stay bounded (nearest lines)", "[as][robust]") {
    // p 1e-6 above a unit light, off its centre lines: cos theta' / pdf <= Theta Gamma h^2 / (Dx Dy) <= pi^2
    const auto r = make_rect(vec3<double>{0, 0, 0}, vec3<double>{1, 0, 0}, vec3<double>{0, 1, 0}).value;
    const vec3<double> p{0.83, 0.27, 1e-6};
    const as_progressive_sampler<double> S(r, p);
    std::mt19937_64 g(5);
    std::uniform_real_distribution<double> U(0, 1);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
        const light_sample<double> ls = S.sample({U(g), U(g)});
        REQUIRE(ls.valid);
        worst = std::max(worst, (-ls.wi.z) / ls.pdf);
    }
    REQUIRE(worst <= 9.87);
    // the memo's centre lines put almost no samples near the foot there: weights ~ 1 / h
    as_params memo = as_params::defaults<double>();
    memo.near_lines = 0;
    const as_progressive_sampler<double> M(r, p, memo);
    const light_sample<double> ls = M.sample({0.5, 0.5});
    REQUIRE(ls.valid);
}

TEST_CASE("as: regimes are decided in the setup", "[as][regime]") {
    const auto r = make_rect(vec3<double>{0, 0, 0}, vec3<double>{1e-4, 0, 0}, vec3<double>{0, 1e-4, 0}).value;
    const as_progressive_sampler<double> tiny(r, vec3<double>{3, 4, 10}, as_params::defaults<float>());
    REQUIRE(tiny.uniform_x());
    REQUIRE(tiny.uniform_y());
    const auto u = make_rect(vec3<double>{0, 0, 0}, vec3<double>{1, 0, 0}, vec3<double>{0, 1, 0}).value;
    const as_progressive_sampler<double> near(u, vec3<double>{0.3, 0.6, 0.5});
    REQUIRE_FALSE(near.uniform_x());
    REQUIRE_FALSE(near.uniform_y());
    // a spike the type cannot resolve: D / extent below min_spread
    const as_progressive_sampler<float> spike(rect_cast<float>(u), vec3<float>{0.5f, 0.5f, 1e-30f});
    REQUIRE(spike.uniform_x());
    const light_sample<float> ls = spike.sample({0.25f, 0.75f});
    REQUIRE(ls.valid);
    REQUIRE(std::isfinite(ls.pdf));
}

TEMPLATE_TEST_CASE("as (stratified): pdf equals the long-double mixture density, round trip", "[as][strat]", float,
                   double) {
    using T = TestType;
    std::mt19937_64 g(6);
    std::uniform_real_distribution<double> U(0.05, 0.95);
    const double tol = std::is_same<T, float>::value ? 1e-3 : 1e-9;
    int checked = 0;
    for (const char* cat : categories) {
        for (int c = 0; c < 40; ++c) {
            const auto s = to<T>(draw(cat, g));
            const int nx = 1 + c % 5, ny = 1 + (c / 5) % 4;
            const as_sampler<T> S(s.light, s.p, nx, ny);
            const as_sampler<LD> R(rect_cast<LD>(s.light), vec_cast<LD>(s.p), nx, ny, as_params::defaults<T>());
            for (int k = 0; k < 6; ++k) {
                const int i = k % nx, j = (k / 2) % ny;
                const vec2<T> xi{T(U(g)), T(U(g))};
                const light_sample<T> a = S.sample(i, j, xi);
                REQUIRE(a.valid);
                const vec2<T> u{T((T(i) + xi.x) / T(nx)), T((T(j) + xi.y) / T(ny))};
                const LD dens = fd_density(R, LD(u.x), LD(u.y), 1e-8L);
                const LD closed = R.sample(vec2<LD>{LD(u.x), LD(u.y)}).pdf;
                REQUIRE(rel(closed, dens) <= 1e-3);
                REQUIRE(rel(LD(a.pdf), closed) <= tol);
                const light_sample<T> b = S.sample(u);
                REQUIRE(rel(b.pdf, a.pdf) <= 1e-4);
                if (std::string(cat) == "typical") {
                    const light_inverse<T> inv = S.invert(a.wi);
                    REQUIRE(inv.valid);
                    REQUIRE(std::abs(double(inv.u.x - u.x)) + std::abs(double(inv.u.y - u.y)) <= 4e-3);
                    // pdf by direction re-finds the point from a rounded direction: at grazing
                    // incidence (cos theta' = 1.5e-5 occurs in this bank) the hit moves by eps / cos,
                    // so the tolerance follows that conditioning, as in the harness (checks.hpp (2))
                    const double cos_l = double(make_local_frame(s.light, s.p).h) / double(a.distance);
                    const double eps = double(std::numeric_limits<T>::epsilon());
                    INFO("cos theta' " << cos_l << ", pdf by direction " << S.pdf(a.wi) << ", sample's " << a.pdf);
                    REQUIRE(rel(S.pdf(a.wi), a.pdf) <= std::max(1e-3, 64 * eps * (1 + 1 / cos_l)));
                }
                ++checked;
            }
        }
    }
    REQUIRE(checked == 1200);
}

TEMPLATE_TEST_CASE("as (stratified): sample_all marches the same cells and the estimator is unbiased", "[as][strat]",
                   float, double) {
    using T = TestType;
    std::mt19937_64 g(7);
    std::uniform_real_distribution<double> U(0, 1);
    const bool is_float = std::is_same<T, float>::value;
    // (the sample standard error below is only trustworthy where the weights' variance is
    // moderate: for huge lights (1e4 at distance 1) the stratified weights are heavy-tailed and
    // 2000 repetitions underestimate it, so that category's unbiasedness is left to the harness,
    // which tests it against the exact standard error: test_as_aa_properties, checks.hpp (4).
    // The march-vs-direct comparison runs on huge lights too.)
    for (const char* cat : {"typical", "glancing-outside", "huge"}) {
        const bool sample_se_ok = std::string(cat) != "huge";
        for (int c = 0; c < 3; ++c) {
            const scene sd = draw(cat, g);
            const auto s = to<T>(sd);
            const int nx = 4 + c, ny = 3 + c;
            const as_sampler<T> S(s.light, s.p, nx, ny);
            // march vs direct edges, same jitter
            std::vector<vec2<T>> xs;
            for (int k = 0; k < nx * ny; ++k) xs.push_back({T(U(g)), T(U(g))});
            int k = 0, cnt = 0;
            S.sample_all([&] { return xs[size_t(k++)]; },
                         [&](const light_sample<T>& ls, T w) {
                             const int i = cnt / ny, j = cnt % ny;
                             const light_sample<T> d = S.sample(i, j, xs[size_t(cnt)]);
                             REQUIRE(ls.valid);
                             REQUIRE(rel(ls.pdf, d.pdf) <= (is_float ? 1e-3 : 1e-9));
                             REQUIRE(length(ls.wi - d.wi) <= (is_float ? 1e-4 : 1e-10));
                             REQUIRE(rel(w, T(1) / T(nx * ny)) <= 1e-6);
                             ++cnt;
                         });
            REQUIRE(cnt == nx * ny);
            // the stratified estimator of int cos theta' dw, averaged over repetitions
            const LD exact = cosine_weighted_solid_angle(rect_cast<LD>(s.light), vec_cast<LD>(s.p));
            const local_frame<T> f = make_local_frame(s.light, s.p);
            const int reps = 2000;
            double m = 0, q = 0;
            for (int r = 0; r < reps; ++r) {
                double e = 0;
                S.sample_all(
                    [&] {
                        return vec2<T>{T(std::min(U(g), 0.999999)), T(std::min(U(g), 0.999999))};
                    },
                    [&](const light_sample<T>& ls, T w) {
                        if (ls.valid) e += double(w) * (double(f.h) / double(ls.distance)) / double(ls.pdf);
                    });
                m += e;
                q += e * e;
            }
            m /= reps;
            const double se = std::sqrt(std::max(q / reps - m * m, 0.0) / reps);
            INFO(cat << " estimate " << m << " exact " << double(exact) << " se " << se);
            if (sample_se_ok) REQUIRE(std::abs(m - double(exact)) <= 4 * se + (is_float ? 1e-5 : 1e-9) * double(exact));
        }
    }
}

TEMPLATE_TEST_CASE("as: bad input gives valid = false, pdf 0 and no NaN", "[as][bad]", float, double) {
    using T = TestType;
    const auto r = make_rect(vec3<T>{0, 0, 0}, vec3<T>{1, 0, 0}, vec3<T>{0, 1, 0}).value;
    const T nan = std::numeric_limits<T>::quiet_NaN();
    const rect<T> zero{};
    struct bad {
        rect<T> light;
        vec3<T> p;
    };
    const bad cases[] = {{r, {T(0.5), T(0.5), T(-1)}},  // behind a one-sided light
                         {r, {T(0.5), T(0.5), T(0)}},   // on its plane
                         {r, {T(3), T(0.5), T(0)}},     // on its plane, outside
                         {r, {nan, T(0.5), T(1)}},
                         {zero, {T(0), T(0), T(1)}}};
    const vec3<T> down{T(0), T(0), T(-1)};
    for (const bad& b : cases) {
        const as_progressive_sampler<T> P(b.light, b.p);
        const as_sampler<T> S(b.light, b.p, 3, 2);
        REQUIRE_FALSE(P.valid());
        REQUIRE_FALSE(S.valid());
        for (const vec2<T> u : {vec2<T>{T(0), T(0)}, vec2<T>{T(0.3), T(0.9)}, vec2<T>{one_minus_epsilon<T>(), T(0)}}) {
            for (const light_sample<T>& ls : {P.sample(u), S.sample(u), S.sample(1, 1, u)}) {
                REQUIRE_FALSE(ls.valid);
                REQUIRE(ls.pdf == T(0));
                REQUIRE(std::isfinite(ls.point.x + ls.point.y + ls.point.z + ls.wi.x + ls.wi.y + ls.wi.z));
            }
        }
        REQUIRE(P.pdf(down) == T(0));
        REQUIRE(as_progressive_sampler<T>::pdf(b.light, b.p, down) == T(0));  // (no sampler built)
        REQUIRE(S.pdf(down) == T(0));
        REQUIRE_FALSE(P.invert(down).valid);
        REQUIRE_FALSE(S.invert(down).valid);
        int calls = 0;
        S.sample_all(
            [] {
                return vec2<T>{T(0.5), T(0.5)};
            },
            [&](const light_sample<T>& ls, T) {
                REQUIRE_FALSE(ls.valid);
                REQUIRE(ls.pdf == T(0));
                ++calls;
            });
        REQUIRE(calls == 6);
    }
    // a direction that misses the light, and cells out of range
    const as_sampler<T> S(r, {T(0.5), T(0.5), T(1)}, 2, 2);
    REQUIRE(S.pdf(normalize(vec3<T>{T(5), T(0), T(-1)})) == T(0));
    REQUIRE_FALSE(S.sample(2, 0, {T(0.5), T(0.5)}).valid);
    REQUIRE_FALSE(as_sampler<T>(r, {T(0.5), T(0.5), T(1)}, 0, 2).valid());
}

TEST_CASE("as-progressive: simd lanes equal the scalar sampler", "[as][simd]") {
    namespace stdx = std::experimental;
    using V = stdx::native_simd<float>;
    constexpr std::size_t W = V::size();
    std::mt19937_64 g(8);
    std::uniform_real_distribution<double> U(0, 1);
    int checked = 0;
    for (int round = 0; round < 50; ++round) {
        cast_scene<float> sc[W];
        for (std::size_t l = 0; l < W; ++l) sc[l] = to<float>(draw(categories[(std::size_t(round) + l) % 5], g));
        rect<V> rv;
        vec3<V> pv;
        auto put = [](vec3<V>& v, std::size_t l, const vec3<float>& s) {
            v.x[l] = s.x;
            v.y[l] = s.y;
            v.z[l] = s.z;
        };
        for (std::size_t l = 0; l < W; ++l) {
            put(rv.s, l, sc[l].light.s);
            put(rv.ux, l, sc[l].light.ux);
            put(rv.uy, l, sc[l].light.uy);
            put(rv.n, l, sc[l].light.n);
            put(rv.ux_lo, l, sc[l].light.ux_lo);  // the frame's residuals (docs/api.md, "The light")
            put(rv.uy_lo, l, sc[l].light.uy_lo);
            put(rv.n_lo, l, sc[l].light.n_lo);
            rv.lx[l] = sc[l].light.lx;
            rv.ly[l] = sc[l].light.ly;
            rv.lx_lo[l] = sc[l].light.lx_lo;
            rv.ly_lo[l] = sc[l].light.ly_lo;
            put(pv, l, sc[l].p);
        }
        const as_progressive_sampler<V> SV(rv, pv);
        vec2<V> u;
        float us[W][2];
        for (std::size_t l = 0; l < W; ++l) {
            us[l][0] = float(U(g));
            us[l][1] = float(U(g));
            u.x[l] = us[l][0];
            u.y[l] = us[l][1];
        }
        const light_sample<V> lv = SV.sample(u);
        const V pdv = SV.pdf(lv.wi);
        const V pdv_free = as_progressive_sampler<V>::pdf(rv, pv, lv.wi);  // the sampler-free form, per lane
        const light_inverse<V> iv = SV.invert(lv.wi, lv.uv);
        for (std::size_t l = 0; l < W; ++l) {
            const as_progressive_sampler<float> S(sc[l].light, sc[l].p);
            const light_sample<float> ls = S.sample({us[l][0], us[l][1]});
            REQUIRE(bool(lv.valid[l]) == ls.valid);
            REQUIRE(rel(float(lv.pdf[l]), ls.pdf) <= 1e-5);
            REQUIRE(std::abs(lv.wi.x[l] - ls.wi.x) + std::abs(lv.wi.y[l] - ls.wi.y) + std::abs(lv.wi.z[l] - ls.wi.z) <=
                    1e-5f);
            // pdf by direction of the same float direction (grazing ones from the wide hit in both)
            const float ps = S.pdf(vec3<float>{lv.wi.x[l], lv.wi.y[l], lv.wi.z[l]});
            REQUIRE(std::abs(double(pdv[l]) - double(ps)) <= 1e-5 * std::abs(double(ps)));
            REQUIRE(std::abs(double(pdv_free[l]) - double(pdv[l])) <= 1e-6 * double(pdv[l]));
            // the inverse from the packet's own direction and uv, against the scalar one of the same inputs
            const light_inverse<float> is = S.invert(vec3<float>{lv.wi.x[l], lv.wi.y[l], lv.wi.z[l]},
                                                     vec2<float>{lv.uv.x[l], lv.uv.y[l]});
            REQUIRE(bool(iv.valid[l]) == bool(is.valid));
            if (is.valid) {
                REQUIRE(std::abs(iv.u.x[l] - is.u.x) <= 1e-3f);
                REQUIRE(std::abs(iv.u.y[l] - is.u.y) <= 1e-3f);
            }
            ++checked;
        }
    }
    REQUIRE(checked == int(50 * W));
}

namespace {
// A light of sides lx x ly and a float point h above it, its foot at rectangle parameters
// (al, be) (inside the light where both are in (0, 1)). The foot is put at the origin, so that p
// is small and its rounding moves its height by little: with a random orientation, by ~eps^2
// times the light's size (the float corner puts the plane ~eps size from the origin); axis-aligned,
// not at all (any height above float's smallest normal).
struct close_scene {
    rect<float> light;
    vec3<float> p;
};
close_scene close_above(std::mt19937_64& g, double lx, double ly, double h, double al, double be, bool aligned = false) {
    std::uniform_real_distribution<double> U(-1, 1);
    for (;;) {
        const vec3<double> a{U(g), U(g), U(g)}, b{U(g), U(g), U(g)};
        if (!aligned && !(length(a) > 0.1 && length(cross(a, b)) > 0.1)) continue;
        const vec3<double> n = aligned ? vec3<double>{0, 0, 1} : normalize(cross(a, b));
        const vec3<double> ex = aligned ? vec3<double>{1, 0, 0} : normalize(a), ey = cross(n, ex);
        const vec3<double> s = (ex * (al * lx) + ey * (be * ly)) * -1.0;
        const auto r = make_rect<float>(vec_cast<float>(s), vec_cast<float>(ex * lx), vec_cast<float>(ey * ly));
        if (!r) continue;
        const rect<double> L = rect_cast<double>(r.value);
        const vec3<float> p = vec_cast<float>(L.n * (h + dot(L.s, L.n)));
        if (make_local_frame(r.value, p).valid) return {r.value, p};
    }
}

/// The long-double density at the float direction w (the reference built with float's
/// thresholds), and whether w resolves it: the density at w with any one component moved by
/// one ulp agrees within 1e-2 (elsewhere no float pdf by direction can be exact).
template <class R, class T>
bool resolved_density(const R& ref, const vec3<T>& w, LD& density) {
    density = ref.pdf(vec_cast<LD>(w));
    if (!(density > 0) || !std::isfinite(density)) return false;
    for (int c = 0; c < 3; ++c)
        for (const T to : {-std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity()}) {
            vec3<T> v = w;
            T& x = c == 0 ? v.x : c == 1 ? v.y : v.z;
            x = std::nextafter(x, to);
            if (!(std::abs(ref.pdf(vec_cast<LD>(v)) / density - 1) <= 1e-2L)) return false;
        }
    return true;
}
}  // namespace

TEST_CASE("as: a point far closer to the light than its size gets samples with their exact pdf (float)", "[as][robust]") {
    // the densities multiply five lengths: with the samples within ~h of the foot of p, in units
    // of the light's size, (h / size)^5 leaves float's range unless the setup's scale centres
    // them (as_scale_centre), and a light much narrower than long needs the wide path of as_pdf
    std::mt19937_64 g(41);
    std::uniform_real_distribution<double> U(0, 1);
    {
        // a light 1e6 wide, the point 1e-6 above its interior: the light covers p's hemisphere
        const close_scene s = close_above(g, 1e6, 1e6, 1e-6, 0.3, 0.6);
        REQUIRE(std::abs(double(make_local_frame(s.light, s.p).h) / 1e-6 - 1) <= 0.1);
        const as_progressive_sampler<float> P(s.light, s.p);
        const as_sampler<float> A(s.light, s.p, 4, 4);
        int valid = 0;
        for (int k = 0; k < 1000; ++k) {
            const vec2<float> u{float(U(g)), float(U(g))};
            const light_sample<float> lp = P.sample(u), la = A.sample(u);
            valid += lp.valid && lp.pdf > 0 && la.valid && la.pdf > 0;
        }
        REQUIRE(valid == 1000);
    }
    struct shape {
        double lx, ly;
    };
    int checked = 0;
    for (const shape sh : {shape{1e6, 1e6}, shape{1, 1}, shape{1e-3, 1e-3}, shape{1, 1e-3}, shape{1e3, 1e-3}}) {
        const double size = std::max(sh.lx, sh.ly);
        for (const double rh : {1e-6, 1e-9, 1e-10, 1e-11, 1e-12, 3e-13, 1e-15, 1e-20, 1e-30}) {
            if (rh * size < 1e-36) continue;  // (the float frame needs h above float's smallest normal)
            for (int c = 0; c < 6; ++c) {
                // above the light (c < 4), or just outside a corner, 1e-12 of the size off both edges
                // (c >= 4: there every length the density multiplies is small); below 1e-13 of the
                // size only an exact frame places p at that height
                const bool corner = c >= 4;
                const double al = corner ? -1e-12 * size / sh.lx : 0.05 + 0.9 * U(g);
                const double be = corner ? -1e-12 * size / sh.ly : 0.05 + 0.9 * U(g);
                const close_scene s = close_above(g, sh.lx, sh.ly, rh * size, al, be, rh < 1e-13 || c == 0 || corner);
                const double h = double(make_local_frame(s.light, s.p).h);
                REQUIRE(std::abs(h / (rh * size) - 1) <= 0.1);
                // (the float frame's height comes from double: off by ~1e-16 of the light's size)
                const double tol = 1e-4 + 1e-15 * size / h;
                const as_progressive_sampler<float> P(s.light, s.p);
                const as_sampler<float> A(s.light, s.p, 4, 4);
                const as_progressive_sampler<LD> RP(rect_cast<LD>(s.light), vec_cast<LD>(s.p), as_params::defaults<float>());
                const as_sampler<LD> RA(rect_cast<LD>(s.light), vec_cast<LD>(s.p), 4, 4, as_params::defaults<float>());
                REQUIRE(P.valid());
                REQUIRE(A.valid());
                for (int k = 0; k < 25; ++k) {
                    const vec2<float> u{float(U(g)), float(U(g))};
                    const vec2<LD> ul{LD(u.x), LD(u.y)};
                    const light_sample<float> lp = P.sample(u), la = A.sample(u);
                    INFO("light " << sh.lx << " x " << sh.ly << (corner ? ", outside a corner" : "") << ", h " << h / size
                                  << " of its size, u " << u.x << " " << u.y
                                  << ": progressive pdf " << lp.pdf << " (reference " << double(RP.sample(ul).pdf)
                                  << "), stratified " << la.pdf << " (" << double(RA.sample(ul).pdf) << ")");
                    // (a density beyond float's range is no sample: the stratified one reaches 1e40 there)
                    const LD top = LD(std::numeric_limits<float>::max());
                    REQUIRE(bool(lp.valid) == (RP.sample(ul).pdf < top));
                    REQUIRE(bool(la.valid) == (RA.sample(ul).pdf < top));
                    if (lp.valid) REQUIRE(rel(LD(lp.pdf), RP.sample(ul).pdf) <= tol);
                    if (la.valid) REQUIRE(rel(LD(la.pdf), RA.sample(ul).pdf) <= 1e-2);  // (cell widths near the foot)
                    checked += lp.valid;
                }
                // straight down onto the foot: the density's numerator and denominator are ~h^4
                const vec3<float> down = s.light.n * -1.0f;
                if (corner) continue;  // (the foot is off the light)
                const LD ref_down = RP.pdf(vec_cast<LD>(down));
                INFO("pdf straight down " << P.pdf(down) << ", reference " << double(ref_down));
                if (ref_down >= LD(std::numeric_limits<float>::min()))
                    REQUIRE(rel(LD(P.pdf(down)), ref_down) <= tol);
                else  // (a density below float's range: p above the foot of a uniform dimension)
                    REQUIRE(P.pdf(down) <= 2 * std::numeric_limits<float>::min());
            }
        }
    }
    // the long-double closed form is the density of its map there as well (finite differences)
    const close_scene s = close_above(g, 1e6, 1e6, 1e-6, 0.3, 0.6);
    const as_progressive_sampler<LD> R(rect_cast<LD>(s.light), vec_cast<LD>(s.p), as_params::defaults<float>());
    for (const vec2<LD> u : {vec2<LD>{0.3L, 0.6L}, vec2<LD>{0.5L, 0.5L}, vec2<LD>{0.9L, 0.2L}})
        REQUIRE(rel(R.sample(u).pdf, fd_density(R, u.x, u.y, 1e-9L)) <= 1e-3);
    REQUIRE(checked > 6000);
}

TEMPLATE_TEST_CASE("as: pdf by direction is the long-double density at that very direction (grazing included)", "[as][pdf]",
                   float, double) {
    // what a renderer's MIS weight needs for a BSDF-sampled direction: the density at the
    // direction given, not at the point the direction was sampled for; at grazing incidence the
    // float hit's t = h / cos theta' carries a relative error eps / cos theta' (as_setup::density_hit)
    using T = TestType;
    const bool is_float = std::is_same<T, float>::value;
    std::mt19937_64 g(42);
    std::uniform_real_distribution<double> U(0, 1);
    for (const char* cat : {"glancing-over", "glancing-outside", "typical", "huge"}) {
        long long compared = 0, unresolved = 0, off = 0;
        double worst_p = 0, worst_s = 0;
        for (int c = 0; c < 150; ++c) {
            const auto s = to<T>(draw(cat, g));
            const as_progressive_sampler<T> P(s.light, s.p);
            const as_sampler<T> A(s.light, s.p, 4, 4);
            const rect<LD> L = rect_cast<LD>(s.light);
            const as_progressive_sampler<LD> RP(L, vec_cast<LD>(s.p), as_params::defaults<T>());
            const as_sampler<LD> RA(L, vec_cast<LD>(s.p), 4, 4, as_params::defaults<T>());
            for (int k = 0; k < 24; ++k) {
                // the samplers' own directions, and directions towards a uniformly chosen point
                const vec2<T> u{T(U(g)), T(U(g))};
                const vec3<T> to_point = normalize(s.light.point(vec2<T>{T(U(g)), T(U(g))}) - s.p);
                for (const vec3<T>& w : {P.sample(u).wi, A.sample(u).wi, to_point}) {
                    LD dp, da;
                    const bool rp = resolved_density(RP, w, dp), ra = resolved_density(RA, w, da);
                    unresolved += !rp;
                    if (rp) {
                        const double e = rel(LD(P.pdf(w)), dp);
                        worst_p = std::max(worst_p, e);
                        off += !(e <= 1e-2);
                        ++compared;
                    }
                    if (ra) {
                        const double e = rel(LD(A.pdf(w)), da);
                        worst_s = std::max(worst_s, e);
                        off += !(e <= 1e-2);
                        ++compared;
                    }
                }
            }
        }
        INFO(cat << ": " << compared << " densities compared (" << unresolved << " directions not resolving it), worst "
                 << worst_p << " (progressive), " << worst_s << " (stratified)");
        REQUIRE(compared > 15000);
        // the target of issue 19: off by > 1e-2 in at most 0.01% (float), never (double); the
        // references here are of the stored frame (rect_cast), which a float setup close above
        // the light replaces by the inputs' own (docs/api.md, "The light")
        REQUIRE(static_cast<double>(off) <= (is_float ? 1e-4 : 0.0) * static_cast<double>(compared));
        if (!is_float) {
            REQUIRE(worst_p <= 1e-9);
            REQUIRE(worst_s <= 1e-9);
        }
    }
}
