// rectsample/view.hpp - the light seen from one shading point: the frame every sampler shares.
//
// Setup: make_local_frame puts the shading point in the light's frame, in the wide type
// (double for float), so that the height above the plane keeps full relative precision at
// grazing incidence. rect_view adds what every map needs from it: the point, direction and
// distance of foot-relative coordinates (directions from (x, y, -h), never from point - p), and
// the ray/plane hit that pdf(direction) and invert start from.
#pragma once

#include "detail/power_of_two.hpp"
#include "light_sample.hpp"
#include "rect.hpp"

#include <limits>

namespace rectsample {

/// The shading point seen in the light's frame: what every sampler's setup starts from.
/// Computed in the wide type (double when T is float) so that the height above the
/// plane keeps full relative precision even when the point is at grazing incidence:
/// this is the main defence against the glancing-angle failures of the peers.
template <class T>
struct local_frame {
    T x0, x1;         ///< horizontal extent of the light relative to the foot of p: [x0, x1] = [-a_p, lx - a_p]
    T y0, y1;         ///< vertical extent [-b_p, ly - b_p]
    T h;              ///< height of p above the emitting side (> 0 where valid)
    vec3<T> nf;       ///< light normal on p's side (n, or -n behind a two-sided light)
    vec3<T> nf_lo{};  ///< its residual (rect::n_lo, on p's side)
    mask_t<T> valid;  ///< p strictly on an emitting side, inputs finite, rectangle non-degenerate
};

template <class T>
RECTSAMPLE_INLINE local_frame<T> make_local_frame(const rect<T>& light, const vec3<T>& p) {
    using VT = value_traits<T>;
    using W = wide_t<T>;
    const vec3<W> d = widen(p) - widen(light.s);  // exact for float inputs
    W a = dot(d, widen(light.ux)), b = dot(d, widen(light.uy)), hw = dot(d, widen(light.n));
    W lxw = VT::widen(light.lx), lyw = VT::widen(light.ly);
    if constexpr (!std::is_same<W, T>::value) {
        // The frame the light was built with, not its rounding to T: the residuals move a, b, h
        // and the far edges by up to ~eps_T |p - s|, which counts where the height is small
        // against that distance (every distance from p to the light is at least h; above 2^-6 of
        // it the residuals change none by more than 4e-6 of itself). There (a rare, predictable
        // branch for typical scenes) the whole frame is taken with its residuals.
        const W lim = (abs(d.x) + abs(d.y) + abs(d.z)) * W(scalar_t<W>(0x1p-6));
        const mask_t<T> low = VT::narrow(abs(hw) - lim) < lit<T>(0);
        if (any_of<T>(low)) {
            using WT = value_traits<W>;
            const auto m = abs(hw) < lim;  // (the same lanes as low, in the wide type)
            const vec3<W> ux = widen(light.ux) + widen(light.ux_lo), uy = widen(light.uy) + widen(light.uy_lo);
            const vec3<W> n = widen(light.n) + widen(light.n_lo);
            a = WT::select(m, dot(d, ux), a);
            b = WT::select(m, dot(d, uy), b);
            hw = WT::select(m, dot(d, n), hw);
            lxw = WT::select(m, lxw + VT::widen(light.lx_lo), lxw);
            lyw = WT::select(m, lyw + VT::widen(light.ly_lo), lyw);
        }
    }
    local_frame<T> f;
    f.x0 = VT::narrow(-a);
    f.x1 = VT::narrow(lxw - a);
    f.y0 = VT::narrow(-b);
    f.y1 = VT::narrow(lyw - b);
    const T hs = VT::narrow(hw);
    const mask_t<T> behind = hs < lit<T>(0);
    const mask_t<T> flip = behind && mask_t<T>(light.two_sided);
    f.h = select<T>(flip, -hs, hs);
    f.nf = select<T>(flip, -light.n, light.n);
    f.nf_lo = select<T>(flip, -light.n_lo, light.n_lo);
    const T smallest = lit<T>(std::numeric_limits<scalar_t<T>>::min());
    f.valid = f.h > smallest && light.lx > lit<T>(0) && light.ly > lit<T>(0) && isfinite(f.x0) && isfinite(f.x1) &&
              isfinite(f.y0) && isfinite(f.y1) && isfinite(f.h);
    return f;
}

namespace detail {
/// Where a direction from the foot-relative frame meets the light's plane.
template <class T>
struct plane_hit {
    T a, b;           ///< rectangle coordinates of the hit, relative to the corner
    T t;              ///< distance along the direction
    T cos_light;      ///< cosine at the light, > 0 when the direction approaches the emitting side
    mask_t<T> inside; ///< hit within the rectangle, from the front, setup valid
};
/// A ray/plane hit with the foot-relative coordinates of the hit point (rect_view::wide_hit).
template <class T>
struct foot_hit {
    plane_hit<T> hit;
    T x, y;  ///< foot-relative coordinates of the hit (full precision near the foot)
};

/// The light seen from a shading point: the frame all samplers share.
template <class T>
struct rect_view {
    vec3<T> s, ux, uy;  ///< the light's corner and unit edges
    vec3<T> p;          ///< shading point
    local_frame<T> f;   ///< p in the light's frame (foot-relative extents, height, facing normal)
    T lx, ly;
    vec3<T> ux_lo, uy_lo;  ///< the edges' residuals (rect::ux_lo, uy_lo), for wide_hit

