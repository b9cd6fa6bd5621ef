// The renderer's BRDFs (brdf.hpp): reciprocity, energy, and that sample() draws the density
// pdf() reports (label "render").
#include "../brdf.hpp"

#include <catch2/catch.hpp>
#include <rectsample/testing/rng.hpp>

#include <cmath>
#include <cstdio>

namespace {
/// uniform() and uniform2() in [0, 1) over the library's test generator
struct rng_t {
    rectsample::testing::pcg32 g;
    explicit rng_t(std::uint64_t seed) : g(seed) {}
    float uniform() { return g.next_float(); }
    rsr::v2 uniform2() {
        const float a = uniform();
        return {a, uniform()};
    }
};
using rsr::brdf_model;
using rsr::shading_brdf;
using rsr::v2;
using rsr::v3;
constexpr float pi = 3.14159265358979323846f;

v3 from_angles(float theta, float phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}
float lum(const v3& c) { return (c.x + c.y + c.z) / 3.f; }

struct estimate {
    double mean = 0, se = 0;
};
/// Mean and standard error of n draws of f().
template <class F>
estimate mc(int n, F&& f) {
    double s = 0, s2 = 0;
    for (int i = 0; i < n; ++i) {
        const double x = f();
        s += x;
        s2 += x * x;
    }
    estimate e;
    e.mean = s / n;
    e.se = std::sqrt(std::max(s2 / n - e.mean * e.mean, 0.0) / n);
    return e;
}
}  // namespace

TEST_CASE("gltf BRDF: reciprocal, and zero below the shading hemisphere", "[brdf]") {
    rng_t rng(11);
    const v3 n{0.f, 0.f, 1.f};
    int cases = 0;
    for (int i = 0; i < 2000; ++i) {
        const v3 base{rng.uniform(), rng.uniform(), rng.uniform()};
        const float metal = rng.uniform(), rough = 0.05f + 0.95f * rng.uniform();
        const v3 a = from_angles(1.5f * rng.uniform(), 2 * pi * rng.uniform());
        const v3 b = from_angles(1.5f * rng.uniform(), 2 * pi * rng.uniform());
        const v3 fab = shading_brdf(brdf_model::gltf, base, metal, rough, n, a).eval(b);
        const v3 fba = shading_brdf(brdf_model::gltf, base, metal, rough, n, b).eval(a);
        CHECK(std::abs(fab.x - fba.x) <= 1e-4f * std::max(fab.x, 1.f));
        CHECK(std::abs(fab.z - fba.z) <= 1e-4f * std::max(fab.z, 1.f));
        const v3 below{b.x, b.y, -b.z};
        const shading_brdf s(brdf_model::gltf, base, metal, rough, n, a);
        CHECK(rsr::is_black(s.eval(below)));
        CHECK(s.pdf(below) == 0.f);
        ++cases;
    }
    CHECK(cases == 2000);
}

