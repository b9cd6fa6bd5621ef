// rectsample/rect.hpp - the rectangular light: corner + two perpendicular edges.
//
// A rect<T> is the *definition* of the light: the set
//   { s + a*ux + b*uy : 0 <= a <= lx, 0 <= b <= ly }
// with the orthonormal frame (ux, uy, n) make_rect computes in the wide type (double for
// float) from the corner and edges the user passed, stored as T plus the residuals T could not
// hold (ux + ux_lo, ...): heights and foot coordinates are those of the light the user passed,
// not of its rounded frame (docs/api.md, "The light"). One-sided lights emit on the +n side.
// Builders validate their input and say why they refuse it; samplers built on an
// invalid (zero) rect return invalid samples with pdf 0.
#pragma once

#include "vec.hpp"

#include <cstdint>
#include <type_traits>

namespace rectsample {

enum class sidedness : std::uint8_t { one_sided, two_sided };

enum class rect_status : std::uint8_t { ok, not_finite, degenerate, not_rectangular, not_planar };

inline const char* to_string(rect_status s) {
    switch (s) {
        case rect_status::ok: return "ok";
        case rect_status::not_finite: return "rectangle has a NaN or infinite coordinate";
        case rect_status::degenerate: return "rectangle has (numerically) zero area";
        case rect_status::not_rectangular: return "edges are not perpendicular within the tolerance";
        case rect_status::not_planar: return "corners are not coplanar within the tolerance";
    }
    return "unknown";
}

template <class T>
struct rect {
    using scalar = T;
    vec3<T> s;       ///< corner
    vec3<T> ux, uy;  ///< unit edge directions (exactly orthogonal frame with n)
    vec3<T> n;       ///< unit normal, cross(ux, uy); emits along +n when one-sided
    T lx{}, ly{};    ///< edge lengths
    /// What T could not hold of the frame computed in the wide type (ux + ux_lo is the unit edge
    /// to ~2^-48 for float input; zero where T is the wide type, double): every setup adds them
    /// in the wide type.
    vec3<T> ux_lo{}, uy_lo{}, n_lo{};
    T lx_lo{}, ly_lo{};
    bool two_sided = false;

