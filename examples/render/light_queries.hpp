// rectsample-render: the lights as seen from one shading point: whether a light can contribute
// there at all (culling), how a punctual light arrives, and mesh emitters sampled by area
// together with the density of that sampling.
#pragma once

#include "scene.hpp"
#include "surface.hpp"

#include <cmath>
#include <cstddef>
#include <limits>

namespace rsr {

/// Can light L contribute at h at all? (front side of a one-sided light, some corner above the tangent plane)
inline bool may_contribute(const rect_light& L, const hit_info& h) {
    const auto& r = L.shape;
    if (!r.two_sided && !(rectsample::dot(h.p - r.s, r.n) > 0.f)) return false;  // facing away / behind
    for (int i = 0; i < 4; ++i)
        if (rectsample::dot(r.corner(i) - h.p, h.ng) > 0.f) return true;
    return false;  // entirely behind the receiver
}

/// Can mesh emitter E contribute at h? (some corner of its bounds above the tangent plane)
inline bool may_contribute(const mesh_emitter& E, const hit_info& h) {
    for (int i = 0; i < 8; ++i) {
        const v3 c{(i & 1) ? E.bounds_max.x : E.bounds_min.x, (i & 2) ? E.bounds_max.y : E.bounds_min.y,
                   (i & 4) ? E.bounds_max.z : E.bounds_min.z};
        if (rectsample::dot(c - h.p, h.ng) > 0.f) return true;
    }
    return false;
}

/// How punctual light P reaches p: unit direction, the point a shadow ray from org runs to (the
/// light, or `far` beyond org for a directional light) and the factor of its intensity
/// (1 / d^2 and the spot's cone; 1 for directional), 0 where it sends nothing.
struct punctual_arrival {
    v3 wi, point;
    float w0 = 0.f;
};
inline punctual_arrival arrive(const punctual_light& P, const v3& p, const v3& org, float far) {
    punctual_arrival a;
    if (P.type == punctual_light::kind::directional) {
        a.wi = -P.direction;
        a.point = org + a.wi * far;
        a.w0 = 1.f;
        return a;
    }
    const v3 d = P.position - p;
    const double d2 = double(rectsample::dot(d, d));
    if (!(d2 > 0) || !std::isfinite(d2)) return a;
    a.wi = d * float(1 / std::sqrt(d2));
    a.point = P.position;
    double att = 1;
    if (P.type == punctual_light::kind::spot) {
        const double x = double(rectsample::dot(P.direction, -a.wi)) * P.angle_scale + P.angle_offset;
        att = std::min(std::max(x, 0.0), 1.0);
        att *= att;
    }
    const double w0 = att / d2;
    a.w0 = w0 < double(std::numeric_limits<float>::max()) ? float(w0) : 0.f;
    return a;
}

/// Uniform density over area A in solid angle, d^2 / (|cos theta'| A), 0 where it is not a
/// positive float.
inline float area_density(double d2, double cos_light, double area) {
    const double pdf = d2 / (std::abs(cos_light) * area);
    return pdf > 0 && pdf < double(std::numeric_limits<float>::max()) ? float(pdf) : 0.f;
}

/// A point of mesh emitter E drawn uniformly by area with u in [0,1)^2 (a triangle by its share
/// of the area, then the square-root warp), seen from p: direction, radiance and the density
/// in solid angle d^2 / (|cos theta'| A); pdf 0 behind a one-sided triangle or where it is
/// not finite (the sample is then not used).
struct mesh_point {
    v3 point, wi, radiance;
    float pdf = 0.f;
};
inline mesh_point mesh_sample(const scene& s, const mesh_emitter& E, v2 u, const v3& p) {
    mesh_point m;
    const std::size_t k = E.pick(u.x);
    const triangle& t = s.triangles[E.tris[k]];
    const float su = std::sqrt(u.x), b1 = su * (1.f - u.y), b2 = su * u.y;  // weights of corners 1, 2
    const v3 a = s.positions[t.v[0]], b = s.positions[t.v[1]], c = s.positions[t.v[2]];
    m.point = a * (1.f - b1 - b2) + b * b1 + c * b2;
    const v3 d = m.point - p;
    const double d2 = double(rectsample::dot(d, d));
    if (!(d2 > 0) || !std::isfinite(d2)) return m;
    m.wi = d * float(1 / std::sqrt(d2));
    const double cl = -double(rectsample::dot(E.normals[k], m.wi));  // > 0: p sees the front face
    if (!(cl > 0) && !(E.two_sided && cl < 0)) return m;
    m.pdf = area_density(d2, cl, E.area);
    if (m.pdf > 0.f) m.radiance = s.emission_at(t, b1, b2);
    return m;
}

/// The density mesh_sample draws the hit e with, seen from p (for the MIS weight of a BSDF sample).
inline float mesh_pdf(const mesh_emitter& E, const hit_info& e, const v3& p) {
    const v3 d = e.p - p;
    const double d2 = double(rectsample::dot(d, d));
    return area_density(d2, double(rectsample::dot(e.ng, d)) / std::sqrt(d2), E.area);
}

}  // namespace rsr
