// rectsample/testing/stress_bank.hpp - the five categories of configurations every sampler
// must survive (typical, glancing-outside, glancing-over, tiny, huge), drawn in double.
#pragma once

#include "../rect.hpp"
#include "rng.hpp"

#include <array>
#include <cmath>
#include <string_view>

namespace rectsample::testing {

enum class category { typical, glancing_outside, glancing_over, tiny, huge };

inline constexpr std::array<category, 5> all_categories{category::typical, category::glancing_outside,
                                                        category::glancing_over, category::tiny, category::huge};

inline const char* to_string(category c) {
    switch (c) {
        case category::typical: return "typical";
        case category::glancing_outside: return "glancing-outside";
        case category::glancing_over: return "glancing-over";
        case category::tiny: return "tiny";
        case category::huge: return "huge";
    }
    return "?";
}

inline bool parse_category(std::string_view s, category& out) {
    for (category c : all_categories)
        if (s == to_string(c)) {
            out = c;
            return true;
        }
    return false;
}

/// One configuration: a one-sided light (centre c, sides a*e1, b*e2, normal n) and a
/// shading point p with a receiver normal.
struct configuration {
    vec3<double> corner, edge_x, edge_y;  ///< the light: corner and edges (normal = e1 x e2)
    vec3<double> p;                       ///< shading point
    vec3<double> receiver_normal;         ///< unit; uniform on the sphere
};

inline vec3<double> random_direction(pcg32& g) {
    const double z = g.uniform(-1.0, 1.0), phi = g.uniform(0.0, 6.283185307179586);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
}

/// Draw a configuration of the given category (stress-bank.md).
inline configuration draw(category cat, pcg32& g) {
    const vec3<double> n = random_direction(g);
    // an orthonormal pair perpendicular to n, randomly rotated about n
    const vec3<double> helper = std::abs(n.x) < 0.9 ? vec3<double>{1, 0, 0} : vec3<double>{0, 1, 0};
    const vec3<double> t1 = normalize(cross(helper, n)), t2 = cross(n, t1);
    const double rot = g.uniform(0.0, 6.283185307179586);
    const vec3<double> e1 = t1 * std::cos(rot) + t2 * std::sin(rot), e2 = cross(n, e1);
    double a = 1, b = 1;
    vec3<double> c{0, 0, 0}, p{0, 0, 0};
    auto cube = [&](double lo, double hi) { return vec3<double>{g.uniform(lo, hi), g.uniform(lo, hi), g.uniform(lo, hi)}; };
    switch (cat) {
        case category::typical:
            a = g.uniform(0.2, 2.0);
            b = g.uniform(0.2, 2.0);
            c = cube(-5, 5);
            p = c + random_direction(g) * g.uniform(0.3, 5.0);
            break;
        case category::glancing_outside:
        case category::glancing_over: {
            a = g.uniform(0.5, 2.0);
            b = g.uniform(0.5, 2.0);
            c = cube(-1, 1);
            const bool want_inside = cat == category::glancing_over;
            double al = 0, be = 0;
            for (;;) {
                al = g.uniform(-1.5 * a, 1.5 * a);
                be = g.uniform(-1.5 * b, 1.5 * b);
                const bool inside = std::abs(al) < 0.5 * a && std::abs(be) < 0.5 * b;
                if (inside == want_inside) break;
            }
            const double h = std::pow(10.0, g.uniform(-6.0, -2.0)) * (g.next_u32() & 1u ? 1.0 : -1.0);
            p = c + e1 * al + e2 * be + n * h;
            break;
        }
        case category::tiny:
            a = b = 1e-4;
            c = cube(-1, 1);
            p = c + random_direction(g) * 10.0;
            break;
        case category::huge:
            a = b = 1e4;
            c = cube(-1, 1);
            p = c + e1 * (g.uniform(-0.75, 0.75) * a) + e2 * (g.uniform(-0.75, 0.75) * b) +
                n * (g.next_u32() & 1u ? 1.0 : -1.0);
            break;
    }
    configuration cfg;
    cfg.edge_x = e1 * a;
    cfg.edge_y = e2 * b;
    cfg.corner = c - cfg.edge_x * 0.5 - cfg.edge_y * 0.5;
    cfg.p = p;
    cfg.receiver_normal = random_direction(g);
    return cfg;
}

/// The configuration in precision T, as a sampler of that precision sees it.
template <class T>
struct typed_configuration {
    rect<T> light;
    vec3<T> p, receiver_normal;
    bool ok = false;  ///< the rectangle survived conversion to T
};

template <class T>
typed_configuration<T> convert(const configuration& c) {
    typed_configuration<T> r;
    const rect_result<T> lr = make_rect<T>(vec_cast<T>(c.corner), vec_cast<T>(c.edge_x), vec_cast<T>(c.edge_y));
    r.ok = lr.ok();
    r.light = lr.value;
    r.p = vec_cast<T>(c.p);
    r.receiver_normal = vec_cast<T>(c.receiver_normal);
    return r;
}

}  // namespace rectsample::testing
