// rectsample/sr_textbook.hpp - Urena et al.'s spherical-rectangle map as the paper writes it.
//
// Urena, Fajardo & King, "An area-preserving parametrization for spherical rectangles", CGF
// 32(4) 2013, Algorithm 1, evaluated literally: the memo's "Mdist 4", with neither of its fixes
// (secs. 3.3, 3.4). It is the yardstick that shows what sr.hpp's fixes and cancellation-free
// form buy; a renderer wants sr_sampler. Setup: the four edge normals and the angles between
// them (S = g0 + g1 - k). Sample: Algorithm 1. pdf: 1 / S inside, 0 outside. Invert: the angle
// at the moving edge, and the sine of the elevation.
#pragma once

#include "sr.hpp"

namespace rectsample {

template <class T>
class sr_textbook_sampler : public sampler_shape<T> {
public:
    /// Per-shading-point setup: Algorithm 1's normals n0..n3, angles g0..g3, k and S.
    sr_textbook_sampler(const rect<T>& light, const vec3<T>& p) : v_(light, p) {
        const T z0 = -v_.f.h, y0 = v_.f.y0, y1 = v_.f.y1, x0 = v_.f.x0, x1 = v_.f.x1;
        const T z2 = z0 * z0;
        const vec3<T> n0 = vec3<T>{lit<T>(0), z0, -y0} / sqrt(z2 + y0 * y0);
        const vec3<T> n1 = vec3<T>{-z0, lit<T>(0), x1} / sqrt(z2 + x1 * x1);
        const vec3<T> n2 = vec3<T>{lit<T>(0), -z0, y1} / sqrt(z2 + y1 * y1);
        const vec3<T> n3 = vec3<T>{z0, lit<T>(0), -x0} / sqrt(z2 + x0 * x0);
        const T g0 = angle(n0, n1), g1 = angle(n1, n2), g2 = angle(n2, n3), g3 = angle(n3, n0);
        b0_ = n0.z;
        b1_ = n2.z;
        n0_ = n0;
        n2_ = n2;
        k_ = lit<T>(2 * 3.14159265358979323846L) - g2 - g3;
        S_ = g0 + g1 - k_;
        valid_ = v_.f.valid && S_ > lit<T>(0);
    }

    mask_t<T> valid() const { return valid_; }
    /// The solid angle S of Algorithm 1 (0 where invalid).
    T solid_angle() const { return select<T>(valid_, S_, lit<T>(0)); }
    /// The textbook map has no fallback regimes.
    mask_t<T> taylor_regime() const { return mask_t<T>(false); }
    mask_t<T> identity_regime() const { return mask_t<T>(false); }

    /// Algorithm 1: u -> direction; pdf with respect to solid angle, 1 / S.
    light_sample<T> sample(const vec2<T>& u) const {
        const T z0 = -v_.f.h, y0 = v_.f.y0, y1 = v_.f.y1, x0 = v_.f.x0;
        const T au = u.x * S_ + k_;
        const T fu = (cos(au) * b0_ - b1_) / sin(au);
        T cu = lit<T>(1) / sqrt(fu * fu + b0_ * b0_);
        cu = select<T>(fu > lit<T>(0), cu, -cu);
        cu = clamp(cu, lit<T>(-1), lit<T>(1));
        T xu = -(cu * z0) / sqrt(lit<T>(1) - cu * cu);
        xu = clamp(xu, x0, v_.f.x1);
        const T d = sqrt(xu * xu + z0 * z0);
        const T h0 = y0 / sqrt(d * d + y0 * y0), h1 = y1 / sqrt(d * d + y1 * y1);
        const T hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
        const T eps = lit<T>(std::numeric_limits<scalar_t<T>>::epsilon());
        const T yv = select<T>(hv2 < lit<T>(1) - eps, hv * d / sqrt(lit<T>(1) - hv2), y1);
        light_sample<T> r;
        const T a = xu - x0, b = yv - y0;
        v_.geometry(a, b, xu, yv, r.point, r.wi, r.distance);
        r.pdf = lit<T>(1) / S_;
        r.uv = {a / v_.lx, b / v_.ly};
        r.valid = valid_;
        // the map breaks down at extreme scales (wi = 0, distance = inf): sanitize makes such a
        // sample invalid rather than a valid one with a broken direction
        return detail::sanitize(r);
    }

    /// Density of wi with respect to solid angle: 1 / S inside, 0 outside (sr.hpp's inside test).
    T pdf(const vec3<T>& wi) const {
        const T zero = lit<T>(0);
        return select<T>(detail::sr_inside_direction(v_, valid_, zero, zero, wi), lit<T>(1) / S_, zero);
    }

    /// The u with sample(u).wi == wi (valid false when wi misses the light).
    light_inverse<T> invert(const vec3<T>& wi) const {
        const T zero = lit<T>(0);
        const detail::foot_hit<T> fh = v_.wide_hit(wi);
        return invert_at(fh.hit.a, fh.hit.b, detail::sr_inside(v_, valid_, zero, zero, fh.hit));
    }
    /// The u of the point with rectangle parameters uv (seen along wi).
    light_inverse<T> invert(const vec3<T>&, const vec2<T>& uv) const {
        const auto q = v_.at_uv(uv);
        return invert_at(q.a, q.b, mask_and<mask_t<T>>(valid_, q.in));
    }

private:
    static T angle(const vec3<T>& a, const vec3<T>& b) {
        using std::acos;
        return acos(clamp(-dot(a, b), lit<T>(-1), lit<T>(1)));
    }

    /// Inverse at corner-relative (a, b): the angles at the moving edge give u1 (au = u1 S + k),
    /// the sine of the elevation u2.
    light_inverse<T> invert_at(const T& ha, const T& hb, const mask_t<T>& valid) const {
        const T zero = lit<T>(0), top = lit<T>(one_minus_epsilon<T>());
        const T a = clamp(ha, zero, v_.lx), b = clamp(hb, zero, v_.ly);
        const T z0 = -v_.f.h, xu = v_.f.x0 + a, yv = v_.f.y0 + b;
        const vec3<T> m = vec3<T>{-z0, lit<T>(0), xu} / sqrt(z0 * z0 + xu * xu);
        const T au = angle(n0_, m) + angle(m, n2_);
        const T u1 = (au - k_) / S_;
        const T d = sqrt(xu * xu + z0 * z0);
        const T y0 = v_.f.y0, y1 = v_.f.y1;
        const T h0 = y0 / sqrt(d * d + y0 * y0), h1 = y1 / sqrt(d * d + y1 * y1), hv = yv / sqrt(d * d + yv * yv);
        light_inverse<T> r;
        r.valid = valid;
        r.u = {clamp(u1, zero, top), clamp((hv - h0) / (h1 - h0), zero, top)};
        r.u = select(r.valid, r.u, vec2<T>{zero, zero});
        return r;
    }

    detail::rect_view<T> v_;
    mask_t<T> valid_{};
    T S_{}, k_{};         ///< Algorithm 1's solid angle S and k = 2 pi - g2 - g3
    T b0_{}, b1_{};       ///< n0.z and n2.z
    vec3<T> n0_{}, n2_{}; ///< the normals of the planes through p and the edges y = y0 and y = y1
};

}  // namespace rectsample
