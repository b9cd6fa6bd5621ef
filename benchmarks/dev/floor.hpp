// benchmarks/dev/floor.hpp - a cost floor for SR's sample1: Urena et al.'s textbook map (the
// sr-nofix map) with the cheapest evaluation we know, and none of sr.hpp's robustness work.
//
// Not a sampler to use: in float it has the textbook map's cancellations (docs/methods/sr.md,
// the sr-nofix tables). It exists so that rectsample-bench can time, in the same run as area
// and sr, what Urena's map costs at the least when it shares the frame and the output record
// every sampler here has (rect_view: the frame in the wide type; area's geometry + sanitize):
//   setup: the merged Van Oosterom-Strackee solid angle and one polynomial atan2 (no acos),
//          the offset angle k = 2 pi - g2 - g3 as (cos k, sin k) in closed form from the
//          corner distances (no trigonometry);
//   sample: one polynomial sincos of u S / 4 doubled twice, Urena's eqs. (6)-(8) with
//          x_u = sign(f_u) h / sqrt(f_u^2 + b0^2 - 1), his second component as printed.
// as_floor_sampler does the same for AS's progressive form: the memo's eq. (1) along as.hpp's
// default lines (the nearest to the foot), x = D (x0 c + D s) / (D c - x0 s) with (s, c) = sincos(u Theta) from x0's end only,
// Theta and Gamma by one polynomial atan2 pair, pdf f_x f_y t^3 / h; no uniform fallback, no
// scaling, no anchoring at the nearer end (as.hpp's robustness work).
// sr-floor-plain: sr-floor with a plain frame in T and no record checks (sr_floor_sampler's Plain).
// docs/performance.md ("A floor for the remaining targets") reports what they measure.
#pragma once

#include <rectsample/area.hpp>
#include <rectsample/detail/trig.hpp>

namespace rectsample::bench {

/// Plain = true ("sr-floor-plain"): the frame in T (p - s and three dot products, as pbrt does)
/// and the record without sanitize: what the map costs without the frame precision glancing
/// points need.
template <class T, bool Plain = false>
class sr_floor_sampler : public sampler_shape<T> {
public:
    sr_floor_sampler(const rect<T>& light, const vec3<T>& p) : v_(frame(light, p)) {
        using detail::root;
        const T h = v_.f.h, h2 = h * h, x0 = v_.f.x0, x1 = v_.f.x1, y0 = v_.f.y0, y1 = v_.f.y1;
        const T r00 = root(x0 * x0 + y0 * y0 + h2), r01 = root(x0 * x0 + y1 * y1 + h2);
        const T r10 = root(x1 * x1 + y0 * y0 + h2), r11 = root(x1 * x1 + y1 * y1 + h2);
        // Omega = 2 atan2(s, c): the merged VOS of the triangles (00, 10, 11) and (00, 11, 01)
        const T d_a0b0 = x0 * x1 + y0 * y0 + h2, d_a0b1 = x0 * x1 + y0 * y1 + h2, d_b0b1 = x1 * x1 + y0 * y1 + h2;
        const T d_a0a1 = x0 * x0 + y0 * y1 + h2, d_b1a1 = x0 * x1 + y1 * y1 + h2;
        const T D1 = (r00 * r10 * r11 + d_a0b0 * r11) + (d_a0b1 * r10 + d_b0b1 * r00);
        const T D2 = (r00 * r11 * r01 + d_a0b1 * r01) + (d_a0a1 * r11 + d_b1a1 * r00);
        const T N = h * v_.lx * v_.ly;
        S_ = lit<T>(2) * detail::atan2_upper(abs(N * (D1 + D2)), D1 * D2 - N * N);
        inv_S_ = lit<T>(1) / S_;
        // edge normals n0 (bottom), n2 (top), n3 (left): b0 = n0.z, b1 = n2.z; the angles g2 (n2, n3)
        // and g3 (n3, n0): cos g2 = x0 y1 / (N2 N3), sin g2 = h r01 / (N2 N3), cos g3 = -x0 y0 / (N3 N0),
        // sin g3 = h r00 / (N3 N0); k = 2 pi - g2 - g3
        const T N0 = root(h2 + y0 * y0), N2 = root(h2 + y1 * y1), N3 = root(h2 + x0 * x0);
        const T i = lit<T>(1) / (N0 * N2 * N3 * N3);
        b0_ = -y0 * N2 * N3 * N3 * i;
        b1_ = y1 * N0 * N3 * N3 * i;
        const T c2 = x0 * y1 * N0 * N3 * i, s2 = h * r01 * N0 * N3 * i;
        const T c3 = -x0 * y0 * N2 * N3 * i, s3 = h * r00 * N2 * N3 * i;
        ck_ = c2 * c3 - s2 * s3;
        sk_ = -(s2 * c3 + c2 * s3);
        valid_ = v_.f.valid && S_ > lit<T>(0);
    }

