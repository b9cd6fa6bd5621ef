// rectsample/testing/checks.hpp - the property checks every sampler must pass, per stress
// category: (1) reported pdf == density actually sampled (long-double Jacobian of the map),
// (2) sample().pdf == pdf(sample().wi), and pdf(wi) == the exact density at that very wi, (3) no
// NaN/Inf/negative pdf, no point off the light,
// (4) unbiasedness of E[1/pdf] = Omega, of the integral of cos theta' and of the irradiance,
// within 4 exact standard errors, (6) round trip u -> wi -> u, (7) the pdf integrates to one
// over the solid angle (independent adaptive quadrature of the pdf formula, in long double
// with the tested precision's parameters; pdf-by-direction in the tested precision is (2)). The
// chi-square test (5) is chi2.hpp. Every reference is computed from the inputs the sampler was
// given (stress_bank.hpp's user_light), not from the frame the tested precision stores.
#pragma once

#include "../analytic.hpp"
#include "../light_sample.hpp"
#include "quadrature.hpp"
#include "stats.hpp"
#include "stress_bank.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace rectsample::testing {

using ld = long double;

struct stress_options {
    int configs = 200;             ///< configurations drawn per category
    int samples = 500;             ///< samples per configuration
    std::uint64_t seed = 1;
    double forced_u_fraction = 0.04;  ///< draws with a coordinate forced to 0 or to the largest value below 1
    int bias_configs = 48;         ///< of those, how many also get the unbiasedness and integral checks
    int bias_samples = 4096;       ///< samples per configuration for the unbiasedness check
    bool axis_aligned = false;     ///< lights with an exactly representable frame (stress_bank.hpp's draw)
};

/// Counts of every failure kind of stress-bank.md, for one sampler, precision and category.
struct stress_report {
    std::string method, precision, category;
    long long configs = 0, configs_visible = 0, samples = 0, valid_samples = 0;
    // hard failures
    long long nan_pdf = 0, inf_pdf = 0, negative_pdf = 0, nan_point = 0, off_rect = 0;
    long long geometry_off = 0;  ///< wi not the unit direction from p to point, or distance not |point - p|
    // soft failures (fractions reported)
    long long invalid_visible = 0;   ///< no sample although the light is visible (pdf 0)
    long long pdf_off_1e2 = 0;       ///< |pdf / density - 1| > 1e-2
    long long pdf_off_2x = 0;        ///< pdf off by more than 2x
    long long pdf_dir_mismatch = 0;  ///< sample().pdf != pdf(sample().wi) beyond rounding
    long long pdf_dir_off_1e3 = 0;   ///< ... by more than 1e-3 relative (what MIS weights notice), where wi resolves it (below)
    /// pdf(sample().wi) against the exact (long-double) density at that very direction: off by more
    /// than 1e-2, counted where the direction resolves the density (the exact densities at wi and at
    /// its neighbours 16 eps of T away in each component agree within 1e-2), else `unresolved`
    long long pdf_wi_tested = 0, pdf_wi_off_1e2 = 0, pdf_wi_unresolved = 0;
    long long map_off_1e3 = 0;       ///< point farther than 1e-3 of the light's size from the long-double map
    long long inverse_tested = 0, inverse_off_1e3 = 0;  ///< |invert(sample(u).wi) - u| > 1e-3 (or invalid)
    /// the same for invert(wi, uv) of the sample, counted only where the exact (long-double)
    /// inverse of the same float wi and uv is within 1e-4 (else the float outputs themselves do
    /// not fix u to better than the tolerance, e.g. a point on the light's edge far from the foot
    /// of a grazing p, seen across the steep part of the map: `unresolvable`)
    long long inverse_uv_tested = 0, inverse_uv_off_1e3 = 0, inverse_uv_unresolvable = 0;
    long long reference_invalid = 0; ///< the reference density could not be resolved to 1e-3 (not counted above)
    // statistics
    long long bias_configs = 0;
    long long bias_flags_solid_angle = 0, bias_flags_cosine = 0, bias_flags_irradiance = 0;  ///< see bias_test
    double max_abs_z = 0;  ///< largest |mean - exact| / standard error met (exact moments)
    long long integral_tested = 0, integral_off = 0;  ///< |integral of pdf d omega - 1| beyond tolerance
    double max_integral_error = 0;
    long long support_gaps = 0;       ///< pdf 0 where the integrand is not (would bias)

    long long hard_failures() const { return nan_pdf + inf_pdf + negative_pdf + nan_point + off_rect + geometry_off; }
};

