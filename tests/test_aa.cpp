// Tests of aa.hpp: Angular Approximation (memo sec. 3.1, eq. 2, sec. 3.4).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <rectsample/aa.hpp>
#include <rectsample/analytic.hpp>

#include "front_side.hpp"

using namespace rectsample;
using LD = long double;

namespace {

using test::scene;

// E over the jitter of AA's estimate of int cos theta' dw: sum_k cos(p_k) w_k, averaged
double aa_estimate(const aa_sampler<double>& S, const vec3<double>& nf, int reps, std::mt19937_64& g) {
    std::uniform_real_distribution<double> U(0, 1);
    double m = 0;
    for (int r = 0; r < reps; ++r)
        for (int i = 0; i < S.nx(); ++i)
            for (int j = 0; j < S.nx(); ++j) {
                const aa_sample<double> s = S.sample(i, j, {U(g), U(g)});
                m += -dot(s.ls.wi, nf) * s.weight;
            }
    return m / reps;
}

}  // namespace

TEST_CASE("aa: bias decreases with n toward 0; aa-memo tends to (pi/4) Omega / int cos", "[aa][bias]") {
    std::mt19937_64 g(11);
    const int ns[] = {1, 4, 16, 64, 256};
    double mean_abs[5] = {}, memo_err[5] = {};
    const int ncfg = 8;
    for (int c = 0; c < ncfg; ++c) {
        const scene s = test::draw_front("typical", g);
        const rect<LD> rl = rect_cast<LD>(s.light);
        const double exact = double(cosine_weighted_solid_angle(rl, vec_cast<LD>(s.p)));
        const double omega = double(solid_angle(rl, vec_cast<LD>(s.p)));
        // aa-memo's weight -> pi R^2 / d^2 with the inscribed R = min(dx, dy) / 2: the estimate tends
        // to (pi/4) (min / max side) Omega, whatever n is
        const double aspect = std::min(s.light.lx, s.light.ly) / std::max(s.light.lx, s.light.ly);
        const double memo_limit = 0.78539816339744831 * aspect * omega / exact;
        const vec3<double> nf = make_local_frame(s.light, s.p).nf;
        for (int k = 0; k < 5; ++k) {
            const int n = ns[k];
            const int reps = std::max(1, 65536 / (n * n));
            const aa_sampler<double> A(s.light, s.p, n);
            const aa_sampler<double> M(s.light, s.p, n, aa_params::literal<double>());
            REQUIRE(A.valid());
            REQUIRE_FALSE(A.taylor_regime());
            mean_abs[k] += std::abs(aa_estimate(A, nf, reps, g) / exact - 1) / ncfg;
            memo_err[k] = std::max(memo_err[k], std::abs(aa_estimate(M, nf, reps, g) / exact / memo_limit - 1));
        }
    }
    for (int k = 0; k < 5; ++k)
        INFO("n = " << ns[k] << ": aa mean |bias| " << mean_abs[k] << ", aa-memo vs its limit " << memo_err[k]);
    // aa: decreasing (O(1/n^2) once the cells are small), and small at n = 256
    for (int k = 1; k < 5; ++k) REQUIRE(mean_abs[k] <= 0.7 * mean_abs[k - 1]);
    REQUIRE(mean_abs[4] <= 1e-3);
    // aa-memo converges, but to (pi/4) Omega / int cos, not to 1
    REQUIRE(memo_err[4] <= 1e-2);
}

TEST_CASE("aa: ls.pdf is the exact density of the jittered samples", "[aa][pdf]") {
    std::mt19937_64 g(12);
    std::uniform_real_distribution<double> U(0.01, 0.99);
    int checked = 0;
    for (int c = 0; c < 100; ++c) {
        const scene s = test::draw_front("typical", g);
        const aa_sampler<double> A(s.light, s.p, 1 + c % 7);
        const area_sampler<double> B(s.light, s.p);
        for (int k = 0; k < 4; ++k) {
            const int i = k % A.nx(), j = (k * 3) % A.nx();
            const aa_sample<double> a = A.sample(i, j, {U(g), U(g)});
            REQUIRE(a.ls.valid);
            // the union of the jittered cells is uniform in area: the area pdf at that direction
            REQUIRE(std::abs(a.ls.pdf / B.pdf(a.ls.wi) - 1) <= 1e-9);
            REQUIRE(std::abs(A.pdf(a.ls.wi) / a.ls.pdf - 1) <= 1e-9);
            REQUIRE(std::isfinite(a.weight));
            REQUIRE(a.weight > 0);
            const light_inverse<double> inv = A.invert(a.ls.wi);
            REQUIRE(inv.valid);
            const light_sample<double> back = A.sample(inv.u);
            REQUIRE(length(back.wi - a.ls.wi) <= 1e-9);
            ++checked;
        }
    }
    REQUIRE(checked == 400);
}

