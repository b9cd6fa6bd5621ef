// rectsample-render: the direct-lighting integrator, a template over the sampling method
// (methods.hpp). At a shading point: each rectangle light that can contribute gets N samples
// from the method, each mesh emitter N samples by area, each punctual light one shadow ray;
// shadow rays (in packets of 16) only for samples with a non-zero contribution; with --mis, one
// BSDF sample more, weighted by the balance heuristic.
//
// Private to render.cpp (its only includer), hence the unnamed namespace: with internal linkage
// the compiler inlines these functions into the image loop as it would in one file, and the
// floating-point code it emits (FMA contraction) and so the images do not depend on the split.
#pragma once

#include "brdf.hpp"
#include "embree_scene.hpp"
#include "light_queries.hpp"
#include "methods.hpp"
#include "render.hpp"
#include "rng.hpp"
#include "scene.hpp"
#include "surface.hpp"
#include "tick_clock.hpp"

#include <rectsample/stratify.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace rsr {
namespace {

constexpr float pi = 3.14159265358979323846f;

/// The aspect ratio rendered with: the camera's, else the image's (glTF: aspectRatio when given).
inline float render_aspect(const camera& cam, const render_options& o) {
    return cam.aspect > 0.f ? cam.aspect : float(o.width) / float(o.height);
}

/// Counts and tick totals of one thread (render_stats sums them).
struct thread_stats {
    std::uint64_t camera_rays = 0, shadow_rays = 0, bsdf_rays = 0, shading_points = 0, light_samples = 0,
                  lights_culled = 0;
    std::uint64_t sampling_ticks = 0, shading_ticks = 0, tracing_ticks = 0;
};

/// What every integrator shares: the camera, the ray offsets, the light-sample strata, and the
/// ray queries (with their counts and timing).
struct integrator_base {
    const scene& s;
    const render_options& opt;
    const embree_scene& es;
    int nx, ny;       ///< light-sample strata
    float n_light;    ///< N, the light samples per light
    float eps;        ///< ray offset, relative to the scene's size
    float far;        ///< beyond every point of the scene from any point of it (directional lights' shadow rays)
    camera cam;
    float tan_y, tan_x;

    integrator_base(const scene& sc, const render_options& o, const embree_scene& e, const camera& c)
        : s(sc), opt(o), es(e), cam(c) {
        const v3 ext = s.bounds_max - s.bounds_min;
        // (the floor only keeps eps > 0 for a scene of one point: the offset scales with the scene)
        const float size = std::max({max_comp(ext), std::abs(max_comp(s.bounds_max)), std::abs(max_comp(s.bounds_min * -1.f)), 1e-30f});
        eps = 2e-5f * size;
        far = 4.f * size + 1.f;
        const rectsample::strata_grid g = rectsample::strata_grid::for_count(o.light_samples);
        nx = g.nx;
        ny = g.ny;
        n_light = float(o.light_samples);
        const float aspect = render_aspect(cam, o);
        tan_y = std::tan(cam.yfov * 0.5f);
        tan_x = tan_y * aspect;
    }

    /// The camera ray through image position (x + j.x, y + j.y): from the eye (perspective) or
    /// from the view plane along the view direction (orthographic: half extents xmag, ymag).
    void camera_ray(int x, int y, v2 j, v3& org, v3& dir) const {
        const float sx = 2.f * (float(x) + j.x) / float(opt.width) - 1.f;
        const float sy = 1.f - 2.f * (float(y) + j.y) / float(opt.height);
        if (cam.orthographic()) {
            org = cam.position + cam.right * (sx * cam.xmag) + cam.up * (sy * cam.ymag);
            dir = cam.forward;
        } else {
            org = cam.position;
            dir = rectsample::normalize(cam.forward + cam.right * (sx * tan_x) + cam.up * (sy * tan_y));
        }
    }

    /// The nearest hit along org + t dir, t in [0, tfar], and its surface.
    bool intersect(const v3& org, const v3& dir, float tfar, hit_info& h, thread_stats& st) const {
        ray_hit rh;
        const std::uint64_t t0 = ticks();
        const bool hit = es.intersect(org, dir, tfar, rh);
        st.tracing_ticks += ticks() - t0;
        if (!hit) return false;
        surface_at(s, rh, dir, opt.brdf, h);
        return true;
    }

    /// Trace the packet's shadow rays; the unoccluded ones add their contributions to acc.
    void flush(shadow_packet& pk, v3& acc, thread_stats& st) const {
        if (pk.n == 0) return;
        const std::uint64_t t0 = ticks();
        pk.occlude(es);
        st.tracing_ticks += ticks() - t0;
        st.shadow_rays += static_cast<std::uint64_t>(pk.n);
        pk.accumulate(acc);
    }

