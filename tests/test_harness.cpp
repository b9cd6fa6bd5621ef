// The checks themselves: each must catch the kind of broken sampler it exists for, and the
// statistics underneath must be right. (A check that cannot fail proves nothing.)
#include <catch2/catch.hpp>

#include <rectsample/testing/adapters.hpp>
#include <rectsample/testing/chi2.hpp>

#include <cmath>

using namespace rectsample;
using namespace rectsample::testing;

namespace {
// Broken on purpose, each in one way.
enum class flaw { pdf_scaled, warped_map, nan_pdf, off_light, lost_edge, bent_direction };

template <class T, flaw F>
struct broken_sampler {
    using scalar = T;
    area_sampler<T> base;
    light_sample<T> sample(const vec2<T>& u) const {
        vec2<T> v = u;
        if constexpr (F == flaw::warped_map) v.x = u.x * u.x;  // non-uniform points, uniform pdf reported
        light_sample<T> s = base.sample(v);
        if constexpr (F == flaw::pdf_scaled) s.pdf *= T(1.05);
        if constexpr (F == flaw::nan_pdf)
            if (u.x < T(0.01)) s.pdf = std::numeric_limits<T>::quiet_NaN();
        if constexpr (F == flaw::off_light) s.point = s.point + s.wi * T(0.01);
        if constexpr (F == flaw::bent_direction) s.wi = normalize(s.wi + vec3<T>{T(0), T(1e-3), T(0)});
        if constexpr (F == flaw::lost_edge)
            if (u.x > T(0.9)) s.valid = false;
        return s;
    }
    T pdf(const vec3<T>& w) const {
        T p = base.pdf(w);
        if constexpr (F == flaw::pdf_scaled) p *= T(1.05);
        return p;
    }
};

template <flaw F>
struct broken_adapter {
    static constexpr const char* name = "broken";
    static constexpr bool has_inverse = false;
    static constexpr bool unbiased = true;
    template <class C, class Target = C>
    broken_sampler<C, F> make(const rect<C>& l, const vec3<C>& p, const vec3<C>&) const {
        return {area_sampler<C>(l, p)};
    }
};

stress_options small() {
    stress_options o;
    o.configs = 60;
    o.samples = 300;
    o.bias_configs = 30;
    o.bias_samples = 20000;
    return o;
}
}  // namespace

TEST_CASE("a pdf 5% too high is caught by the density, bias and integral checks", "[harness]") {
    const auto r = run_stress<double>(broken_adapter<flaw::pdf_scaled>{}, category::typical, small());
    INFO(format_table(&r, 1));
    // every sample, but those on the border of [0,1)^2 (measure zero: not evaluable when off)
    REQUIRE(r.pdf_off_1e2 + r.reference_invalid == r.valid_samples);
    REQUIRE(r.pdf_off_1e2 >= r.valid_samples * 9 / 10);
    REQUIRE(r.integral_off == r.integral_tested);
    REQUIRE(r.bias_flags_solid_angle > r.bias_configs / 2);
}

TEST_CASE("points drawn from another density than reported are caught", "[harness]") {
    const auto r = run_stress<double>(broken_adapter<flaw::warped_map>{}, category::typical, small());
    INFO(format_table(&r, 1));
    REQUIRE(r.pdf_off_1e2 > r.valid_samples / 2);
    REQUIRE(r.bias_flags_cosine + r.bias_flags_irradiance > 0);
    const auto c = run_chi2<double>(broken_adapter<flaw::warped_map>{}, category::typical);
    REQUIRE(c.failed == c.tests);
    REQUIRE(c.report.find("observed") != std::string::npos);
}

TEST_CASE("NaN pdfs and points off the light are hard failures", "[harness]") {
    const auto a = run_stress<float>(broken_adapter<flaw::nan_pdf>{}, category::typical, small());
    REQUIRE(a.nan_pdf > 0);
    REQUIRE(a.hard_failures() > 0);
    const auto b = run_stress<float>(broken_adapter<flaw::off_light>{}, category::typical, small());
    REQUIRE(b.off_rect == b.valid_samples);
    // a direction 1e-3 off the point (the point itself on the light): also hard
    const auto c = run_stress<float>(broken_adapter<flaw::bent_direction>{}, category::typical, small());
    INFO(format_table(&c, 1));
    REQUIRE(c.off_rect == 0);
    REQUIRE(c.geometry_off >= c.valid_samples * 99 / 100);  // (all but wi nearly along the bend)
    REQUIRE(c.hard_failures() == c.geometry_off);
}

