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

/// The member types of every sampler (the shape of docs/api.md): its scalar and mask types.
template <class T>
struct sampler_shape {
    using scalar = T;
    using mask = mask_t<T>;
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

/// The one rule for what a sampler may return: a sample is valid where its map says so, every
/// field is finite, the pdf is positive and wi is about a unit vector (unit_direction: false
/// only where a map broke down). Every field of an invalid lane is zeroed, so no NaN or Inf
/// escapes. (x * 0 == 0 exactly when x is finite: one comparison tests all the fields.)
template <class T>
RECTSAMPLE_INLINE light_sample<T> sanitize(light_sample<T> s) {
    const T z = lit<T>(0);
    const T any = s.pdf * z + s.point.x * z + s.point.y * z + s.point.z * z + s.wi.x * z + s.wi.y * z + s.wi.z * z +
                  s.distance * z;
    s.valid = s.valid && any == z && s.pdf > z && unit_direction(s.wi);
    const vec3<T> zero{z, z, z};
    s.point = select(s.valid, s.point, zero);
    s.wi = select(s.valid, s.wi, zero);
    s.distance = select<T>(s.valid, s.distance, z);
    s.pdf = select<T>(s.valid, s.pdf, z);
    s.uv = select(s.valid, s.uv, vec2<T>{z, z});
    return s;
}

}  // namespace detail

}  // namespace rectsample
