// rectsample/aa.hpp - Angular Approximation (Pekelis & Hery, Pixar memo 14-01, sec. 3.1).
//
// n x n equal-area cells B_k, one uniform (area) jitter p_k in each, and the estimator
//     sum_k f(p_k) * omega(C_k),   omega(C_k) ~ solid angle of B_k seen from p,
// with omega of a disk from the on-axis formula (memo eq. 2):
//     omega = 2 pi (1 - 1 / sqrt(1 + r^2)),  r = R / |p - c_k|,
// evaluated as 2 pi K / (e (e + d)), K = R^2, d = |p - c_k|, e = sqrt(d^2 + K) (identical
// algebra, no cancellation for small r).
//   aa      : R^2 = |B_k| / pi (equal-area disk) and the obliquity cos theta'_k = h / d, so that
//             omega -> |B_k| cos theta'_k / d^2 = the true solid angle of B_k as n grows.
//   aa-memo : the memo's literal C_k: inscribed disk R = delta / 2, p on its normal line,
//             no obliquity; tends to (pi / 4) |B_k| / d^2 instead (biased for every n).
// Memo sec. 3.4 fallback: where the light's own disk ratio r = sqrt(A / pi) / |p - c| < eps,
// the weight is the first-order (r -> 0) form at the sample, |B_k| cos theta' / d^2, i.e.
// the pdf d^2 / (cos theta' w h) the memo states: exact area sampling (unbiased).
// AA is biased at finite n by design: `weight` is that approximation; `ls.pdf` is the exact
// density of the jittered samples (uniform area, in solid angle), for MIS. See docs/methods/aa.md.
#pragma once

#include "area.hpp"

#include <type_traits>

namespace rectsample {

struct aa_params {
    /// true: the memo's literal disk (radius delta / 2, on-axis, no obliquity) = "aa-memo".
    bool memo;
    /// Memo sec. 3.4: light disk ratio below which the weight is the area-sampling weight.
    double taylor;

    template <class S>
    static constexpr aa_params defaults() {
        return {false, std::is_same<S, float>::value ? 1.0 / 1024.0 : 1e-6};
    }
    /// The memo's literal form ("aa-memo").
    template <class S>
    static constexpr aa_params literal() {
        aa_params p = defaults<S>();
        p.memo = true;
        return p;
    }
};

template <class T>
struct aa_sample {
    light_sample<T> ls;  ///< the jittered sample; ls.pdf = exact density (uniform area, per sr)
    T weight;            ///< approximate solid angle of its cell [sr]: estimator sum_k f(ls_k.wi) * weight_k
};

template <class T>
class aa_sampler : public sampler_shape<T> {
public:
    aa_sampler(const rect<T>& light, const vec3<T>& p, int n, const aa_params& prm = aa_params::defaults<scalar_t<T>>())
        : aa_sampler(light, p, n, n, prm) {}

    /// nx x ny equal-area cells (rectangular cells when nx != ny: any sample count factors).
    aa_sampler(const rect<T>& light, const vec3<T>& p, int nx, int ny, const aa_params& prm)
        : area_(light, p), nx_(nx > 0 ? nx : 1), ny_(ny > 0 ? ny : 1), ok_(nx > 0 && ny > 0) {
        const detail::rect_view<T>& v = area_.view();
        dx_ = light.lx / lit<T>(static_cast<long double>(nx_));
        dy_ = light.ly / lit<T>(static_cast<long double>(ny_));
        cell_area_ = dx_ * dy_;
        const T rmin = vmin(dx_, dy_) * lit<T>(0.5);
        k_ = prm.memo ? rmin * rmin : cell_area_ * lit<T>(0.31830988618379067154L);  // R^2
        oblique_ = !prm.memo;
        // memo sec. 3.4: r^2 = (A / pi) / |p - c|^2 < eps^2
        const T xc = v.f.x0 + light.lx * lit<T>(0.5), yc = v.f.y0 + light.ly * lit<T>(0.5);
        const T eps = lit<T>(prm.taylor);
        taylor_ =
            light.lx * light.ly < lit<T>(3.14159265358979323846L) * eps * eps * (xc * xc + yc * yc + v.f.h * v.f.h);
    }

