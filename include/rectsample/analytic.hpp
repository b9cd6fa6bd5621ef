// rectsample/analytic.hpp - exact ground truth: solid angle and irradiance of a rectangle.
//
// solid_angle: Van Oosterom & Strackee 1983 (IEEE TBME 30(2)), eq. 8, on two triangles, or on
// the four quadrants about the foot of p when it lies over the light.
// projected_solid_angle: Lambert's polygon formula (Arvo 1995 thesis, eq. 3.11), with the
// light clipped against the receiver's horizon; the receiver normal is expressed in the
// light's frame made exactly orthonormal (orthonormal_light). Where the formula's edge terms
// cancel (a far light seen at a grazing angle: terms ~ 1/d, sum ~ h^2/d^4), Gauss-Legendre
// quadrature of the smooth integrand over the clipped polygon instead. Templated on the scalar:
// use long double for references. solid_angle also takes packets; the irradiance (a clipping
// loop) is scalar.
#pragma once

#include "view.hpp"

#include <array>
#include <cmath>

namespace rectsample {

namespace detail {
/// Van Oosterom-Strackee: solid angle of the triangle (a, b, c) seen from the origin,
/// given the triple product a.(b x c) computed accurately by the caller.
template <class T>
T vos_triangle(const vec3<T>& a, const vec3<T>& b, const vec3<T>& c, const T& triple) {
    const T la = length(a), lb = length(b), lc = length(c);
    const T den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    return lit<T>(2) * atan2(abs(triple), den);
}
/// The light with its frame made exactly orthonormal in T, around the stored normal: the plane
/// is the one through s with normal n (what every setup measures heights against), the edges
/// are the stored ones projected into it (Gram-Schmidt in the order n, ux, uy, which keeps the
/// frame's orientation).
template <class T>
rect<T> orthonormal_light(const rect<T>& light) {
    rect<T> L = light;
    L.n = normalize(L.n);
    L.ux = normalize(L.ux - L.n * dot(L.ux, L.n));
    L.uy = normalize(L.uy - L.n * dot(L.uy, L.n) - L.ux * dot(L.uy, L.ux));
    return L;
}

/// Gauss-Legendre nodes and weights on [0, 1], N points (Newton on the Legendre recurrence, in
/// long double, once).
template <int N>
struct gauss_legendre01 {
    std::array<long double, N> x{}, w{};
    gauss_legendre01() {
        const long double pi = 3.141592653589793238462643383279502884L;
        for (int i = 0; i < N; ++i) {
            long double z = std::cos(pi * (static_cast<long double>(i) + 0.75L) / (N + 0.5L)), dp = 1;
            for (int it = 0; it < 100; ++it) {
                long double p0 = 1, p1 = z;  // P_0, P_1 -> P_N, P_{N-1}
                for (int k = 2; k <= N; ++k) {
                    const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = N * (z * p1 - p0) / (z * z - 1);
                const long double dz = p1 / dp;
                z -= dz;
                if (std::abs(dz) < 1e-19L) break;
            }
            x[static_cast<std::size_t>(i)] = (1 - z) / 2;
            w[static_cast<std::size_t>(i)] = 1 / ((1 - z * z) * dp * dp);  // 2 / ((1 - z^2) P'^2), halved for [0, 1]
        }
    }
    static const gauss_legendre01& get() {
        static const gauss_legendre01 g;
        return g;
    }
};

/// Integral over the convex polygon q[0..nq) of the plane z = -h (points relative to p in the
/// light's frame) of (w . m) dw = h (q . m) / |q|^4 dA: fan triangles, each mapped from the unit
/// square (Duffy), 16 x 16 Gauss-Legendre nodes. For a polygon whose distance from p is at least
/// three times its diameter the integrand is analytic well beyond it and the rule is exact to
/// rounding (error below 1e-30 of the value).
template <class T, std::size_t K>
T far_polygon_integral(const std::array<vec3<T>, K>& q, int nq, const vec3<T>& m, const T& h) {
    const auto& g = gauss_legendre01<16>::get();
    T sum = T(0);
    for (int i = 1; i + 1 < nq; ++i) {
        const vec3<T>& a = q[0];
        const vec3<T> e1 = q[static_cast<std::size_t>(i)] - a, e2 = q[static_cast<std::size_t>(i + 1)] - q[static_cast<std::size_t>(i)];
        const T jac = std::abs(e1.x * e2.y - e1.y * e2.x);  // twice the triangle's area
        T tri = T(0);
        for (std::size_t is = 0; is < 16; ++is) {
            const T sv = T(g.x[is]);
            T row = T(0);
            for (std::size_t it = 0; it < 16; ++it) {
                const vec3<T> x = a + e1 * sv + e2 * (sv * T(g.x[it]));
                const T r2 = dot(x, x);
                row += T(g.w[it]) * std::max(T(0), dot(x, m)) / (r2 * r2);
            }
            tri += T(g.w[is]) * sv * row;
        }
        sum += tri * jac;
    }
    return sum * h;
}
}  // namespace detail

/// Solid angle [sr] subtended by the light at p; 0 where p cannot see its emitting side.
/// Branch-free: T may be a packet (one shading point per lane).
template <class T>
T solid_angle(const rect<T>& light, const vec3<T>& p) {
    const local_frame<T> f = make_local_frame(light, p);
    // corners relative to p in the light's frame (x, y, -h): both triple products are exactly h*lx*ly
    const vec3<T> c0{f.x0, f.y0, -f.h}, c1{f.x1, f.y0, -f.h}, c2{f.x1, f.y1, -f.h}, c3{f.x0, f.y1, -f.h};
    const T triple = f.h * light.lx * light.ly;
    const T split = detail::vos_triangle(c0, c1, c2, triple) + detail::vos_triangle(c0, c2, c3, triple);
    // With the foot of p inside, the diagonal split cancels (relative error ~ eps d^3 / (h A) near
    // the diagonal): sum the four quadrants about the foot instead, atan2(X Y, h sqrt(X^2+Y^2+h^2)),
    // each well-conditioned and positive.
    auto quadrant = [&](const T& x, const T& y) {
        const T ax = abs(x), ay = abs(y);
        return atan2(ax * ay, f.h * sqrt(ax * ax + ay * ay + f.h * f.h));
    };
    const T quads = quadrant(f.x0, f.y0) + quadrant(f.x1, f.y0) + quadrant(f.x1, f.y1) + quadrant(f.x0, f.y1);
    const mask_t<T> inside = f.x0 < lit<T>(0) && f.x1 > lit<T>(0) && f.y0 < lit<T>(0) && f.y1 > lit<T>(0);
    const T omega = select<T>(inside, quads, split);
    return select<T>(f.valid && isfinite(omega), omega, lit<T>(0));
}

/// Integral over the light's solid angle of max(0, dot(w, normal)) [sr]: the unoccluded
/// irradiance at p with receiver normal `normal` per unit radiance (E = L * this), and pi
/// times the point-to-area form factor. The light is clipped against the receiver's horizon.
template <class T>
T projected_solid_angle(const rect<T>& light, const vec3<T>& p, const vec3<T>& normal) {
    const local_frame<T> f = make_local_frame(light, p);
    const T ln = length(normal);
    if (!f.valid || !(ln > T(0)) || !std::isfinite(ln)) return T(0);
    const vec3<T> nw = normalize(normal);
    // Corners relative to p in the light's frame (ux, uy, nf) as every sampler sees them
    // (make_local_frame), and the receiver normal in that frame made exactly orthonormal: a frame
    // stored in a lower precision (a float light cast to long double) is orthonormal only to that
    // rounding, and dot products with it would mix ~1e-7 of the in-plane directions into the
    // out-of-plane component, which near the light's plane (h ~ 1e-6) is all of the irradiance.
    rect<T> o = light;
    o.n = f.nf;
    o = detail::orthonormal_light(o);
    const vec3<T> m{dot(nw, o.ux), dot(nw, o.uy), dot(nw, o.n)};
    std::array<vec3<T>, 4> v{{{f.x0, f.y0, -f.h}, {f.x1, f.y0, -f.h}, {f.x1, f.y1, -f.h}, {f.x0, f.y1, -f.h}}};
    // Sutherland-Hodgman against the horizon dot(w, m) >= 0
    std::array<vec3<T>, 8> q{};
    int nq = 0;
    for (int i = 0; i < 4; ++i) {
        const vec3<T>& a = v[static_cast<std::size_t>(i)];
        const vec3<T>& b = v[static_cast<std::size_t>((i + 1) & 3)];
        const T da = dot(a, m), db = dot(b, m);
        if (da >= T(0)) q[static_cast<std::size_t>(nq++)] = a;
        if ((da >= T(0)) != (db >= T(0))) {
            const T t = da / (da - db);
            q[static_cast<std::size_t>(nq++)] = a + (b - a) * t;
        }
    }
    if (nq < 3) return T(0);
    T sum = T(0), magnitude = T(0);
    for (int i = 0; i < nq; ++i) {
        const vec3<T>& a = q[static_cast<std::size_t>(i)];
        const vec3<T>& b = q[static_cast<std::size_t>((i + 1) % nq)];
        const vec3<T> g = cross(a, b - a);  // = a x b, from the edge to avoid cancellation
        const T lg = length(g);
        if (!(lg > T(0))) continue;
        const T theta = std::atan2(lg, dot(a, b));
        const T term = theta * dot(g, m) / lg;
        sum += term;
        magnitude += std::abs(term);
    }
    // corners run counter-clockwise about nf, so seen from p (below, along -nf) the sum is negative
    T r = std::abs(sum) * T(0.5);
    // The terms are ~ the edges' angles; for a far light seen at a grazing angle their sum is
    // far smaller (~ h^2 / d^4 against 1 / d for the light's own normal), and their rounding is
    // all of it (percents in double at distance 1000 and height 1e-3 from a unit light: the test
    // in tests/test_core.cpp). Where more than a digit cancels and the light is
    // far (distance >= 3 diameters), quadrature of the smooth integrand instead.
    if (!(magnitude <= T(16) * std::abs(sum))) {
        const T dx = f.x0 > T(0) ? f.x0 : (f.x1 < T(0) ? -f.x1 : T(0));
        const T dy = f.y0 > T(0) ? f.y0 : (f.y1 < T(0) ? -f.y1 : T(0));
        const T near2 = dx * dx + dy * dy + f.h * f.h, diam2 = light.lx * light.lx + light.ly * light.ly;
        if (near2 >= T(9) * diam2) r = detail::far_polygon_integral(q, nq, m, f.h);
    }
    return std::isfinite(r) ? r : T(0);
}

/// Integral over the light's solid angle of the cosine at the light, cos theta' [sr]
/// (the projected solid angle onto a plane parallel to the light).
template <class T>
T cosine_weighted_solid_angle(const rect<T>& light, const vec3<T>& p) {
    const local_frame<T> f = make_local_frame(light, p);
    if (!f.valid) return T(0);
    return projected_solid_angle(light, p, -f.nf);
}

}  // namespace rectsample
