// rectsample/area.hpp - uniform area sampling: the baseline every method is measured against.
//
// Setup: the shading point in the light's frame (view.hpp). Sample: a uniform point on
// the rectangle, pdf converted to solid angle, p_w = d^2 / (cos theta' * A) (pbrt-v4 4ed
// sec. 4.5.3, eq. 4.13). pdf(direction): ray/plane intersection. invert: the hit's uv.
#pragma once

#include "view.hpp"

namespace rectsample {


template <class T>
class area_sampler : public sampler_shape<T> {
public:
    /// Per-shading-point setup (cheap: the light's frame and the height of p).
    RECTSAMPLE_INLINE area_sampler(const rect<T>& light, const vec3<T>& p) : v_(light, p), inv_area_(lit<T>(1) / (light.lx * light.ly)) {}

    /// False where no direction can reach the light (p behind a one-sided light, on its plane, bad input).
    mask_t<T> valid() const { return v_.f.valid; }

    /// The light seen from p (the frame every sampler shares).
    const detail::rect_view<T>& view() const { return v_; }

    /// Uniform point on the light; pdf with respect to solid angle: d^3 / (h * A) = d^2 / (cos theta' * A).
    /// u outside [0, 1]^2 is clamped onto it (NaN to 0), as by every sampler (docs/api.md).
    RECTSAMPLE_INLINE light_sample<T> sample(const vec2<T>& u) const {
        const T zero = lit<T>(0), one = lit<T>(1);
        const vec2<T> uc{clamp(u.x, zero, one), clamp(u.y, zero, one)};
        return at(uc.x * v_.lx, uc.y * v_.ly, uc);
    }

    /// The sample at the point with corner-relative coordinates (a, b) = (uv.x lx, uv.y ly).
    RECTSAMPLE_INLINE light_sample<T> at(const T& a, const T& b, const vec2<T>& uv) const {
        light_sample<T> r;
        v_.geometry(a, b, v_.f.x0 + a, v_.f.y0 + b, r.point, r.wi, r.distance);
        // as (d^2 / A) (d / h): dimensionless factors (d^3 alone overflows float for lights
        // ~1e13 away and loses its digits below ~1e-13), d (d / A) so that no product is denormal
        r.pdf = (r.distance * (r.distance * inv_area_)) * (r.distance / v_.f.h);
        r.uv = uv;
        r.valid = v_.f.valid;
        return detail::sanitize(r);
    }

    /// Density of direction wi with respect to solid angle at p (0 if wi misses the light).
    RECTSAMPLE_INLINE T pdf(const vec3<T>& wi) const {
        const detail::plane_hit<T> h = v_.hit(wi);
        const T pdf = h.t * h.t * inv_area_ / h.cos_light;
        return select<T>(h.inside && isfinite(pdf), pdf, lit<T>(0));
    }

    /// The u with sample(u).wi == wi.
    RECTSAMPLE_INLINE light_inverse<T> invert(const vec3<T>& wi) const {
        const detail::plane_hit<T> h = v_.hit(wi);
        light_inverse<T> r;
        const T top = lit<T>(one_minus_epsilon<T>());
        r.u = {clamp(h.a / v_.lx, lit<T>(0), top), clamp(h.b / v_.ly, lit<T>(0), top)};
        r.valid = h.inside;
        r.u = select(r.valid, r.u, vec2<T>{lit<T>(0), lit<T>(0)});
        return r;
    }
    /// The u of the point with rectangle parameters uv (seen along wi): uv itself.
    RECTSAMPLE_INLINE light_inverse<T> invert(const vec3<T>&, const vec2<T>& uv) const {
        return detail::uv_inverse(v_, uv);
    }

private:
    detail::rect_view<T> v_;
    T inv_area_;
};

}  // namespace rectsample
