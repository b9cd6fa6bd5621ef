// rectsample-render: the pseudo-method "exact-unoccluded", the tests' reference: every hit's
// unoccluded direct lighting without rays towards the lights, in closed form from analytic.hpp
// (Lambertian) or by quadrature over each light (--brdf gltf). Private to render.cpp, like
// integrator.hpp.
#pragma once

#include "integrator.hpp"

#include <rectsample/analytic.hpp>

#include <cmath>

namespace rsr {
namespace {

struct reference_integrator : integrator_base {
    using integrator_base::integrator_base;
    struct scratch {};
    scratch new_scratch() const { return {}; }

    v3 direct(const hit_info& h, pixel_rng&, scratch&, thread_stats&) const {
        if (opt.brdf == brdf_model::gltf) return quadrature(h);
        v3 acc{0.f, 0.f, 0.f};
        for (const rect_light& L : s.lights) {
            const auto r = rectsample::rect_cast<double>(L.shape);
            const rectsample::vec3<double> p{h.p.x, h.p.y, h.p.z}, n{h.ns.x, h.ns.y, h.ns.z};
            const double psa = rectsample::projected_solid_angle(r, p, n);
            acc = acc + mul(h.albedo, L.radiance) * static_cast<float>(psa / 3.14159265358979323846);
        }
        return acc + punctual(h, shading_brdf(opt.brdf, h.albedo, h.metallic, h.roughness, h.ns, h.wo));
    }

    /// Punctual lights, unshadowed: f I cos / d^2 (E cos for directional), zero below either hemisphere.
    v3 punctual(const hit_info& h, const shading_brdf& bsdf) const {
        v3 acc{0.f, 0.f, 0.f};
        for (const punctual_light& P : s.punctual_lights) {
            const punctual_arrival a = arrive(P, h.p, h.p, far);
            const float cs = rectsample::dot(h.ns, a.wi), cg = rectsample::dot(h.ng, a.wi);
            if (!(a.w0 > 0.f) || !(cs > 0.f) || !(cg > 0.f)) continue;
            const v3 f = opt.brdf == brdf_model::lambert ? h.albedo * (1.f / pi) : bsdf.eval(a.wi);
            acc = acc + mul(f, P.intensity) * (a.w0 * cs);
        }
        return acc;
    }

    /// --brdf gltf: no closed form; the unshadowed integral of f cos over each light by composite
    /// Gauss-Legendre quadrature on the rectangle (8 x 8 panels of 4 x 4 nodes; on the tests' glossy and
    /// metal planes within 1.2e-7 of 16 x 16 panels, and those within 8e-8 of 32 x 32), in double,
    /// with the integrand of direct(): f(wo, wi) L cos theta cos theta' / d^2, zero below the
    /// shading or geometric hemisphere and behind a one-sided light.
    v3 quadrature(const hit_info& h) const {
        static constexpr double x4[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
        static constexpr double w4[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
        constexpr int panels = 8;
        const shading_brdf bsdf(opt.brdf, h.albedo, h.metallic, h.roughness, h.ns, h.wo);
        double acc[3] = {0, 0, 0};
        for (const rect_light& L : s.lights) {
            const auto& r = L.shape;
            if (!r.two_sided && !(rectsample::dot(h.p - r.s, r.n) > 0.f)) continue;
            const double da = double(r.lx) / panels, db = double(r.ly) / panels;
            for (int pa = 0; pa < panels; ++pa)
                for (int ia = 0; ia < 4; ++ia)
                    for (int pb = 0; pb < panels; ++pb)
                        for (int ib = 0; ib < 4; ++ib) {
                            const double a = (pa + 0.5 * (1 + x4[ia])) * da, b = (pb + 0.5 * (1 + x4[ib])) * db;
                            const v3 x = r.s + r.ux * float(a) + r.uy * float(b);
                            const v3 d = x - h.p;
                            const double d2 = double(rectsample::dot(d, d));
                            if (!(d2 > 0)) continue;
                            const v3 wi = d * float(1 / std::sqrt(d2));
                            const float cs = rectsample::dot(h.ns, wi), cg = rectsample::dot(h.ng, wi);
                            const float cl = std::abs(rectsample::dot(r.n, wi));
                            if (!(cs > 0.f) || !(cg > 0.f)) continue;
                            const v3 f = mul(bsdf.eval(wi), L.radiance);
                            const double g = w4[ia] * w4[ib] * 0.25 * da * db * double(cs) * double(cl) / d2;
                            acc[0] += g * double(f.x);
                            acc[1] += g * double(f.y);
                            acc[2] += g * double(f.z);
                        }
        }
        return v3{float(acc[0]), float(acc[1]), float(acc[2])} + punctual(h, bsdf);
    }
};

}  // namespace
}  // namespace rsr