    RECTSAMPLE_INLINE rect_view(const rect<T>& light, const vec3<T>& point)
        : s(light.s), ux(light.ux), uy(light.uy), p(point), f(make_local_frame(light, point)), lx(light.lx),
          ly(light.ly), ux_lo(light.ux_lo), uy_lo(light.uy_lo) {}
    /// From its fields, already computed (e.g. broadcast from a scalar view into packets).
    RECTSAMPLE_INLINE rect_view(const vec3<T>& s_, const vec3<T>& ux_, const vec3<T>& uy_, const vec3<T>& p_,
                                const local_frame<T>& f_, const T& lx_, const T& ly_, const vec3<T>& ux_lo_ = {},
                                const vec3<T>& uy_lo_ = {})
        : s(s_), ux(ux_), uy(uy_), p(p_), f(f_), lx(lx_), ly(ly_), ux_lo(ux_lo_), uy_lo(uy_lo_) {}

    /// A point on the light, given both by its corner-relative (a, b) and foot-relative (x, y)
    /// coordinates -> world point, unit direction, distance. Computing the direction from
    /// (x, y, -h) rather than (point - p) keeps full precision at grazing incidence.
    RECTSAMPLE_INLINE void geometry(const T& a, const T& b, const T& x, const T& y, vec3<T>& point, vec3<T>& wi, T& dist) const {
        point = s + ux * a + uy * b;
        const T d2 = x * x + y * y + f.h * f.h;
        dist = sqrt(d2);
        T inv = lit<T>(1) / dist;
        // squares of lengths below ~sqrt(min normal / eps^2) (1e-12 in float) lose their digits:
        // there the distance from the coordinates scaled by a power of two (rare: a branch)
        using S = scalar_t<T>;
        const T small = lit<T>(std::numeric_limits<S>::min() / (std::numeric_limits<S>::epsilon() * std::numeric_limits<S>::epsilon()));
        const mask_t<T> tiny = d2 < small;
        if (any_of<T>(tiny)) {
            const T k = inverse_power_of_two(vmax(vmax(abs(x), abs(y)), f.h));
            const T xs = x * k, ys = y * k, hs = f.h * k;
            const T ds = sqrt(xs * xs + ys * ys + hs * hs);
            dist = select<T>(tiny, ds / k, dist);
            inv = select<T>(tiny, k / ds, inv);
        }
        wi = direction(x, y, f.h, inv);
    }

