// Core types: rectangle builders, the local frame, analytic ground truth, area sampling, strata.
#include <catch2/catch.hpp>

#include <rectsample/analytic.hpp>
#include <rectsample/area.hpp>
#include <rectsample/detail/blend.hpp>
#include <rectsample/stratify.hpp>
#include <rectsample/testing/quadrature.hpp>
#include <rectsample/testing/rng.hpp>
#include <rectsample/testing/stress_bank.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <iostream>

using namespace rectsample;
using ld = long double;

TEST_CASE("make_rect builds an orthonormal frame and refuses bad edges", "[rect]") {
    const auto r = make_rect<double>({0, 0, 0}, {2, 0, 0}, {0, 3, 0});
    REQUIRE(r.ok());
    REQUIRE(r.value.area() == Approx(6.0));
    REQUIRE(r.value.n.z == Approx(1.0));
    REQUIRE(std::abs(dot(r.value.ux, r.value.uy)) <= 1e-15);
    REQUIRE(length(r.value.center() - vec3<double>{1, 1.5, 0}) <= 1e-15);
    CHECK(make_rect<double>({0, 0, 0}, {1, 0, 0}, {0.1, 1, 0}).status == rect_status::not_rectangular);
    CHECK(make_rect<double>({0, 0, 0}, {0, 0, 0}, {0, 1, 0}).status == rect_status::degenerate);
    CHECK(make_rect<double>({0, 0, 0}, {1, 0, 0}, {2, 0, 0}).status == rect_status::not_rectangular);
    CHECK(make_rect<double>({0, NAN, 0}, {1, 0, 0}, {0, 1, 0}).status == rect_status::not_finite);
    CHECK(make_rect<float>({0, 0, 0}, {1e-30f, 0, 0}, {0, 1e-30f, 0}).status == rect_status::degenerate);
    CHECK(std::string(make_rect<double>({0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}).message()).find("perpendicular") != std::string::npos);
}

TEST_CASE("rectangles from a centre and axes, and from four corners", "[rect]") {
    const auto c = make_rect_centered<double>({1, 2, 3}, {0, 0, 5}, {0, 7, 0}, 0.5, 2.0);
    REQUIRE(c.ok());
    REQUIRE(c.value.lx == Approx(1.0));
    REQUIRE(c.value.ly == Approx(4.0));
    REQUIRE(length(c.value.center() - vec3<double>{1, 2, 3}) <= 1e-14);
    const vec3<double> p0{0, 0, 0}, p1{2, 0, 0}, p2{2, 1, 0}, p3{0, 1, 0};
    const auto q = make_rect_from_corners(p0, p1, p2, p3);
    REQUIRE(q.ok());
    REQUIRE(q.value.n.z == Approx(1.0));
    const auto w = make_rect_from_corners(p0, p3, p2, p1);  // other winding: normal flips
    REQUIRE(w.ok());
    REQUIRE(w.value.n.z == Approx(-1.0));
    CHECK(make_rect_from_corners(p0, p1, vec3<double>{2, 1, 0.01}, p3).status == rect_status::not_planar);
    CHECK(make_rect_from_corners(p0, p1, vec3<double>{2.3, 1, 0}, p3).status == rect_status::not_rectangular);
    CHECK(make_rect_from_corners(p0, p1, vec3<double>{2, 1, 0}, vec3<double>{0.01, 1, 0}).status != rect_status::ok);
}

TEST_CASE("one-sided lights see only their front; two-sided ones both sides", "[rect]") {
    auto r = make_rect<double>({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}).value;
    CHECK(make_local_frame(r, vec3<double>{0, 0, 1}).valid);
    CHECK_FALSE(make_local_frame(r, vec3<double>{0, 0, -1}).valid);
    CHECK_FALSE(make_local_frame(r, vec3<double>{0.3, 0.2, 0}).valid);  // in the plane
    r.two_sided = true;
    const auto f = make_local_frame(r, vec3<double>{0, 0, -1});
    REQUIRE(f.valid);
    CHECK(f.h == Approx(1.0));
    CHECK(f.nf.z == Approx(-1.0));
    CHECK(solid_angle(r, vec3<double>{0, 0, -1}) == Approx(solid_angle(r, vec3<double>{0, 0, 1})));
}