namespace detail {

/// Whether sampler S has invert(wi, uv) (the inverse from a sample's direction and rectangle parameters).
template <class S, class LS, class = void> struct has_uv_inverse : std::false_type {};
template <class S, class LS>
struct has_uv_inverse<S, LS, std::void_t<decltype(std::declval<const S&>().invert(std::declval<const LS&>().wi,
                                                                                  std::declval<const LS&>().uv))>>
    : std::true_type {};

template <class T> constexpr ld eps() { return static_cast<ld>(std::numeric_limits<T>::epsilon()); }

/// Corner-relative coordinates (a, b) and plane offset of a world point, in long double.
inline void light_coords(const rect<ld>& L, const vec3<ld>& x, ld& a, ld& b, ld& z) {
    const vec3<ld> d = x - L.s;
    a = dot(d, L.ux);
    b = dot(d, L.uy);
    z = dot(d, L.n);
}

/// Evaluate a (reference) sampler of any scalar type at long-double arguments.
template <class R>
auto sample_at(const R& ref, ld u1, ld u2) {
    using S = typename R::scalar;
    return ref.sample(vec2<S>{static_cast<S>(u1), static_cast<S>(u2)});
}
template <class R>
ld pdf_at(const R& ref, const vec3<ld>& w) {
    using S = typename R::scalar;
    return static_cast<ld>(ref.pdf(vec_cast<S>(w)));
}

template <class R>
bool ref_point(const R& ref, ld u1, ld u2, const rect<ld>& L, ld& a, ld& b, vec3<ld>* wi = nullptr) {
    const auto s = sample_at(ref, u1, u2);
    if (!static_cast<bool>(s.valid)) return false;
    ld z;
    light_coords(L, vec_cast<ld>(s.point), a, b, z);
    if (wi) *wi = vec_cast<ld>(s.wi);
    return std::isfinite(a) && std::isfinite(b);
}

/// Density (solid angle) of the reference map at u, by central differences of either the
/// point on the light (p_w = d^2 / (cos theta' |d(a,b)/du|)) or the direction
/// (p_w = 1 / |dw/du1 x dw/du2|). The point map is near-linear for area-like samplers, the
/// direction map for solid-angle samplers (whose point map is violently non-linear under a
/// grazing point); each is taken at three steps and Richardson-extrapolated, and the one whose
/// extrapolations agree best is returned, their disagreement in `fd_error`. False if not evaluable.
template <class R>
bool reference_density(const R& ref, const rect<ld>& L, const local_frame<ld>& F, ld u1, ld u2, ld& density,
                       ld& a0, ld& b0, ld& fd_error, ld base_step = 1e-5L) {
    // the direction map from the reference's own directions, which samplers compute from
    // foot-relative coordinates: under a point 1e-12 of the light's size above it, most of the
    // solid angle lies within a few heights of the foot, where neither the world point nor the
    // rectangle coordinates (rounded to ~eps_ld of the light's extent) resolve it
    vec3<ld> w0{};
    if (!ref_point(ref, u1, u2, L, a0, b0, &w0)) return false;
    const ld h_p = F.h;
    const vec3<ld> x0 = L.ux * (a0 + F.x0) + L.uy * (b0 + F.y0) - F.nf * F.h;
    const ld d0 = length(x0);
    const ld top = 1.0L - 1e-12L;
    w0 = normalize(w0);
    struct pt { ld a, b; vec3<ld> w; };
    auto at = [&](ld v1, ld v2, pt& q) {
        if (!ref_point(ref, v1, v2, L, q.a, q.b, &q.w)) return false;
        q.w = normalize(q.w);
        return true;
    };
    // derivative along coordinate c with step s: central inside, second-order one-sided at the ends
    auto deriv = [&](int c, ld step, pt& d) {
        const ld u = c == 0 ? u1 : u2;
        auto eval = [&](ld v, pt& q) { return c == 0 ? at(v, u2, q) : at(u1, v, q); };
        pt f1, f2;
        if (u - step >= 0 && u + step <= top) {
            if (!eval(u + step, f1) || !eval(u - step, f2)) return false;
            d = {(f1.a - f2.a) / (2 * step), (f1.b - f2.b) / (2 * step), (f1.w - f2.w) / (2 * step)};
            return true;
        }
        const ld sg = u - step < 0 ? 1 : -1;  // step inwards
        if (!eval(u + sg * step, f1) || !eval(u + 2 * sg * step, f2)) return false;
        auto one = [&](ld g0, ld g1, ld g2) { return sg * (-3 * g0 + 4 * g1 - g2) / (2 * step); };
        d = {one(a0, f1.a, f2.a), one(b0, f1.b, f2.b),
             vec3<ld>{one(w0.x, f1.w.x, f2.w.x), one(w0.y, f1.w.y, f2.w.y), one(w0.z, f1.w.z, f2.w.z)}};
        return true;
    };
    ld est[2][3];  // [mode][step]
    for (int k = 0; k < 3; ++k) {
        const ld step = base_step / (k == 0 ? 1 : k == 1 ? 4 : 16);
        pt du, dv;
        if (!deriv(0, step, du) || !deriv(1, step, dv)) return false;
        const ld jac = std::abs(du.a * dv.b - dv.a * du.b);
        est[0][k] = d0 * d0 * d0 / (h_p * jac);  // d^2 / cos, cos = h / d
        est[1][k] = 1 / length(cross(du.w, dv.w));
    }
    ld best_err = std::numeric_limits<ld>::infinity();
    for (int m = 0; m < 2; ++m) {
        // the differences are second order: Richardson-extrapolate two pairs of steps, and trust
        // the result only as far as the two extrapolations agree (a map that is not smooth at u,
        // e.g. singular at the border of [0,1)^2, fails this instead of converging falsely)
        const ld r01 = (16 * est[m][1] - est[m][0]) / 15, r12 = (16 * est[m][2] - est[m][1]) / 15;
        if (!std::isfinite(r12) || !(r12 > 0) || !std::isfinite(r01)) continue;
        const ld e = std::abs(r12 - r01) / r12;
        if (e < best_err) {
            best_err = e;
            density = r12;
        }
    }
    fd_error = best_err;
    return std::isfinite(best_err);
}

/// The light the user passed, in long double: make_rect of the very inputs (corner, edges) the
/// sampler of precision T was given, rounded to T as a renderer sends them. ok false where
/// long double refuses what T accepted (never met in the bank).
template <class T>
bool reference_light(const typed_configuration<T>& tc, rect<ld>& out) {
    const rect_result<ld> r = user_light<ld>(tc);
    out = r.value;
    return r.ok();
}

/// Samplers whose density is piecewise (stratified mixtures) may expose where it jumps, as
/// cell_edges_x() / cell_edges_y() in rectangle coordinates; the quadrature splits there.
template <class S, class = void> struct has_cell_edges : std::false_type {};
template <class S>
struct has_cell_edges<S, std::void_t<decltype(std::declval<const S&>().cell_edges_x()),
                                     decltype(std::declval<const S&>().cell_edges_y())>> : std::true_type {};
template <class S>
void add_cell_edges(const S& s, const rect<ld>& L, std::vector<ld>& xs, std::vector<ld>& ys) {
    if constexpr (has_cell_edges<S>::value) {
        for (const auto& v : s.cell_edges_x())
            if (static_cast<ld>(v) > 0 && static_cast<ld>(v) < L.lx) xs.push_back(static_cast<ld>(v));
        for (const auto& v : s.cell_edges_y())
            if (static_cast<ld>(v) > 0 && static_cast<ld>(v) < L.ly) ys.push_back(static_cast<ld>(v));
    }
}

inline ld rel_err(ld a, ld b) { return std::abs(a - b) / std::max(std::abs(b), std::numeric_limits<ld>::min()); }

}  // namespace detail

