// rectsample/sr.hpp - spherical rectangles: exact, invertible solid-angle sampling of a rectangle.
//
// Urena, Fajardo & King, "An area-preserving parametrization for spherical rectangles",
// CGF 32(4) 2013 (EGSR): u in [0,1)^2 -> direction, uniform in solid angle over the
// rectangle seen from p; with the two numerical fixes of Pekelis & Hery, Pixar Tech Memo
// 14-01 (2014), secs. 3.3 and 3.4, each reporting the exact density of its own map.
//
// The map is Urena's, evaluated in a cancellation-free form (docs/methods/sr.md):
// in the light's frame (foot-relative extents [x0,x1] x [y0,y1], height h), the first
// component splits the solid angle at a line x = const. With e0 and e1 the solid angles of
// the strips of the light's plane beyond its left and right edges and B = beta1 - beta0
// (beta_j = atan(y_j / h)), the strips (-inf, x] and [x, inf) subtend
//     theta_- = e0 + u Omega,   theta_+ = e1 + (1 - u) Omega,   theta_- + theta_+ = 2 B,
// and Urena's eqs. (6)-(8) become
//     x = h sin((theta_- - theta_+)/2) / (2 sqrt(S_+ S_- K_+ K_-)),
// S_+- = sin(theta_+-/2), K_+- = cos(beta1 - theta_+-/2): half angles only, each computed
// from the side where it is small, from one sincos of u Omega / 2 per sample. The second
// component (Urena's second step: the sine of the elevation uniform) is evaluated through 1 + h_v and
// 1 - h_v, both sums of positive terms. Near the line of an edge, between its corners, the
// VOS denominators of Omega and of the strips are regrouped so that they do not cancel.
#pragma once

#include "view.hpp"
#include "detail/blend.hpp"
#include "detail/trig.hpp"
#include "detail/pack4.hpp"
#include "detail/pack8.hpp"
#include "detail/pack_twin.hpp"
#include "detail/power_of_two.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace rectsample {

/// Thresholds of the memo's two fixes, in the light's own geometry (docs/methods/sr.md).
struct sr_params {
    double small_angle = 1e-9;  ///< sec. 3.3: Omega below this -> first component is the identity (x uniform)
    double taylor = 2e-3;       ///< sec. 3.4: half-diagonal / distance below this -> area sampling, pdf d^2/(cos th' A)

    /// Thresholds for the precision S (float, double, long double): one to two decades inside
    /// the range where the map agrees with the exact one (docs/methods/sr.md).
    template <class S>
    static sr_params defaults() {
        sr_params p;
        if (std::is_same<S, float>::value) {
            p.small_angle = 1e-9;
            p.taylor = 2e-3;
        } else if (std::is_same<S, double>::value) {
            p.small_angle = 1e-18;
            p.taylor = 1e-6;
        } else {
            p.small_angle = 1e-22;
            p.taylor = 1e-8;
        }
        return p;
    }
};