TEST_CASE("solid angle: closed form on the axis and quadrature everywhere", "[analytic]") {
    // square of side 2a seen from distance h on its axis: 4 atan(a^2 / (h sqrt(h^2 + 2 a^2)))
    for (ld a : {1e-4L, 0.5L, 1.0L, 1e4L})
        for (ld h : {1e-6L, 0.1L, 1.0L, 10.0L}) {
            const auto r = make_rect<ld>({-a, -a, 0}, {2 * a, 0, 0}, {0, 2 * a, 0}).value;
            const ld exact = 4 * std::atan(a * a / (h * std::sqrt(h * h + 2 * a * a)));
            const ld got = solid_angle(r, vec3<ld>{0, 0, h});
            INFO("a = " << static_cast<double>(a) << " h = " << static_cast<double>(h));
            REQUIRE(std::abs(got - exact) <= 1e-15L * exact);
        }
    // random configurations of every category against adaptive quadrature of h / d^3 over the light
    testing::pcg32 g(3);
    int cases = 0;
    for (auto cat : testing::all_categories)
        for (int i = 0; i < 40; ++i) {
            const auto c = testing::draw(cat, g);
            const auto r = make_rect<ld>(vec_cast<ld>(c.corner), vec_cast<ld>(c.edge_x), vec_cast<ld>(c.edge_y)).value;
            const vec3<ld> p = vec_cast<ld>(c.p);
            const auto f = make_local_frame(r, p);
            if (!f.valid) continue;
            auto dens = [&](ld a, ld b) {
                const ld x = f.x0 + a, y = f.y0 + b, d2 = x * x + y * y + f.h * f.h;
                return f.h / (d2 * std::sqrt(d2));
            };
            auto cosw = [&](ld a, ld b) {
                const ld x = f.x0 + a, y = f.y0 + b, d2 = x * x + y * y + f.h * f.h;
                return f.h * f.h / (d2 * d2);
            };
            const auto xs = testing::graded_breaks(0, r.lx, -f.x0, f.h), ys = testing::graded_breaks(0, r.ly, -f.y0, f.h);
            const auto q = testing::integrate_rectangle(dens, xs, ys, 1e-12L, 0, 4000);
            const auto qc = testing::integrate_rectangle(cosw, xs, ys, 1e-12L, 0, 4000);
            const ld om = solid_angle(r, p), cw = cosine_weighted_solid_angle(r, p);
            INFO(testing::to_string(cat) << " h=" << static_cast<double>(f.h) << " omega=" << static_cast<double>(om));
            REQUIRE(std::abs(om - q.value) <= 1e-9L * q.value + 4 * q.error);
            REQUIRE(std::abs(cw - qc.value) <= 1e-7L * qc.value + 4 * qc.error);
            ++cases;
        }
    std::cout << "[solid angle vs quadrature] " << cases << " visible configurations checked\n";
    REQUIRE(cases > 80);
}

TEST_CASE("irradiance with the light cut by the receiver's horizon", "[analytic]") {
    // unit square light at z = 1 facing down; receiver at the origin
    const auto r = make_rect<ld>({-0.5L, -0.5L, 1}, {0, 1, 0}, {1, 0, 0}).value;
    REQUIRE(r.n.z == Approx(-1.0));
    const vec3<ld> p{0, 0, 0};
    // receiver facing the light: equals the cosine-weighted solid angle
    REQUIRE(std::abs(projected_solid_angle(r, p, vec3<ld>{0, 0, 1}) - cosine_weighted_solid_angle(r, p)) <= 1e-18L);
    // receiver facing away: 0; facing sideways: half of the light by symmetry of |x|
    REQUIRE(projected_solid_angle(r, p, vec3<ld>{0, 0, -1}) == 0);
    auto quad = [&](vec3<ld> n) {
        auto g = [&](ld a, ld b) {
            const vec3<ld> x{-0.5L + b, -0.5L + a, 1};  // uy = +x, ux = +y for this light
            const ld d = length(x);
            return std::max<ld>(0, dot(x / d, n)) / (d * d * d);
        };
        return testing::integrate_rectangle(g, 0, 1, 0, 1, 1e-13L, 0, 20000);
    };
    for (vec3<ld> n : {vec3<ld>{1, 0, 0}, normalize(vec3<ld>{1, 0.3L, 0.2L}), normalize(vec3<ld>{-0.2L, 1, 0.05L})}) {
        const auto q = quad(n);
        REQUIRE(std::abs(projected_solid_angle(r, p, n) - q.value) <= 1e-9L + 4 * q.error);
    }
}