    /// The direction of the foot-relative point (x, y, -h) times inv = 1 / its length, in the
    /// frame held in T (its rounding turns the direction by an eps or two, which the harness's
    /// resolution of a direction allows for: docs/testing.md).
    RECTSAMPLE_INLINE vec3<T> direction(const T& x, const T& y, const T& h, const T& inv) const {
        vec3<T> d = ux * x + uy * y - f.nf * h;
        return d * inv;
    }

    /// The point with rectangle parameters uv: corner-relative (a, b), foot-relative (x, y) (in
    /// the wide type: x0 + a in T would round x near the foot); `wi_x`, `wi_y` where the hit of
    /// a float direction places that coordinate better than a float uv: the hit's error in x is
    /// ~eps d (h + |x|) / h (d = |p - point|), uv's ~eps lx (near the foot of a grazing point
    /// the direction wins, on a small or distant light uv); `in`: uv in [0,1]^2 (to rounding:
    /// uv is clamped onto it), frame valid.
    struct uv_point {
        T a, b, x, y;
        mask_t<T> wi_x, wi_y, in;
    };
    /// uv within rounding of [0,1]^2 (a / lx rounded up at the far edge counts as on the light;
    /// NaN does not), and the frame valid.
    RECTSAMPLE_INLINE mask_t<T> uv_on_light(const vec2<T>& uv) const {
        using M = mask_t<T>;
        const T one = lit<T>(1), tol = lit<T>(8 * std::numeric_limits<scalar_t<T>>::epsilon());
        const M in_x = mask_and<M>(uv.x >= -tol, uv.x <= one + tol), in_y = mask_and<M>(uv.y >= -tol, uv.y <= one + tol);
        return mask_and<M>(mask_and<M>(in_x, in_y), f.valid);
    }
    RECTSAMPLE_INLINE uv_point at_uv(const vec2<T>& uv_in) const {
        using VT = value_traits<T>;
        using W = wide_t<T>;
        const T zero = lit<T>(0), one = lit<T>(1);
        const vec2<T> uv{clamp(uv_in.x, zero, one), clamp(uv_in.y, zero, one)};
        uv_point q;
        q.a = uv.x * lx;
        q.b = uv.y * ly;
        const W xw = VT::widen(f.x0) + VT::widen(uv.x) * VT::widen(lx);
        const W yw = VT::widen(f.y0) + VT::widen(uv.y) * VT::widen(ly);
        const W hw = VT::widen(f.h), dw = sqrt(xw * xw + yw * yw + hw * hw);
        q.x = VT::narrow(xw);
        q.y = VT::narrow(yw);
        q.wi_x = VT::narrow(dw * (hw + abs(xw))) < f.h * lx;
        q.wi_y = VT::narrow(dw * (hw + abs(yw))) < f.h * ly;
        q.in = uv_on_light(uv_in);
        return q;
    }