namespace detail {
/// sqrt of the smallest normal number of S, exactly (a power of two), at compile time.
template <class S> constexpr long double sqrt_min_normal() {
    long double r = 1;
    for (int k = 0; k < (1 - std::numeric_limits<S>::min_exponent + 1) / 2; ++k) r *= 0.5L;
    return r;
}
static_assert(sqrt_min_normal<float>() == 0x1p-63L && sqrt_min_normal<double>() == 0x1p-511L, "sqrt(min normal)");
template <class T> RECTSAMPLE_INLINE sin_cos<T> sc_add(const sin_cos<T>& a, const sin_cos<T>& b) {
    return {a.s * b.c + a.c * b.s, a.c * b.c - a.s * b.s};
}
template <class T> RECTSAMPLE_INLINE sin_cos<T> sc_sub(const sin_cos<T>& a, const sin_cos<T>& b) {
    return {a.s * b.c - a.c * b.s, a.c * b.c + a.s * b.s};
}
template <class T> RECTSAMPLE_INLINE sin_cos<T> sc_select(const mask_t<T>& m, const sin_cos<T>& a, const sin_cos<T>& b) {
    return {select<T>(m, a.s, b.s), select<T>(m, a.c, b.c)};
}
/// The exact power-of-two rescaling of a setup whose largest length is m: inverse_power_of_two(m)
/// where products up to degree 12 of such lengths could leave the range of T (m outside
/// [2^-8, 2^8]), else 1. Exact either way, so it changes no result; the common case skips it
/// (a predictable branch).
template <class T> struct scale_factor {
    T k, inv;  ///< the factor and 1 / k
};
template <class T> RECTSAMPLE_INLINE scale_factor<T> rescale_factor(const T& m) {
    const mask_t<T> rescale = mask_or<mask_t<T>>(!(m >= lit<T>(0x1p-8)), m > lit<T>(0x1p8));
    scale_factor<T> f{lit<T>(1), lit<T>(1)};
    if (any_of<T>(rescale)) {
        f.k = select<T>(rescale, inverse_power_of_two(m), f.k);  // finite for any m
        f.inv = lit<T>(1) / f.k;
    }
    return f;
}

struct broadcast_tag {};
template <class T, class U> T bcast(const U& u) { return T(u); }
template <class T, class U> sin_cos<T> bcast_sc(const sin_cos<U>& u) { return {T(u.s), T(u.c)}; }

/// VOS denominator of the triangle (corner_a, corner_b, +-e_x) for the strip beyond a light
/// edge: X is the signed distance of the edge from the foot, away from the light (-x0 or x1),
/// ra, rb the distances to its two corners, Ds = X^2 + h^2, bb = B0^2 B1^2, hyy = h^2 + y0 y1.
/// It is S + X (ra + rb) with S = |a||b| + a.b, taken without cancellation as |a x b|^2 /
/// (|a||b| - a.b) when a.b < 0. For X < 0 that sum cancels where the strip is seen from far along
/// it (S ~ -X (ra + rb) ~ 2 X^2), and the other form, (ra + X)(rb + X) + hyy = B0^2 B1^2 / ((ra - X)
/// (rb - X)) + hyy, cancels where the foot is near the edge's line between its corners (hyy < 0):
/// of the two, the one that keeps more of its terms (tests/test_sr.cpp bounds the strip's half
/// angle over random float configurations). One division for both.
template <class T> RECTSAMPLE_INLINE T edge_den(const T& X, const T& Ds, const T& ra, const T& rb, const T& ly, const T& hyy,
                              const T& bb, const T& y0y1) {
    const T nn = ra * rb, d = Ds + y0y1, one = lit<T>(1);
    const mask_t<T> dpos = d >= lit<T>(0);
    const T A = (ra - X) * (rb - X);
    const T Bd = select<T>(dpos, one, vmax(nn - d, lit<T>(std::numeric_limits<scalar_t<T>>::min())));
    const T inv = one / (A * Bd);
    const T S = select<T>(dpos, nn + d, ly * ly * Ds * A * inv);
    const T w = X * (ra + rb);
    const T n = S + w;
    const T q = bb * Bd * inv;
    const T o = q + hyy;
    const mask_t<T> use_o = mask_and<mask_t<T>>(X < lit<T>(0), abs(o) * (S - w) >= abs(n) * (q + abs(hyy)));
    return select<T>(use_o, o, n);
}
/// 1 + h_v and 1 - h_v (times r0 r1) for the second component at abscissa with D^2 = Ds:
/// Urena et al.'s second component rewritten as sums of positive terms. y0 + y1 >= 0 (the caller mirrors).
template <class T>
struct elevation {
    T P0, Q1, DR;  ///< (1 + h0) r0 r1, (1 - h1) r0 r1, (h1 - h0) r0 r1
    T r0, r1;
};
template <class T> RECTSAMPLE_INLINE elevation<T> make_elevation(const T& Ds, const T& y0, const T& y1, const T& ly) {
    elevation<T> e;
    e.r0 = root(Ds + y0 * y0);
    e.r1 = root(Ds + y1 * y1);
    const mask_t<T> pos0 = y0 >= lit<T>(0);
    const T den = select<T>(pos0, y1 * e.r0 + y0 * e.r1, e.r0 - y0);
    const T r1y = e.r1 + y1;
    const T inv = lit<T>(1) / (den * r1y);
    const T inv_den = r1y * inv, inv_r1y = den * inv;
    e.P0 = select<T>(pos0, (e.r0 + y0) * e.r1, Ds * e.r1 * inv_den);
    e.DR = select<T>(pos0, Ds * ly * (y1 + y0) * inv_den, y1 * e.r0 - y0 * e.r1);
    e.Q1 = Ds * e.r0 * inv_r1y;
    return e;
}
/// h(ya) - h(yb) = ya/ra - yb/rb without cancellation, given dy = ya - yb >= 0 (Ds = D^2).
template <class T> T elevation_diff(const T& ya, const T& ra, const T& yb, const T& rb, const T& dy, const T& Ds) {
    const mask_t<T> same = ya * yb > lit<T>(0);
    const T den = ya * rb + yb * ra;
    const T same_v = Ds * dy * (ya + yb) / (select<T>(same, den, lit<T>(1)) * ra * rb);
    return select<T>(same, same_v, ya / ra - yb / rb);
}
/// The two triangle denominators of rect_half_angle regrouped about the pair of corners of an
/// edge whose line passes near the foot, between them (rect_half_angle's comment): each part
/// without cancellation. my, mx: what x_k^2 + h^2 (y_k^2 + h^2) must stay below for that edge.
template <class T>
RECTSAMPLE_COLD void regroup_near_edges(T xa, T xb, T y0, T y1, T h2, T ra0, T ra1, T rb0, T rb1, T my, T mx, T& D1, T& D2) {
    using M = mask_t<T>;
    const T zero = lit<T>(0);
    const T D0s = xa * xa + h2, D1s = xb * xb + h2, B0s = y0 * y0 + h2, B1s = y1 * y1 + h2;
    const T y0y1 = y0 * y1, x0x1 = xa * xb;
    const T d_a0b0 = x0x1 + B0s, d_b0b1 = D1s + y0y1, d_a0a1 = D0s + y0y1, d_b1a1 = x0x1 + B1s;
    const M y_in = y0y1 < zero, x_in = x0x1 < zero;
    const M near_l = mask_and<M>(y_in, D0s < my), near_r = mask_and<M>(y_in, D1s < my);
    const M near_b = mask_and<M>(x_in, B0s < mx), near_t = mask_and<M>(x_in, B1s < mx);
    const T ly = y1 - y0, lx = xb - xa, dy2 = y1 * y1 - y0 * y0, dx2 = xb * xb - xa * xa;
    // |a||b| + a.b of a pair differing in one coordinate by l (|a x b|^2 = l^2 Ds)
    const auto pair_sum = [&](const T& ra, const T& rb, const T& dot, const T& l, const T& Ds) {
        return select<T>(dot < zero, l * l * Ds / (ra * rb - dot), ra * rb + dot);
    };
    // a_k |b| + b_k |a| for the coordinate in which they differ (a_k < 0 < b_k: (b_k^2 |a|^2 -
    // a_k^2 |b|^2) / (b_k |a| - a_k |b|) with b_k^2 |a|^2 - a_k^2 |b|^2 = Ds (b_k^2 - a_k^2))
    const auto comp_sum = [&](const T& ak, const T& bk, const T& ra, const T& rb, const T& Ds, const T& d2) {
        return select<T>(ak * bk < zero, Ds * d2 / (bk * ra - ak * rb), ak * rb + bk * ra);
    };
    // triangle 1 (a0, b0, b1): about the right edge (b0, b1), or the bottom edge (a0, b0)
    const T Gr = pair_sum(rb0, rb1, d_b0b1, ly, D1s), Yr = comp_sum(y0, y1, rb0, rb1, D1s, dy2);
    const T D1r = ra0 * Gr + ((x0x1 + h2) * (rb0 + rb1) + y0 * Yr);
    const T Gb = pair_sum(ra0, rb0, d_a0b0, lx, B0s), Xb = comp_sum(xa, xb, ra0, rb0, B0s, dx2);
    const T D1b = rb1 * Gb + (xb * Xb + (y0y1 + h2) * (ra0 + rb0));
    // triangle 2 (a0, b1, a1): about the left edge (a0, a1), or the top edge (a1, b1)
    const T Gl = pair_sum(ra0, ra1, d_a0a1, ly, D0s), Yl = comp_sum(y0, y1, ra0, ra1, D0s, dy2);
    const T D2l = rb1 * Gl + ((x0x1 + h2) * (ra0 + ra1) + y1 * Yl);
    const T Gt = pair_sum(ra1, rb1, d_b1a1, lx, B1s), Xt = comp_sum(xa, xb, ra1, rb1, B1s, dx2);
    const T D2t = ra0 * Gt + (xa * Xt + (y0y1 + h2) * (ra1 + rb1));
    D1 = select<T>(near_r, D1r, select<T>(near_b, D1b, D1));
    D2 = select<T>(near_l, D2l, select<T>(near_t, D2t, D2));
}
/// Solid angle of the rectangle [xa, xb] x [y0, y1] at height h with corner distances
/// r_a0, r_a1, r_b0, r_b1: merged Van Oosterom-Strackee, (sin, cos) of Omega/2 up to a common
/// positive factor (accurate while Omega/2 <= pi/2; the angle itself is accurate up to 2 pi).
template <class T> RECTSAMPLE_INLINE sin_cos<T> rect_half_angle(const T& xa, const T& xb, const T& y0, const T& y1, const T& h2,
                                              const T& ra0, const T& ra1, const T& rb0, const T& rb1, const T& N) {
    const T d_a0b0 = xa * xb + y0 * y0 + h2, d_a0b1 = xa * xb + y0 * y1 + h2, d_b0b1 = xb * xb + y0 * y1 + h2;
    const T d_a0a1 = xa * xa + y0 * y1 + h2, d_b1a1 = xa * xb + y1 * y1 + h2;
    // summed as trees: shorter dependency chains
    T D1 = (ra0 * rb0 * rb1 + d_a0b0 * rb1) + (d_a0b1 * rb0 + d_b0b1 * ra0);
    T D2 = (ra0 * rb1 * ra1 + d_a0b1 * ra1) + (d_a0a1 * rb1 + d_b1a1 * ra0);
    // Near the line of an edge, between its corners, the two corners of that edge are seen nearly
    // opposite and the four terms of the triangle holding it cancel (to ~ (distance to the line /
    // corner distance)^2 of their size: Omega loses percents in float beside an edge at a
    // grazing height, tests/test_sr.cpp). There the triangle's
    // denominator is regrouped as r_c (|a||b| + a.b) + c.(a |b| + b |a|) about that pair (a, b), each
    // part without cancellation: |a||b| + a.b = |a x b|^2 / (|a||b| - a.b), and the one cancelling
    // component of a |b| + b |a| as (a_k^2 |b|^2 - b_k^2 |a|^2) / (a_k |b| - b_k |a|). Rare (more
    // than 10 bits at stake): a predictable branch, out of line.
    using M = mask_t<T>;
    const T tau = lit<T>(0x1p-10);
    const T xs = vmin(xa * xa, xb * xb), ys = vmin(y0 * y0, y1 * y1);  // the smaller squares: x_k^2 + h^2 is D_k^2
    const T my = tau * ys, mx = tau * xs;
    if (any_of<T>(mask_or<M>(xs + h2 < my, ys + h2 < mx)))
        regroup_near_edges(xa, xb, y0, y1, h2, ra0, ra1, rb0, rb1, my, mx, D1, D2);
    return {N * (D1 + D2), D1 * D2 - N * N};  // tan(Omega/2) = s/c (not normalised)
}
/// Omega / 2 for a foot over the light (xa <= 0 <= xb, y0 <= 0 <= y1), as (sin, cos) up to a
/// common positive factor: the sum of the four quadrants' solid angles about the foot,
/// atan(|x y| / (h r)) each, whose half angles are the arguments of (D_x B_y + h r) + i |x y|
/// (D_x = sqrt(x^2 + h^2), B_y = sqrt(y^2 + h^2): D_x^2 B_y^2 = h^2 r^2 + x^2 y^2), multiplied.
/// Every part is a sum of positive terms, where the merged VOS splits the light along its
/// diagonal a0-b1 and cancels near it (error ~ eps d / h, tan(Omega/2) of two terms ~ d^3).
/// The result has magnitude ~1 (not the VOS pair's common factor: the caller normalises).
template <class T>
RECTSAMPLE_INLINE sin_cos<T> over_half_angle(const T& xa, const T& xb, const T& y0, const T& y1, const T& h, const T& D0,
                                             const T& D1, const T& B0, const T& B1, const T& ra0, const T& ra1,
                                             const T& rb0, const T& rb1) {
    const auto quadrant = [&](const T& D, const T& B, const T& x, const T& y, const T& r) {
        return sin_cos<T>{abs(x * y), D * B + h * r};
    };
    const auto mul = [](const sin_cos<T>& a, const sin_cos<T>& b) { return sc_add(a, b); };  // (c + i s) products
    // each pair brought to magnitude ~1 by a power of two (exact): the product of all four has
    // degree 8, its squared magnitude degree 16, beyond float's range for lengths ~2^8
    const auto unit = [](const sin_cos<T>& z) {
        const T k = inverse_power_of_two(vmax(abs(z.s), abs(z.c)));
        return sin_cos<T>{z.s * k, z.c * k};
    };
    const sin_cos<T> left = unit(mul(quadrant(D0, B0, xa, y0, ra0), quadrant(D0, B1, xa, y1, ra1)));
    const sin_cos<T> right = unit(mul(quadrant(D1, B0, xb, y0, rb0), quadrant(D1, B1, xb, y1, rb1)));
    return mul(left, right);
}
/// SR's inside test of pdf() and invert(): the hit is on the light up to the rounding of the hit
/// itself (tol_x, tol_y, plus the error of wi, ~eps, amplified by 1/cos(theta') = t/h at
/// glancing directions), so that directions sampled on the boundary count as inside.
template <class T>
RECTSAMPLE_INLINE mask_t<T> sr_inside(const rect_view<T>& v, const mask_t<T>& valid, const T& tol_x, const T& tol_y,
                                       const plane_hit<T>& hit) {
    // tolerance tol + 8 eps |coordinate| t / h, compared after multiplying through by h > 0
    // (valid implies h > 0; invalid lanes compare garbage and are masked)
    const T h = v.f.h;
    const T amp = lit<T>(8 * std::numeric_limits<scalar_t<T>>::epsilon()) * hit.t;
    const T tx = tol_x * h + amp * abs(hit.a + v.f.x0), ty = tol_y * h + amp * abs(hit.b + v.f.y0);
    const T ah = hit.a * h, bh = hit.b * h;
    using M = mask_t<T>;
    const M front = mask_and<M>(mask_and<M>(valid, hit.cos_light > lit<T>(0)), isfinite(hit.t));
    const M in_x = mask_and<M>(ah >= -tx, ah <= v.lx * h + tx), in_y = mask_and<M>(bh >= -ty, bh <= v.ly * h + ty);
    return mask_and<M>(front, mask_and<M>(in_x, in_y));
}

/// sr_inside(hit) for the hit of wi, without the ray/plane division t = h / cos theta': both
/// sides of each comparison multiplied by cos^2 > 0 (c t = h, c |x| = h |wi.ux|), so the
/// same test and the same tolerance (pdf() needs only this mask, not the hit).
template <class T>
RECTSAMPLE_INLINE mask_t<T> sr_inside_direction(const rect_view<T>& v, const mask_t<T>& valid, const T& tol_x,
                                                 const T& tol_y, const vec3<T>& wi) {
    const T c = -dot(wi, v.f.nf), h = v.f.h;  // cos theta' at the light; front side: c > 0
    const T px = dot(wi, v.ux), py = dot(wi, v.uy);
    const T hx = h * px, hy = h * py;  // x c and y c for the hit (x, y)
    const T hc = h * c, hc2 = hc * c;
    const T e8h = lit<T>(8 * std::numeric_limits<scalar_t<T>>::epsilon()) * h;
    const T ax = hc * (hx - v.f.x0 * c), by = hc * (hy - v.f.y0 * c);  // a h c^2, b h c^2
    const T tx = tol_x * hc2 + e8h * abs(hx), ty = tol_y * hc2 + e8h * abs(hy);
    using M = mask_t<T>;
    // (sr_inside also asks for a finite t = h / c: here h <= c max, without dividing)
    const T big = lit<T>(std::numeric_limits<scalar_t<T>>::max());
    const M front = mask_and<M>(mask_and<M>(valid, c > lit<T>(0)), mask_and<M>(isfinite(c), h <= c * big));
    const M in_x = mask_and<M>(ax >= -tx, ax <= v.lx * hc2 + tx), in_y = mask_and<M>(by >= -ty, by <= v.ly * hc2 + ty);
    return mask_and<M>(front, mask_and<M>(in_x, in_y));
}

}  // namespace detail

