// Randomised properties with shrinking (rapidcheck): on failure it prints a minimal configuration.
#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <rectsample/analytic.hpp>
#include <rectsample/area.hpp>

#include <atomic>
#include <cmath>
#include <iostream>

using namespace rectsample;

namespace {
// A light and a point as generated values: extents and positions over many orders of magnitude.
struct scene {
    double cx, cy, cz, nx, ny, nz, rot, a, b, px, py, pz;
};
rc::Gen<double> in(double lo, double hi) {
    return rc::gen::map(rc::gen::inRange(0, 1 << 30), [lo, hi](int k) { return lo + (hi - lo) * k / double(1 << 30); });
}
rc::Gen<scene> scenes() {
    return rc::gen::build<scene>(rc::gen::set(&scene::cx, in(-5, 5)), rc::gen::set(&scene::cy, in(-5, 5)),
                                 rc::gen::set(&scene::cz, in(-5, 5)), rc::gen::set(&scene::nx, in(-1, 1)),
                                 rc::gen::set(&scene::ny, in(-1, 1)), rc::gen::set(&scene::nz, in(-1, 1)),
                                 rc::gen::set(&scene::rot, in(0, 6.28)), rc::gen::set(&scene::a, in(-4, 4)),
                                 rc::gen::set(&scene::b, in(-4, 4)), rc::gen::set(&scene::px, in(-5, 5)),
                                 rc::gen::set(&scene::py, in(-5, 5)), rc::gen::set(&scene::pz, in(-5, 5)));
}
bool build(const scene& s, rect<double>& r, vec3<double>& p) {
    vec3<double> n{s.nx, s.ny, s.nz};
    if (!(length(n) > 1e-3)) return false;
    n = normalize(n);
    const vec3<double> h = std::abs(n.x) < 0.9 ? vec3<double>{1, 0, 0} : vec3<double>{0, 1, 0};
    const vec3<double> t1 = normalize(cross(h, n)), t2 = cross(n, t1);
    const vec3<double> e1 = t1 * std::cos(s.rot) + t2 * std::sin(s.rot), e2 = cross(n, e1);
    const double a = std::pow(10.0, s.a), b = std::pow(10.0, s.b);
    const auto rr = make_rect_centered<double>({s.cx, s.cy, s.cz}, e1, e2, a / 2, b / 2);
    if (!rr.ok()) return false;
    r = rr.value;
    p = {s.px, s.py, s.pz};
    return true;
}
std::atomic<int> exercised{0};
}  // namespace

TEST_CASE("rapidcheck: area sample, pdf by direction and inverse agree", "[area][rapidcheck]") {
    exercised = 0;
    rc::prop("sample().pdf == pdf(sample().wi) and invert(sample(u).wi) == u", [] {
        const scene s = *scenes();
        const double u1 = *in(0, 1), u2 = *in(0, 1);
        rect<double> r;
        vec3<double> p;
        RC_PRE(build(s, r, p));
        const area_sampler<double> smp(r, p);
        const auto ls = smp.sample({u1, u2});
        RC_ASSERT(std::isfinite(ls.pdf));
        RC_ASSERT(ls.pdf >= 0);
        if (!ls.valid) {
            RC_ASSERT(ls.pdf == 0);
            return;
        }
        const double q = smp.pdf(ls.wi);
        RC_ASSERT(std::abs(q / ls.pdf - 1) <= 1e-6);
        const auto iu = smp.invert(ls.wi);
        RC_ASSERT(iu.valid);
        RC_ASSERT(std::abs(iu.u.x - u1) <= 1e-5);
        RC_ASSERT(std::abs(iu.u.y - u2) <= 1e-5);
        ++exercised;
    });
    std::cout << "[rapidcheck area] " << exercised << " valid cases exercised\n";
    REQUIRE(exercised > 10);
}

TEST_CASE("rapidcheck: 0 <= projected solid angle <= solid angle <= 2 pi", "[analytic][rapidcheck]") {
    exercised = 0;
    rc::prop("analytic bounds", [] {
        const scene s = *scenes();
        rect<double> r;
        vec3<double> p;
        RC_PRE(build(s, r, p));
        const vec3<double> n = normalize(vec3<double>{*in(-1, 1), *in(-1, 1), *in(-1, 1) + 1e-3});
        const rect<long double> rl = rect_cast<long double>(r);
        const vec3<long double> pl = vec_cast<long double>(p), nl = vec_cast<long double>(n);
        const long double om = solid_angle(rl, pl), ps = projected_solid_angle(rl, pl, nl),
                          cw = cosine_weighted_solid_angle(rl, pl);
        RC_ASSERT(om >= 0);
        RC_ASSERT(om <= 2 * 3.14159265358979323846L * (1 + 1e-15L));
        RC_ASSERT(ps >= 0);
        RC_ASSERT(ps <= om * (1 + 1e-12L) + 1e-300L);
        RC_ASSERT(cw <= om * (1 + 1e-12L) + 1e-300L);
        RC_ASSERT(ps <= 3.14159265358979323846L * (1 + 1e-12L));
        ++exercised;
    });
    std::cout << "[rapidcheck analytic] " << exercised << " cases exercised\n";
    REQUIRE(exercised > 10);
}