TEST_CASE("aa: sec. 3.4 fallback for small lights gives the exact area weights (unbiased)", "[aa][taylor]") {
    const auto r = make_rect(vec3<double>{0, 0, 0}, vec3<double>{1e-4, 0, 0}, vec3<double>{0, 2e-4, 0}).value;
    const vec3<double> p{1, 2, 5};
    for (const aa_params prm : {aa_params::defaults<float>(), aa_params::literal<float>()}) {
        const aa_sampler<double> A(r, p, 4, prm);
        REQUIRE(A.taylor_regime());
        std::mt19937_64 g(13);
        const double exact = double(cosine_weighted_solid_angle(rect_cast<LD>(r), vec_cast<LD>(p)));
        REQUIRE(std::abs(aa_estimate(A, {0, 0, 1}, 200, g) / exact - 1) <= 1e-6);
        const aa_sample<double> s = A.sample(1, 2, {0.3, 0.7});
        REQUIRE(std::abs(s.weight * 16 * s.ls.pdf - 1) <= 1e-12);
    }
    // a unit light nearby is not in the fallback
    const auto u = make_rect(vec3<double>{0, 0, 0}, vec3<double>{1, 0, 0}, vec3<double>{0, 1, 0}).value;
    REQUIRE_FALSE(aa_sampler<double>(u, p, 4).taylor_regime());
}

TEST_CASE("aa: eq. 2 evaluated without cancellation", "[aa][precision]") {
    // one cell, on-axis: omega = 2 pi (1 - 1 / sqrt(1 + r^2)) with r = R / d; for aa R^2 = A / pi
    const auto r = make_rect(vec3<float>{-0.5f, -0.5f, 0}, vec3<float>{1, 0, 0}, vec3<float>{0, 1, 0}).value;
    for (const float d : {0.5f, 10.f, 300.f}) {
        aa_params prm = aa_params::defaults<float>();
        prm.taylor = 0;  // keep the disk even where the light is small
        const aa_sampler<float> A(r, {0, 0, d}, 1, prm);
        const double R2 = 1.0 / 3.14159265358979323846, dd = double(d);
        const double ref = 2 * 3.14159265358979323846 * R2 / (dd * dd) /
                           (std::sqrt(1 + R2 / (dd * dd)) * (1 + std::sqrt(1 + R2 / (dd * dd))));
        const float w = A.sample(0, 0, {0.5f, 0.5f}).weight;  // on-axis: obliquity 1
        REQUIRE(std::abs(double(w) / ref - 1) <= 1e-5);
    }
}

TEMPLATE_TEST_CASE("aa: bad input gives valid = false, weight 0, pdf 0, no NaN", "[aa][bad]", float, double) {
    using T = TestType;
    const auto r = make_rect(vec3<T>{0, 0, 0}, vec3<T>{1, 0, 0}, vec3<T>{0, 1, 0}).value;
    const T nan = std::numeric_limits<T>::quiet_NaN();
    const rect<T> zero{};
    struct bad {
        rect<T> light;
        vec3<T> p;
        int n;
    };
    const bad cases[] = {{r, {T(0.5), T(0.5), T(-1)}, 4},
                         {r, {T(0.5), T(0.5), T(0)}, 4},
                         {r, {nan, T(0), T(1)}, 4},
                         {zero, {T(0), T(0), T(1)}, 4},
                         {r, {T(0.5), T(0.5), T(1)}, 0}};
    for (const bad& b : cases) {
        for (const bool memo : {false, true}) {
            aa_params prm = aa_params::defaults<T>();
            prm.memo = memo;
            const aa_sampler<T> A(b.light, b.p, b.n, prm);
            REQUIRE_FALSE(A.valid());
            const aa_sample<T> s = A.sample(0, 0, {T(0.5), T(0.5)});
            REQUIRE_FALSE(s.ls.valid);
            REQUIRE(s.weight == T(0));
            REQUIRE(s.ls.pdf == T(0));
            REQUIRE(std::isfinite(s.ls.point.x + s.ls.wi.x));
            REQUIRE_FALSE(A.sample({T(0.2), T(0.4)}).valid);
            REQUIRE(A.pdf({T(0), T(0), T(-1)}) == T(0));
            REQUIRE_FALSE(A.invert({T(0), T(0), T(-1)}).valid);
        }
    }
    const aa_sampler<T> A(r, {T(0.5), T(0.5), T(1)}, 3);
    REQUIRE_FALSE(A.sample(3, 0, {T(0.5), T(0.5)}).ls.valid);
    REQUIRE(A.sample(3, 0, {T(0.5), T(0.5)}).weight == T(0));
}