template <class T>
class sr_sampler : public sampler_shape<T> {
public:
    /// Per-shading-point setup: frame, corner distances, Omega and the half angles e0/2, e1/2, B.
    RECTSAMPLE_INLINE sr_sampler(const rect<T>& light, const vec3<T>& p, const sr_params& prm = sr_params::defaults<scalar_t<T>>())
        : sr_sampler(light, p, prm, true) {}

    /// pdf by direction with only the part of the setup it needs (frame, Omega, regimes): what a
    /// renderer's MIS weight calls for a BSDF-sampled direction. Equal to sr_sampler(light, p, prm).pdf(wi).
    RECTSAMPLE_INLINE static T pdf(const rect<T>& light, const vec3<T>& p, const vec3<T>& wi,
                                      const sr_params& prm = sr_params::defaults<scalar_t<T>>()) {
        return sr_sampler(light, p, prm, false).pdf(wi);
    }

private:
    /// The setup; with map = false, only what pdf() reads (the sampling constants are left zero).
    RECTSAMPLE_INLINE sr_sampler(const rect<T>& light, const vec3<T>& p, const sr_params& prm, bool map)
        : v_(light, p) {
        const T zero = lit<T>(0), one = lit<T>(1);
        valid_ = v_.f.valid;
        // Invalid lanes (bad input) compute garbage, possibly NaN, that never leaves: every result
        // is selected by valid_ (nothing below waits for the validity test: short dependency chain).
        const T hf = v_.f.h, xa = v_.f.x0, xb = v_.f.x1, ya = v_.f.y0, yb = v_.f.y1;
        // work in units of the setup's largest length (the map is scale-invariant): no overflow
        // of the VOS products (degree 6) for huge or far lights, in float. The length is
        // max(|p - s|_inf, lx, ly), within a factor 3 of the frame's extents, taken from the
        // inputs so that the scaling does not wait for the frame (short dependency chain).
        const vec3<T> ds = p - light.s;
        const T m = vmax(vmax(vmax(abs(ds.x), abs(ds.y)), vmax(abs(ds.z), light.lx)), light.ly);
        const detail::scale_factor<T> k = detail::rescale_factor(m);  // (|VOS|^2 has degree 12)
        scale_ = k.k;
        inv_scale_ = k.inv;
        const T xc = (xa + xb) * lit<T>(0.5), yc = (ya + yb) * lit<T>(0.5);
        const T h = hf * scale_, x0 = xa * scale_, x1 = xb * scale_;
        lx_ = v_.lx * scale_;
        ly_ = v_.ly * scale_;
        mirror_y_ = (ya + yb) < zero;  // mirror y so that y1 >= |y0| (the map is symmetric)
        // (the same test as a blend: it follows the configuration and sits early on the setup's chain)
        const detail::blend_mask<T> flip_b = detail::blend_mask<T>::less(ya + yb, zero);
        y0_ = flip_b(-yb, ya) * scale_;
        y1_ = flip_b(-ya, yb) * scale_;
        y0_unmirrored_ = ya * scale_;
        h_ = h;
        x0_ = x0;
        x1_ = x1;
        h2_ = h * h;
        // tolerance of the inside test of pdf()/invert(): directions computed from points on the
        // boundary must count as inside (rounding of the ray/plane hit, in light units)
        const T eps8 = lit<T>(8 * std::numeric_limits<scalar_t<T>>::epsilon());
        tol_x_ = eps8 * (abs(xa) + abs(xb) + hf);
        tol_y_ = eps8 * (abs(ya) + abs(yb) + hf);
        const T y0 = y0_, y1 = y1_, h2 = h2_;
        const T D0s = x0 * x0 + h2, D1s = x1 * x1 + h2;
        r00_ = detail::root(D0s + y0 * y0);
        r01_ = detail::root(D0s + y1 * y1);
        r10_ = detail::root(D1s + y0 * y0);
        r11_ = detail::root(D1s + y1 * y1);
        // Omega: one merged VOS atan2; with the foot over the light, the four quadrants about it
        // (over_half_angle: VOS cancels near the diagonal it splits along). Their product has
        // degree 8: only where it stays normal (D0 D1 B0 B1 > 2^-40, in the setup's units).
        using M = mask_t<T>;
        detail::sin_cos<T> vos_raw =
            detail::rect_half_angle(x0, x1, y0, y1, h2, r00_, r01_, r10_, r11_, h * lx_ * ly_);
        const M over_foot = mask_and<M>(mask_and<M>(x0 <= zero, x1 >= zero), mask_and<M>(y0 <= zero, y1 >= zero));
        M over = M(false);
        if (any_of<T>(over_foot)) {
            const T D0 = detail::root(D0s), D1 = detail::root(D1s);
            const T B0 = detail::root(h2 + y0 * y0), B1 = detail::root(h2 + y1 * y1);
            over = mask_and<M>(over_foot, (D0 * D1) * (B0 * B1) > lit<T>(0x1p-40));
            const detail::sin_cos<T> q = detail::over_half_angle(x0, x1, y0, y1, h, D0, D1, B0, B1, r00_, r01_, r10_, r11_);
            vos_raw = detail::sc_select(over, q, vos_raw);
        }
        // 1 / Omega (the pdf): for Omega <= pi/2 (|s| <= c) and float lanes, the reciprocal of
        // 2 atan(s / c) by its own polynomial, which need not wait for the angle; else 1 / Omega.
        // Omega itself only where the map or the other case needs it.
        const T vs = abs(vos_raw.s), vc = vos_raw.c;
        T inv_omega = lit<T>(0);
        M small = M(false);
        if constexpr (detail::is_float_lane<T>) {
            small = vs <= vc;  // (false for NaN; s = c = 0 gives NaN below, i.e. Omega = 0)
            const T q = vs / vc, iq = vc / vs;  // (shared by both kernels)
            inv_omega = detail::inv_twice_atan01(q, iq);
            const bool all_small = all_of<T>(small);
            if (map || !all_small) omega_ = lit<T>(2) * detail::atan2_upper_quotients(vs, vc, q, iq);
            if (!all_small) inv_omega = select<T>(small, inv_omega, one / omega_);  // (Omega = 0 gives inf)
        } else {
            omega_ = lit<T>(2) * detail::atan2_upper(vs, vc);
            inv_omega = one / omega_;
        }
        // regimes: sec. 3.4 (light small seen from p: area sampling), sec. 3.3 (Omega unresolved)
        const T xcs = xc * scale_, ycs = yc * scale_;
        const T dc2 = xcs * xcs + ycs * ycs + h2;
        const T rad2 = (lx_ * lx_ + ly_ * ly_) * lit<T>(0.25);
        const T tay = static_cast<T>(static_cast<scalar_t<T>>(prm.taylor));
        taylor_ = mask_and<M>(valid_, rad2 < tay * tay * dc2);
        // Omega >= small_angle as 1 / Omega <= 1 / small_angle (inf and NaN, i.e. Omega = 0, fail it)
        const T inv_small = static_cast<T>(static_cast<scalar_t<T>>(
            prm.small_angle > 0 ? 1 / prm.small_angle : std::numeric_limits<double>::infinity()));
        identity_ = mask_and<M>(mask_and<M>(valid_, !taylor_), !(inv_omega <= inv_small));
        const M omega_ok = mask_and<M>(inv_omega > zero, isfinite(inv_omega));
        // (not finite and positive only in lanes that are invalid or in a fallback regime, whose
        // density replaces it: no select on the pdf's path)
        inv_omega_ = inv_omega;
        valid_ = mask_and<M>(valid_, mask_or<M>(mask_or<M>(taylor_, identity_), omega_ok));
        // every squared distance of the setup and the map contains h^2: with h below sqrt of the
        // smallest normal number (x 8) in units of the largest length, they leave the normal range
        // of T and nothing computed from them holds (pdfs orders of magnitude off; the fuzz
        // target's find is a test in tests/test_sr.cpp). Only such a point (within ~1e-18 of the
        // light's size of its plane, in float) gets no sample.
        constexpr long double h_min_v = 8 * detail::sqrt_min_normal<scalar_t<T>>();  // 2^-60 (float), 2^-508 (double)
        const T h_min = lit<T>(h_min_v);
        valid_ = mask_and<M>(valid_, h >= h_min);
        if (map) map_setup(vos_raw, over);
    }

