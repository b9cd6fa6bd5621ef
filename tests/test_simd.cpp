// The area sampler and the analytic solid angle on std::experimental::native_simd<float>,
// lane by lane against the scalar code (built with -march=x86-64-v3: 8 lanes).
#include <catch2/catch.hpp>

#include <rectsample/analytic.hpp>
#include <rectsample/area.hpp>
#include <rectsample/simd.hpp>
#include <rectsample/testing/stress_bank.hpp>

#include <iostream>

using namespace rectsample;
using P = std::experimental::native_simd<float>;
constexpr std::size_t W = P::size();

namespace {
template <class F> P gather(F&& f) {
    P v;
    for (std::size_t i = 0; i < W; ++i) v[i] = f(i);
    return v;
}
template <class F> vec3<P> gather3(F&& f) {
    return {gather([&](std::size_t i) { return f(i).x; }), gather([&](std::size_t i) { return f(i).y; }),
            gather([&](std::size_t i) { return f(i).z; })};
}
// a few ulps: the packet and scalar paths may contract a*b+c into FMAs differently
bool same(float a, float b) { return a == b || std::abs(a - b) <= 1e-6f * std::max(std::abs(a), std::abs(b)); }
}  // namespace

TEST_CASE("area sampler and solid angle: packet lanes equal scalar results", "[simd]") {
    std::cout << "[simd] native_simd<float> has " << W << " lanes\n";
    testing::pcg32 g(11);
    int lanes = 0, valid_lanes = 0;
    for (int round = 0; round < 400; ++round) {
        // one light for the packet, a different shading point (and category) per lane
        const auto cat = testing::all_categories[static_cast<std::size_t>(round) % 5];
        const auto c0 = testing::draw(cat, g);
        const auto light = testing::convert<float>(c0).light;
        std::array<vec3<float>, 16> pts{};
        std::array<vec2<float>, 16> us{};
        for (std::size_t i = 0; i < W; ++i) {
            pts[i] = testing::convert<float>(testing::draw(cat, g)).p;
            if (i % 3 == 0) pts[i] = testing::convert<float>(c0).p;
            us[i] = {g.next_float(), g.next_float()};
        }
        const rect<P> lp = rect_cast<P>(light);
        const vec3<P> pp = gather3([&](std::size_t i) { return pts[i]; });
        const vec2<P> up{gather([&](std::size_t i) { return us[i].x; }), gather([&](std::size_t i) { return us[i].y; })};
        const area_sampler<P> sp(lp, pp);
        const auto lsp = sp.sample(up);
        const P pdfp = sp.pdf(lsp.wi);
        const auto invp = sp.invert(lsp.wi);
        const auto iuvp = sp.invert(lsp.wi, lsp.uv);
        const P omp = solid_angle(lp, pp);
        for (std::size_t i = 0; i < W; ++i) {
            const area_sampler<float> ss(light, pts[i]);
            const auto ls = ss.sample(us[i]);
            REQUIRE(static_cast<bool>(lsp.valid[i]) == static_cast<bool>(ls.valid));
            REQUIRE(same(lsp.pdf[i], ls.pdf));
            REQUIRE(same(lsp.point.x[i], ls.point.x));
            REQUIRE(std::abs(lsp.wi.z[i] - ls.wi.z) <= 1e-6f);  // unit vector: absolute
            // pdf by direction is conditioned like 1/cos at the light: FMA contraction may differ per path
            const float q = ss.pdf(ls.wi), cos_l = ls.valid ? std::abs(dot(ls.wi, light.n)) : 1.0f;
            INFO("lane " << i << " packet " << pdfp[i] << " scalar " << q << " cos " << cos_l);
            REQUIRE(std::abs(pdfp[i] - q) <= 64 * 6e-8f * (1 + 1 / cos_l) * std::abs(q));
            REQUIRE(static_cast<bool>(invp.valid[i]) == static_cast<bool>(ss.invert(ls.wi).valid));
            const auto iuv = ss.invert(ls.wi, ls.uv);  // area sampling: u = uv
            REQUIRE(static_cast<bool>(iuvp.valid[i]) == static_cast<bool>(iuv.valid));
            REQUIRE(same(iuvp.u.x[i], iuv.u.x));
            REQUIRE(same(iuvp.u.y[i], iuv.u.y));
            const float om = solid_angle(light, pts[i]);
            INFO("lane " << i << " solid angle: packet " << omp[i] << " scalar " << om);
            // the packet's atan2 is std::experimental's, not libm's: a few ulps apart
            REQUIRE(std::abs(omp[i] - om) <= 4e-6f * om + 1e-30f);
            ++lanes;
            valid_lanes += ls.valid;
        }
    }
    std::cout << "[simd] " << lanes << " lanes compared, " << valid_lanes << " with a valid sample\n";
    REQUIRE(valid_lanes > lanes / 4);
}