// Independent reference for a light x in [xa, xb], y in [y0, y1] (foot-relative, y0 < 0 < y1) at
// height h: the y integral in closed form, each term a sum of positive parts, then Gauss-Legendre
// in x. With weight (x mx - h mz) / |q| for the receiver normal (mx, 0, mz) (its horizon x = xc
// cuts the light along a line of constant x), or the cosine at the light (mx = 0, mz = -1).
static ld strip_reference(ld xa, ld xb, ld y0, ld y1, ld h, ld mx, ld mz) {
    const auto& g = detail::gauss_legendre01<16>::get();
    ld sum = 0;
    const int panels = 64;
    for (int k = 0; k < panels; ++k) {
        const ld a = xa + (xb - xa) * k / panels, b = xa + (xb - xa) * (k + 1) / panels;
        for (std::size_t i = 0; i < 16; ++i) {
            const ld x = a + (b - a) * g.x[i], D2 = x * x + h * h, D = std::sqrt(D2);
            // int dy / (D^2 + y^2)^2 = [y / (D^2 + y^2) + atan(y / D) / D] / (2 D^2)
            const ld ly = y1 - y0;
            const ld inner = (ly * (D2 - y0 * y1) / ((D2 + y0 * y0) * (D2 + y1 * y1)) + std::atan(ly * D / (D2 + y0 * y1)) / D) / (2 * D2);
            sum += g.w[i] * (b - a) * std::max<ld>(0, x * mx - h * mz) * h * inner;
        }
    }
    return sum;
}

TEST_CASE("irradiance of a far light seen at a grazing angle: no cancellation", "[analytic]") {
    // Lambert's edge terms are ~ 1 / d and cancel to ~ h^2 / d^4 here: before the quadrature
    // fallback, 2.4e-2 relative error in double at d = 1000, h = 1e-3 (5e-5 in long double)
    int cases = 0;
    for (ld d : {30.0L, 1000.0L, 3e4L})
        for (ld hr : {1e-1L, 1e-4L, 1e-7L}) {
            const ld h = d * hr;
            // light [0, 1] x [-0.5, 0.5] in z = 0, facing +z; p at (d, 0.1, h): x in [-d, 1 - d], y in [-0.6, 0.4]
            const vec3<ld> pl{d, 0.1L, h};
            const ld cos_ref = strip_reference(-d, 1 - d, -0.6L, 0.4L, h, 0, -1);
            // a receiver normal whose horizon crosses the light: (mx, 0, mz) with mx x - h mz = 0 at x = 0.5 - d
            const ld mx = -1, mz = (0.5L - d) * mx / h, nm = std::sqrt(mx * mx + mz * mz);
            const vec3<ld> nr{mx / nm, 0, mz / nm};
            const ld e_ref = strip_reference(-d, 1 - d, -0.6L, 0.4L, h, nr.x, nr.z);
            const auto rl = make_rect<ld>({0, -0.5L, 0}, {1, 0, 0}, {0, 1, 0}).value;
            const auto rd = make_rect<double>({0, -0.5, 0}, {1, 0, 0}, {0, 1, 0}).value;
            const vec3<double> pd = vec_cast<double>(pl);
            INFO("d = " << static_cast<double>(d) << " h = " << static_cast<double>(h));
            REQUIRE(std::abs(cosine_weighted_solid_angle(rl, pl) - cos_ref) <= 1e-16L * cos_ref);
            REQUIRE(std::abs(static_cast<ld>(cosine_weighted_solid_angle(rd, pd)) - cos_ref) <= 1e-13L * cos_ref);
            REQUIRE(e_ref > 0);
            // (the problem itself amplifies the rounding of the normal by ~d: x mx - h mz cancels
            // near the horizon, which the rounding moves)
            const ld cond = 64 * d;
            REQUIRE(std::abs(projected_solid_angle(rl, pl, nr) - e_ref) <= cond * std::numeric_limits<ld>::epsilon() * e_ref);
            REQUIRE(std::abs(static_cast<ld>(projected_solid_angle(rd, pd, vec_cast<double>(nr))) - e_ref) <=
                    cond * std::numeric_limits<double>::epsilon() * e_ref);
            ++cases;
        }
    REQUIRE(cases == 9);
}

