// rectsample/sr_cosine.hpp - spherical rectangles warped by the receiver's cosine ("sr-cos").
//
// Hart, Pharr, Mueller, Lopes, McGuire & Shirley, "Practical product sampling by fitting and
// composing warps", EGSR 2020 (bilinear warp): a bilinear density on the unit square with the
// receiver's clamped cosines at the light's four corners as corner values, composed with the
// spherical-rectangle map (sr.hpp). The pdf is exact: the bilinear density at the warped u
// times the density of the SR map there (1/Omega, or the memo fallback's density).
#pragma once

#include "sr.hpp"

namespace rectsample {

namespace detail {
/// Floor of the corner weights (cosines lie in [0, 1]): keeps the density positive on the whole
/// light, so that nothing the integrand may reach gets probability zero (the receiver's
/// horizon can cut the light; all four weights may be zero) and never divides by zero.
constexpr long double sr_cos_floor = 0.01L;

/// Sample the linear density proportional to lerp(x, a, b) on [0,1] (Hart et al. 2020, linear
/// warp), in the wide type, unclamped (x in [0, 1]; the caller narrows x and 1 - x).
template <class W> W sample_linear_wide(const W& u, const W& a, const W& b) {
    const W zero = W(scalar_t<W>(0));
    const W l = a * a + u * (b * b - a * a);
    const W x = u * (a + b) / (a + sqrt(value_traits<W>::select(l > zero, l, zero)));
    return value_traits<W>::select(x < zero, zero, value_traits<W>::select(x > W(scalar_t<W>(1)), W(scalar_t<W>(1)), x));
}
/// Its inverse: the CDF, x (a (2 - x) + b x) / (a + b).
template <class T> T invert_linear(const T& x, const T& a, const T& b) {
    return x * (a * (lit<T>(2) - x) + b * x) / (a + b);
}
}  // namespace detail

template <class T>
class sr_cos_sampler : public sampler_shape<T> {
public:
    /// Setup: the SR setup, and the receiver's clamped cosines towards the four corners.
    sr_cos_sampler(const rect<T>& light, const vec3<T>& p, const vec3<T>& receiver_normal,
                   const sr_params& prm = sr_params::defaults<scalar_t<T>>())
        : sr_(light, p, prm) {
        const detail::rect_view<T>& v = sr_.view();
        const T zero = lit<T>(0), one = lit<T>(1);
        const T ln = length(receiver_normal);
        const mask_t<T> nok = ln > zero && isfinite(ln);
        const vec3<T> nr = receiver_normal / select<T>(nok, ln, one);
        const T mx = dot(nr, v.ux), my = dot(nr, v.uy), mz = dot(nr, v.f.nf);
        const T h = select<T>(v.f.valid, v.f.h, one);
        auto cosine = [&](const T& x, const T& y) {
            const T c = (mx * x + my * y - mz * h) / detail::root(x * x + y * y + h * h);
            return vmax(select<T>(isfinite(c), c, zero), lit<T>(detail::sr_cos_floor));
        };
        const T x0 = v.f.x0, x1 = v.f.x1, y0 = v.f.y0, y1 = v.f.y1;
        w00_ = cosine(x0, y0);  // u = (0, 0) is the corner (x0, y0), u = (1, 0) is (x1, y0), ...
        w10_ = cosine(x1, y0);
        w01_ = cosine(x0, y1);
        w11_ = cosine(x1, y1);
        inv_sum_ = one / (w00_ + w10_ + w01_ + w11_);
        valid_ = sr_.valid() && nok;
    }

    mask_t<T> valid() const { return valid_; }
    T solid_angle() const { return sr_.solid_angle(); }

    /// Bilinear warp (Hart et al. 2020: v from the marginal, then u given v), then SR.
    light_sample<T> sample(const vec2<T>& u) const {
        vec2<T> w, cw;
        warp(u, w, cw);
        light_sample<T> r = sr_.sample_with_complement(w, cw);
        r.pdf = r.pdf * density(w);
        r.valid = r.valid && valid_;
        return detail::sanitize(r);
    }

    /// Many samples for one shading point: the bilinear warps, then SR's batch entry point.
    void sample(const vec2<T>* u, light_sample<T>* out, std::size_t n) const {
        constexpr std::size_t chunk = 64;
        vec2<T> w[chunk], cw[chunk];
        for (std::size_t i = 0; i < n; i += chunk) {
            const std::size_t m = n - i < chunk ? n - i : chunk;
            for (std::size_t k = 0; k < m; ++k) warp(u[i + k], w[k], cw[k]);
            sr_.sample_batch(w, cw, out + i, m);
            for (std::size_t k = 0; k < m; ++k) {
                light_sample<T>& r = out[i + k];
                r.pdf = r.pdf * density(w[k]);
                r.valid = r.valid && valid_;
                r = detail::sanitize(r);
            }
        }
    }