    /// The sampling constants: beta_j, B, e0/2, e1/2, Omega/2 (normalisations sharing two divisions).
    RECTSAMPLE_INLINE void map_setup(const detail::sin_cos<T>& vos_raw, const mask_t<T>& over) {
        const T zero = lit<T>(0), one = lit<T>(1);
        const T x0 = x0_, x1 = x1_, y0 = y0_, y1 = y1_, h = h_, h2 = h2_;
        const T D0s = x0 * x0 + h2, D1s = x1 * x1 + h2;
        const T B0s = h2 + y0 * y0, B1s = h2 + y1 * y1;
        const T B0 = detail::root(B0s), B1 = detail::root(B1s);
        const T y0y1 = y0 * y1, hyy = h2 + y0y1, bb = B0s * B1s;
        const T N = h * ly_;  // triple product of each edge triangle
        const T g0 = detail::edge_den(-x0, D0s, r00_, r01_, ly_, hyy, bb, y0y1);
        const T g1 = detail::edge_den(x1, D1s, r10_, r11_, ly_, hyy, bb, y0y1);
        const T rho0 = detail::root(N * N + g0 * g0), rho1 = detail::root(N * N + g1 * g1);
        const T rhov = detail::root(vos_raw.s * vos_raw.s + vos_raw.c * vos_raw.c);
        const T tiny = lit<T>(std::numeric_limits<scalar_t<T>>::min());
        const T i01 = one / vmax(rho0 * rho1, tiny), ivB = one / vmax(rhov * B0 * B1, tiny);
        const T iB = rhov * ivB;  // 1 / (B0 B1)
        sin_beta0_ = y0 * B1 * iB;
        cos_beta0_ = h * B1 * iB;
        sin_beta1_ = y1 * B0 * iB;
        cos_beta1_ = h * B0 * iB;
        beta_diff_ = {h * ly_ * iB, hyy * iB};  // (sin, cos) of B = beta1 - beta0
        half_e0_ = {N * rho1 * i01, g0 * rho1 * i01};
        half_e1_ = {N * rho0 * i01, g1 * rho0 * i01};
        const T iA = one / (lx_ * ly_);  // 1 / lx and 1 / ly sharing one division (for uv)
        inv_lx_ = ly_ * iA;
        inv_ly_ = lx_ * iA;
        // Omega / 2: merged VOS while below pi/2, else pi - ((pi - B) + e0/2 + e1/2); the
        // quadrants' product (over the light) at any angle
        const T irv = B0 * B1 * ivB;  // 1 / rhov
        const detail::sin_cos<T> vos{vos_raw.s * irv, vos_raw.c * irv};
        const detail::sin_cos<T> comp =
            detail::sc_add(detail::sc_add(detail::sin_cos<T>{beta_diff_.s, -beta_diff_.c}, half_e0_), half_e1_);
        half_omega_ = detail::sc_select(mask_or<mask_t<T>>(vos.c >= zero, over), vos, detail::sin_cos<T>{comp.s, -comp.c});
    }

public:

    /// The same setup in every lane of a packet type T, from a scalar sampler (batch sampling).
    template <class U>
    sr_sampler(const sr_sampler<U>& o, detail::broadcast_tag)
        : v_(bcast_view(o.v_)) {
        using detail::bcast;
        valid_ = mask_t<T>(bool(o.valid_)), mirror_y_ = mask_t<T>(bool(o.mirror_y_));
        taylor_ = mask_t<T>(bool(o.taylor_)), identity_ = mask_t<T>(bool(o.identity_));
        x0_ = bcast<T>(o.x0_), x1_ = bcast<T>(o.x1_), y0_ = bcast<T>(o.y0_), y1_ = bcast<T>(o.y1_);
        h_ = bcast<T>(o.h_), h2_ = bcast<T>(o.h2_), lx_ = bcast<T>(o.lx_), ly_ = bcast<T>(o.ly_);
        r00_ = bcast<T>(o.r00_), r01_ = bcast<T>(o.r01_), r10_ = bcast<T>(o.r10_), r11_ = bcast<T>(o.r11_);
        sin_beta0_ = bcast<T>(o.sin_beta0_), cos_beta0_ = bcast<T>(o.cos_beta0_), sin_beta1_ = bcast<T>(o.sin_beta1_), cos_beta1_ = bcast<T>(o.cos_beta1_);
        inv_lx_ = bcast<T>(o.inv_lx_), inv_ly_ = bcast<T>(o.inv_ly_);
        beta_diff_ = detail::bcast_sc<T>(o.beta_diff_), half_e0_ = detail::bcast_sc<T>(o.half_e0_);
        half_e1_ = detail::bcast_sc<T>(o.half_e1_), half_omega_ = detail::bcast_sc<T>(o.half_omega_);
        omega_ = bcast<T>(o.omega_), inv_omega_ = bcast<T>(o.inv_omega_);
        scale_ = bcast<T>(o.scale_), inv_scale_ = bcast<T>(o.inv_scale_);
        y0_unmirrored_ = bcast<T>(o.y0_unmirrored_), tol_x_ = bcast<T>(o.tol_x_), tol_y_ = bcast<T>(o.tol_y_);
    }

    mask_t<T> valid() const { return valid_; }
    /// The light seen from p (frame shared with the other samplers; used by sr_cosine.hpp).
    const detail::rect_view<T>& view() const { return v_; }
    T solid_angle() const { return select<T>(valid_, omega_, lit<T>(0)); }
    /// Which regime each lane is in (for tests and the stress tool): sec. 3.4 fallback, sec. 3.3 fix.
    mask_t<T> taylor_regime() const { return taylor_; }
    mask_t<T> identity_regime() const { return identity_; }

    /// Urena et al. 2013 (first component, eqs. 6-8 as cited by the memo, in half-angle form), or the
    /// memo's fallbacks; pdf with respect to solid angle, the exact density of the map used.
    light_sample<T> sample(const vec2<T>& u) const {
        const T one = lit<T>(1), zero = lit<T>(0), top = lit<T>(one_minus_epsilon<T>());
        const vec2<T> uc{clamp(u.x, zero, top), clamp(u.y, zero, top)};
        return sample_with_complement(uc, vec2<T>{one - uc.x, one - uc.y});
    }

