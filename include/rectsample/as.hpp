// rectsample/as.hpp - Angular Stratification (Pekelis & Hery, Pixar memo 14-01, sec. 3.2).
//
// Frame: the light is [x0, x1] x [y0, y1] at height h below p (foot-relative coordinates,
// view.hpp). The horizontal angle Theta is the angle a line of the light parallel to its x
// edge, y = yl, subtends at p (the memo: the centre line; default here: the such line nearest
// to the foot of p, see as_params::near_lines); that line is at distance Dx = sqrt(yl^2 + h^2)
// from p, so a point x on it is seen at phi(x) = atan(x / Dx) and Theta = phi(x1) - phi(x0).
// Likewise Gamma along x = xl, Dy = sqrt(xl^2 + h^2). Equiangular in x means
//     x(u) = Dx tan(phi(x0) + u Theta),   density  f_x(x) = Dx / ((Dx^2 + x^2) Theta),
// (memo eq. 1's pdf_W: sin^2(a + theta) / (Theta |W1| sin a) is the same function of x).
// The progressive sampler draws x and y independently (eq. 1); the stratified sampler cuts
// [x0, x1] at x(i / nx) and [y0, y1] at y(j / ny) and jitters uniformly in each cell
// (Algorithm 1). Derivations, deviations from the memo and measurements: docs/methods/as.md.
#pragma once

#include "detail/as_hit.hpp"
#include "detail/blend.hpp"
#include "detail/power_of_two.hpp"
#include "detail/trig.hpp"
#include "view.hpp"

#include <array>
#include <vector>

namespace rectsample {

/// Regime thresholds of AS, decided once per shading point from these and the geometry.
struct as_params {
    /// Memo sec. 3.4: if the light's disk ratio r = sqrt(A / pi) / |p - centre| is below this,
    /// both dimensions are sampled uniformly (pdf = d^2 / (cos theta' w h)).
    double taylor;
    /// Per dimension: if the equiangular density varies by less than this (max / min - 1)
    /// over the light, that dimension is sampled uniformly (the two differ by < this).
    double uniform_tol;
    /// Per dimension: if D / max(|x0|, |x1|) is below this, the equiangular density is a spike
    /// the scalar type cannot resolve (D^2 underflows against x^2): that dimension is uniform.
    double min_spread;
    /// Which line each angle is measured along. 0: the light's centre lines (the memo's
    /// W1/W2/H1/H2). k > 0: the centre line, but no farther from p than k times the nearest
    /// line of the light parallel to it; 1 (default): the nearest line, which bounds the
    /// weights cos theta' / pdf by pi^2 (docs/methods/as.md sec. 6).
    double near_lines;