    T area() const { return lx * ly; }
    vec3<T> edge_x() const { return ux * lx; }
    vec3<T> edge_y() const { return uy * ly; }
    vec3<T> center() const { return s + ux * (lx * lit<T>(0.5)) + uy * (ly * lit<T>(0.5)); }
    /// Point at rectangle parameters (a/lx, b/ly) = uv in [0,1]^2.
    vec3<T> point(const vec2<T>& uv) const { return s + ux * (uv.x * lx) + uy * (uv.y * ly); }
    /// Corner i in counter-clockwise order about n: s, s+ex, s+ex+ey, s+ey.
    vec3<T> corner(int i) const {
        switch (i & 3) {
            case 0: return s;
            case 1: return s + edge_x();
            case 2: return s + edge_x() + edge_y();
            default: return s + edge_y();
        }
    }
};

/// Result of a validating builder: `ok()` or a `message()` saying why not.
template <class T>
struct rect_result {
    rect<T> value{};
    rect_status status = rect_status::degenerate;
    bool ok() const { return status == rect_status::ok; }
    explicit operator bool() const { return ok(); }
    const char* message() const { return to_string(status); }
};

namespace detail {
template <class T> bool finite3(const vec3<T>& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
/// A builder's refusal: no light, and why.
template <class T> rect_result<T> refused(rect_status why) {
    rect_result<T> r;
    r.status = why;
    return r;
}
/// v as hi + lo in T: hi holds v's leading digits, lo the rest rounded to T (zero where T is W).
/// For float from double, hi is Veltkamp's split (53 - 29 = 24 leading bits, exactly a float),
/// computed in double: no float -> double round trip, which GCC 12.2's SLP vectoriser (-O2)
/// wrongly folds back to v (a residual of 0).
template <class T, class W> void split(const W& v, T& hi, T& lo) {
    if constexpr (std::is_same<T, float>::value && std::is_same<W, double>::value) {
        const double c = v * 536870913.0;  // 2^29 + 1
        const double h = c - (c - v);
        hi = static_cast<float>(h);  // exact
        lo = static_cast<float>(v - h);
    } else {
        hi = static_cast<T>(v);
        lo = static_cast<T>(v - static_cast<W>(hi));
    }
}
template <class T, class W> void split(const vec3<W>& v, vec3<T>& hi, vec3<T>& lo) {
    split(v.x, hi.x, lo.x);
    split(v.y, hi.y, lo.y);
    split(v.z, hi.z, lo.z);
}
/// |v| without squaring v itself (its squares underflow or overflow for vectors far from unit
/// length): v divided by its largest component first. 0 for a zero vector; not finite when v is not.
template <class W> W stable_length(const vec3<W>& v) {
    using std::abs;
    const W m = std::max(abs(v.x), std::max(abs(v.y), abs(v.z)));
    return m > W(0) && std::isfinite(m) ? m * length(v / m) : m;
}
/// stable_length(v) and v / |v|. False for a zero or non-finite vector.
template <class W> bool length_and_unit(const vec3<W>& v, W& len, vec3<W>& unit) {
    len = stable_length(v);
    if (!(len > W(0)) || !std::isfinite(len)) return false;
    unit = v / len;
    return true;
}
}  // namespace detail

/// From a corner and two edge vectors. `tolerance` bounds |cos| of the angle between the edges.
/// The frame is computed in the wide type (double for float) so that n is as exact as T allows.
template <class T>
rect_result<T> make_rect(const vec3<T>& corner, const vec3<T>& edge_x, const vec3<T>& edge_y,
                         sidedness sides = sidedness::one_sided, T tolerance = T(1e-4)) {
    using W = wide_t<T>;
    if (!detail::finite3(corner) || !detail::finite3(edge_x) || !detail::finite3(edge_y) || !std::isfinite(tolerance))
        return detail::refused<T>(rect_status::not_finite);
    rect_result<T> r;
    const vec3<W> ex = vec_cast<W>(edge_x), ey = vec_cast<W>(edge_y);
    W lx = 0, ly = 0;
    vec3<W> ux{}, uy0{};
    const bool nonzero = detail::length_and_unit(ex, lx, ux) && detail::length_and_unit(ey, ly, uy0);
    const W tiny = std::numeric_limits<T>::min() / std::numeric_limits<T>::epsilon();
    if (!nonzero || !(lx > tiny) || !(ly > tiny) || !std::isfinite(lx * ly) || !(static_cast<T>(lx * ly) > T(0)))
        return detail::refused<T>(rect_status::degenerate);
    if (!(std::abs(dot(ux, uy0)) <= W(tolerance)))
        return detail::refused<T>(rect_status::not_rectangular);
    const vec3<W> n = normalize(cross(ux, uy0));
    const vec3<W> uy = cross(n, ux);  // exactly orthogonal frame
    r.value.s = corner;
    detail::split(ux, r.value.ux, r.value.ux_lo);
    detail::split(uy, r.value.uy, r.value.uy_lo);
    detail::split(n, r.value.n, r.value.n_lo);
    detail::split(lx, r.value.lx, r.value.lx_lo);
    detail::split(dot(ey, uy), r.value.ly, r.value.ly_lo);
    r.value.two_sided = sides == sidedness::two_sided;
    r.status = rect_status::ok;
    return r;
}

/// From a centre, two in-plane axis directions (need not be unit) and half-sizes along them.
template <class T>
rect_result<T> make_rect_centered(const vec3<T>& center, const vec3<T>& axis_x, const vec3<T>& axis_y, T half_x,
                                  T half_y, sidedness sides = sidedness::one_sided, T tolerance = T(1e-4)) {
    using W = wide_t<T>;
    const vec3<W> ax = vec_cast<W>(axis_x), ay = vec_cast<W>(axis_y);
    const W la = length(ax), lb = length(ay);
    if (!(la > W(0)) || !(lb > W(0)) || !std::isfinite(la) || !std::isfinite(lb)) {
        return detail::refused<T>(detail::finite3(axis_x) && detail::finite3(axis_y) ? rect_status::degenerate
                                                                                   : rect_status::not_finite);
    }
    const vec3<W> ex = ax * (W(2) * W(half_x) / la), ey = ay * (W(2) * W(half_y) / lb);
    const vec3<W> s = vec_cast<W>(center) - ex * W(0.5) - ey * W(0.5);
    return make_rect(vec_cast<T>(s), vec_cast<T>(ex), vec_cast<T>(ey), sides, tolerance);
}

/// From four corners in order around the rectangle (either winding; the normal follows
/// the right-hand rule on p0 -> p1 -> p2). Refuses corners that are not planar and
/// rectangular within `tolerance` (relative to the edge lengths).
template <class T>
rect_result<T> make_rect_from_corners(const vec3<T>& p0, const vec3<T>& p1, const vec3<T>& p2, const vec3<T>& p3,
                                      sidedness sides = sidedness::one_sided, T tolerance = T(1e-4)) {
    using W = wide_t<T>;
    if (!detail::finite3(p0) || !detail::finite3(p1) || !detail::finite3(p2) || !detail::finite3(p3))
        return detail::refused<T>(rect_status::not_finite);
    const vec3<W> q0 = vec_cast<W>(p0), q1 = vec_cast<W>(p1), q2 = vec_cast<W>(p2), q3 = vec_cast<W>(p3);
    const vec3<W> ex = q1 - q0, ey = q3 - q0;
    W lx = 0, ly = 0;
    vec3<W> ex1{}, ey1{};
    if (!detail::length_and_unit(ex, lx, ex1) || !detail::length_and_unit(ey, ly, ey1))
        return detail::refused<T>(rect_status::degenerate);
    const W size = lx > ly ? lx : ly;
    // the fourth corner must close the parallelogram, in the plane
    const vec3<W> miss = q2 - (q0 + ex + ey);
    const vec3<W> n = normalize(cross(ex1, ey1));
    if (!(std::abs(dot(miss, n)) <= W(tolerance) * size))
        return detail::refused<T>(rect_status::not_planar);
    if (!(detail::stable_length(miss) <= W(tolerance) * size))
        return detail::refused<T>(rect_status::not_rectangular);
    return make_rect(p0, vec_cast<T>(ex), vec_cast<T>(ey), sides, tolerance);
}

namespace detail {
/// A frame value hi + lo of T in U: merged where U is wider, split where it is narrower, copied
/// (a packet of T's lanes) where it has T's precision.
template <class U, class T> void cast_frame(const T& hi, const T& lo, U& ohi, U& olo) {
    using SU = scalar_t<U>;
    using ST = scalar_t<T>;
    constexpr int du = std::numeric_limits<SU>::digits, dt = std::numeric_limits<ST>::digits;
    if constexpr (du > dt) {
        ohi = U(hi) + U(lo);
        olo = U(SU(0));
    } else if constexpr (du == dt) {
        ohi = U(hi);
        olo = U(lo);
    } else {
        const SU h = static_cast<SU>(hi);
        ohi = U(h);
        olo = U(static_cast<SU>((hi - static_cast<T>(h)) + lo));
    }
}
template <class U, class T> void cast_frame(const vec3<T>& hi, const vec3<T>& lo, vec3<U>& ohi, vec3<U>& olo) {
    cast_frame(hi.x, lo.x, ohi.x, olo.x);
    cast_frame(hi.y, lo.y, ohi.y, olo.y);
    cast_frame(hi.z, lo.z, ohi.z, olo.z);
}
}  // namespace detail

/// The same light in another scalar type (e.g. long double for references, or a packet
/// type whose lanes all see this light). Nothing is recomputed: the frame and its residuals
/// are merged into a wider type, split for a narrower one, copied for a packet of T.
template <class U, class T>
rect<U> rect_cast(const rect<T>& r) {
    rect<U> o;
    o.s = vec_cast<U>(r.s);
    detail::cast_frame(r.ux, r.ux_lo, o.ux, o.ux_lo);
    detail::cast_frame(r.uy, r.uy_lo, o.uy, o.uy_lo);
    detail::cast_frame(r.n, r.n_lo, o.n, o.n_lo);
    detail::cast_frame(r.lx, r.lx_lo, o.lx, o.lx_lo);
    detail::cast_frame(r.ly, r.ly_lo, o.ly, o.ly_lo);
    o.two_sided = r.two_sided;
    return o;
}

}  // namespace rectsample