    /// Queue a shadow ray; a full packet is traced at once.
    void push(shadow_packet& pk, const v3& org, const v3& dir, float tfar, const v3& c, v3& acc, thread_stats& st) const {
        pk.add(org, dir, tfar, c);
        if (pk.full()) {
            const std::uint64_t t1 = ticks();
            flush(pk, acc, st);
            st.shading_ticks -= ticks() - t1;  // flushing is tracing, not shading
        }
    }
};

/// The shading point's values every light sample uses.
struct shading_point {
    const hit_info& h;
    shading_brdf bsdf;
    bool lambert;  ///< --brdf lambert: f below, else bsdf.eval per direction
    v3 f;          ///< the Lambertian BRDF, albedo / pi
    v3 org;        ///< where shadow and BSDF rays start: h.p offset along the geometric normal
};

template <class M>
struct integrator : integrator_base {
    using sampler = typename M::sampler;
    using integrator_base::integrator_base;

    /// Per-thread buffers, reused from one shading point to the next.
    struct scratch {
        std::vector<sampler> samplers;       ///< --mis: this point's samplers, for the BSDF sample's weight
        std::vector<int> sampler_of_light;   ///< index into samplers per light, -1: none
        methods::draws drawn;
        shadow_packet packet;
    };
    scratch new_scratch() const {
        scratch sc{};
        sc.sampler_of_light.assign(s.lights.size(), -1);
        sc.drawn.reserve(static_cast<size_t>(opt.light_samples));
        sc.samplers.reserve(s.lights.size());
        return sc;
    }

    /// Direct lighting at h (reflected towards the camera), light sampling + optional MIS.
    v3 direct(const hit_info& h, pixel_rng& rng, scratch& sc, thread_stats& st) const {
        v3 acc{0.f, 0.f, 0.f};
        const shading_point sp{h, shading_brdf(opt.brdf, h.albedo, h.metallic, h.roughness, h.ns, h.wo),
                               opt.brdf == brdf_model::lambert, h.albedo * (1.f / pi), h.p + h.ng * eps};
        if (sp.bsdf.black()) return acc;
        sc.samplers.clear();
        sample_rect_lights(sp, rng, sc, st, acc);
        sample_mesh_emitters(sp, rng, sc, st, acc);
        sample_punctual_lights(sp, sc, st, acc);
        flush(sc.packet, acc, st);
        if (opt.mis) sample_bsdf(sp, rng, sc, st, acc);
        return acc;
    }

    /// One light sample towards `point` (unit direction wi): BSDF x cosine x w0 (1 / (N pdf)), the
    /// MIS weight against the BSDF's density (pdf 0: a punctual light, which no BSDF sample
    /// reaches), and a shadow ray only for a non-zero contribution; radiance(fb) is the BSDF times
    /// the light's radiance (--brdf gltf: fb holds f and the BSDF's density, together).
    template <class Radiance>
    void shade(const shading_point& sp, const v3& wi, const v3& point, float pdf, float w0, const Radiance& radiance,
               scratch& sc, v3& acc, thread_stats& st) const {
        const hit_info& h = sp.h;
        const float cs = rectsample::dot(h.ns, wi), cg = rectsample::dot(h.ng, wi);
        if (!(cs > 0.f) || !(cg > 0.f)) return;
        float w = w0 * cs;
        const shading_brdf::value fb = sp.lambert ? shading_brdf::value{sp.f, 0.f} : sp.bsdf.eval_pdf(wi);
        if (opt.mis && pdf > 0.f) {
            const float pb = sp.lambert ? cs / pi : fb.pdf, pl = n_light * pdf;
            w *= pl / (pl + pb);
        }
        if (!(w > 0.f) || !std::isfinite(w)) return;
        // the shadow ray runs from the offset origin to the sampled point and stops eps
        // short of it (stopping short along wi instead misses at grazing incidence)
        const v3 d = point - sp.org;
        const float len = rectsample::length(d);
        const float tfar = len - eps;
        if (!(tfar > 0.f)) return;
        const v3 c = radiance(fb) * w;
        if (is_black(c)) return;  // (a black texel: no shadow ray)
        push(sc.packet, sp.org, d / len, tfar, c, acc, st);
    }

    /// Rectangle lights: culling, then the method's sampler and its N samples (timed as light
    /// sampling proper), then each sample shaded.
    void sample_rect_lights(const shading_point& sp, pixel_rng& rng, scratch& sc, thread_stats& st, v3& acc) const {
        const hit_info& h = sp.h;
        for (size_t k = 0; k < s.lights.size(); ++k) {
            sc.sampler_of_light[k] = -1;
            const rect_light& L = s.lights[k];
            if (!may_contribute(L, h)) {
                ++st.lights_culled;
                continue;
            }
            // 1. light sampling proper: the method's setup and its N samples
            const std::uint64_t t0 = ticks();
            const sampler smp = M::make(L.shape, h.p, h.ns, nx, ny);
            sc.drawn.n = 0;
            if (smp.valid()) M::draw(smp, nx, ny, [&]() { return rng.uniform2(); }, sc.drawn);
            const std::uint64_t t1 = ticks();
            st.sampling_ticks += t1 - t0;
            if (!smp.valid()) {
                ++st.lights_culled;
                continue;
            }
            if (opt.mis) {  // kept for the MIS weight of the BSDF sample only
                sc.sampler_of_light[k] = static_cast<int>(sc.samplers.size());
                sc.samplers.push_back(smp);
            }
            // 2. shading: BSDF x cosine x weight, and shadow rays only for non-zero contributions
            const bool textured = !L.textured_triangles.empty();
            const v3 fl = mul(sp.f, L.radiance);
            for (std::size_t q = 0; q < sc.drawn.n; ++q) {
                const methods::sample_t& ls = sc.drawn.ls[q];
                if (!ls.valid) continue;
                ++st.light_samples;
                shade(sp, ls.wi, ls.point, ls.pdf, sc.drawn.w[q], [&](const shading_brdf::value& fb) {
                    return textured ? mul(fb.f, s.light_radiance_at(L, ls.point)) : (sp.lambert ? fl : mul(fb.f, L.radiance));
                }, sc, acc, st);
            }
            st.shading_ticks += ticks() - t1;
        }
    }