    template <class S>
    static constexpr as_params defaults() {
        if (std::is_same<S, float>::value)
            return {1.0 / 1024.0, 1.0 / 1048576.0, 9.094947017729282e-13, 1.0};  // 2^-10, 2^-20, 2^-40
        return {1e-6, 1e-12, 7.888609052210118e-31, 1.0};                        // 2^-100
    }
};

namespace detail {

/// One dimension of AS: the 1-D equiangular distribution on [x0, x1] (or its uniform fallback).
template <class T>
struct as_axis {
    T x0, x1, len;  ///< interval relative to the foot of p; len = the light's side (exact)
    T D;            ///< distance from p to the line the angle is measured along
    T theta;        ///< angle that line subtends at p (memo's Theta / Gamma)
    T phi_f;        ///< angle from the x0 end to the foot: below it the map is anchored at x0, above at x1
    T inv_len;
    mask_t<T> uniform;     ///< fallback: uniform in this dimension (density 1 / len)
    /// The regime's density as alpha / (beta + gamma x^2), no select in pdf(), in units of the
    /// setup's scale (as_setup::k: lengths times k, the density divided by k), so that its
    /// products stay in range for lights of any size and distance.
    T alpha, beta, gamma;
};

/// Setup of one dimension (memo sec. 3.2; Theta by one merged atan2 instead of Algorithm 1's
/// law-of-cosines acos, which loses all digits for small angles).
template <class T>
RECTSAMPLE_INLINE as_axis<T> as_make_axis(const T& x0, const T& x1, const T& len, const T& inv_len, const T& D,
                                             const T& theta, const T& phi_f, const T& far, const T& near,
                                             const mask_t<T>& force_uniform, const T& k, const as_params& prm) {
    as_axis<T> A;
    A.x0 = x0;
    A.x1 = x1;
    A.len = len;
    A.D = D;
    A.inv_len = inv_len;
    // tan(Theta) = D (x1 - x0) / (D^2 + x0 x1): accurate for every Theta in (0, pi)
    A.theta = theta;
    A.phi_f = phi_f;
    // (far, near: distances from the foot to the farthest and nearest points of [x0, x1])
    // equiangular density ratio max/min = (D^2 + far^2) / (D^2 + near^2)
    const mask_t<T> flat = far * far - near * near <= lit<T>(prm.uniform_tol) * (D * D + near * near);
    const mask_t<T> spike = D <= lit<T>(prm.min_spread) * far;
    // theta = atan2(D len, .) is in [0, pi] or NaN; > 0 unless D or the interval is degenerate
    const mask_t<T> bad_theta = !(A.theta > lit<T>(0));
    A.uniform = mask_or<mask_t<T>>(mask_or<mask_t<T>>(force_uniform, flat), mask_or<mask_t<T>>(spike, bad_theta));
    // equiangular D / (D^2 Theta + Theta x^2); uniform 1 / (len + 0 x^2); lengths scaled by k
    const T Dk = D * k;
    A.alpha = select<T>(A.uniform, lit<T>(1), Dk);
    A.beta = select<T>(A.uniform, len * k, Dk * Dk * A.theta);
    A.gamma = select<T>(A.uniform, lit<T>(0), A.theta);
    return A;
}

/// The two halves of as_axis_map (so that two dimensions can share one division).
template <class T>
struct as_map_step {
    T num_x, num_a, q;
    blend_mask<T> left;  ///< anchored at x0 (follows u: chosen without a branch, detail/blend.hpp)
};

template <class T>
RECTSAMPLE_INLINE as_map_step<T> as_axis_map_begin(const as_axis<T>& A, const T& u) {
    const T w = u * A.theta;
    as_map_step<T> m;
    m.left = blend_mask<T>::less_equal(w, A.phi_f);
    const T ang = m.left(w, (lit<T>(1) - u) * A.theta);
    const sin_cos<T> sc = sincos_quadrant(ang);
    const T s = sc.s, c = sc.c;
    const T e = m.left(A.x0, A.x1);
    const T g = m.left(A.D, -A.D);
    const T k = m.left(A.x0, -A.x1);
    m.q = select<T>(A.uniform, lit<T>(1), A.D * c - k * s);
    m.num_x = A.D * (e * c + g * s);
    m.num_a = (A.D * A.D + e * e) * s;  // distance from the anchor end, times q
    return m;
}

template <class T>
RECTSAMPLE_INLINE void as_axis_map_end(const as_axis<T>& A, const T& u, const as_map_step<T>& m, const T& inv_q,
                                          T& x, T& a) {
    const T xe = m.num_x * inv_q;
    const T de = m.num_a * inv_q;
    const T ae = m.left(de, A.len - de);
    const T xu = A.x0 + u * A.len;
    T xr = clamp(select<T>(A.uniform, xu, xe), A.x0, A.x1);
    xr = select<T>(u <= lit<T>(0), A.x0, select<T>(u >= lit<T>(1), A.x1, xr));
    T ar = select<T>(A.uniform, u * A.len, ae);
    ar = select<T>(u <= lit<T>(0), lit<T>(0), select<T>(u >= lit<T>(1), A.len, ar));
    x = xr;
    a = clamp(ar, lit<T>(0), A.len);
}

/// u in [0, 1] -> foot-relative x and corner-relative a = x - x0 (memo eq. 1, inverse cdf).
/// x = D tan(phi0 + u Theta) written as a tangent addition anchored at the nearer pole side:
///   u Theta <= phi_f :  x = D (x0 c + D s) / q,  a = (D^2 + x0^2) s / q,        q = D c - x0 s,
///                       (s, c) = sincos(u Theta)
///   otherwise        :  x = D (x1 c - D s) / q,  a = len - (D^2 + x1^2) s / q,  q = D c + x1 s,
///                       (s, c) = sincos((1 - u) Theta)
/// (the memo's law-of-sines step, Algorithm 1 line 24, from either end). Both q are sums of
/// non-negative terms where used, so x keeps full relative precision near the ends and
/// absolute precision D*eps near the foot, and a never comes from x - x0 (which would lose
/// everything for a small light far from the foot).
template <class T>
RECTSAMPLE_INLINE void as_axis_map(const as_axis<T>& A, const T& u, T& x, T& a) {
    const as_map_step<T> m = as_axis_map_begin(A, u);
    as_axis_map_end(A, u, m, lit<T>(1) / m.q, x, a);
}

/// Both dimensions at once: one division for the two maps (q is a length, q_x q_y cannot overflow).
template <class T>
RECTSAMPLE_INLINE void as_map2(const as_axis<T>& X, const as_axis<T>& Y, const vec2<T>& u, T& x, T& a, T& y, T& b) {
    const as_map_step<T> mx = as_axis_map_begin(X, u.x), my = as_axis_map_begin(Y, u.y);
    const T inv = lit<T>(1) / (mx.q * my.q);
    as_axis_map_end(X, u.x, mx, my.q * inv, x, a);
    as_axis_map_end(Y, u.y, my, mx.q * inv, y, b);
}

/// Width of the cell [lo, hi] from whichever coordinate is more precise there: foot-relative
/// x near the foot of p, corner-relative a elsewhere (a small light far away).
template <class T>
RECTSAMPLE_INLINE T as_width(const as_axis<T>& A, const T& xlo, const T& xhi, const T& alo, const T& ahi) {
    const mask_t<T> by_x = vmax(abs(xlo), abs(xhi)) < A.len;
    return select<T>(by_x, xhi - xlo, ahi - alo);
}

/// Density per unit length of the regime's 1-D map at foot-relative x (memo eq. 1, pdf_W),
/// as num / den so that the two dimensions and the solid-angle factor share one division:
/// equiangular D / ((D^2 + x^2) Theta), uniform 1 / len; x in the setup's scale (times k).
template <class T>
RECTSAMPLE_INLINE void as_axis_density(const as_axis<T>& A, const T& x, T& num, T& den) {
    num = A.alpha;
    den = A.beta + A.gamma * (x * x);
}

/// as_pdf's quotient (fx fy t) / (dx dy h) of factors in T, its products in the wide type
/// (double for float): a rare path.
template <class T>
RECTSAMPLE_INLINE T as_pdf_wide(const T fx, const T fy, const T t, const T dx, const T dy, const T h) {
    using VT = value_traits<T>;
    return VT::narrow((VT::widen(fx) * VT::widen(fy) * VT::widen(t)) / (VT::widen(dx) * VT::widen(dy) * VT::widen(h)));
}

/// Solid-angle pdf f_x(x) f_y(y) t^3 / h (memo eq. 1), one division; x, y, t, h in the setup's
/// scale (times k: the pdf is scale-invariant, the products of five lengths are not). In that
/// scale the lengths lie within [2^-20, 2^21] where p is no closer to the plane than
/// min_spread times the frame's largest extent (as_scale_centre), so that numerator and
/// denominator stay normal; the lanes `low` where they may not (as_setup::low_range: p closer
/// still to the plane outside the light, near a corner; a light much narrower than long) take
/// as_pdf_wide.
template <class T>
RECTSAMPLE_INLINE T as_pdf(const as_axis<T>& X, const as_axis<T>& Y, const T& x, const T& y, const T& t,
                              const T& h, const mask_t<T>& low) {
    T nx, dx, ny, dy;
    as_axis_density(X, x, nx, dx);
    as_axis_density(Y, y, ny, dy);
    const T fx = t * nx, fy = t * ny;
    const T pdf = fx * fy * t / (dx * dy * h);
    if constexpr (!std::is_same<wide_t<T>, T>::value)
        if (any_of<T>(low)) return select<T>(low, as_pdf_wide(fx, fy, t, dx, dy, h), pdf);
    return pdf;
}
/// as_pdf in T alone, and `low`: its numerator or denominator below T's normal range (a NaN
/// compares false: invalid lanes are not low).
template <class T>
RECTSAMPLE_INLINE T as_pdf_narrow(const as_axis<T>& X, const as_axis<T>& Y, const T& x, const T& y, const T& t,
                                     const T& h, mask_t<T>& low) {
    T nx, dx, ny, dy;
    as_axis_density(X, x, nx, dx);
    as_axis_density(Y, y, ny, dy);
    const T num = (t * nx) * (t * ny) * t, den = dx * dy * h;
    low = vmin(num, den) < lit<T>(std::numeric_limits<scalar_t<T>>::min());
    return num / den;
}

/// The cdf: u of foot-relative x, a = x - x0 (the inverse of as_axis_map).
/// u Theta = angle between the rays to x0 and x = atan2(D a, D^2 + x x0).
template <class T>
RECTSAMPLE_INLINE T as_axis_cdf(const as_axis<T>& A, const T& x, const T& a) {
    const T ue = atan2_full(A.D * a, A.D * A.D + x * A.x0) / A.theta;
    return select<T>(A.uniform, a * A.inv_len, ue);
}

/// Edges x_k = x(k / n), k = 0..n (foot-relative) and a_k (corner-relative), by Algorithm 1's
/// incremental tangent addition (lines 23-24), marched from both ends towards the foot so
/// that no step cancels; (s, c) = sincos(Theta / n):
///   forward  (x_k <= 0): q = D c - x_k s, x_{k+1} = D (x_k c + D s) / q, a_{k+1} = a_k + (D^2 + x_k^2) s / q
///   backward (x_k >= 0): q = D c + x_k s, x_{k-1} = D (x_k c - D s) / q, b_{k-1} = b_k + (D^2 + x_k^2) s / q
/// with b = x1 - x = len - a: the cell widths come out of the step, never from x - x0.
template <class T>
void as_axis_march(const as_axis<T>& A, int n, T* xs, T* as) {
    const T nt = lit<T>(static_cast<long double>(n));
    const T delta = A.theta / nt;
    const sin_cos<T> sc = sincos_quadrant(delta);
    const T s = sc.s, c = sc.c;
    const T Ds = A.D * s, Dc = A.D * c, DD = A.D * A.D;
    xs[0] = A.x0;
    as[0] = lit<T>(0);
    xs[n] = A.x1;
    as[n] = A.len;
    T xb = A.x1, bb = lit<T>(0);
    for (int k = n - 1; k >= 1; --k) {
        const T inv = lit<T>(1) / (Dc + xb * s);
        bb = bb + (DD + xb * xb) * s * inv;
        xb = A.D * (xb * c - Ds) * inv;
        xs[k] = xb;
        as[k] = A.len - bb;
    }
    T xf = A.x0, af = lit<T>(0);
    for (int k = 1; k < n; ++k) {
        const T inv = lit<T>(1) / (Dc - xf * s);
        af = af + (DD + xf * xf) * s * inv;
        xf = A.D * (xf * c + Ds) * inv;
        const T kt = lit<T>(static_cast<long double>(k));
        const mask_t<T> fwd = kt * delta <= A.phi_f;
        const T au = (kt / nt) * A.len;
        const T xk = select<T>(A.uniform, A.x0 + au, select<T>(fwd, xf, xs[k]));
        const T ak = select<T>(A.uniform, au, select<T>(fwd, af, as[k]));
        xs[k] = vmax(clamp(xk, A.x0, A.x1), xs[k - 1]);
        as[k] = vmax(clamp(ak, lit<T>(0), A.len), as[k - 1]);
    }
}

/// The factor on 1 / (largest extent) in as_setup::k. The densities multiply five lengths, which
/// in the equiangular regime range from min_spread (2^-40 float, 2^-100 double) times the
/// largest extent to the largest extent itself (the samples of a point close above the light
/// gather within its height of the foot): scaled by 2^20 (float) / 2^50 (double) that range is
/// centred on 1 and its fifth powers stay normal (in float (2^-20)^5 = 2^-100 to 2^112 with the
/// angles; with the factor 1 they would underflow to 0 / 0 for a point below ~1e-9 of the
/// light's size above it). Long double's range needs none.
template <class S>
constexpr S as_scale_centre() {
    if (std::numeric_limits<S>::max_exponent <= 128) return S(1048576.0);  // 2^20
    if (std::numeric_limits<S>::max_exponent <= 1024) return S(1125899906842624.0);  // 2^50
    return S(1);
}

/// The shared per-shading-point setup of both AS samplers.
template <class T>
struct as_setup {
    rect_view<T> v;
    as_axis<T> ax, ay;
    T h_safe;  ///< h where valid, 1 elsewhere (no division by zero)
    T inv_h;   ///< 1 / h_safe
    T k;       ///< power of two near as_scale_centre / (largest extent of the frame): the densities' scale
    T h_k;     ///< h_safe * k