TEST_CASE("area sampling: pdf, pdf by direction and inverse agree", "[area]") {
    const auto r = make_rect<double>({-0.5, -0.5, 1}, {0, 1, 0}, {1, 0, 0}).value;
    const area_sampler<double> s(r, vec3<double>{0.1, 0.2, 0});
    REQUIRE(s.valid());
    testing::pcg32 g(1);
    for (int i = 0; i < 1000; ++i) {
        const vec2<double> u{g.next_double(), g.next_double()};
        const auto ls = s.sample(u);
        REQUIRE(ls.valid);
        REQUIRE(std::abs(length(ls.wi) - 1) <= 1e-14);
        REQUIRE(std::abs(s.pdf(ls.wi) / ls.pdf - 1) <= 1e-12);
        const auto iu = s.invert(ls.wi);
        REQUIRE(iu.valid);
        REQUIRE(std::abs(iu.u.x - u.x) + std::abs(iu.u.y - u.y) <= 1e-12);
        REQUIRE(length(ls.point - (vec3<double>{0.1, 0.2, 0} + ls.wi * ls.distance)) <= 1e-12);
    }
    // a direction that misses
    REQUIRE(s.pdf(normalize(vec3<double>{1, 0, 0.1})) == 0);
    REQUIRE_FALSE(s.invert(normalize(vec3<double>{1, 0, 0.1})).valid);
}

TEST_CASE("stratified driver visits every stratum once", "[stratify]") {
    const auto r = make_rect<double>({-0.5, -0.5, 1}, {0, 1, 0}, {1, 0, 0}).value;
    const area_sampler<double> s(r, vec3<double>{0, 0, 0});
    int count[4][3] = {};
    double wsum = 0;
    testing::pcg32 g(2);
    sample_stratified(s, 4, 3, [&] { return vec2<double>{g.next_double(), g.next_double()}; },
                      [&](const light_sample<double>& ls, double w) {
                          const int i = static_cast<int>(ls.uv.x * 4), j = static_cast<int>(ls.uv.y * 3);
                          ++count[i][j];
                          wsum += w;
                      });
    for (auto& row : count)
        for (int c : row) REQUIRE(c == 1);
    REQUIRE(wsum == Approx(1.0));
    REQUIRE(stratum(3, 2, 4, 3, vec2<float>{0.99999999f, 0.99999999f}).x < 1.0f);
}

TEST_CASE("branch-free blends choose exactly as select, NaN and signed zeros included", "[value]") {
    using rectsample::detail::blend_mask;
    using rectsample::detail::blend_max;
    auto same_bits = [](auto a, auto b) { return std::memcmp(&a, &b, sizeof a) == 0; };
    auto check = [&](auto zero) {
        using T = decltype(zero);
        const T inf = std::numeric_limits<T>::infinity(), nan = std::numeric_limits<T>::quiet_NaN();
        const T values[] = {T(0), -T(0), T(1), T(-2.5), T(1e-30), -T(1e30), inf, -inf, nan,
                            std::numeric_limits<T>::denorm_min(), std::numeric_limits<T>::max()};
        int cases = 0;
        for (T a : values)
            for (T b : values) {
                const T x = T(3), y = -T(7);
                CHECK(same_bits(blend_mask<T>::less(a, b)(x, y), rectsample::select<T>(a < b, x, y)));
                CHECK(same_bits(blend_mask<T>::less_equal(a, b)(x, y), rectsample::select<T>(a <= b, x, y)));
                CHECK(same_bits(blend_max(a, b), rectsample::vmax(a, b)));
                ++cases;
            }
        return cases;
    };
    CHECK(check(0.0f) == 121);
    CHECK(check(0.0) == 121);
}