    /// sample(u), with 1 - u given by the caller (computed in higher precision where u itself was
    /// rounded, e.g. by a warp in front of this map, sr_cosine.hpp): near u = 1 the map is steep.
    RECTSAMPLE_INLINE light_sample<T> sample_with_complement(const vec2<T>& u, const vec2<T>& cu) const {
        return fixed_sample(u, cu);
    }

private:
    /// The map (sample_with_complement): no call that takes this sampler's address, so that a packet copy (sample_packets) can live in registers.
    RECTSAMPLE_INLINE light_sample<T> fixed_sample(const vec2<T>& u, const vec2<T>& cu) const {
        const T one = lit<T>(1), zero = lit<T>(0);
        const T top = lit<T>(one_minus_epsilon<T>());
        const T u1 = clamp(u.x, zero, top), u2 = clamp(u.y, zero, top);
        const T cu1 = clamp(cu.x, zero, one), cu2 = clamp(cu.y, zero, one);
        const mask_t<T> sr = valid_ && !taylor_ && !identity_;
        // First component (scaled units): Urena eqs. (6)-(8) as x = X / Wt, or the identity
        // (memo secs. 3.3/3.4, Wt = 1). The second component is computed on the homogeneous
        // (X, y Wt, h Wt), so that its square roots need not wait for the division by Wt.
        T X = x0_ + u1 * lx_, Wt = one;
        if (any_of<T>(sr)) {
            const detail::sin_cos<T> fc = first_component(u1, cu1);  // (X, W)
            // bring (X, W) to magnitude ~1 (exactly, by a power of two, for scalars): the
            // products below have degree up to 6 and W alone can be 1e-7 at glancing angles
            const T sc = detail::rescale_factor(vmax(abs(fc.s), fc.c)).k;
            X = select<T>(sr, fc.s * sc, X);
            Wt = select<T>(sr, fc.c * sc, one);
        }
        X = clamp(X, x0_ * Wt, x1_ * Wt);
        // second component (Urena et al.: sine of the elevation uniform), homogeneous; v and 1 - v mirrored
        const T Ds = X * X + h2_ * (Wt * Wt);  // (x^2 + h^2) Wt^2
        const T D = detail::root(Ds);
        const detail::elevation<T> el = detail::make_elevation(Ds, y0_ * Wt, y1_ * Wt, ly_ * Wt);
        const T vlo = select<T>(mirror_y_, cu2, u2), vhi = select<T>(mirror_y_, u2, cu2);
        const T P = el.P0 + vlo * el.DR, Q = el.Q1 + vhi * el.DR;
        const T G = detail::root(P * Q), M = D * el.r0 * el.r1;
        const T GM = G * M, inv = one / (GM * Wt);  // the one division after the first component: 1 / (G M Wt)
        const T iW = GM * inv;                      // 1 / Wt
        const T x = clamp(X * iW, x0_, x1_);  // x itself (not x0 + a) keeps its precision near the foot
        const T a = clamp(select<T>(sr, x - x0_, u1 * lx_), zero, lx_);
        const T ym = (P - Q) * lit<T>(0.5) * D * M * inv;  // h_v D / sqrt(1 - h_v^2) = (P - Q) D / (2 G Wt)
        const T y_sr = select<T>(mirror_y_, -ym, ym);
        const T bt = u2 * ly_;  // sec. 3.4: uniform on the light
        const T y = select<T>(taylor_, y0_unmirrored_ + bt, clamp(y_sr, y0_unmirrored_, y0_unmirrored_ + ly_));
        const T b = clamp(select<T>(taylor_, bt, y - y0_unmirrored_), zero, ly_);

        light_sample<T> r;
        r.point = v_.s + v_.ux * (a * inv_scale_) + v_.uy * (b * inv_scale_);
        T inv_d = G * G * (Wt * Wt) * inv, dist = M * M * inv;  // G Wt / M and M / (G Wt)
        r.pdf = inv_omega_;
        if (any_of<T>(identity_))  // sec. 3.3: D^2 / (lx h (h1 - h0)), the density of x uniform, h_v uniform
            r.pdf = select<T>(identity_, Ds * el.r0 * el.r1 / (lx_ * h_ * el.DR), r.pdf);
        if (any_of<T>(taylor_)) {  // sec. 3.4: uniform on the light, d^2 / (cos th' A) = d^3 / (h A)
            const T d2 = Ds + y * y, id = one / detail::root(d2);
            inv_d = select<T>(taylor_, id, inv_d);
            dist = select<T>(taylor_, d2 * id, dist);
            r.pdf = select<T>(taylor_, dist * dist * dist / (h_ * lx_ * ly_), r.pdf);
        }
        // 1 / distance from the map's own quantities is that of (x, y, h) up to rounding, but not
        // where the point was clamped onto the light (the map overshoots an edge by its rounding
        // where it is steep: u at the border of [0,1) seen from a grazing point, ~1e-5 in float)
        // or where the map ran out of precision (denormal u): then from the point itself
        const T d2 = x * x + y * y + h2_, e = d2 * inv_d * inv_d - one;  // |wi|^2 - 1
        const T tol_e = lit<T>(32 * std::numeric_limits<scalar_t<T>>::epsilon());
        const mask_t<T> off = mask_and<mask_t<T>>(!taylor_, !(abs(e) <= tol_e));
        if (any_of<T>(off)) {  // (rare: a predictable branch)
            const T dd = detail::root(d2);
            inv_d = select<T>(off, one / dd, inv_d);
            dist = select<T>(off, dd, dist);
        }
        r.distance = dist * inv_scale_;
        r.wi = v_.direction(x, y, h_, inv_d);
        r.uv = {vmin(a * inv_lx_, one), vmin(b * inv_ly_, one)};
        r.valid = valid_;
        return detail::sanitize(r);
    }

public:

    /// Many samples for this one shading point (stratified use): the setup is shared. For float,
    /// eight (AVX2 builds) or four (SSE) samples at a time in SIMD lanes, by the same code
    /// (results equal to sample(u[i]) up to the compiler's contraction of a * b + c).
    void sample(const vec2<T>* u, light_sample<T>* out, std::size_t n) const { sample_batch(u, nullptr, out, n); }

    /// The batch with 1 - u given by the caller (may be null: then computed from u).
    void sample_batch(const vec2<T>* u, const vec2<T>* cu, light_sample<T>* out, std::size_t n) const {
        std::size_t i = 0;
        if constexpr (std::is_same<T, float>::value) {
#ifdef RECTSAMPLE_HAS_PACK8
            if (n >= 16) i = sample_packets<detail::twin<detail::f8>>(u, cu, out, n, i);
            if (n - i >= 8) i = sample_packets<detail::f8>(u, cu, out, n, i);
#endif
#ifdef RECTSAMPLE_HAS_PACK4
            if (n - i >= 8) i = sample_packets<detail::twin<detail::f4>>(u, cu, out, n, i);
            if (n - i >= 4) i = sample_packets<detail::f4>(u, cu, out, n, i);
#endif
        }
        for (; i < n; ++i) out[i] = cu ? sample_with_complement(u[i], cu[i]) : sample(u[i]);
    }