TEST_CASE("missing part of the light is caught as bias and by chi-square", "[harness]") {
    const auto r = run_stress<double>(broken_adapter<flaw::lost_edge>{}, category::typical, small());
    INFO(format_table(&r, 1));
    REQUIRE(r.invalid_visible > 0);
    REQUIRE(r.bias_flags_solid_angle > 0);
    const auto c = run_chi2<double>(broken_adapter<flaw::lost_edge>{}, category::typical);
    REQUIRE(c.failed == c.tests);
}

TEST_CASE("statistics: chi-square tail, normal quantile, Sidak", "[harness][stats]") {
    // reference values (R: pchisq(x, k, lower.tail = FALSE))
    REQUIRE(chi2_survival(3.84145882069412, 1) == Approx(0.05).epsilon(1e-9));
    REQUIRE(chi2_survival(18.3070380532751, 10) == Approx(0.05).epsilon(1e-9));
    REQUIRE(chi2_survival(100, 100) == Approx(0.481191).epsilon(1e-5));
    REQUIRE(chi2_survival(0.5, 3) == Approx(0.918891).epsilon(1e-5));
    REQUIRE(normal_two_sided_quantile(0.05) == Approx(1.959964).epsilon(1e-6));
    REQUIRE(normal_two_sided(4.0) == Approx(6.334248e-05).epsilon(1e-5));
    REQUIRE(sidak(0.01, 1) == Approx(0.01));
    REQUIRE(sidak(0.01, 100) == Approx(1.00503e-4).epsilon(1e-4));
}

TEST_CASE("bias test: heavy tails are not flagged, real bias is", "[harness][stats]") {
    // X = 1/q with probability q, else 0: E[X] = 1, E[X^2] = 1/q, sup X = 1/q. With n = 1000 and
    // q = 1e-4, two hits (mean 20) happen with probability 0.47%: the normal approximation calls
    // it z = 6 (p ~ 1e-9); the distribution-free bound knows better.
    const bias_verdict two_hits = bias_test(20, 1, 1e4L, 1e4L, 1000, 0);
    REQUIRE(two_hits.z > 4);
    REQUIRE(two_hits.tail_p > 1e-3);
    REQUIRE_FALSE(two_hits.flagged);
    // a light-tailed estimator off by 10 standard errors is flagged, one within 1 is not
    const bias_verdict off = bias_test(1.01L, 1.0L, 1.0L + 0.01L, 2.0L, 10000, 0);
    REQUIRE(off.z == Approx(10.0).epsilon(1e-6));
    REQUIRE(off.flagged);
    const bias_verdict fine = bias_test(1.001L, 1.0L, 1.0L + 0.01L, 2.0L, 10000, 0);
    REQUIRE_FALSE(fine.flagged);
    // below the mean, the sub-Gaussian bound of non-negative variables: far too low is flagged
    const bias_verdict low = bias_test(0.9L, 1.0L, 1.0L + 0.01L, 2.0L, 10000, 0);
    REQUIRE(low.flagged);
}

TEST_CASE("quadrature resolves a peak of width 1e-6 when split at it", "[harness][quadrature]") {
    const long double h = 1e-6L;
    auto g = [&](long double a, long double b) {
        const long double x = a - 0.3L, y = b - 0.4L, d2 = x * x + y * y + h * h;
        return h / (d2 * std::sqrt(d2));  // solid angle density of the plane under a point at height h
    };
    const auto xs = graded_breaks(0, 1, 0.3L, h), ys = graded_breaks(0, 1, 0.4L, h);
    const auto q = integrate_rectangle(g, xs, ys, 1e-10L, 0, 4000);
    const auto r = make_rect<long double>({0, 0, 0}, {1, 0, 0}, {0, 1, 0}).value;
    const long double exact = solid_angle(r, vec3<long double>{0.3L, 0.4L, h});
    REQUIRE(std::abs(q.value - exact) <= 1e-9L * exact);
    REQUIRE(q.error >= std::abs(q.value - exact));  // the error estimate is conservative
}
