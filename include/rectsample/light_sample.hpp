// rectsample/light_sample.hpp - what every sampler returns (pbrt's LightLiSample, for rectangles).
#pragma once

#include "vec.hpp"

namespace rectsample {

/// One sample of a rectangular light seen from a shading point p.
/// Invalid lanes carry valid = false, pdf = 0 and finite (zero) geometry: never NaN.
template <class T>
struct light_sample {
    vec3<T> point;      ///< the sampled point on the light (world space)
    vec3<T> wi;         ///< unit direction from p towards `point`
    T distance;         ///< |point - p|
    T pdf;              ///< density of wi, with respect to solid angle at p [1/sr]
    vec2<T> uv;         ///< rectangle parameters of `point` in [0,1]^2 (for textured emitters)
    mask_t<T> valid;    ///< false: no contribution (behind a one-sided light, degenerate input, ...)
};

/// Result of invert(direction): the u in [0,1)^2 that sample() maps to that direction.
template <class T>
struct light_inverse {
    vec2<T> u;
    mask_t<T> valid;    ///< false: the direction misses the light (or the setup is invalid)
};

namespace detail {
/// wi has about unit length (|wi|^2 in (0.5, 1.5)): false only where a map broke down (its
/// squares left the range of T), never for rounding.
template <class T>
RECTSAMPLE_INLINE mask_t<T> unit_direction(const vec3<T>& wi) {
    const T w2 = dot(wi, wi);
    return mask_and<mask_t<T>>(w2 > lit<T>(0.5), w2 < lit<T>(1.5));
}

/// Zero every field of the invalid lanes so that no NaN or Inf escapes; a sample whose direction
/// is not a unit vector (a map that broke down) or whose distance is not finite is invalid too.
template <class T>
RECTSAMPLE_INLINE light_sample<T> sanitize(light_sample<T> s) {
    const vec3<T> zero{lit<T>(0), lit<T>(0), lit<T>(0)};
    s.valid = s.valid && isfinite(s.pdf) && s.pdf > lit<T>(0) && all_finite(s.point) && all_finite(s.wi) &&
              isfinite(s.distance) && unit_direction(s.wi);
    s.point = select(s.valid, s.point, zero);
    s.wi = select(s.valid, s.wi, zero);
    s.distance = select<T>(s.valid, s.distance, lit<T>(0));
    s.pdf = select<T>(s.valid, s.pdf, lit<T>(0));
    s.uv = select(s.valid, s.uv, vec2<T>{lit<T>(0), lit<T>(0)});
    return s;
}

/// Where a direction from the foot-relative frame meets the light's plane.
template <class T>
struct plane_hit {
    T a, b;           ///< rectangle coordinates of the hit, relative to the corner
    T t;              ///< distance along the direction
    T cos_light;      ///< cosine at the light, > 0 when the direction approaches the emitting side
    mask_t<T> inside; ///< hit within the rectangle, from the front, setup valid
};
}  // namespace detail

}  // namespace rectsample
