// The registry (rectsample/methods.hpp): every entry is found by its name, builds a sampler whose
// pdf by direction is its sample's pdf, reads the receiver's normal exactly when it says so, and
// runs on packets lane by lane when it says so.
#include <catch2/catch.hpp>

#include <rectsample/methods.hpp>
#include <rectsample/simd.hpp>
#include <rectsample/testing/adapters.hpp>
#include <rectsample/testing/stress_bank.hpp>

#include <iostream>
#include <limits>
#include <utility>
#include <set>
#include <string>

using namespace rectsample;

TEST_CASE("registry: names are unique and each is found by with_name and the harness", "[registry]") {
    const std::vector<std::string> names = methods::names();
    REQUIRE(names.size() >= 8);
    REQUIRE(std::set<std::string>(names.begin(), names.end()).size() == names.size());
    for (const std::string& n : names) {
        std::string seen;
        REQUIRE(methods::with_name(n, [&](auto m) { seen = decltype(m)::name; }));
        REQUIRE(seen == n);
        REQUIRE(testing::with_method(n, [](const auto&) {}));
    }
    REQUIRE_FALSE(methods::with_name("nosuch", [](auto) {}));
    REQUIRE_FALSE(methods::with_name("", [](auto) {}));
}

TEST_CASE("registry: every entry samples, and its pdf by direction is the sample's pdf", "[registry]") {
    const rect<double> light = make_rect<double>({-0.5, -0.5, 1}, {0, 1, 0}, {1, 0, 0}).value;  // emits down
    const vec3<double> p{0.2, -0.1, 0}, n{0, 0, 1};
    testing::pcg32 g(5);
    int entries = 0, samples = 0;
    methods::for_each([&](auto m) {
        using M = decltype(m);
        const auto s = M::template make<double>(light, p, n, 4, 4);
        INFO(M::name);
        REQUIRE(s.valid());
        for (int k = 0; k < 64; ++k) {
            const light_sample<double> ls = s.sample(vec2<double>{g.next_double(), g.next_double()});
            REQUIRE(ls.valid);
            REQUIRE(s.pdf(ls.wi) == Approx(ls.pdf).epsilon(1e-9));
            ++samples;
        }
        ++entries;
    });
    std::cout << "[registry] " << entries << " entries, " << samples << " samples checked\n";
}

// docs/api.md: u outside [0, 1)^2 is clamped onto it (NaN to 0) by every sampler: a valid
// sample on the light, the one of the clamped u.
TEST_CASE("registry: every entry clamps u outside [0, 1)^2 onto it", "[registry]") {
    const rect<float> light = make_rect<float>({-0.5f, -0.5f, 1}, {0, 1, 0}, {1, 0, 0}).value;  // emits down
    const vec3<float> p{0.2f, -0.1f, 0}, n{0, 0, 1};
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const float top = one_minus_epsilon<float>();
    // (outside, clamped) pairs for one coordinate; the other stays at 0.4
    const std::pair<float, float> cases[] = {{-0.5f, 0.f}, {-inf, 0.f}, {nan, 0.f}, {1.f, top}, {1.5f, top}, {inf, top}};
    int checked = 0;
    methods::for_each([&](auto m) {
        using M = decltype(m);
        INFO(M::name);
        const auto s = M::template make<float>(light, p, n, 4, 4);
        for (const auto& c : cases)
            for (int axis = 0; axis < 2; ++axis) {
                const vec2<float> u = axis ? vec2<float>{0.4f, c.first} : vec2<float>{c.first, 0.4f};
                const vec2<float> uc = axis ? vec2<float>{0.4f, c.second} : vec2<float>{c.second, 0.4f};
                INFO("u = (" << u.x << ", " << u.y << ")");
                const light_sample<float> a = s.sample(u), b = s.sample(uc);
                REQUIRE(a.valid);
                REQUIRE(b.valid);
                // on the light (the frame: z = 1, |x|, |y| <= 0.5)
                REQUIRE(std::abs(a.point.z - 1) <= 1e-6f);
                REQUIRE(std::abs(a.point.x) <= 0.5f + 1e-6f);
                REQUIRE(std::abs(a.point.y) <= 0.5f + 1e-6f);
                REQUIRE(a.point.x == Approx(b.point.x).margin(1e-6));
                REQUIRE(a.point.y == Approx(b.point.y).margin(1e-6));
                REQUIRE(a.pdf == Approx(b.pdf).epsilon(1e-5));
                ++checked;
            }
    });
    std::cout << "[registry] u outside [0,1)^2: " << checked << " samples clamped\n";
    REQUIRE(checked >= 8 * 12);
}

TEST_CASE("registry: uses_normal says whether make() reads the receiver's normal", "[registry]") {
    const rect<double> light = make_rect<double>({-0.5, -0.5, 1}, {0, 1, 0}, {1, 0, 0}).value;
    const vec3<double> p{0.2, -0.1, 0}, up{0, 0, 1}, tilted = normalize(vec3<double>{1, 0, 1});
    methods::for_each([&](auto m) {
        using M = decltype(m);
        INFO(M::name);
        const light_sample<double> a = M::template make<double>(light, p, up).sample({0.3, 0.6});
        const light_sample<double> b = M::template make<double>(light, p, tilted).sample({0.3, 0.6});
        REQUIRE((a.pdf != b.pdf) == M::uses_normal);
    });
}

TEST_CASE("registry: entries marked packets run on native_simd<float>, lane by lane as scalars", "[registry][simd]") {
    using P = std::experimental::native_simd<float>;
    constexpr std::size_t W = P::size();
    testing::pcg32 g(9);
    int packet_entries = 0;
    methods::for_each([&](auto m) {
        using M = decltype(m);
        if constexpr (M::packets) {
            INFO(M::name);
            for (int round = 0; round < 50; ++round) {
                const auto c = testing::convert<float>(testing::draw(testing::category::typical, g));
                if (!c.ok) continue;
                vec3<P> pp{}, nn{};
                vec2<P> uu{};
                std::array<vec2<float>, 64> us{};
                for (std::size_t l = 0; l < W; ++l) {
                    us[l] = {g.next_float(), g.next_float()};
                    pp.x[l] = c.p.x;
                    pp.y[l] = c.p.y;
                    pp.z[l] = c.p.z;
                    nn.x[l] = c.receiver_normal.x;
                    nn.y[l] = c.receiver_normal.y;
                    nn.z[l] = c.receiver_normal.z;
                    uu.x[l] = us[l].x;
                    uu.y[l] = us[l].y;
                }
                const auto sp = M::template make<P>(rect_cast<P>(c.light), pp, nn);
                const light_sample<P> lp = sp.sample(uu);
                const auto ss = M::template make<float>(c.light, c.p, c.receiver_normal);
                for (std::size_t l = 0; l < W; ++l) {
                    const light_sample<float> ls = ss.sample(us[l]);
                    REQUIRE(bool(lp.valid[l]) == bool(ls.valid));
                    if (ls.valid) REQUIRE(lp.pdf[l] == Approx(ls.pdf).epsilon(1e-4));
                }
            }
            ++packet_entries;
        }
    });
    std::cout << "[registry] " << packet_entries << " entries run on " << W << "-lane packets\n";
    REQUIRE(packet_entries >= 3);
}
