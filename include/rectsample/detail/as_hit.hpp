// rectsample/detail/as_hit.hpp - the hit test AS and AA use for pdf(direction) and invert.
//
// rect_view::hit accepts only hits exactly inside [0, lx] x [0, ly]; a sample drawn exactly on
// an edge (u = 0 or the largest float below 1) comes back from its own direction a few ulps
// outside about half the time, and its pdf by direction would be 0. Here the test has a
// tolerance of a few ulps of the coordinates and of the grazing-angle error of a float
// direction, and the hit is clamped onto the light. as_wide_foot: the same plane hit in the
// wide type, for the densities at grazing incidence.
#pragma once

#include "../view.hpp"

namespace rectsample {
namespace detail {

/// Below this cos theta' the float hit's coordinates would cost the density more than ~2e-5
/// (their relative error is a few eps / cos theta'): the densities take them from as_wide_foot
/// instead (as_setup::density_hit, as_progressive_sampler::pdf).
constexpr double as_hit_grazing = 1.0 / 128;

/// rect_view::hit in the wide type (double for float): the plane at height h along the stored
/// normal nf, c = cos theta' = -wi.nf, t = h / c, the foot-relative hit (x, y) = t (wi.ux, wi.uy)
/// and the corner-relative (a, b) = (x - x0, y - y0), all from dot products in the wide type of
/// the float direction given, so that a grazing direction keeps the precision it has. c <= 0:
/// parallel or from behind (t = h then). Out of line (a rare path), its inputs by value.
template <class T>
struct wide_foot {
    T x, y, a, b, t, c;
};
template <class T>
RECTSAMPLE_COLD wide_foot<T> as_wide_foot(const vec3<T>& wi, const vec3<T> nf, const vec3<T> ux, const vec3<T> uy,
                                          const T h, const T x0, const T y0) {
    using VT = value_traits<T>;
    using W = wide_t<T>;
    const vec3<W> d = widen(wi);
    const W c = -dot(d, widen(nf));
    const auto front = c > W(scalar_t<W>(0));
    const W t = VT::widen(h) / value_traits<W>::select(front, c, W(scalar_t<W>(1)));
    const W x = t * dot(d, widen(ux)), y = t * dot(d, widen(uy));
    return {VT::narrow(x), VT::narrow(y), VT::narrow(x - VT::widen(x0)), VT::narrow(y - VT::widen(y0)), VT::narrow(t),
            VT::narrow(c)};
}

template <class T>
RECTSAMPLE_INLINE plane_hit<T> as_hit(const rect_view<T>& v, const vec3<T>& wi) {
    plane_hit<T> h = v.hit(wi);
    const T e = lit<T>(16 * static_cast<long double>(std::numeric_limits<scalar_t<T>>::epsilon()));
    // a float direction fixes the hit to about eps * t / cos theta' = eps * t^2 / h
    using M = mask_t<T>;
    const M front = mask_and<M>(mask_and<M>(h.cos_light > lit<T>(0), v.f.valid),
                              h.t < lit<T>(std::numeric_limits<scalar_t<T>>::infinity()));
    // the test a >= -tol, a <= lx + tol with tol = e (|x0| + |x1| + t / cos), times cos (> 0
    // where it matters): no division, and no overflow of t / cos at grazing incidence
    const T c = select<T>(front, h.cos_light, lit<T>(0));
    const T tx = e * ((abs(v.f.x0) + abs(v.f.x1)) * c + h.t), ty = e * ((abs(v.f.y0) + abs(v.f.y1)) * c + h.t);
    h.inside = mask_and<M>(mask_and<M>(front, mask_and<M>(h.a * c >= -tx, (h.a - v.lx) * c <= tx)),
                         mask_and<M>(h.b * c >= -ty, (h.b - v.ly) * c <= ty));
    h.a = clamp(h.a, lit<T>(0), v.lx);
    h.b = clamp(h.b, lit<T>(0), v.ly);
    return h;
}

}  // namespace detail
}  // namespace rectsample
