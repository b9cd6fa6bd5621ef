// The cost floors of benchmarks/dev/floor.hpp compute the maps they stand for: in double on the
// typical category, where the textbook evaluations are accurate, sr-floor's samples are sr's and
// as-floor's are as-progressive's (the same u -> the same point, the same pdf). A floor that
// skipped work would time less than the map costs, and docs/performance.md's argument from it
// ("A floor for the remaining targets") would not hold.
#include "../benchmarks/dev/floor.hpp"

#include <rectsample/as.hpp>
#include <rectsample/sr.hpp>
#include <rectsample/testing/rng.hpp>
#include <rectsample/testing/stress_bank.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace rectsample;
using namespace rectsample::testing;

namespace {
struct agreement {
    int compared = 0;
    double point = 0, pdf = 0;  ///< worst |point difference| / light diagonal, worst relative pdf difference
};

template <class Floor, class Method, class Use>
agreement compare(Use use) {
    agreement a;
    pcg32 g(7, 11);
    for (int i = 0; i < 20000; ++i) {  // (about half of the typical draws see the light)
        const typed_configuration<double> t = convert<double>(draw(category::typical, g));
        const vec2<double> u{uniform01<double>(g), uniform01<double>(g)};
        if (!t.ok) continue;
        const Method m(t.light, t.p);
        const Floor f(t.light, t.p);
        if (!use(m)) continue;
        const light_sample<double> sm = m.sample(u), sf = f.sample(u);
        REQUIRE(sf.valid == sm.valid);
        if (!sm.valid) continue;
        ++a.compared;
        const vec3<double> d = sf.point - sm.point;
        const double diag = std::sqrt(t.light.lx * t.light.lx + t.light.ly * t.light.ly);
        a.point = std::max(a.point, std::sqrt(dot(d, d)) / diag);
        a.pdf = std::max(a.pdf, std::abs(sf.pdf / sm.pdf - 1));
        a.pdf = std::max(a.pdf, std::abs(f.pdf(sm.wi) / m.pdf(sm.wi) - 1));
    }
    return a;
}
}  // namespace

TEST_CASE("sr-floor samples Urena's map: sr's points and pdf in double (typical)", "[floor]") {
    // sr's regimes other than the map itself (sec. 3.3, 3.4) are left out: the floor has none
    const agreement a = compare<bench::sr_floor_sampler<double>, sr_sampler<double>>(
        [](const sr_sampler<double>& s) { return s.valid() && !s.taylor_regime() && !s.identity_regime(); });
    INFO("compared " << a.compared << " samples; worst point " << a.point << " of the diagonal, pdf " << a.pdf);
    CHECK(a.compared > 8000);
    CHECK(a.point < 1e-5);  // measured 1.6e-6: the textbook form's own rounding in double
    CHECK(a.pdf < 1e-12);
}

TEST_CASE("sr-floor-plain samples Urena's map too (double, typical)", "[floor]") {
    const agreement a = compare<bench::sr_floor_sampler<double, true>, sr_sampler<double>>(
        [](const sr_sampler<double>& s) { return s.valid() && !s.taylor_regime() && !s.identity_regime(); });
    INFO("compared " << a.compared << " samples; worst point " << a.point << " of the diagonal, pdf " << a.pdf);
    CHECK(a.compared > 8000);
    CHECK(a.point < 1e-5);
    CHECK(a.pdf < 1e-9);
}

TEST_CASE("as-floor samples the memo's eq. (1): as-progressive's points and pdf in double (typical)", "[floor]") {
    // where as-progressive uses its equiangular map in both dimensions (no uniform fallback)
    const agreement a = compare<bench::as_floor_sampler<double>, as_progressive_sampler<double>>(
        [](const as_progressive_sampler<double>& s) { return s.valid() && !s.uniform_x() && !s.uniform_y(); });
    INFO("compared " << a.compared << " samples; worst point " << a.point << " of the diagonal, pdf " << a.pdf);
    CHECK(a.compared > 8000);
    CHECK(a.point < 1e-12);
    CHECK(a.pdf < 1e-12);
}