/// Verdict on one estimate of a known integral.
struct bias_verdict {
    double z = 0;          ///< (mean - exact) / standard error, from the exact second moment
    double tail_p = 1;     ///< distribution-free bound on the probability of a deviation this large
    bool flagged = false;  ///< |z| > 4 and tail_p < 6.3e-5 (the two-sided 4-sigma level)
};

/// Is `mean`, an average of n independent non-negative estimates X = f/pdf of `exact`, biased?
/// The standard error comes from the exact second moment `second` = E[X^2] (by quadrature),
/// not from the sample, which under-reports it for heavy tails (area sampling close above a
/// light). A 4-sigma normal test alone is not sound there (the CLT is far from holding at any
/// practical n), so a deviation is flagged only if a distribution-free tail bound agrees:
/// Bernstein's inequality above the mean (X <= bound), and the sub-Gaussian lower tail of
/// non-negative variables below it, P(mean - E <= -t) <= exp(-n t^2 / (2 E[X^2])) (Maurer 2003).
/// `rho` allows for the relative rounding of the sampler's precision; `floor` is the relative
/// error below which no estimate is flagged (for an estimator of zero variance, such as SR's
/// 1 / pdf = Omega, the test is then |mean / exact - 1| > floor: sound without a variance).
inline bias_verdict bias_test(ld mean, ld exact, ld second, ld bound, int n, ld rho, ld floor = 0) {
    bias_verdict v;
    const ld var = std::max<ld>(0, second - exact * exact);
    const ld slack = std::abs(exact) * rho;
    const ld se = std::sqrt(var / n + slack * slack);
    const ld dev = mean - exact;
    v.z = se > 0 ? static_cast<double>(dev / se) : (dev == 0 ? 0.0 : 1e300);
    const ld t = std::max<ld>(0, std::abs(dev) - slack);
    ld expo;
    if (dev > 0) expo = n * t * t / (2 * var + 2 * bound * t / 3);
    else expo = n * t * t / (2 * std::max(second, std::numeric_limits<ld>::min()));
    v.tail_p = static_cast<double>(std::exp(-std::min<ld>(expo, 700)));
    v.flagged = !(std::abs(v.z) <= 4) && v.tail_p < 6.3e-5 && !(std::abs(dev) <= floor * std::abs(exact));
    return v;
}