TEST_CASE("gltf BRDF: a white surface reflects at most what it receives, and its sampling is its pdf", "[brdf]") {
    // integral of f cos over the hemisphere (white furnace) two ways: importance sampling through
    // sample()/pdf() and uniform hemisphere sampling; the fraction of sample() directions above the
    // horizon against the integral of pdf() by uniform sampling (pdf() is sample()'s density)
    rng_t rng(5);
    const v3 n{0.f, 0.f, 1.f}, white{1.f, 1.f, 1.f};
    int configs = 0;
    for (float metal : {0.f, 0.5f, 1.f})
        for (float rough : {0.3f, 0.6f, 1.f})
            for (float theta_o : {0.f, 0.8f, 1.35f}) {
                const v3 wo = from_angles(theta_o, 0.3f);
                const shading_brdf s(brdf_model::gltf, white, metal, rough, n, wo);
                constexpr int N = 100000;
                int drawn = 0;
                const estimate is = mc(N, [&] {
                    v3 wi;
                    const v2 u = rng.uniform2();
                    if (!s.sample(u, rng.uniform(), wi)) return 0.0;
                    ++drawn;
                    const float p = s.pdf(wi);
                    REQUIRE(p > 0.f);
                    return double(lum(s.eval(wi)) * rectsample::dot(n, wi) / p);
                });
                const estimate un = mc(N, [&] {
                    const v2 u = rng.uniform2();
                    const float z = u.x, r = std::sqrt(std::max(0.f, 1.f - z * z)), phi = 2 * pi * u.y;
                    const v3 wi{r * std::cos(phi), r * std::sin(phi), z};
                    return double(lum(s.eval(wi)) * z * 2 * pi);
                });
                const estimate mass = mc(N, [&] {
                    const v2 u = rng.uniform2();
                    const float z = u.x, r = std::sqrt(std::max(0.f, 1.f - z * z)), phi = 2 * pi * u.y;
                    return double(s.pdf({r * std::cos(phi), r * std::sin(phi), z}) * 2 * pi);
                });
                const double frac = double(drawn) / N, frac_se = std::sqrt(frac * (1 - frac) / N);
                INFO("metallic " << metal << " roughness " << rough << " theta_o " << theta_o << ": E " << is.mean
                                 << " +- " << is.se << " (importance), " << un.mean << " +- " << un.se
                                 << " (uniform); mass " << mass.mean << " +- " << mass.se << ", drawn " << frac);
                CHECK(std::abs(is.mean - un.mean) <= 4 * std::hypot(is.se, un.se));
                CHECK(std::abs(mass.mean - frac) <= 4 * std::hypot(mass.se, frac_se));
                // energy: the metal lobe (single-scattering GGX, F <= 1) conserves it; the
                // specification's dielectric fresnel_mix (weights 1 - F(v.h) and F(v.h) per
                // half vector) gains energy at grazing views: measured 1.18 (metallic 0) and 1.05
                // (metallic 0.5) at theta_o = 1.35 rad, 1.002 at 0.8 (roughness 0.3); <= 1 at normal incidence
                // (a property of the model: the two integrals agree, so not of the sampling)
                if (metal == 1.f || theta_o == 0.f) CHECK(is.mean <= 1.0 + 4 * is.se);
                CHECK(is.mean <= 1.25);
                CHECK(is.mean >= 0.25);
                if (metal == 1.f && rough == 1.f && theta_o == 0.f) {
                    // alpha = 1: D = 1 / pi, V = 1 / (2 (n.l + n.v)), so at normal incidence
                    // E = integral_0^1 mu / (1 + mu) dmu = 1 - ln 2
                    CHECK(std::abs(is.mean - (1 - std::log(2.0))) <= 4 * is.se);
                    CHECK(std::abs(un.mean - (1 - std::log(2.0))) <= 4 * un.se);
                }
                ++configs;
            }
    CHECK(configs == 27);
}

TEST_CASE("gltf BRDF: a white mirror-like metal keeps nearly all energy; lambert is base / pi", "[brdf]") {
    rng_t rng(3);
    const v3 n{0.f, 0.f, 1.f};
    const shading_brdf m(brdf_model::gltf, {1.f, 1.f, 1.f}, 1.f, 0.1f, n, from_angles(0.3f, 0.f));
    const estimate e = mc(200000, [&] {
        v3 wi;
        if (!m.sample(rng.uniform2(), rng.uniform(), wi)) return 0.0;
        return double(lum(m.eval(wi)) * rectsample::dot(n, wi) / m.pdf(wi));
    });
    INFO("white metal, roughness 0.1: " << e.mean << " +- " << e.se);
    CHECK(e.mean > 0.97);
    CHECK(e.mean <= 1.0 + 4 * e.se);
    const v3 base{0.2f, 0.5f, 0.8f};
    const shading_brdf l(brdf_model::lambert, base, 0.f, 1.f, n, from_angles(0.5f, 1.f));
    const v3 wi = from_angles(0.7f, 2.f);
    CHECK(l.eval(wi).y == Approx(0.5f / pi));
    CHECK(l.pdf(wi) == Approx(std::cos(0.7f) / pi));
    CHECK(!l.black());
    CHECK(shading_brdf(brdf_model::lambert, {0.f, 0.f, 0.f}, 0.f, 1.f, n, wi).black());
    CHECK(!shading_brdf(brdf_model::gltf, {0.f, 0.f, 0.f}, 0.f, 1.f, n, wi).black());  // F0 = 0.04 remains
}