    /// Density of wi w.r.t. solid angle: SR's density times the bilinear density at SR's inverse.
    T pdf(const vec3<T>& wi) const {
        const T p = sr_.pdf(wi);
        light_inverse<T> iv = sr_.invert(wi);
        if constexpr (std::is_same<T, float>::value) {
            // under a point close above the light (h below 2^-10 of its size) SR's inverse in float
            // does not fix u to the 1e-4 the bilinear density needs: there the inverse of the same
            // light in double (a rare, predictable branch; the map itself is SR's in float)
            const detail::rect_view<T>& v = sr_.view();
            if (v.f.valid && v.f.h < 0x1p-10f * (v.lx + v.ly)) iv = wide_inverse(wi);
        }
        const T d = p * density(iv.u);
        return select<T>(valid_ && iv.valid && isfinite(d), d, lit<T>(0));
    }

    /// The u with sample(u).wi == wi: SR's inverse, then the bilinear CDFs.
    light_inverse<T> invert(const vec3<T>& wi) const { return unwarp(sr_.invert(wi)); }
    /// The u of the point with rectangle parameters uv seen in direction wi (sr_sampler::invert(wi, uv)).
    light_inverse<T> invert(const vec3<T>& wi, const vec2<T>& uv) const { return unwarp(sr_.invert(wi, uv)); }

    /// Corner weights (for tests): clamped cosines at u = (0,0), (1,0), (0,1), (1,1).
    T weight(int i) const { return i == 0 ? w00_ : i == 1 ? w10_ : i == 2 ? w01_ : w11_; }

private:
    /// SR's inverse of wi computed in double, on the light as the float view holds it (its frame
    /// with the residuals), as a float inverse.
    light_inverse<T> wide_inverse(const vec3<T>& wi) const {
        const detail::rect_view<T>& v = sr_.view();
        rect<double> l;
        l.s = widen(v.s);
        l.ux = widen(v.ux) + widen(v.ux_lo);
        l.uy = widen(v.uy) + widen(v.uy_lo);
        l.n = widen(v.f.nf) + widen(v.f.nf_lo);  // p's side: one-sided towards p
        l.lx = double(v.lx);
        l.ly = double(v.ly);
        // (float thresholds: the same regimes; under a point this close above the light, none applies)
        const light_inverse<double> w = sr_sampler<double>(l, widen(v.p), sr_params::defaults<float>()).invert(widen(wi));
        return {vec2<T>{static_cast<T>(w.u.x), static_cast<T>(w.u.y)}, w.valid};
    }
    /// SR's u -> the u of the bilinear warp in front of it (the warp's CDFs).
    light_inverse<T> unwarp(light_inverse<T> r) const {
        const T v = detail::invert_linear(r.u.y, w00_ + w10_, w01_ + w11_);
        const T a = w00_ + r.u.y * (w01_ - w00_), b = w10_ + r.u.y * (w11_ - w10_);
        const T u = detail::invert_linear(r.u.x, a, b);
        const T top = lit<T>(one_minus_epsilon<T>());
        r.valid = r.valid && valid_;
        r.u = select(r.valid, vec2<T>{clamp(u, lit<T>(0), top), clamp(v, lit<T>(0), top)}, vec2<T>{lit<T>(0), lit<T>(0)});
        return r;
    }

    /// The warped u and 1 - u, computed in the wide type: the SR map behind is steep near its
    /// edges at grazing incidence, so 1 - u must not come from a u rounded to T.
    void warp(const vec2<T>& u, vec2<T>& w, vec2<T>& cw) const {
        using VT = value_traits<T>;
        using W = wide_t<T>;
        const W one = W(scalar_t<W>(1));
        const W uy = VT::widen(clamp(u.y, lit<T>(0), lit<T>(one_minus_epsilon<T>())));
        const W ux = VT::widen(clamp(u.x, lit<T>(0), lit<T>(one_minus_epsilon<T>())));
        const W a0 = VT::widen(w00_), a1 = VT::widen(w10_), b0 = VT::widen(w01_), b1 = VT::widen(w11_);
        const W v = detail::sample_linear_wide(uy, a0 + a1, b0 + b1);
        const W a = a0 + v * (b0 - a0), b = a1 + v * (b1 - a1);
        const W x = detail::sample_linear_wide(ux, a, b);
        w = {VT::narrow(x), VT::narrow(v)};
        cw = {VT::narrow(one - x), VT::narrow(one - v)};
    }
    /// Bilinear density on the unit square, 4 bilerp(u, v) / sum of the weights (Hart et al. 2020).
    T density(const vec2<T>& w) const {
        const T a = w00_ + w.y * (w01_ - w00_), b = w10_ + w.y * (w11_ - w10_);
        return lit<T>(4) * (a + w.x * (b - a)) * inv_sum_;
    }

    sr_sampler<T> sr_;
    T w00_{}, w10_{}, w01_{}, w11_{}, inv_sum_{};
    mask_t<T> valid_{};
};

}  // namespace rectsample