namespace detail {
/// One configuration as the checks see it: the tested precision's inputs, the light and point in
/// long double, the reference frame and solid angle, and the tolerances that follow from them.
template <class T>
struct stress_case {
    typed_configuration<T> tc;
    rect<ld> L;
    vec3<ld> p, nr;
    local_frame<ld> F;
    ld omega, size, off_tol;
    bool visible;
};

/// (1) The pdf against the density actually sampled (finite differences of the long-double map
/// at u, stepped off kinks and the border of [0,1)^2 where they do not resolve it).
template <class T, class R>
void check_density(const stress_case<T>& c, const R& ref, ld e1, ld e2, ld pdf, stress_report& rep) {
    const ld top_u = static_cast<ld>(one_minus_epsilon<T>());
    // The finite differences must resolve the density ten times better than the 1e-2 asked
    // of it. Where the map is not smooth at u - at a stratum's edge (a kink of a stratified
    // map), or at the border of [0,1)^2, where a solid-angle map under a grazing point
    // compresses a whole edge of the light into a sliver of u and differences can even
    // converge to a wrong value - the density is also taken 1e-6, 1e-5 and 1e-4 away on
    // either side (stencils a quarter of that), and the sample is off only if it is off
    // from all of them. A sample on the border (a set of measure zero, where no finite
    // difference need converge) that agrees with none of them counts as "reference not
    // evaluable", like one whose density resolves nowhere.
    auto inside = [&](ld v, ld m) { return std::min(std::max(v, m), top_u - m); };
    ld best = std::numeric_limits<ld>::infinity(), best_dens = 0;
    auto attempt = [&](ld v1, ld v2, ld step) {
        ld dens = 0, a_in = 0, b_in = 0, fd_err = 0;
        if (reference_density(ref, c.L, c.F, v1, v2, dens, a_in, b_in, fd_err, step) && fd_err <= 1e-3L) {
            const ld e = rel_err(pdf, dens);
            if (e < best) {
                best = e;
                best_dens = dens;
            }
        }
    };
    attempt(e1, e2, 1e-5L);
    for (ld delta : {1e-6L, 1e-5L, 1e-4L}) {  // a kink within delta: step off it, stencil delta / 4
        if (best <= 1e-2L) break;
        attempt(inside(e1 - delta, delta), inside(e2, delta), delta / 4);
        attempt(inside(e1 + delta, delta), inside(e2, delta), delta / 4);
        attempt(inside(e1, delta), inside(e2 - delta, delta), delta / 4);
        attempt(inside(e1, delta), inside(e2 + delta, delta), delta / 4);
    }
    const bool on_border = inside(e1, 1e-4L) != e1 || inside(e2, 1e-4L) != e2;
    if (on_border && best > 1e-2L) best = std::numeric_limits<ld>::infinity();  // measure zero: unresolvable
    if (std::isfinite(best)) {
        if (best > 1e-2L) ++rep.pdf_off_1e2;
        if (pdf > 2 * best_dens || 2 * pdf < best_dens) ++rep.pdf_off_2x;
    } else {
        ++rep.reference_invalid;
    }
}

/// Does the direction w (a unit vector computed in T) resolve the density `value` to `tol`? A
/// unit vector computed in T from a frame held in T (ux x + uy y - n h, normalised) carries an
/// error of up to ~16 eps: the reference density must be within tol of value 16 eps of T away
/// along each axis, and the hit of w must lie farther from the light's boundary than such a
/// perturbation moves it (16 eps t / cos theta': a small light seen at a glancing angle may fit
/// between the axis neighbours) plus what T resolves of the boundary itself (16 eps of the
/// foot-relative extents |x0| + |x1| + |y0| + |y1|).
template <class T, class R>
bool direction_resolves(const stress_case<T>& c, const R& ref, const vec3<ld>& w, ld value, ld tol) {
    if (!std::isfinite(value)) return false;
    for (int k = 0; k < 6; ++k) {
        vec3<ld> wn = w;
        ld& comp = k / 2 == 0 ? wn.x : (k / 2 == 1 ? wn.y : wn.z);
        comp += ((k & 1) ? 16 : -16) * eps<T>();
        const ld dn = pdf_at(ref, wn);
        if (!(value > 0 ? rel_err(dn, value) <= tol : dn == 0)) return false;
    }
    const rect<ld>& L = c.L;
    const ld cosl = -dot(w, c.F.nf);
    if (!(cosl > 16 * eps<T>())) return value == 0 && cosl <= 0;  // behind the plane, or grazing it within rounding
    const ld t = c.F.h / cosl;
    const ld move = 16 * eps<T>() * (t / cosl + std::abs(c.F.x0) + std::abs(c.F.x1) + std::abs(c.F.y0) + std::abs(c.F.y1));
    const ld a = t * dot(w, L.ux) - c.F.x0, b = t * dot(w, L.uy) - c.F.y0;
    const ld dx = a < 0 ? -a : (a > L.lx ? a - L.lx : 0), dy = b < 0 ? -b : (b > L.ly ? b - L.ly : 0);
    const ld margin = dx == 0 && dy == 0 ? std::min({a, L.lx - a, b, L.ly - b}) : std::sqrt(dx * dx + dy * dy);
    return margin > move;
}

/// The checks of one valid sample ls = s.sample(u) at (a, b, z) in the light's frame: on the
/// light, its direction and distance, (1) the point vs the exact map and the pdf vs the density,
/// (2) the pdf by direction, (6) the round trips.
template <class T, class Adapter, class S, class R, class LS>
void check_sample(const stress_case<T>& c, const S& s, const R& ref, const vec2<T>& u, const LS& ls, ld pdf,
                  stress_report& rep) {
    const rect<ld>& L = c.L;
    const ld top_u = static_cast<ld>(one_minus_epsilon<T>());
    const vec3<ld> x = vec_cast<ld>(ls.point);
    ld a, b, z;
    light_coords(L, x, a, b, z);
    if (!(a >= -c.off_tol) || !(a <= L.lx + c.off_tol) || !(b >= -c.off_tol) || !(b <= L.ly + c.off_tol) ||
        !(std::abs(z) <= c.off_tol))
        ++rep.off_rect;
    // the returned direction and distance are those of the returned point, up to the rounding
    // of the point itself (off_tol) and of a unit vector
    {
        const vec3<ld> dx = x - vec_cast<ld>(c.tc.p), wi = vec_cast<ld>(ls.wi);
        const ld dist = length(dx), wl = length(wi);
        const ld ang_tol = 4 * c.off_tol / dist + 64 * eps<T>();
        const bool unit = std::abs(wl - 1) <= 64 * eps<T>();
        // (a point within rounding of p, e.g. the foot of a point 1e-9 above a float light, has no
        // direction to compare)
        const bool aligned = unit && (dist <= 4 * c.off_tol || length(wi / wl - dx / dist) <= ang_tol);
        const bool dist_ok = std::abs(static_cast<ld>(ls.distance) - dist) <= 4 * c.off_tol + 64 * eps<T>() * dist;
        if (!(aligned && dist_ok)) ++rep.geometry_off;
    }
    // (1) the point vs the exact map, and the pdf vs the density actually sampled
    const ld e1 = std::min(static_cast<ld>(u.x), top_u), e2 = std::min(static_cast<ld>(u.y), top_u);
    ld ar = 0, br = 0;
    if (ref_point(ref, e1, e2, L, ar, br) && std::max(std::abs(a - ar), std::abs(b - br)) > 1e-3L * c.size)
        ++rep.map_off_1e3;
    check_density(c, ref, e1, e2, pdf, rep);
    // (2) pdf by direction; the tolerance follows the conditioning of the ray/plane hit
    const ld cos_l = std::max<ld>(c.F.h / length(x - c.p), std::numeric_limits<ld>::min());
    const ld pd = static_cast<ld>(s.pdf(ls.wi));
    const ld dir_err = rel_err(pd, pdf);
    if (!(dir_err <= 64 * eps<T>() * (1 + 1 / cos_l))) ++rep.pdf_dir_mismatch;
    // (2b) pdf by direction against the exact density at that very direction (what a BSDF-sampled
    // direction's MIS weight needs), where the direction resolves it
    const vec3<ld> w = vec_cast<ld>(ls.wi);
    const ld exact = pdf_at(ref, w);
    ++rep.pdf_wi_tested;

    // (a forced draw on the border of [0,1)^2 returns a point on the light's edge, a set of measure
    // zero whose side no direction computed in T decides: not resolved, as in the density check)
    const bool border_u = u.x == T(0) || u.y == T(0) || u.x == one_minus_epsilon<T>() || u.y == one_minus_epsilon<T>();
    if (!(rel_err(pd, exact) <= 1e-2L))
        (!border_u && direction_resolves(c, ref, w, exact, 1e-2L) ? rep.pdf_wi_off_1e2 : rep.pdf_wi_unresolved)++;
    if (!(dir_err <= 1e-3L) && !border_u && direction_resolves(c, ref, w, pdf, 1e-3L)) ++rep.pdf_dir_off_1e3;
    // (6) round trip
    if constexpr (Adapter::has_inverse) {
        // the larger of the two coordinates' errors in u; invalid counts as off
        auto u_off = [&](const auto& iv, ld tol) {
            const ld d = std::max(std::abs(static_cast<ld>(iv.u.x) - static_cast<ld>(u.x)),
                                  std::abs(static_cast<ld>(iv.u.y) - static_cast<ld>(u.y)));
            return !static_cast<bool>(iv.valid) || !(d <= tol);
        };
        ++rep.inverse_tested;
        if (u_off(s.invert(ls.wi), 1e-3L)) ++rep.inverse_off_1e3;
        if constexpr (has_uv_inverse<S, LS>::value) {
            ++rep.inverse_uv_tested;
            if (u_off(s.invert(ls.wi, ls.uv), 1e-3L)) {
                const vec2<ld> uv{static_cast<ld>(ls.uv.x), static_cast<ld>(ls.uv.y)};
                if (!u_off(ref.invert(vec_cast<ld>(ls.wi), uv), 1e-4L)) ++rep.inverse_uv_off_1e3;
                else ++rep.inverse_uv_unresolvable;
            }
        }
    }
}

/// (4) Unbiasedness of the estimates acc (of Omega, the cosine-weighted solid angle and the
/// irradiance over n_uniform uniform draws) against exact values with exact standard errors, and
/// (7) the integral of the pdf over the solid angle, both by adaptive quadrature of the reference.
template <class T, class R>
void check_bias_and_integral(const stress_case<T>& c, const R& ref, const ld (&acc)[3], int n_uniform, ld rho,
                             ld floor, stress_report& rep) {
    const rect<ld>& L = c.L;
    const local_frame<ld>& F = c.F;
    const vec3<ld>& p = c.p;
    const vec3<ld>& nr = c.nr;
    ++rep.bias_configs;
    const ld exact[3] = {c.omega, cosine_weighted_solid_angle(L, p), projected_solid_angle(L, p, nr)};
    bool gap = false;
    auto dir_at = [&](ld aa, ld bb, ld& jac) {
        const vec3<ld> d = (L.ux * (aa + F.x0) + L.uy * (bb + F.y0)) - F.nf * F.h;  // from p, foot-relative
        const ld dist = length(d);
        jac = F.h / (dist * dist * dist);  // d omega / dA = cos / d^2
        return d / dist;
    };
    // the integrands peak at the foot of p (width ~h): pre-split the light geometrically there
    std::vector<ld> xs = graded_breaks(0, L.lx, -F.x0, F.h), ys = graded_breaks(0, L.ly, -F.y0, F.h);
    // ... and where the receiver's horizon crosses the light's edges, so that a sliver of the
    // light above the horizon gets cells of its own instead of falling between the nodes
    {
        const ld cc = dot(L.s - p, nr), ga = dot(L.ux, nr), gb = dot(L.uy, nr);
        auto add = [](std::vector<ld>& v, ld x, ld hi) {
            if (std::isfinite(x) && x > 0 && x < hi) v.push_back(x);
        };
        if (ga != 0) {
            add(xs, -cc / ga, L.lx);
            add(xs, -(cc + L.ly * gb) / ga, L.lx);
        }
        if (gb != 0) {
            add(ys, -cc / gb, L.ly);
            add(ys, -(cc + L.lx * ga) / gb, L.ly);
        }
        add_cell_edges(ref, L, xs, ys);  // a stratified mixture's pdf jumps at its cells' edges
        std::sort(xs.begin(), xs.end());
        std::sort(ys.begin(), ys.end());
    }
    for (int f = 0; f < 3; ++f) {
        ld sup = 0;  // largest value of f / pdf met by the quadrature: the bound B for Bernstein
        auto integrand = [&](ld aa, ld bb) -> ld {
            ld jac;
            const vec3<ld> w = dir_at(aa, bb, jac);
            const ld val = f == 0 ? 1 : (f == 1 ? -dot(w, F.nf) : std::max<ld>(0, dot(w, nr)));
            if (val <= 0) return 0;
            const ld q = pdf_at(ref, w);
            if (!(q > 0)) {
                gap = true;
                return 0;
            }
            sup = std::max(sup, val / q);
            return val * val / q * jac;
        };
        const quadrature_result m2 = integrate_rectangle(integrand, xs, ys, 1e-7L, 0, 1500);
        const bias_verdict v = bias_test(acc[f] / n_uniform, exact[f], m2.value + m2.error, 2 * sup, n_uniform, rho, floor);
        rep.max_abs_z = std::max(rep.max_abs_z, std::abs(v.z));
        if (v.flagged) (f == 0 ? rep.bias_flags_solid_angle : f == 1 ? rep.bias_flags_cosine : rep.bias_flags_irradiance)++;
    }
    if (gap) ++rep.support_gaps;
    auto integrand = [&](ld aa, ld bb) -> ld {
        ld jac;
        const vec3<ld> w = dir_at(aa, bb, jac);
        const ld q = pdf_at(ref, w);
        return std::isfinite(q) ? q * jac : 0;
    };
    const quadrature_result qi = integrate_rectangle(integrand, xs, ys, 1e-9L, 0, 1500);
    ++rep.integral_tested;
    const ld err = std::abs(qi.value - 1);
    const ld tol = 1e-6L + 4 * qi.error;
    rep.max_integral_error = std::max(rep.max_integral_error, static_cast<double>(err));
    if (!(err <= tol)) ++rep.integral_off;
}
}  // namespace detail