    /// The setup; with full = false, only what the density reads (pdf by direction: no 1 / area,
    /// 1 / h or cdf scales; those are left zero).
    RECTSAMPLE_INLINE as_setup(const rect<T>& light, const vec3<T>& p, const as_params& prm, bool full = true)
        : v(light, p) {
        const T h = v.f.h;
        const T hh = h * h;
        // centre of the light relative to the foot of p (T precision is enough for the
        // sec. 3.4 test; the memo's centre-line distances are recomputed in the wide type)
        T xc = (v.f.x0 + v.f.x1) * lit<T>(0.5), yc = (v.f.y0 + v.f.y1) * lit<T>(0.5);
        // nearest lines: the line of the light parallel to each edge that is closest to the foot
        // |clamp(0, y0, y1)|, branch-free (y0 < y1)
        // (which side follows the configuration: maxss, no branch; detail/blend.hpp)
        const T yn = detail::blend_max(detail::blend_max(v.f.y0, -v.f.y1), lit<T>(0));
        const T xn = detail::blend_max(detail::blend_max(v.f.x0, -v.f.x1), lit<T>(0));
        T dx = sqrt(yn * yn + hh), dy = sqrt(xn * xn + hh);
        if (!(prm.near_lines == 1.0)) {
            using VT = value_traits<T>;
            using W = wide_t<T>;
            // (y0 + y1) / 2 in T would cancel to eps * ly, not small against h at grazing incidence
            const vec3<W> d = widen(p) - widen(light.s);
            const T xcw = VT::narrow(VT::widen(light.lx * lit<T>(0.5)) - dot(d, widen(light.ux)));
            const T ycw = VT::narrow(VT::widen(light.ly * lit<T>(0.5)) - dot(d, widen(light.uy)));
            const T cx = sqrt(ycw * ycw + hh), cy = sqrt(xcw * xcw + hh);
            if (prm.near_lines > 0) {
                const T kn = lit<T>(prm.near_lines);
                dx = vmin(cx, kn * dx);
                dy = vmin(cy, kn * dy);
            } else {
                dx = cx;
                dy = cy;
            }
        }
        // memo sec. 3.4: r^2 = (A / pi) / |p - c|^2 < eps^2 -> uniform area in both dimensions
        const T eps = lit<T>(prm.taylor);
        const T area = light.lx * light.ly;
        const mask_t<T> taylor = area < lit<T>(3.14159265358979323846L) * eps * eps * (xc * xc + yc * yc + hh);
        const T inv_area = full ? lit<T>(1) / area : lit<T>(0);
        // tan(Theta) = D (x1 - x0) / (D^2 + x0 x1), accurate for every Theta in (0, pi); phi_f = atan(-x0 / D)
        T tx, ty, fx, fy;
        angles(dx, v.f.x0, v.f.x1, light.lx, dy, v.f.y0, v.f.y1, light.ly, tx, fx, ty, fy);
        // farthest distances from the foot along each axis: max(|x0|, |x1|) = max(-x0, x1) (x0 < x1)
        const T xf = vmax(-v.f.x0, v.f.x1), yf = vmax(-v.f.y0, v.f.y1);
        // (exact: a power of two; from the frame, finite where valid)
        k = inverse_power_of_two(vmax(vmax(xf, yf), h)) * lit<T>(as_scale_centre<scalar_t<T>>());
        // the regime tests' nearest distances: for the pdf alone xn, yn above (maxss); in the
        // sampler the same values as compares the predictor speculates past, which shortens
        // the map's chain
        const T xr = full ? vmax(vmax(v.f.x0, -v.f.x1), lit<T>(0)) : xn;
        const T yr = full ? vmax(vmax(v.f.y0, -v.f.y1), lit<T>(0)) : yn;
        ax = as_make_axis(v.f.x0, v.f.x1, light.lx, light.ly * inv_area, dx, tx, fx, xf, xr, taylor, k, prm);
        ay = as_make_axis(v.f.y0, v.f.y1, light.ly, light.lx * inv_area, dy, ty, fy, yf, yr, taylor, k, prm);
        h_safe = select<T>(v.f.valid, h, lit<T>(1));
        h_k = h_safe * k;
        inv_h = full ? lit<T>(1) / h_safe : lit<T>(0);
    }

