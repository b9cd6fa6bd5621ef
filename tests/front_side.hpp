// tests/front_side.hpp - the stress bank's configurations (rectsample/testing/stress_bank.hpp),
// restricted to points on the emitting side, for the focused AS and AA tests.
#pragma once

#include <rectsample/rect.hpp>
#include <rectsample/testing/stress_bank.hpp>

#include <random>
#include <string>

namespace rectsample::test {

struct scene {
    rect<double> light;
    vec3<double> p;
};

/// A configuration of the named category whose point sees the light's emitting side; the bank
/// is driven by a PCG32 seeded from g, so the caller's generator stays the one source of seeds.
inline scene draw_front(const std::string& name, std::mt19937_64& g) {
    testing::category cat = testing::category::typical;
    testing::parse_category(name, cat);
    testing::pcg32 rng(g());
    for (;;) {
        const testing::configuration c = testing::draw(cat, rng);
        const rect_result<double> r = make_rect(c.corner, c.edge_x, c.edge_y);
        if (r && dot(c.p - r.value.s, r.value.n) > 0) return {r.value, c.p};
    }
}

}  // namespace rectsample::test