/// Run every per-sample check and the unbiasedness checks of `adapter` in precision T on
/// `opt.configs` configurations of category `cat`.
template <class T, class Adapter>
stress_report run_stress(const Adapter& adapter, category cat, const stress_options& opt = {}) {
    stress_report rep;
    rep.method = Adapter::name;
    rep.precision = std::numeric_limits<T>::digits <= 24 ? "float" : (std::numeric_limits<T>::digits <= 53 ? "double" : "long double");
    rep.category = to_string(cat);
    pcg32 g(opt.seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(cat) + 1, 17);
    // the bias check: rounding allowance, and the relative error below which nothing is flagged
    const bool is_float = std::numeric_limits<T>::digits <= 24;
    const ld rho = is_float ? 1e-5L : 1e-12L, floor = is_float ? 1e-4L : 4e-9L;
    for (int ci = 0; ci < opt.configs; ++ci) {
        const configuration cfg = draw(cat, g, opt.axis_aligned);
        detail::stress_case<T> c;
        c.tc = convert<T>(cfg);
        if (!c.tc.ok || !detail::reference_light(c.tc, c.L)) continue;
        ++rep.configs;
        c.p = vec_cast<ld>(c.tc.p);
        c.nr = vec_cast<ld>(c.tc.receiver_normal);
        c.F = make_local_frame(c.L, c.p);
        c.omega = solid_angle(c.L, c.p);
        c.visible = c.F.valid && c.omega > 0;
        rep.configs_visible += c.visible;
        const auto s = adapter.template make<T, T>(c.tc.light, c.tc.p, c.tc.receiver_normal);
        const auto ref = adapter.template make<ld, T>(c.L, c.p, c.nr);
        const rect<ld>& L = c.L;
        c.size = std::max(L.lx, L.ly);
        const ld extent = std::max({std::abs(L.s.x), std::abs(L.s.y), std::abs(L.s.z)}) + L.lx + L.ly;
        c.off_tol = 8 * detail::eps<T>() * extent;
        const bool do_bias = ci < opt.bias_configs && c.visible && Adapter::unbiased;
        const int n = do_bias ? std::max(opt.samples, opt.bias_samples) : opt.samples;
        ld acc[3] = {0, 0, 0};
        int n_uniform = 0;  // uniform (not forced) draws, which alone make up the unbiasedness estimate
        for (int k = 0; k < n; ++k) {
            vec2<T> u{uniform01<T>(g), uniform01<T>(g)};
            bool forced = false;
            if (g.next_double() < opt.forced_u_fraction) {
                const T v = (g.next_u32() & 1u) ? T(0) : one_minus_epsilon<T>();
                ((g.next_u32() & 1u) ? u.x : u.y) = v;
                forced = true;
            }
            if (do_bias && !forced) ++n_uniform;  // an invalid draw counts as a zero estimate
            const bool full = k < opt.samples;  // the per-sample checks
            const auto ls = s.sample(u);
            const ld pdf = static_cast<ld>(ls.pdf);
            if (full) {
                ++rep.samples;
                if (std::isnan(pdf)) ++rep.nan_pdf;
                else if (std::isinf(pdf)) ++rep.inf_pdf;
                else if (pdf < 0) ++rep.negative_pdf;
                if (!std::isfinite(static_cast<ld>(ls.point.x)) || !std::isfinite(static_cast<ld>(ls.point.y)) ||
                    !std::isfinite(static_cast<ld>(ls.point.z)))
                    ++rep.nan_point;
            }
            const bool valid = static_cast<bool>(ls.valid) && pdf > 0 && std::isfinite(pdf);
            if (!valid) {
                if (full && c.visible) ++rep.invalid_visible;
                continue;
            }
            if (full) {
                ++rep.valid_samples;
                detail::check_sample<T, Adapter>(c, s, ref, u, ls, pdf, rep);
            }
            if (do_bias && !forced) {  // forced border draws are not uniform: not part of the estimate
                // the integrand at the sampled point projected onto the light, in long double:
                // rounding of the returned world point is not the sampler's density. Where that
                // rounding exceeds 1e-4 of the height (a float light a hair below p), the point does
                // not resolve the geometry near the foot: there from the direction and the distance,
                // as a renderer evaluates it (cos theta' = h / distance)
                ld cl = 0, cr = 0;
                if (c.off_tol <= 1e-4L * c.F.h) {
                    ld a, b, z;
                    detail::light_coords(L, vec_cast<ld>(ls.point), a, b, z);
                    const vec3<ld> w = normalize((L.ux * (a + c.F.x0) + L.uy * (b + c.F.y0)) - c.F.nf * c.F.h);
                    cl = std::max<ld>(0, -dot(w, c.F.nf));
                    cr = std::max<ld>(0, dot(w, c.nr));
                } else {
                    const vec3<ld> w = normalize(vec_cast<ld>(ls.wi));
                    cl = std::min<ld>(1, c.F.h / static_cast<ld>(ls.distance));
                    cr = std::max<ld>(0, dot(w, c.nr));
                }
                acc[0] += 1 / pdf;
                acc[1] += cl / pdf;
                acc[2] += cr / pdf;
            }
        }
        if (do_bias) detail::check_bias_and_integral(c, ref, acc, n_uniform, rho, floor, rep);
    }
    return rep;
}