    /// Density of wi w.r.t. solid angle: 1/Omega inside, the fallback's density in its regime, 0 outside.
    RECTSAMPLE_INLINE T pdf(const vec3<T>& wi) const {
        const mask_t<T> in = inside_direction(wi);
        using M = mask_t<T>;
        T pdf = inv_omega_;  // finite and positive in every lane inside and not in a fallback regime
        M ok = in;
        const M fallback = mask_and<M>(in, mask_or<M>(taylor_, identity_));
        if (any_of<T>(fallback)) {  // densities that depend on the hit: the precise one
            const detail::foot_hit<T> fh = v_.wide_hit(wi);
            const T pa = fh.hit.t * fh.hit.t / (fh.hit.cos_light * v_.lx * v_.ly);
            const T x = clamp(fh.x * scale_, x0_, x1_);
            const T Ds = x * x + h2_;
            const detail::elevation<T> el = detail::make_elevation(Ds, y0_, y1_, ly_);
            const T pi = Ds * el.r0 * el.r1 / (lx_ * h_ * el.DR);
            pdf = select<T>(taylor_, pa, select<T>(identity_, pi, pdf));
            // (> 0 also drops a fallback density whose wide-precision hit disagrees about the side
            // for a direction grazing the plane: such a direction misses the light)
            ok = mask_and<M>(ok, mask_or<M>(!fallback, mask_and<M>(isfinite(pdf), pdf > lit<T>(0))));
        }
        return select<T>(ok, pdf, lit<T>(0));
    }

    /// The u with sample(u).wi == wi (u in [0,1)^2; valid false when wi misses the light).
    light_inverse<T> invert(const vec3<T>& wi) const {
        const detail::foot_hit<T> fh = v_.wide_hit(wi);
        return invert_at(fh.hit.a, fh.hit.b, fh.x, fh.y, inside(fh.hit));
    }

    /// The u of the point with rectangle parameters uv, seen in direction wi (both from a sample,
    /// or from a ray that hit the light): each coordinate from whichever input resolves it
    /// (rect_view::at_uv: a float wi near the foot of a grazing point, a float uv on a small or
    /// distant light). The round trip invert(s.wi, s.uv) of a sample s returns its u in every
    /// stress category, float included; invert(wi) alone is limited by the direction's
    /// resolution (docs/methods/sr.md).
    light_inverse<T> invert(const vec3<T>& wi, const vec2<T>& uv) const {
        const auto q = v_.at_uv(uv);
        const detail::foot_hit<T> fh = v_.wide_hit(wi);
        return invert_at(q.a, q.b, select<T>(q.wi_x, fh.x, q.x), select<T>(q.wi_y, fh.y, q.y),
                         mask_and<mask_t<T>>(valid_, q.in));
    }

private:
    /// The inverse at a point of the light given by corner-relative (a, b) and foot-relative (x, y).
    light_inverse<T> invert_at(const T& ha, const T& hb, const T& fx, const T& fy, const mask_t<T>& valid) const {
        light_inverse<T> r;
        r.valid = valid;
        const T zero = lit<T>(0), one = lit<T>(1), top = lit<T>(one_minus_epsilon<T>());
        const T a = clamp(ha * scale_, zero, lx_), b = clamp(hb * scale_, zero, ly_);
        const T x = clamp(fx * scale_, x0_, x1_);  // not x0 + a: keeps its precision near the foot
        const T Ds = x * x + h2_;
        const T yo = clamp(fy * scale_, y0_unmirrored_, y0_unmirrored_ + ly_);
        // first component: u = (solid angle of the strip [x0, x]) / Omega, from the nearer side
        T u1 = a / lx_;
        const mask_t<T> sr = r.valid && !taylor_ && !identity_;
        const T rx0 = detail::root(Ds + y0_ * y0_), rx1 = detail::root(Ds + y1_ * y1_);
        if (any_of<T>(sr)) {
            // in the wide type: near the foot at grazing heights the strip's dot products
            // (x0 x + y0^2 + h^2) would lose x in float, and du/dx ~ 1/h there
            using VT = value_traits<T>;
            using W = wide_t<T>;
            const auto wd = [](const T& v) { return VT::widen(v); };
            const W xw = wd(x), x0w = wd(x0_), x1w = wd(x1_), y0w = wd(y0_), y1w = wd(y1_), hw = wd(h_);
            const W h2w = hw * hw, Dsw = xw * xw + h2w;
            const W rx0w = sqrt(Dsw + y0w * y0w), rx1w = sqrt(Dsw + y1w * y1w);
            const W lyw = wd(ly_), alw = xw - x0w, arw = x1w - xw;
            // the corner distances again in the wide type: the strip's VOS terms cancel where the
            // light's y range straddles the foot (y0 y1 < 0), and a float distance (1 ulp of
            // 6e3 for a 1e4 light seen from 1) left u off by 5e-3 there
            const W D0w = x0w * x0w + h2w, D1w = x1w * x1w + h2w;
            const W r00w = sqrt(D0w + y0w * y0w), r01w = sqrt(D0w + y1w * y1w);
            const W r10w = sqrt(D1w + y0w * y0w), r11w = sqrt(D1w + y1w * y1w);
            const detail::sin_cos<W> L = detail::rect_half_angle(x0w, xw, y0w, y1w, h2w, r00w, r01w, rx0w, rx1w,
                                                                 hw * alw * lyw);
            const detail::sin_cos<W> R = detail::rect_half_angle(xw, x1w, y0w, y1w, h2w, rx0w, rx1w, r10w, r11w,
                                                                 hw * arw * lyw);
            const auto left = alw <= arw;
            using WT = value_traits<W>;
            const W w = W(scalar_t<W>(2)) * detail::atan2_upper(abs(WT::select(left, L.s, R.s)), WT::select(left, L.c, R.c));
            const T wn = VT::narrow(w) * inv_omega_;
            const mask_t<T> leftn = a <= lx_ - a;
            u1 = select<T>(sr, select<T>(leftn, wn, one - wn), u1);
        }
        // second component (mirrored frame): v (h1 - h0) = h_v - h0 and (1 - v)(h1 - h0) = h1 - h_v
        const T y = select<T>(mirror_y_, -yo, yo);
        const T bm = select<T>(mirror_y_, ly_ - b, b);  // y - y0 in the mirrored frame
        const T ry = detail::root(Ds + y * y);
        const T lo = detail::elevation_diff(y, ry, y0_, rx0, bm, Ds);
        const T hi = detail::elevation_diff(y1_, rx1, y, ry, ly_ - bm, Ds);
        const T lo_o = select<T>(mirror_y_, hi, lo), hi_o = select<T>(mirror_y_, lo, hi);
        const T tot = lo_o + hi_o;
        const T itot = one / select<T>(tot > zero, tot, one);
        T u2 = select<T>(lo_o <= hi_o, lo_o * itot, one - hi_o * itot);
        u2 = select<T>(taylor_, b / ly_, u2);
        r.u = {u1, u2};
        r.u = {clamp(r.u.x, zero, top), clamp(r.u.y, zero, top)};
        r.u = select(r.valid, r.u, vec2<T>{zero, zero});
        return r;
    }