    mask_t<T> valid() const { return area_.valid() && mask_t<T>(ok_); }
    int nx() const { return nx_; }
    int ny() const { return ny_; }

    /// Cell (i, j) jittered by xi (memo sec. 3.1 steps 1-2) and its weight omega(C_k) (step 3, eq. 2).
    aa_sample<T> sample(int i, int j, const vec2<T>& xi) const {
        const detail::rect_view<T>& v = area_.view();
        const T fi = lit<T>(static_cast<long double>(i)), fj = lit<T>(static_cast<long double>(j));
        const T a = clamp((fi + xi.x) * dx_, lit<T>(0), v.lx);
        const T b = clamp((fj + xi.y) * dy_, lit<T>(0), v.ly);
        aa_sample<T> r;
        r.ls = valid_only(area_.at(a, b, {a / v.lx, b / v.ly}), i >= 0 && i < nx_ && j >= 0 && j < ny_);
        // cell centre relative to the foot of p
        const T xc = v.f.x0 + (fi + lit<T>(0.5)) * dx_, yc = v.f.y0 + (fj + lit<T>(0.5)) * dy_;
        const T dc2 = xc * xc + yc * yc + v.f.h * v.f.h;
        const T dc = sqrt(dc2), e = sqrt(dc2 + k_);
        const T omega = lit<T>(6.28318530717958647693L) * k_ / (e * (e + dc));  // eq. 2, cancellation-free
        const T disk = oblique_ ? omega * v.f.h / dc : omega;
        const T d = r.ls.distance;
        const T id = lit<T>(1) / d;  // sec. 3.4: |B_k| cos theta' / d^2, as dimensionless factors
        const T area_w = (cell_area_ * id * id) * (v.f.h * id);
        r.weight = select<T>(r.ls.valid, select<T>(taylor_, area_w, disk), lit<T>(0));
        r.weight = select<T>(isfinite(r.weight), r.weight, lit<T>(0));
        return r;
    }

    /// Exact-pdf form for the generic harness: the density of AA's jittered samples is uniform in
    /// area whatever n is, so sample(u), pdf(wi) and invert are area sampling's (area.hpp).
    light_sample<T> sample(const vec2<T>& u) const { return valid_only(area_.sample(u)); }
    /// The exact density of AA's samples at wi (uniform area, per sr), for MIS.
    T pdf(const vec3<T>& wi) const { return select<T>(valid(), area_.pdf(wi), lit<T>(0)); }
    /// Inverse of the u-form.
    light_inverse<T> invert(const vec3<T>& wi) const { return valid_only(area_.invert(wi)); }
    /// The u of the point with rectangle parameters uv (seen along wi): uv itself (the u-form).
    light_inverse<T> invert(const vec3<T>& wi, const vec2<T>& uv) const { return valid_only(area_.invert(wi, uv)); }

    /// True where the sec. 3.4 fallback is active (weights = exact area-sampling weights).
    mask_t<T> taylor_regime() const { return taylor_; }

private:
    /// An area sample, invalid where the grid is (or the cell is outside it).
    light_sample<T> valid_only(light_sample<T> r, bool in_grid = true) const {
        r.valid = r.valid && mask_t<T>(ok_ && in_grid);
        return detail::sanitize(r);
    }
    light_inverse<T> valid_only(light_inverse<T> r) const {
        r.valid = r.valid && mask_t<T>(ok_);
        r.u = select(r.valid, r.u, vec2<T>{lit<T>(0), lit<T>(0)});
        return r;
    }

    area_sampler<T> area_;  ///< AA's samples are area sampling's, in cells
    int nx_, ny_;
    bool ok_;
    bool oblique_ = true;
    T dx_, dy_, cell_area_, k_;
    mask_t<T> taylor_;
};

}  // namespace rectsample