    /// The four setup angles (memo sec. 3.2's Theta and Gamma, and the anchor switches).
    static RECTSAMPLE_INLINE void angles(const T& dx, const T& x0, const T& x1, const T& lx, const T& dy,
                                            const T& y0, const T& y1, const T& ly, T& tx, T& fx, T& ty, T& fy) {
#ifdef RECTSAMPLE_HAS_ATAN2_X4
        if constexpr (std::is_same<T, float>::value) {
            const float yy[4] = {dx * lx, -x0, dy * ly, -y0}, xx[4] = {dx * dx + x0 * x1, dx, dy * dy + y0 * y1, dy};
            float rr[4];
            atan2_x4(yy, xx, rr);
            tx = rr[0];
            fx = rr[1];
            ty = rr[2];
            fy = rr[3];
            return;
        }
#endif
        atan2_pair(dx * lx, dx * dx + x0 * x1, -x0, dx, tx, fx);
        atan2_pair(dy * ly, dy * dy + y0 * y1, -y0, dy, ty, fy);
    }

    /// Where wi meets the light's plane, as the densities read it: foot-relative (x, y) (from
    /// the direction, not as a + x0, to keep precision near the foot; up to as_hit's tolerance
    /// beyond the edges), corner-relative (a, b) clamped onto the light, the distance t, and
    /// whether wi hits the light.
    struct density_point {
        T x, y, a, b, t;
        mask_t<T> in;
    };
    /// A float direction fixes cos theta' = -wi.nf only to ~eps absolute, so the float hit's
    /// t = h / cos theta' and x, y = t wi.ux, t wi.uy carry relative errors ~eps / cos theta',
    /// which the densities (t^3, and D / (D^2 + x^2) near the foot) carry on (~1e6x for a point
    /// 1e-6 above a unit light). Below cos theta' = as_hit_grazing (one compare; a rare branch
    /// for most configurations) the point comes from as_wide_foot: the same plane hit in the
    /// wide type, i.e. the density at the float direction given, to float's rounding of it.
    RECTSAMPLE_INLINE density_point density_hit(const vec3<T>& wi) const {
        const plane_hit<T> h = as_hit(v, wi);
        density_point r{h.t * dot(wi, v.ux), h.t * dot(wi, v.uy), h.a, h.b, h.t, h.inside};
        if constexpr (!std::is_same<wide_t<T>, T>::value) {
            using M = mask_t<T>;
            const M m = mask_and<M>(h.inside, h.cos_light < lit<T>(as_hit_grazing));
            if (any_of<T>(m)) {
                const wide_foot<T> w = as_wide_foot(wi, v.f.nf, v.ux, v.uy, v.f.h, v.f.x0, v.f.y0);
                r.x = select<T>(m, w.x, r.x);
                r.y = select<T>(m, w.y, r.y);
                r.a = select<T>(m, clamp(w.a, lit<T>(0), ax.len), r.a);
                r.b = select<T>(m, clamp(w.b, lit<T>(0), ay.len), r.b);
                r.t = select<T>(m, w.t, r.t);
                // a direction this close to the plane that the wide hit finds parallel or behind misses
                r.in = mask_and<M>(r.in, mask_or<M>(!m, w.c > lit<T>(0)));
            }
        }
        return r;
    }