    /// Emissive geometry that is not rectangles: the same N samples per emitter (nx x ny strata), by area.
    void sample_mesh_emitters(const shading_point& sp, pixel_rng& rng, scratch& sc, thread_stats& st, v3& acc) const {
        for (const mesh_emitter& E : s.mesh_emitters) {
            if (!may_contribute(E, sp.h)) {
                ++st.lights_culled;
                continue;
            }
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    const v2 xi = rng.uniform2();
                    const mesh_point m = mesh_sample(s, E, {(float(i) + xi.x) / float(nx), (float(j) + xi.y) / float(ny)}, sp.h.p);
                    ++st.light_samples;
                    if (!(m.pdf > 0.f)) continue;  // behind a one-sided triangle, or degenerate
                    shade(sp, m.wi, m.point, m.pdf, 1.f / (n_light * m.pdf),
                          [&](const shading_brdf::value& fb) { return mul(fb.f, m.radiance); }, sc, acc, st);
                }
        }
    }

    /// KHR_lights_punctual: one shadow ray each (irradiance I / d^2, or E for directional).
    void sample_punctual_lights(const shading_point& sp, scratch& sc, thread_stats& st, v3& acc) const {
        for (const punctual_light& P : s.punctual_lights) {
            const punctual_arrival a = arrive(P, sp.h.p, sp.org, far);
            if (!(a.w0 > 0.f)) continue;
            shade(sp, a.wi, a.point, 0.f, a.w0, [&](const shading_brdf::value& fb) { return mul(fb.f, P.intensity); }, sc,
                  acc, st);
        }
    }

    /// --mis: one direction drawn from the BSDF; where it reaches an emitter, its radiance weighted
    /// by the balance heuristic against that emitter's light sampling.
    void sample_bsdf(const shading_point& sp, pixel_rng& rng, const scratch& sc, thread_stats& st, v3& acc) const {
        const hit_info& h = sp.h;
        v3 wi;
        const v2 ub = rng.uniform2();
        const bool drawn = sp.bsdf.sample(ub, sp.lambert ? 0.f : rng.uniform(), wi);
        const float cs = rectsample::dot(h.ns, wi);
        if (!drawn || !(cs > 0.f) || !(rectsample::dot(h.ng, wi) > 0.f)) return;
        ++st.bsdf_rays;
        hit_info e;
        if (!intersect(sp.org, wi, std::numeric_limits<float>::infinity(), e, st)) return;
        const v3 le = emitted(s, e);
        if (is_black(le)) return;
        const shading_brdf::value fb = sp.lambert ? shading_brdf::value{sp.f, cs / pi} : sp.bsdf.eval_pdf(wi);
        const float pb = fb.pdf;
        if (!(pb > 0.f)) return;  // (a sampled direction has pb > 0 up to rounding)
        const float w = bsdf_weight(pb, e, wi, h.p, sc, st);
        acc = acc + mul(fb.f, le) * (w * cs / pb);
    }

    /// The balance-heuristic weight of a BSDF sample of density pb that hit emitter point e along
    /// wi: against the sampler this point used for e's rectangle light, or the area density of
    /// e's mesh emitter; 1 for emitters that are not light-sampled here.
    float bsdf_weight(float pb, const hit_info& e, const v3& wi, const v3& p, const scratch& sc, thread_stats& st) const {
        float w = 1.f;
        const int li = e.tri->light;
        if (li >= 0 && sc.sampler_of_light[static_cast<size_t>(li)] >= 0) {
            const std::uint64_t t0 = ticks();
            const float pl = sc.samplers[static_cast<size_t>(sc.sampler_of_light[static_cast<size_t>(li)])].pdf(wi);
            st.sampling_ticks += ticks() - t0;
            w = pb / (pb + n_light * pl);
        } else if (e.tri->emitter >= 0) {  // a mesh emitter's area density at the hit
            const float pl = mesh_pdf(s.mesh_emitters[static_cast<size_t>(e.tri->emitter)], e, p);
            w = pb / (pb + n_light * pl);
        }
        return w;
    }
};

}  // namespace
}  // namespace rsr