    light_sample<T> sample(const vec2<T>& u) const {
        using detail::root;
        const T one = lit<T>(1), h = v_.f.h, h2 = h * h;
        detail::sin_cos<T> w = detail::sincos_quadrant(u.x * S_ * lit<T>(0.25));  // u S / 4 in [0, pi/2)
        w = {lit<T>(2) * w.s * w.c, w.c * w.c - w.s * w.s};
        w = {lit<T>(2) * w.s * w.c, w.c * w.c - w.s * w.s};
        const T ca = ck_ * w.c - sk_ * w.s, sa = sk_ * w.c + ck_ * w.s;  // cos, sin of u S + k
        const T fu = (ca * b0_ - b1_) / sa;
        const T xa = h / root(vmax(fu * fu + b0_ * b0_ - one, lit<T>(std::numeric_limits<scalar_t<T>>::min())));
        const T xu = clamp(fu < lit<T>(0) ? -xa : xa, v_.f.x0, v_.f.x1);
        const T d2 = xu * xu + h2, d = root(d2);
        const T y0 = v_.f.y0, y1 = v_.f.y1;
        const T h0 = y0 / root(d2 + y0 * y0), h1 = y1 / root(d2 + y1 * y1);
        const T hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
        const T yv = hv2 < one - lit<T>(std::numeric_limits<scalar_t<T>>::epsilon()) ? hv * d / root(one - hv2) : y1;
        light_sample<T> r;
        const T a = xu - v_.f.x0, b = yv - y0;
        r.pdf = inv_S_;
        r.uv = {a / v_.lx, b / v_.ly};
        r.valid = valid_;
        if constexpr (Plain) {
            r.point = v_.s + v_.ux * a + v_.uy * b;
            r.distance = root(d2 + yv * yv);
            r.wi = (v_.ux * xu + v_.uy * yv - v_.f.nf * h) * (one / r.distance);
            return r;
        } else {
            v_.geometry(a, b, xu, yv, r.point, r.wi, r.distance);
            return detail::sanitize(r);
        }
    }

    mask_t<T> valid() const { return valid_; }
    /// 1 / Omega where wi hits the light (area's hit test): the textbook pdf by direction.
    T pdf(const vec3<T>& wi) const {
        const detail::plane_hit<T> hit = v_.hit(wi);
        return select<T>(hit.inside && valid_, inv_S_, lit<T>(0));
    }

private:
    static detail::rect_view<T> frame(const rect<T>& light, const vec3<T>& p) {
        if constexpr (Plain) {
            const vec3<T> d = p - light.s;
            local_frame<T> f;
            const T a = dot(d, light.ux), b = dot(d, light.uy);
            f.x0 = -a;
            f.x1 = light.lx - a;
            f.y0 = -b;
            f.y1 = light.ly - b;
            f.h = dot(d, light.n);
            f.nf = light.n;
            f.valid = f.h > lit<T>(0);
            return detail::rect_view<T>(light.s, light.ux, light.uy, p, f, light.lx, light.ly);
        } else {
            return detail::rect_view<T>(light, p);
        }
    }
    detail::rect_view<T> v_;
    T S_{}, inv_S_{}, b0_{}, b1_{}, ck_{}, sk_{};
    bool valid_ = false;
};

template <class T>
class as_floor_sampler : public sampler_shape<T> {
public:
    as_floor_sampler(const rect<T>& light, const vec3<T>& p) : v_(light, p) {
        // along as.hpp's default lines (the light's lines nearest to the foot: the same distribution)
        const T h2 = v_.f.h * v_.f.h, zero = lit<T>(0);
        const T yn = vmax(vmax(v_.f.y0, -v_.f.y1), zero), xn = vmax(vmax(v_.f.x0, -v_.f.x1), zero);
        Dx_ = detail::root(yn * yn + h2);
        Dy_ = detail::root(xn * xn + h2);
        // tan(Theta) = D lx / (D^2 + x0 x1)
        detail::atan2_pair(Dx_ * v_.lx, Dx_ * Dx_ + v_.f.x0 * v_.f.x1, Dy_ * v_.ly, Dy_ * Dy_ + v_.f.y0 * v_.f.y1,
                              theta_, gamma_);
        inv_tg_ = lit<T>(1) / (theta_ * gamma_ * v_.f.h);
    }
    mask_t<T> valid() const { return v_.f.valid; }

    light_sample<T> sample(const vec2<T>& u) const {
        const detail::sin_cos<T> scx = detail::sincos_quadrant(u.x * theta_), scy = detail::sincos_quadrant(u.y * gamma_);
        const T sx = scx.s, cx = scx.c, sy = scy.s, cy = scy.c;
        const T x0 = v_.f.x0, y0 = v_.f.y0;
        const T qx = Dx_ * cx - x0 * sx, qy = Dy_ * cy - y0 * sy;
        const T inv = lit<T>(1) / (qx * qy);
        const T x = clamp(Dx_ * (x0 * cx + Dx_ * sx) * qy * inv, x0, v_.f.x1);
        const T y = clamp(Dy_ * (y0 * cy + Dy_ * sy) * qx * inv, y0, v_.f.y1);
        light_sample<T> r;
        const T a = x - x0, b = y - y0;
        v_.geometry(a, b, x, y, r.point, r.wi, r.distance);
        r.pdf = density(x, y, r.distance);
        r.uv = {a / v_.lx, b / v_.ly};
        r.valid = v_.f.valid;
        return detail::sanitize(r);
    }
    T pdf(const vec3<T>& wi) const {
        const detail::plane_hit<T> hit = v_.hit(wi);
        const T x = hit.a + v_.f.x0, y = hit.b + v_.f.y0;
        return select<T>(hit.inside, density(x, y, hit.t), lit<T>(0));
    }

private:
    /// f_x f_y t^3 / h, f_x = D_x / ((D_x^2 + x^2) Theta) (memo eq. 1)
    T density(const T& x, const T& y, const T& t) const {
        return Dx_ * Dy_ * t * t * t * inv_tg_ / ((Dx_ * Dx_ + x * x) * (Dy_ * Dy_ + y * y));
    }
    detail::rect_view<T> v_;
    T Dx_{}, Dy_{}, theta_{}, gamma_{}, inv_tg_{};
};

}  // namespace rectsample::bench