/// A stress report as one line per failure kind (what rectsample-stress prints).
inline std::string format_table(const stress_report* reports, std::size_t count) {
    std::ostringstream o;
    auto pct = [](long long k, long long n) {
        std::ostringstream s;
        s.precision(3);
        if (n == 0) s << "-";
        else s << k << " (" << 100.0 * static_cast<double>(k) / static_cast<double>(n) << "%)";
        return s.str();
    };
    o << "| measure |";
    for (std::size_t i = 0; i < count; ++i) o << " " << reports[i].category << " |";
    o << "\n|---|";
    for (std::size_t i = 0; i < count; ++i) o << "---|";
    o << "\n";
    auto row = [&](const char* name, auto get) {
        o << "| " << name << " |";
        for (std::size_t i = 0; i < count; ++i) o << " " << get(reports[i]) << " |";
        o << "\n";
    };
    using R = stress_report;
    row("configurations (visible)", [](const R& r) { return std::to_string(r.configs) + " (" + std::to_string(r.configs_visible) + ")"; });
    row("samples (valid)", [](const R& r) { return std::to_string(r.samples) + " (" + std::to_string(r.valid_samples) + ")"; });
    row("NaN pdf", [&](const R& r) { return pct(r.nan_pdf, r.samples); });
    row("Inf pdf", [&](const R& r) { return pct(r.inf_pdf, r.samples); });
    row("negative pdf", [&](const R& r) { return pct(r.negative_pdf, r.samples); });
    row("NaN point", [&](const R& r) { return pct(r.nan_point, r.samples); });
    row("point off the rectangle", [&](const R& r) { return pct(r.off_rect, r.valid_samples); });
    row("wi or distance not those of the point", [&](const R& r) { return pct(r.geometry_off, r.valid_samples); });
    row("pdf 0 although visible", [&](const R& r) { return pct(r.invalid_visible, r.samples); });
    row("pdf vs density > 1e-2", [&](const R& r) { return pct(r.pdf_off_1e2, r.valid_samples); });
    row("pdf vs density > 2x", [&](const R& r) { return pct(r.pdf_off_2x, r.valid_samples); });
    row("point vs exact map > 1e-3", [&](const R& r) { return pct(r.map_off_1e3, r.valid_samples); });
    row("pdf(sample) != pdf(direction)", [&](const R& r) { return pct(r.pdf_dir_mismatch, r.valid_samples); });
    row("pdf(sample) vs pdf(direction) > 1e-3", [&](const R& r) { return pct(r.pdf_dir_off_1e3, r.valid_samples); });
    row("pdf(wi) vs exact density at wi > 1e-2", [&](const R& r) { return pct(r.pdf_wi_off_1e2, r.pdf_wi_tested); });
    row("... not resolved by the direction", [&](const R& r) { return pct(r.pdf_wi_unresolved, r.pdf_wi_tested); });
    row("inverse round trip > 1e-3", [&](const R& r) { return pct(r.inverse_off_1e3, r.inverse_tested); });
    row("inverse round trip from (wi, uv) > 1e-3", [&](const R& r) { return pct(r.inverse_uv_off_1e3, r.inverse_uv_tested); });
    row("... not resolved by the sample's wi, uv themselves", [&](const R& r) { return pct(r.inverse_uv_unresolvable, r.inverse_uv_tested); });
    row("reference not evaluable", [&](const R& r) { return pct(r.reference_invalid, r.valid_samples); });
    row("biased (z>4, tail p<6e-5, rel. error > floor): Omega / cos / E", [](const R& r) {
        return std::to_string(r.bias_flags_solid_angle) + " / " + std::to_string(r.bias_flags_cosine) + " / " +
               std::to_string(r.bias_flags_irradiance) + " of " + std::to_string(r.bias_configs);
    });
    row("max |z|", [](const R& r) { std::ostringstream s; s.precision(2); s << std::fixed << r.max_abs_z; return s.str(); });
    row("integral of pdf != 1", [&](const R& r) {
        std::ostringstream s;
        s.precision(2);
        s << pct(r.integral_off, r.integral_tested) << ", max " << std::scientific << r.max_integral_error;
        return s.str();
    });
    row("pdf 0 where integrand is not", [&](const R& r) { return pct(r.support_gaps, r.bias_configs); });
    return o.str();
}