    template <class U> friend class sr_sampler;
    /// Batch samples [i, i + W k) of sample_batch in packets P of W lanes (float only); returns
    /// the index of the first sample left.
    template <class P>
    std::size_t sample_packets(const vec2<T>* u, const vec2<T>* cu, light_sample<T>* out, std::size_t n, std::size_t i) const {
        constexpr std::size_t W = value_traits<P>::width;
        const sr_sampler<P> w(*this, detail::broadcast_tag{});
        const P top(one_minus_epsilon<float>()), z(0.0f), f1(1.0f);
        static_assert(sizeof(vec2<float>) == 8 && sizeof(light_sample<float>) == 44 &&
                          offsetof(light_sample<float>, wi) == 12 && offsetof(light_sample<float>, distance) == 24 &&
                          offsetof(light_sample<float>, pdf) == 28 && offsetof(light_sample<float>, uv) == 32 &&
                          offsetof(light_sample<float>, valid) == 40,
                      "the packet loads and stores assume this layout");
        for (; i + W <= n; i += W) {
            vec2<P> uu, cc;
            detail::load_pairs(&u[i].x, uu.x, uu.y);
            uu = {clamp(uu.x, z, top), clamp(uu.y, z, top)};
            if (cu) detail::load_pairs(&cu[i].x, cc.x, cc.y);
            else cc = {f1 - uu.x, f1 - uu.y};
            const light_sample<P> r = w.fixed_sample(uu, cc);
            const P f[10] = {r.point.x, r.point.y, r.point.z, r.wi.x, r.wi.y, r.wi.z, r.distance, r.pdf, r.uv.x, r.uv.y};
            detail::store_records(reinterpret_cast<float*>(out + i), f, r.valid);
        }
        return i;
    }
    template <class U> static detail::rect_view<T> bcast_view(const detail::rect_view<U>& v) {
        using detail::bcast;
        local_frame<T> f;
        f.x0 = bcast<T>(v.f.x0), f.x1 = bcast<T>(v.f.x1), f.y0 = bcast<T>(v.f.y0), f.y1 = bcast<T>(v.f.y1);
        f.h = bcast<T>(v.f.h), f.nf = broadcast<T>(v.f.nf), f.nf_lo = broadcast<T>(v.f.nf_lo);
        f.valid = mask_t<T>(bool(v.f.valid));
        return detail::rect_view<T>(broadcast<T>(v.s), broadcast<T>(v.ux), broadcast<T>(v.uy), broadcast<T>(v.p), f,
                                    bcast<T>(v.lx), bcast<T>(v.ly), broadcast<T>(v.ux_lo), broadcast<T>(v.uy_lo));
    }
    RECTSAMPLE_INLINE mask_t<T> inside(const detail::plane_hit<T>& hit) const {
        return detail::sr_inside(v_, valid_, tol_x_, tol_y_, hit);
    }
    RECTSAMPLE_INLINE mask_t<T> inside_direction(const vec3<T>& wi) const {
        return detail::sr_inside_direction(v_, valid_, tol_x_, tol_y_, wi);
    }

    /// x(u) = X / W: the abscissa where the strip [x0, x] subtends u Omega (half-angle form of
    /// Urena eqs. 6-8, file comment), returned as {X, W} in a sin_cos pair.
    RECTSAMPLE_INLINE detail::sin_cos<T> first_component(const T& u1, const T& cu1) const {
        using sc = detail::sin_cos<T>;
        const T half = lit<T>(0.5), zero = lit<T>(0);
        const mask_t<T> lo = u1 < half;
        const sc w = detail::sincos_quadrant(select<T>(lo, u1, cu1) * (omega_ * half));
        const sc o = detail::sc_sub(half_omega_, w);      // Omega/2 minus the directly computed part
        const sc L = detail::sc_select(lo, w, o);   // u Omega / 2
        const sc R = detail::sc_select(lo, o, w);   // (1 - u) Omega / 2
        const sc tm = detail::sc_add(half_e0_, L);       // theta_- / 2
        const sc tp = detail::sc_add(half_e1_, R);       // theta_+ / 2
        // sin(theta/2) past pi/2 from its complement: sin(B - theta_other/2)
        const T Sm = select<T>(tm.c < zero, beta_diff_.s * tp.c - beta_diff_.c * tp.s, tm.s);
        const T Sp = select<T>(tp.c < zero, beta_diff_.s * tm.c - beta_diff_.c * tm.s, tp.s);
        // K = cos(beta1 - theta/2) = cos(beta0 + theta_other/2), whichever is a sum of positive terms
        const T Kp = select<T>(tp.c >= zero, cos_beta1_ * tp.c + sin_beta1_ * Sp, cos_beta0_ * tm.c - sin_beta0_ * Sm);
        const T Km = select<T>(tm.c >= zero, cos_beta1_ * tm.c + sin_beta1_ * Sm, cos_beta0_ * tp.c - sin_beta0_ * Sp);
        const T num = Sm * tp.c - tm.c * Sp;  // sin(tau), tau = (theta_- - theta_+)/2
        const T W = detail::root(lit<T>(4) * vmax(Sp * Sm * Kp * Km, zero));
        return {h_ * num, vmax(W, lit<T>(std::numeric_limits<scalar_t<T>>::min()))};  // x = X / W
    }

    // The setup (the broadcast constructor copies each of these). Lengths are in units of the
    // setup's largest length (times scale_), the y range mirrored so that y1 >= |y0|.
    detail::rect_view<T> v_;                                  ///< the frame, in the light's own units
    mask_t<T> valid_{}, mirror_y_{};                          ///< setup valid; y mirrored
    mask_t<T> taylor_{}, identity_{};                         ///< regimes: sec. 3.4 (area sampling), sec. 3.3 (x uniform)
    T x0_{}, x1_{}, y0_{}, y1_{}, h_{}, h2_{}, lx_{}, ly_{};  ///< the light's extents and height, h^2, edge lengths
    T r00_{}, r01_{}, r10_{}, r11_{};                         ///< distances to the corners (x_i, y_j)
    T sin_beta0_{}, cos_beta0_{}, sin_beta1_{}, cos_beta1_{}; ///< beta_j = atan(y_j / h)
    detail::sin_cos<T> beta_diff_{};                          ///< B = beta1 - beta0
    detail::sin_cos<T> half_e0_{}, half_e1_{};                ///< e0 / 2, e1 / 2: the strips beyond the x edges
    detail::sin_cos<T> half_omega_{};                         ///< Omega / 2
    T omega_{}, inv_omega_{};                                 ///< Omega [sr] and the pdf 1 / Omega
    T inv_lx_{}, inv_ly_{};                                   ///< for uv
    T scale_{}, inv_scale_{};                                 ///< the exact power-of-two scale and its inverse
    T y0_unmirrored_{};                                       ///< y0 before the mirror (scaled)
    T tol_x_{}, tol_y_{};                                     ///< sr_inside's tolerances (light units)
};

}  // namespace rectsample