    /// The ray/plane hit as the exact inverse of the forward geometry wi ~ x ux + y uy - h nf:
    /// the dual basis of the frame (with its residuals: the light's own) and dot products in the
    /// wide type (double for float), so that a grazing float direction keeps the precision it
    /// has. For inverses and fallback densities; `inside` is left false (each caller decides,
    /// with its tolerance).
    foot_hit<T> wide_hit(const vec3<T>& wi) const {
        using VT = value_traits<T>;
        using W = wide_t<T>;
        vec3<W> wx = widen(ux), wy = widen(uy), nw = widen(f.nf);
        if constexpr (!std::is_same<W, T>::value) {
            wx = wx + widen(ux_lo);
            wy = wy + widen(uy_lo);
            nw = nw + widen(f.nf_lo);
        }
        const vec3<W> d = widen(wi);
        const vec3<W> cx = cross(wy, nw), cy = cross(nw, wx), cz = cross(wx, wy);
        const W det = dot(wx, cx);  // (x, y, -h) / dist = (cx.wi, cy.wi, cz.wi) / det
        const W qx = dot(cx, d), qy = dot(cy, d), qz = -dot(cz, d);
        const W one = W(scalar_t<W>(1)), zero = W(scalar_t<W>(0));
        const auto front = qz * det > zero;
        const W hw = VT::widen(select<T>(f.valid, f.h, lit<T>(1)));
        const W iq = one / value_traits<W>::select(front, qz, one);
        plane_hit<T> r;
        const W xw = hw * qx * iq, yw = hw * qy * iq;
        r.a = VT::narrow(xw - VT::widen(f.x0));
        r.b = VT::narrow(yw - VT::widen(f.y0));
        const W len = sqrt(dot(d, d));
        r.t = VT::narrow(hw * len * det * iq / abs(det));  // distance along wi to the plane
        r.cos_light = select<T>(VT::narrow(value_traits<W>::select(front, one, zero)) > lit<T>(0), lit<T>(1), lit<T>(-1)) *
                      abs(VT::narrow(qz / (det * len)));
        r.inside = mask_t<T>(false);
        return {r, VT::narrow(xw), VT::narrow(yw)};
    }

    /// Intersect the ray p + t wi with the light's plane.
    RECTSAMPLE_INLINE plane_hit<T> hit(const vec3<T>& wi) const {
        plane_hit<T> r;
        r.cos_light = -dot(wi, f.nf);
        // in T the cosine is off by ~eps absolute (the normal's rounding and the dot product's),
        // 1e-7 / cos relative in float: below 2^-7 (a rare, predictable branch) it comes from
        // the wide type and the normal's residual, exact for the direction given
        if constexpr (!std::is_same<wide_t<T>, T>::value) {
            const mask_t<T> grazing = abs(r.cos_light) < lit<T>(0x1p-7);
            if (any_of<T>(grazing)) {
                const vec3<wide_t<T>> w = widen(wi);
                const auto cw = -(dot(w, widen(f.nf)) + dot(w, widen(f.nf_lo)));
                r.cos_light = select<T>(grazing, value_traits<T>::narrow(cw), r.cos_light);
            }
        }
        const mask_t<T> front = r.cos_light > lit<T>(0) && f.valid;
        r.t = f.h / select<T>(front, r.cos_light, lit<T>(1));
        const T x = r.t * dot(wi, ux), y = r.t * dot(wi, uy);
        r.a = x - f.x0;
        r.b = y - f.y0;
        // accept hits within rounding of the edges (a direction sampled on an edge must not get
        // pdf 0); t = h / cos carries a relative error of a few ulps / cos
        const T slack = lit<T>(8 * std::numeric_limits<scalar_t<T>>::epsilon());
        const T ic = lit<T>(1) + lit<T>(1) / select<T>(front, r.cos_light, lit<T>(1));
        const T ta = slack * (lx + abs(f.x0) + (abs(x) + r.t) * ic), tb = slack * (ly + abs(f.y0) + (abs(y) + r.t) * ic);
        r.inside = front && r.a >= -ta && r.a <= lx + ta && r.b >= -tb && r.b <= ly + tb && isfinite(r.t);
        return r;
    }
};

/// The inverse of a map whose u is the rectangle parameters themselves (area sampling, AA's u-form).
template <class T> RECTSAMPLE_INLINE light_inverse<T> uv_inverse(const rect_view<T>& v, const vec2<T>& uv) {
    const T zero = lit<T>(0), top = lit<T>(one_minus_epsilon<T>());
    light_inverse<T> r;
    r.valid = v.uv_on_light(uv);
    r.u = select(r.valid, vec2<T>{clamp(uv.x, zero, top), clamp(uv.y, zero, top)}, vec2<T>{zero, zero});
    return r;
}
}  // namespace detail

}  // namespace rectsample