/// JSON object for one report.
inline std::string format_json(const stress_report& r) {
    std::ostringstream o;
    o.precision(6);
    o << "{\"method\":\"" << r.method << "\",\"precision\":\"" << r.precision << "\",\"category\":\"" << r.category
      << "\",\"configs\":" << r.configs << ",\"configs_visible\":" << r.configs_visible << ",\"samples\":" << r.samples
      << ",\"valid_samples\":" << r.valid_samples << ",\"nan_pdf\":" << r.nan_pdf << ",\"inf_pdf\":" << r.inf_pdf
      << ",\"negative_pdf\":" << r.negative_pdf << ",\"nan_point\":" << r.nan_point << ",\"off_rect\":" << r.off_rect << ",\"geometry_off\":" << r.geometry_off
      << ",\"invalid_visible\":" << r.invalid_visible << ",\"pdf_off_1e-2\":" << r.pdf_off_1e2
      << ",\"pdf_off_2x\":" << r.pdf_off_2x << ",\"map_off_1e-3\":" << r.map_off_1e3
      << ",\"pdf_dir_mismatch\":" << r.pdf_dir_mismatch << ",\"pdf_dir_off_1e-3\":" << r.pdf_dir_off_1e3
      << ",\"pdf_wi_tested\":" << r.pdf_wi_tested << ",\"pdf_wi_off_1e-2\":" << r.pdf_wi_off_1e2
      << ",\"pdf_wi_unresolved\":" << r.pdf_wi_unresolved << ",\"inverse_tested\":" << r.inverse_tested
      << ",\"inverse_off_1e-3\":" << r.inverse_off_1e3 << ",\"inverse_uv_tested\":" << r.inverse_uv_tested
      << ",\"inverse_uv_off_1e-3\":" << r.inverse_uv_off_1e3 << ",\"inverse_uv_unresolvable\":" << r.inverse_uv_unresolvable
      << ",\"reference_invalid\":" << r.reference_invalid
      << ",\"bias_configs\":" << r.bias_configs << ",\"bias_flags\":{\"solid_angle\":" << r.bias_flags_solid_angle
      << ",\"cosine\":" << r.bias_flags_cosine << ",\"irradiance\":" << r.bias_flags_irradiance << "}"
      << ",\"max_abs_z\":" << r.max_abs_z
      << ",\"integral_tested\":" << r.integral_tested << ",\"integral_off\":" << r.integral_off
      << ",\"max_integral_error\":" << r.max_integral_error << ",\"support_gaps\":" << r.support_gaps
      << ",\"hard_failures\":" << r.hard_failures() << "}";
    return o.str();
}

}  // namespace rectsample::testing