    /// as_pdf's numerator or denominator may leave T's normal range somewhere on the light: their
    /// bounds over it (t >= h, |x|, |y| >= 0) are below it. False for double, whose range holds
    /// them (a NaN compares false: invalid lanes are not low).
    RECTSAMPLE_INLINE mask_t<T> low_range() const {
        if constexpr (!std::is_same<wide_t<T>, T>::value) {
            // (the products in as_pdf's order: rounding is monotonic, the bounds stay below)
            return vmin(h_k * ax.alpha * (h_k * ay.alpha) * h_k, ax.beta * ay.beta * h_k) <
                   lit<T>(std::numeric_limits<scalar_t<T>>::min());
        } else {
            return mask_t<T>(false);
        }
    }

    /// A point for the inverses, clamped onto the light: foot-relative (x, y), corner-relative
    /// (a, b), and whether it is one.
    struct inverse_point {
        T x, y, a, b;
        mask_t<T> in;
    };
    RECTSAMPLE_INLINE inverse_point on_light(const T& x, const T& y, const T& a, const T& b, const mask_t<T>& in) const {
        return {clamp(x, ax.x0, ax.x1), clamp(y, ay.x0, ay.x1), clamp(a, lit<T>(0), ax.len),
                clamp(b, lit<T>(0), ay.len), in};
    }

    /// The point wi hits: coordinates from the wide hit (rect_view::wide_hit: the float hit_xy
    /// loses a grazing direction's precision), validity from as_hit's tolerance.
    inverse_point hit_point(const vec3<T>& wi) const {
        const foot_hit<T> fh = v.wide_hit(wi);
        return on_light(fh.x, fh.y, fh.hit.a, fh.hit.b, as_hit(v, wi).inside);
    }

    /// The point with rectangle parameters uv seen along wi, each coordinate from whichever input
    /// resolves it (rect_view::at_uv); `in` as at_uv.
    inverse_point point_at(const vec3<T>& wi, const vec2<T>& uv) const {
        const auto q = v.at_uv(uv);
        const foot_hit<T> fh = v.wide_hit(wi);
        return on_light(select<T>(q.wi_x, fh.x, q.x), select<T>(q.wi_y, fh.y, q.y), q.a, q.b, q.in);
    }
};

}  // namespace detail

/// AS, progressive form (memo sec. 3.2, eq. 1): theta ~ U(0, Theta), gamma ~ U(0, Gamma)
/// independently, mapped to the light along its centre lines.
template <class T>
class as_progressive_sampler : public sampler_shape<T> {
public:
    RECTSAMPLE_INLINE as_progressive_sampler(const rect<T>& light, const vec3<T>& p,
                                                const as_params& prm = as_params::defaults<scalar_t<T>>())
        : s_(light, p, prm), low_(s_.low_range()) {}

    mask_t<T> valid() const { return s_.v.f.valid; }
    /// The light seen from p (the frame all samplers share).
    const detail::rect_view<T>& view() const { return s_.v; }

