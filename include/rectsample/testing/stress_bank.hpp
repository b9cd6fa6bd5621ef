// rectsample/testing/stress_bank.hpp - the five categories of configurations every sampler
// must survive (typical, glancing-outside, glancing-over, tiny, huge), drawn in double; five
// more beyond the bank (elongated, near-edge, far, far-grazing, mixed), and two where the
// precision of a renderer's inputs is at stake (over-interior, vast), docs/testing.md. Every
// configuration reaches a sampler as a user passes it (corner, edges and point rounded to the
// tested precision), and its references are computed from those same rounded inputs.
#pragma once

#include "../rect.hpp"
#include "rng.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

namespace rectsample::testing {

enum class category {
    typical, glancing_outside, glancing_over, tiny, huge, elongated, near_edge, far, far_grazing, mixed, over_interior, vast
};

/// The stress bank (stress-bank.md).
inline constexpr std::array<category, 5> all_categories{category::typical, category::glancing_outside,
                                                        category::glancing_over, category::tiny, category::huge};
/// Beyond the bank: configurations no target was set on, for probing (docs/testing.md).
inline constexpr std::array<category, 5> extended_categories{category::elongated, category::near_edge, category::far,
                                                             category::far_grazing, category::mixed};
/// Where the rounding of the inputs decides (docs/testing.md): a point over the light's interior
/// at h / size 1e-12..1e-4, and lights 1e3..1e7 times larger than their distance to the point.
inline constexpr std::array<category, 2> precision_categories{category::over_interior, category::vast};

inline const char* to_string(category c) {
    switch (c) {
        case category::typical: return "typical";
        case category::glancing_outside: return "glancing-outside";
        case category::glancing_over: return "glancing-over";
        case category::tiny: return "tiny";
        case category::huge: return "huge";
        case category::elongated: return "elongated";
        case category::near_edge: return "near-edge";
        case category::far: return "far";
        case category::far_grazing: return "far-grazing";
        case category::mixed: return "mixed";
        case category::over_interior: return "over-interior";
        case category::vast: return "vast";
    }
    return "?";
}

inline bool parse_category(std::string_view s, category& out) {
    for (int k = 0; k <= static_cast<int>(category::vast); ++k)
        if (s == to_string(static_cast<category>(k))) {
            out = static_cast<category>(k);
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

/// Draw a configuration of the given category (stress-bank.md; the extended ones docs/testing.md).
/// axis_aligned: the light in the plane z = const facing +z with edges along x and y, whose
/// frame every precision represents exactly (the same draws otherwise).
inline configuration draw(category cat, pcg32& g, bool axis_aligned = false) {
    vec3<double> n = random_direction(g);
    if (axis_aligned) n = {0, 0, 1};
    // an orthonormal pair perpendicular to n, randomly rotated about n
    const vec3<double> helper = std::abs(n.x) < 0.9 ? vec3<double>{1, 0, 0} : vec3<double>{0, 1, 0};
    const vec3<double> t1 = normalize(cross(helper, n)), t2 = cross(n, t1);
    double rot = g.uniform(0.0, 6.283185307179586);
    if (axis_aligned) rot = 0;
    vec3<double> e1 = t1 * std::cos(rot) + t2 * std::sin(rot), e2 = cross(n, e1);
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
        case category::elongated:  // sides 1e-2..1e2 each (aspect up to 1e4), distance 1e-2..10 long sides
            a = std::pow(10.0, g.uniform(-2.0, 2.0));
            b = std::pow(10.0, g.uniform(-2.0, 2.0));
            c = cube(-1, 1);
            p = c + random_direction(g) * (std::max(a, b) * std::pow(10.0, g.uniform(-2.0, 1.0)));
            break;
        case category::near_edge: {  // 1e-7..1e-1 from a corner or an edge's line, height 1e-7..1e-1, in front
            a = g.uniform(0.5, 2.0);
            b = g.uniform(0.5, 2.0);
            c = cube(-1, 1);
            auto off = [&] { return std::pow(10.0, g.uniform(-7.0, -1.0)) * (g.next_u32() & 1u ? 1.0 : -1.0); };
            const double sx = g.next_u32() & 1u ? 0.5 : -0.5, sy = g.next_u32() & 1u ? 0.5 : -0.5;
            double al = sx * a + off(), be = sy * b + off();
            const unsigned k = g.next_u32() % 3u;  // near a corner, or along an edge parallel to x or to y
            if (k == 1) al = g.uniform(-0.6, 0.6) * a;
            if (k == 2) be = g.uniform(-0.6, 0.6) * b;
            p = c + e1 * al + e2 * be + n * std::pow(10.0, g.uniform(-7.0, -1.0));
            break;
        }
        case category::far:  // sides 0.2..2 at distance 10..1e5: through the sec. 3.4 thresholds
            a = g.uniform(0.2, 2.0);
            b = g.uniform(0.2, 2.0);
            c = cube(-1, 1);
            p = c + random_direction(g) * std::pow(10.0, g.uniform(1.0, 5.0));
            break;
        case category::far_grazing: {  // 3..3000 to the side, height 1e-6..1 of that: small and grazing at once
            a = g.uniform(0.2, 2.0);
            b = g.uniform(0.2, 2.0);
            c = cube(-1, 1);
            const double d = std::pow(10.0, g.uniform(0.5, 3.5)), phi = g.uniform(0.0, 6.283185307179586);
            const double h = d * std::pow(10.0, g.uniform(-6.0, 0.0));
            p = c + e1 * (d * std::cos(phi)) + e2 * (d * std::sin(phi)) + n * (g.next_u32() & 1u ? h : -h);
            break;
        }
        case category::mixed: {  // scale 1e-3..1e3, sides within 10x of it, foot within 3 sides, height 1e-5..1e2 scales
            const double sc = std::pow(10.0, g.uniform(-3.0, 3.0));
            a = sc * std::pow(10.0, g.uniform(-1.0, 1.0));
            b = sc * std::pow(10.0, g.uniform(-1.0, 1.0));
            c = cube(-10, 10);
            const double al = g.uniform(-3.0, 3.0) * a, be = g.uniform(-3.0, 3.0) * b;
            const double h = sc * std::pow(10.0, g.uniform(-5.0, 2.0));
            p = c + e1 * al + e2 * be + n * (g.next_u32() % 4u ? h : -h);  // a quarter behind
            break;
        }
        case category::over_interior: {  // foot over the centre, a diagonal, a midline or near a corner; h / size 10^U(-12,-4)
            a = std::pow(10.0, g.uniform(-1.0, 1.0));
            b = g.next_u32() & 1u ? a : a * std::pow(10.0, g.uniform(-0.5, 0.5));
            c = cube(-1, 1);
            double al = 0, be = 0;  // foot relative to the centre
            const double t = g.uniform(-0.5, 0.5);
            switch (g.next_u32() % 5u) {
                case 0: break;                                            // the centre
                case 1: al = t * a, be = t * b; break;                    // a diagonal
                case 2: al = t * a, be = -t * b; break;                   // the other diagonal
                case 3: (g.next_u32() & 1u ? al : be) = t * (g.next_u32() & 1u ? a : b); break;  // a midline
                default: {                                                // 10^U(-7,-1) sizes inside a corner
                    const double sa = g.next_u32() & 1u ? 1 : -1, sb = g.next_u32() & 1u ? 1 : -1;
                    al = sa * (0.5 - std::pow(10.0, g.uniform(-7.0, -1.0))) * a;
                    be = sb * (0.5 - std::pow(10.0, g.uniform(-7.0, -1.0))) * b;
                }
            }
            const double h = std::max(a, b) * std::pow(10.0, g.uniform(-12.0, -4.0));
            if (!axis_aligned && (g.next_u32() & 1u)) {  // half in the plane z = 0: heights every precision holds
                n = {0, 0, 1};
                c.z = 0;
            }
            const vec3<double> hz = std::abs(n.x) < 0.9 ? vec3<double>{1, 0, 0} : vec3<double>{0, 1, 0};
            const vec3<double> f1 = normalize(cross(hz, n)), f2 = cross(n, f1);
            const vec3<double> g1 = f1 * std::cos(rot) + f2 * std::sin(rot);
            e1 = g1;
            e2 = cross(n, g1);
            p = c + e1 * al + e2 * be + n * h;
            break;
        }
        case category::vast: {  // sides 10^U(3,7) distances; foot inside, near a corner or on its diagonal; a quarter behind
            const double h = std::pow(10.0, g.uniform(-3.0, 1.0));
            a = h * std::pow(10.0, g.uniform(3.0, 7.0));
            b = g.next_u32() & 1u ? a : a * std::pow(10.0, g.uniform(-1.0, 1.0));
            c = cube(-1, 1);
            // the foot at (da, db) from a corner, each 10^U(-1, 7) heights, at most half the side;
            // on the 45-degree line from the corner for a third
            double da = std::min(0.5 * a, h * std::pow(10.0, g.uniform(-1.0, 7.0)));
            double db = std::min(0.5 * b, h * std::pow(10.0, g.uniform(-1.0, 7.0)));
            if (g.next_u32() % 3u == 0) db = da = std::min(da, 0.5 * b);
            const double al = (g.next_u32() & 1u) ? -0.5 * a + da : 0.5 * a - da;
            const double be = (g.next_u32() & 1u) ? -0.5 * b + db : 0.5 * b - db;
            p = c + e1 * al + e2 * be + n * (g.next_u32() % 4u ? h : -h);
            break;
        }
    }
    configuration cfg;
    cfg.edge_x = e1 * a;
    cfg.edge_y = e2 * b;
    cfg.corner = c - cfg.edge_x * 0.5 - cfg.edge_y * 0.5;
    cfg.p = p;
    cfg.receiver_normal = random_direction(g);
    return cfg;
}

/// The configuration in precision T, as a renderer passes it: corner, edges and point rounded
/// to T, and the light make_rect<T> builds from them.
template <class T>
struct typed_configuration {
    vec3<T> corner, edge_x, edge_y;  ///< the inputs, in T
    rect<T> light;
    vec3<T> p, receiver_normal;
    bool ok = false;  ///< the rectangle survived conversion to T
};

namespace detail {
/// v, opaque to the optimiser. GCC 12.2's SLP vectoriser (-O2) folds (double)(float)x back to x
/// where a float rounded from a double is widened again in the same function: the light and
/// the point would be built from the unrounded double inputs instead of the float ones.
template <class T> vec3<T> opaque(vec3<T> v) {
#if defined(__GNUC__) && !defined(__clang__)
    __asm__("" : "+m"(v));
#endif
    return v;
}
}  // namespace detail

template <class T>
typed_configuration<T> convert(const configuration& c) {
    typed_configuration<T> r;
    r.corner = detail::opaque(vec_cast<T>(c.corner));
    r.edge_x = detail::opaque(vec_cast<T>(c.edge_x));
    r.edge_y = detail::opaque(vec_cast<T>(c.edge_y));
    const rect_result<T> lr = make_rect<T>(r.corner, r.edge_x, r.edge_y);
    r.ok = lr.ok();
    r.light = lr.value;
    r.p = detail::opaque(vec_cast<T>(c.p));
    r.receiver_normal = detail::opaque(vec_cast<T>(c.receiver_normal));
    return r;
}

/// The light the user passed, in U (long double for references): make_rect<U> of the very
/// inputs the sampler of precision T was given, not the frame T stores. ok false if U refuses it.
template <class U, class T>
rect_result<U> user_light(const typed_configuration<T>& c) {
    return make_rect<U>(vec_cast<U>(c.corner), vec_cast<U>(c.edge_x), vec_cast<U>(c.edge_y));
}

}  // namespace rectsample::testing
