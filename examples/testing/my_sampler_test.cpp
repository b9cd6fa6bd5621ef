// A renderer team's own rectangle sampler, run through rectsample's installed property suite.
// This file is the complete example of docs/testing.md (CTest builds and runs it).
#include <catch2/catch.hpp>

#include <rectsample/testing/catch2.hpp>

#include <cmath>

// --- the team's code: their own light type and sampler, knowing nothing of rectsample -------
namespace my_renderer {
struct Vec {
    double x, y, z;
};
struct QuadLight {
    Vec corner, edge_u, edge_v;  // perpendicular edges; emits along cross(edge_u, edge_v)
};
struct LightSample {
    Vec point, wi;
    double pdf;  // solid angle
    bool ok;
};
// uniform area sampling written the way many renderers do it
inline LightSample sample_quad(const QuadLight& l, const Vec& p, double u1, double u2) {
    const Vec x{l.corner.x + u1 * l.edge_u.x + u2 * l.edge_v.x, l.corner.y + u1 * l.edge_u.y + u2 * l.edge_v.y,
                l.corner.z + u1 * l.edge_u.z + u2 * l.edge_v.z};
    const Vec n{l.edge_u.y * l.edge_v.z - l.edge_u.z * l.edge_v.y, l.edge_u.z * l.edge_v.x - l.edge_u.x * l.edge_v.z,
                l.edge_u.x * l.edge_v.y - l.edge_u.y * l.edge_v.x};
    const double area = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    const Vec d{x.x - p.x, x.y - p.y, x.z - p.z};
    const double d2 = d.x * d.x + d.y * d.y + d.z * d.z, len = std::sqrt(d2);
    const double cos_l = -(d.x * n.x + d.y * n.y + d.z * n.z) / (len * area);
    if (!(cos_l > 0)) return {x, {0, 0, 0}, 0, false};
    return {x, {d.x / len, d.y / len, d.z / len}, d2 / (cos_l * area), true};
}
inline double pdf_quad(const QuadLight& l, const Vec& p, const Vec& w) {
    const Vec n{l.edge_u.y * l.edge_v.z - l.edge_u.z * l.edge_v.y, l.edge_u.z * l.edge_v.x - l.edge_u.x * l.edge_v.z,
                l.edge_u.x * l.edge_v.y - l.edge_u.y * l.edge_v.x};
    const double area = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    const double denom = -(w.x * n.x + w.y * n.y + w.z * n.z) / area;
    if (!(denom > 0)) return 0;
    const double t = ((l.corner.x - p.x) * n.x + (l.corner.y - p.y) * n.y + (l.corner.z - p.z) * n.z) / -(denom * area);
    const Vec h{p.x + t * w.x - l.corner.x, p.y + t * w.y - l.corner.y, p.z + t * w.z - l.corner.z};
    const double lu2 = l.edge_u.x * l.edge_u.x + l.edge_u.y * l.edge_u.y + l.edge_u.z * l.edge_u.z;
    const double lv2 = l.edge_v.x * l.edge_v.x + l.edge_v.y * l.edge_v.y + l.edge_v.z * l.edge_v.z;
    const double a = (h.x * l.edge_u.x + h.y * l.edge_u.y + h.z * l.edge_u.z) / lu2;
    const double b = (h.x * l.edge_v.x + h.y * l.edge_v.y + h.z * l.edge_v.z) / lv2;
    if (t <= 0 || a < 0 || a > 1 || b < 0 || b > 1) return 0;
    return t * t / (denom * area);
}
}  // namespace my_renderer

// --- the adapter: about 30 lines between their types and rectsample's checks -----------------
namespace rs = rectsample;

struct my_sampler {  // what the checks call: sample(u) -> light_sample, pdf(wi)
    using scalar = double;
    my_renderer::QuadLight light;
    my_renderer::Vec p;
    rs::light_sample<double> sample(const rs::vec2<double>& u) const {
        const my_renderer::LightSample s = my_renderer::sample_quad(light, p, u.x, u.y);
        rs::light_sample<double> r{};
        r.point = {s.point.x, s.point.y, s.point.z};
        r.wi = {s.wi.x, s.wi.y, s.wi.z};
        r.distance = rs::length(r.point - rs::vec3<double>{p.x, p.y, p.z});  // (theirs has none: the checks want it)
        r.pdf = s.pdf;
        r.valid = s.ok;
        return r;
    }
    double pdf(const rs::vec3<double>& w) const { return my_renderer::pdf_quad(light, p, {w.x, w.y, w.z}); }
};

struct my_adapter {
    static constexpr const char* name = "my-quad";
    static constexpr bool has_inverse = false;
    static constexpr bool unbiased = true;
    // The sampler only exists in double; Compute = long double asks for the reference, for
    // which the same double code serves (the checks then measure its own Jacobian).
    template <class Compute, class Target = Compute>
    my_sampler make(const rs::rect<Compute>& l, const rs::vec3<Compute>& p, const rs::vec3<Compute>&) const {
        auto v = [](const rs::vec3<Compute>& a) {
            return my_renderer::Vec{static_cast<double>(a.x), static_cast<double>(a.y), static_cast<double>(a.z)};
        };
        return {{v(l.s), v(l.edge_x()), v(l.edge_y())}, v(p)};
    }
};

// --- the one line that runs every check on every stress category -------------------------------
TEST_CASE("my renderer's quad light sampler passes rectsample's property suite", "[user-example]") {
    rs::testing::expectations e;
    // What the suite found in their code, accepted for now: pdf_quad rebuilds the hit from the
    // direction in plain double and tests it strictly against the edges, so a direction sampled
    // on an edge (u = 0 or the largest double below 1) gets pdf 0 about half the time (~1.5% of
    // the suite's draws, which force such u on purpose). rectsample's own samplers are held to 0.
    e.pdf_dir_mismatch = 0.05;
    e.pdf_dir_off_1e3 = 0.05;
    rs::testing::require_properties<double>(my_adapter{}, e);
}