    /// Memo eq. 1: pdf = f_x(x) f_y(y) d^2 / cos theta' = f_x f_y d^3 / h [1/sr], exact for each regime.
    RECTSAMPLE_INLINE light_sample<T> sample(const vec2<T>& u_in) const {
        // u outside [0, 1)^2 clamped onto it, NaN as 0 (docs/api.md)
        const T zero = lit<T>(0), top = lit<T>(one_minus_epsilon<T>());
        const vec2<T> u{clamp(u_in.x, zero, top), clamp(u_in.y, zero, top)};
        T x, a, y, b;
        detail::as_map2(s_.ax, s_.ay, u, x, a, y, b);
        light_sample<T> r;
        s_.v.geometry(a, b, x, y, r.point, r.wi, r.distance);
        const T k = s_.k;
        r.pdf = detail::as_pdf(s_.ax, s_.ay, x * k, y * k, r.distance * k, s_.h_k, low_);
        r.uv = {a * s_.ax.inv_len, b * s_.ay.inv_len};
        r.valid = s_.v.f.valid;
        return detail::sanitize(r);
    }

    /// pdf by direction with only the part of the setup it needs (frame, lines, angles, regimes):
    /// what a renderer's MIS weight calls for a BSDF-sampled direction. Equal to
    /// as_progressive_sampler(light, p, prm).pdf(wi) (the same code; up to a compiler's FMA
    /// contraction, which may differ between the two inlining contexts).
    RECTSAMPLE_INLINE static T pdf(const rect<T>& light, const vec3<T>& p, const vec3<T>& wi,
                                      const as_params& prm = as_params::defaults<scalar_t<T>>()) {
        return as_progressive_sampler(light, p, prm, false).pdf(wi);
    }

    /// Density of wi with respect to solid angle (memo eq. 1 at the hit point); 0 off the light.
    RECTSAMPLE_INLINE T pdf(const vec3<T>& wi) const {
        using M = mask_t<T>;
        const detail::plane_hit<T> h = detail::as_hit(s_.v, wi);
        // the hit's foot-relative coordinates, not clamped: the density is smooth across the
        // tolerance as_hit allows beyond the edges, and off the light the result is 0 anyway
        const T k = s_.k;
        M low;
        const T pdf = detail::as_pdf_narrow(s_.ax, s_.ay, h.t * dot(wi, s_.v.ux) * k, h.t * dot(wi, s_.v.uy) * k, h.t * k,
                                            s_.h_k, low);
        // every factor is >= 0 on the light: pdf is >= 0, inf or NaN (a NaN compares false)
        const M ok = mask_and<M>(h.inside, pdf < lit<T>(std::numeric_limits<scalar_t<T>>::infinity()));
        const T r = select<T>(ok, pdf, lit<T>(0));
        if constexpr (!std::is_same<wide_t<T>, T>::value) {
            // one rare path for grazing directions (their hit in the wide type, as in
            // as_setup::density_hit) and for products out of T's normal range (as in as_pdf)
            const M m = mask_and<M>(h.inside, mask_or<M>(h.cos_light < lit<T>(detail::as_hit_grazing), low));
            if (any_of<T>(m)) return wide_pdf(s_.ax, s_.ay, k, s_.h_k, wi, s_.v.f.nf, s_.v.ux, s_.v.uy, s_.v.f.h, m, r);
        }
        return r;
    }

    /// The u with sample(u).wi == wi: u = (angle from the x0 end) / Theta, per dimension.
    light_inverse<T> invert(const vec3<T>& wi) const { return invert_at(s_.hit_point(wi)); }
    /// The u of the point with rectangle parameters uv seen along wi (both from a sample, or from
    /// a ray that hit the light; sr_sampler::invert(wi, uv)): free of the direction's resolution.
    light_inverse<T> invert(const vec3<T>& wi, const vec2<T>& uv) const { return invert_at(s_.point_at(wi, uv)); }

    /// Which dimensions fell back to uniform (for tests and the study).
    mask_t<T> uniform_x() const { return s_.ax.uniform; }
    mask_t<T> uniform_y() const { return s_.ay.uniform; }

private:
    /// pdf(wi)'s rare path: in the lanes m (hits on the light), the density at the hit in the
    /// wide type (as_wide_foot), its products too (as_pdf_wide); 0 where that hit finds wi parallel
    /// to the plane or behind it; r elsewhere. Out of line, at the end of pdf(wi), its inputs by
    /// value: the common path keeps its registers.
    static RECTSAMPLE_COLD T wide_pdf(const detail::as_axis<T> ax, const detail::as_axis<T> ay, const T k, const T h_k,
                                         const vec3<T>& wi, const vec3<T> nf, const vec3<T> ux, const vec3<T> uy, const T h,
                                         const mask_t<T> m, const T r) {
        const detail::wide_foot<T> w = detail::as_wide_foot(wi, nf, ux, uy, h, lit<T>(0), lit<T>(0));
        const T pdf = detail::as_pdf(ax, ay, w.x * k, w.y * k, w.t * k, h_k, mask_t<T>(true));
        const mask_t<T> ok = mask_and<mask_t<T>>(w.c > lit<T>(0), pdf < lit<T>(std::numeric_limits<scalar_t<T>>::infinity()));
        return select<T>(m, select<T>(ok, pdf, lit<T>(0)), r);
    }
    /// The pdf-only setup (pdf(light, p, wi)): pdf(wi) tests its own products.
    RECTSAMPLE_INLINE as_progressive_sampler(const rect<T>& light, const vec3<T>& p, const as_params& prm, bool full)
        : s_(light, p, prm, full), low_(false) {}

    light_inverse<T> invert_at(const typename detail::as_setup<T>::inverse_point& q) const {
        const T top = lit<T>(one_minus_epsilon<T>());
        light_inverse<T> r;
        r.u = {clamp(detail::as_axis_cdf(s_.ax, q.x, q.a), lit<T>(0), top),
               clamp(detail::as_axis_cdf(s_.ay, q.y, q.b), lit<T>(0), top)};
        r.valid = q.in;
        r.u = select(r.valid, r.u, vec2<T>{lit<T>(0), lit<T>(0)});
        return r;
    }

    detail::as_setup<T> s_;
    mask_t<T> low_;  ///< as_setup::low_range: sample() evaluates these lanes' density in the wide type
};

/// AS, stratified form (memo sec. 3.2, Algorithm 1): nx x ny equiangular cells, one jitter,
/// uniform in area, in each.
template <class T>
class as_sampler : public sampler_shape<T> {
public:
    /// sample_all marches edges into buffers of this many cells per side; beyond, it computes
    /// every cell's edges directly.
    static constexpr int max_march = 64;

    as_sampler(const rect<T>& light, const vec3<T>& p, int nx, int ny,
               const as_params& prm = as_params::defaults<scalar_t<T>>())
        : s_(light, p, prm),
          nx_(nx > 0 ? nx : 1),
          ny_(ny > 0 ? ny : 1),
          ntx_(lit<T>(static_cast<long double>(nx_))),
          nty_(lit<T>(static_cast<long double>(ny_))),
          weight_(lit<T>(1) / lit<T>(static_cast<long double>(nx_) * static_cast<long double>(ny_))),
          ok_(nx > 0 && ny > 0) {}

    mask_t<T> valid() const { return s_.v.f.valid && mask_t<T>(ok_); }
    int nx() const { return nx_; }
    int ny() const { return ny_; }

    /// The cells' edges in rectangle coordinates (corner-relative: 0 ... lx, nx + 1 values; and
    /// 0 ... ly, ny + 1 values): where the mixture density jumps (for quadrature, visualisation).
    std::vector<T> cell_edges_x() const { return edges(s_.ax, nx_); }
    std::vector<T> cell_edges_y() const { return edges(s_.ay, ny_); }

    /// Sample of cell (i, j) jittered by xi in [0,1)^2. pdf = the stratified mixture's density
    /// there, Algorithm 1 line 40: d^2 / (cos theta' Lx Ly N) [1/sr].
    light_sample<T> sample(int i, int j, const vec2<T>& xi) const {
        return cell_sample(lit<T>(static_cast<long double>(i)), lit<T>(static_cast<long double>(j)), xi);
    }

    /// u in [0,1)^2 -> cell (floor(u nx), floor(u ny)) jittered by the fractional parts: the
    /// same mixture as one sample(i, j, xi) per cell, as a map the generic harness can use.
    light_sample<T> sample(const vec2<T>& u) const {
        T i, j, fx, fy;
        split(u.x, ntx_, i, fx);
        split(u.y, nty_, j, fy);
        return cell_sample(i, j, {fx, fy});
    }

    /// All nx * ny cells like Algorithm 1 (x outer, y inner; cell edges by tangent addition),
    /// calling f(light_sample, weight = 1 / N) with jitter pairs from next().
    template <class Next, class F>
    void sample_all(Next&& next, F&& f) const {
        if (nx_ > max_march || ny_ > max_march) {
            for (int i = 0; i < nx_; ++i)
                for (int j = 0; j < ny_; ++j) f(sample(i, j, next()), weight_);
            return;
        }
        std::array<T, max_march + 1> ex, ea, ey, eb;
        std::array<T, max_march> wy, cy;
        detail::as_axis_march(s_.ax, nx_, ex.data(), ea.data());
        detail::as_axis_march(s_.ay, ny_, ey.data(), eb.data());
        for (int j = 0; j < ny_; ++j) {
            wy[idx(j)] = detail::as_width(s_.ay, ey[idx(j)], ey[idx(j + 1)], eb[idx(j)], eb[idx(j + 1)]);
            cy[idx(j)] = lit<T>(1) / (wy[idx(j)] * nty_);
        }
        const mask_t<T> ok = valid();
        for (int i = 0; i < nx_; ++i) {
            const cell cx{ex[idx(i)], ea[idx(i)],
                          detail::as_width(s_.ax, ex[idx(i)], ex[idx(i + 1)], ea[idx(i)], ea[idx(i + 1)])};
            const T kx = lit<T>(1) / (cx.w * ntx_);
            for (int j = 0; j < ny_; ++j) {
                const vec2<T> xi = next();
                const cell cyj{ey[idx(j)], eb[idx(j)], wy[idx(j)]};
                f(finish(cx, cyj, xi, kx * cy[idx(j)], ok), weight_);
            }
        }
    }

    /// Density of wi w.r.t. solid angle: the mixture density of the cell wi hits (for MIS).
    T pdf(const vec3<T>& wi) const {
        const auto q = s_.density_hit(wi);
        T i, j;
        cell cx, cy;
        locate(clamp(q.x, s_.ax.x0, s_.ax.x1), clamp(q.y, s_.ay.x0, s_.ay.x1), q.a, q.b, i, j, cx, cy);
        const T t = q.t;  // (t^2 / (Lx Ly N)) (t / h): dimensionless factors, in range for any scale
        const T pdf = t * t / ((cx.w * ntx_) * (cy.w * nty_)) * (t * s_.inv_h);
        return select<T>(q.in && valid() && isfinite(pdf) && pdf > lit<T>(0), pdf, lit<T>(0));
    }

    /// The u with sample(u).wi == wi (inverse of the u-form: cell index + position in the cell).
    light_inverse<T> invert(const vec3<T>& wi) const { return invert_at(s_.hit_point(wi)); }
    /// The u of the point with rectangle parameters uv seen along wi (as_progressive_sampler::invert(wi, uv)).
    light_inverse<T> invert(const vec3<T>& wi, const vec2<T>& uv) const { return invert_at(s_.point_at(wi, uv)); }

    mask_t<T> uniform_x() const { return s_.ax.uniform; }
    mask_t<T> uniform_y() const { return s_.ay.uniform; }

private:
    static std::vector<T> edges(const detail::as_axis<T>& A, int n) {
        std::vector<T> x(static_cast<std::size_t>(n) + 1), a(static_cast<std::size_t>(n) + 1);
        detail::as_axis_march(A, n, x.data(), a.data());
        return a;
    }
    static std::size_t idx(int k) { return static_cast<std::size_t>(k); }

    /// u -> cell index (as T, in [0, n-1]) and position in the cell, in [0, 1).
    static void split(const T& u, const T& n, T& cell, T& frac) {
        using std::floor;
        const T t = u * n;
        cell = clamp(floor(t), lit<T>(0), n - lit<T>(1));
        frac = clamp(t - cell, lit<T>(0), lit<T>(one_minus_epsilon<T>()));
    }

    /// One dimension of a cell: lower edge (foot- and corner-relative) and width.
    struct cell {
        T x, a, w;
    };

    /// Cell c of an axis: edges x(c / n) and x((c + 1) / n).
    static cell edges(const detail::as_axis<T>& A, const T& c, const T& n) {
        T xlo, alo, xhi, ahi;
        detail::as_axis_map(A, c / n, xlo, alo);
        detail::as_axis_map(A, (c + lit<T>(1)) / n, xhi, ahi);
        return {xlo, alo, detail::as_width(A, xlo, xhi, alo, ahi)};
    }

    /// Position of (x, a) within the cell, in [0, 1], from the same coordinate as the width.
    static T in_cell(const detail::as_axis<T>& A, const cell& k, const T& x, const T& a) {
        const mask_t<T> by_x = abs(x) < A.len;
        return select<T>(by_x, x - k.x, a - k.a) / k.w;
    }

    light_sample<T> cell_sample(const T& i, const T& j, const vec2<T>& xi) const {
        const cell cx = edges(s_.ax, i, ntx_), cy = edges(s_.ay, j, nty_);
        const T k = lit<T>(1) / ((cx.w * ntx_) * (cy.w * nty_));
        const mask_t<T> ok = valid() && i >= lit<T>(0) && i < ntx_ && j >= lit<T>(0) && j < nty_;
        return finish(cx, cy, xi, k, ok);
    }

    /// The point at jitter xi in the cell; pdf = d^3 / (h Lx Ly N) = (d^2 k) (d / h) with
    /// k = 1 / (Lx Ly N): dimensionless factors (d^3 alone overflows float ~1e13 away).
    light_sample<T> finish(const cell& cx, const cell& cy, const vec2<T>& xi, const T& k, const mask_t<T>& ok) const {
        const T x = clamp(cx.x + xi.x * cx.w, s_.ax.x0, s_.ax.x1),
                y = clamp(cy.x + xi.y * cy.w, s_.ay.x0, s_.ay.x1);
        const T a = clamp(cx.a + xi.x * cx.w, lit<T>(0), s_.ax.len),
                b = clamp(cy.a + xi.y * cy.w, lit<T>(0), s_.ay.len);
        light_sample<T> r;
        s_.v.geometry(a, b, x, y, r.point, r.wi, r.distance);
        const T d = r.distance;
        r.pdf = (d * (d * k)) * (d * s_.inv_h);
        r.uv = {a * s_.ax.inv_len, b * s_.ay.inv_len};
        r.valid = ok;
        return detail::sanitize(r);
    }

    /// The cell of the point (x, y) foot-relative, (a, b) corner-relative, and the cell's edges.
    void locate(const T& x, const T& y, const T& a, const T& b, T& i, T& j, cell& cx, cell& cy) const {
        T fx, fy;
        split(detail::as_axis_cdf(s_.ax, x, a), ntx_, i, fx);
        split(detail::as_axis_cdf(s_.ay, y, b), nty_, j, fy);
        cx = edges(s_.ax, i, ntx_);
        cy = edges(s_.ay, j, nty_);
    }

    /// u of the point: its cell (i, j) and its position in the cell.
    light_inverse<T> invert_at(const typename detail::as_setup<T>::inverse_point& q) const {
        T i, j;
        cell cx, cy;
        locate(q.x, q.y, q.a, q.b, i, j, cx, cy);
        const T top = lit<T>(one_minus_epsilon<T>());
        const T fx = clamp(in_cell(s_.ax, cx, q.x, q.a), lit<T>(0), top);
        const T fy = clamp(in_cell(s_.ay, cy, q.y, q.b), lit<T>(0), top);
        light_inverse<T> r;
        r.u = {clamp((i + fx) / ntx_, lit<T>(0), top), clamp((j + fy) / nty_, lit<T>(0), top)};
        r.valid = q.in && valid();
        r.u = select(r.valid, r.u, vec2<T>{lit<T>(0), lit<T>(0)});
        return r;
    }

    detail::as_setup<T> s_;
    int nx_, ny_;
    T ntx_, nty_, weight_;
    bool ok_;
};

}  // namespace rectsample
