// rectsample-render: the direct-lighting integrator.
//
// One Embree BVH (one commit), oneTBB over 16x16 tiles, a random sequence per pixel
// that depends only on (seed, pixel), so images do not depend on threads or scheduling.
// For each camera sample: first hit -> emitted radiance if it is an emitter's front ->
// for each rectangle light that can contribute, N samples from the chosen method ->
// shadow rays (in packets of 16) only for samples with a non-zero contribution.
#include "render.hpp"

#include "methods.hpp"

#include <rectsample/analytic.hpp>

#include <embree3/rtcore.h>
#include <tbb/blocked_range2d.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <sys/resource.h>

#if defined(__x86_64__) || defined(_M_X64)
#include <x86intrin.h>
#define RSR_HAVE_TSC 1
#endif

namespace rsr {

namespace {

constexpr float pi = 3.14159265358979323846f;
using clock_type = std::chrono::steady_clock;

inline std::uint64_t ticks() {
#ifdef RSR_HAVE_TSC
    return __rdtsc();
#else
    return static_cast<std::uint64_t>(clock_type::now().time_since_epoch().count());
#endif
}

// ---------------------------------------------------------------------------
/// PCG32 (O'Neill 2014): the per-pixel random sequence.
struct pcg32 {
    std::uint64_t state, inc;
    static std::uint64_t mix(std::uint64_t z) {  // splitmix64 finaliser
        z += 0x9e3779b97f4a7c15ull;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    pcg32(std::uint64_t seed, std::uint64_t pixel, std::uint64_t stream) {
        inc = (mix(stream * 0x632be59bd9b4e019ull ^ pixel) << 1) | 1u;
        state = mix(seed ^ mix(pixel + 0x1234567ull * stream));
        next();
    }
    std::uint32_t next() {
        const std::uint64_t old = state;
        state = old * 6364136223846793005ull + inc;
        const auto x = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto r = static_cast<std::uint32_t>(old >> 59u);
        return (x >> r) | (x << ((32u - r) & 31u));
    }
    float uniform() { return static_cast<float>(next() >> 8) * 0x1p-24f; }  // [0, 1)
    v2 uniform2() {
        const float a = uniform();
        return {a, uniform()};
    }
};

/// Embree hit filter for glTF alphaMode MASK / BLEND: a hit on a transparent point is rejected
/// (the ray goes on). BLEND's coverage is decided by a hash of the ray and the triangle, so the
/// same ray always sees the same surface (deterministic for any thread count).
void alpha_filter(const RTCFilterFunctionNArguments* args) {
    const scene& s = *static_cast<const scene*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
        std::uint64_t hsh = prim;
        for (float c : {RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i),
                        RTCRayN_org_z(args->ray, args->N, i), RTCRayN_dir_x(args->ray, args->N, i),
                        RTCRayN_dir_y(args->ray, args->N, i), RTCRayN_dir_z(args->ray, args->N, i)}) {
            std::uint32_t b;
            std::memcpy(&b, &c, sizeof b);
            hsh = pcg32::mix(hsh ^ b);
        }
        const float xi = static_cast<float>(hsh >> 40) * 0x1p-24f;
        if (!s.stops(s.triangles[prim], RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i), xi))
            args->valid[i] = 0;
    }
}

// ---------------------------------------------------------------------------
struct embree_scene {
    RTCDevice device = nullptr;
    RTCScene rtc = nullptr;
    explicit embree_scene(const scene& s) {
        device = rtcNewDevice(nullptr);
        if (!device) throw std::runtime_error("embree: cannot create a device");
        rtcSetDeviceErrorFunction(
            device, [](void*, RTCError code, const char* msg) { std::fprintf(stderr, "embree error %d: %s\n", int(code), msg); },
            nullptr);
        rtc = rtcNewScene(device);
        rtcSetSceneBuildQuality(rtc, RTC_BUILD_QUALITY_MEDIUM);
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), s.positions.size()));
        auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                  3 * sizeof(unsigned), s.triangles.size()));
        if (!vb || !ib) throw std::runtime_error("embree: cannot allocate the geometry buffers");
        for (size_t i = 0; i < s.positions.size(); ++i) {
            vb[3 * i] = s.positions[i].x;
            vb[3 * i + 1] = s.positions[i].y;
            vb[3 * i + 2] = s.positions[i].z;
        }
        for (size_t i = 0; i < s.triangles.size(); ++i)
            for (int k = 0; k < 3; ++k) ib[3 * i + static_cast<size_t>(k)] = s.triangles[i].v[k];
        if (s.has_alpha) {  // (only then: opaque scenes pay nothing per hit)
            rtcSetGeometryUserData(g, const_cast<scene*>(&s));
            rtcSetGeometryIntersectFilterFunction(g, alpha_filter);
            rtcSetGeometryOccludedFilterFunction(g, alpha_filter);
        }
        rtcCommitGeometry(g);
        rtcAttachGeometry(rtc, g);
        rtcReleaseGeometry(g);
        rtcCommitScene(rtc);
        if (rtcGetDeviceError(device) != RTC_ERROR_NONE) throw std::runtime_error("embree: scene build failed");
    }
    ~embree_scene() {
        if (rtc) rtcReleaseScene(rtc);
        if (device) rtcReleaseDevice(device);
    }
    embree_scene(const embree_scene&) = delete;
    embree_scene& operator=(const embree_scene&) = delete;
};

/// N samples -> nx x ny strata, nx the largest divisor of N not above sqrt(N).
void strata(int n, int& nx, int& ny) {
    nx = std::max(1, static_cast<int>(std::floor(std::sqrt(static_cast<double>(n)))));
    while (n % nx != 0) --nx;
    ny = n / nx;
}

/// The aspect ratio rendered with: the camera's, else the image's (glTF: aspectRatio when given).
float render_aspect(const camera& cam, const render_options& o) {
    return cam.aspect > 0.f ? cam.aspect : float(o.width) / float(o.height);
}

struct thread_stats {
    std::uint64_t camera_rays = 0, shadow_rays = 0, bsdf_rays = 0, shading_points = 0, light_samples = 0,
                  lights_culled = 0;
    std::uint64_t sampling_ticks = 0, shading_ticks = 0, tracing_ticks = 0;
};

/// Up to 16 shadow rays from one shading point, traced with rtcOccluded16.
struct alignas(64) shadow_packet {
    RTCRay16 ray;
    int valid[16];
    v3 contribution[16];
    int n = 0;
};

struct hit_info {
    v3 p, ng, ns;  ///< position, geometric and shading normals, both facing the incoming ray's origin
    const triangle* tri;
    const material* mat;
    v3 albedo;
    v3 wo{0.f, 0.f, 1.f};              ///< unit direction back along the incoming ray (--brdf gltf only)
    float metallic = 0.f, roughness = 1.f;  ///< --brdf gltf only (factor x metallicRoughnessTexture)
    float bu, bv;  ///< barycentric coordinates of the hit (weights of the triangle's corners 1 and 2)
    bool front;    ///< the ray hit the triangle's front face (glTF counter-clockwise winding)
};

struct integrator_base {
    const scene& s;
    const render_options& opt;
    RTCScene rtc;
    int nx, ny;       ///< light-sample strata
    float eps;        ///< ray offset, relative to the scene's size
    float far;        ///< beyond every point of the scene from any point of it (directional lights' shadow rays)
    camera cam;
    float tan_y, tan_x;

    integrator_base(const scene& sc, const render_options& o, RTCScene r, const camera& c)
        : s(sc), opt(o), rtc(r), cam(c) {
        const v3 ext = s.bounds_max - s.bounds_min;
        // (the floor only keeps eps > 0 for a scene of one point: the offset scales with the scene)
        const float size = std::max({max_comp(ext), std::abs(max_comp(s.bounds_max)), std::abs(max_comp(s.bounds_min * -1.f)), 1e-30f});
        eps = 2e-5f * size;
        far = 4.f * size + 1.f;
        strata(o.light_samples, nx, ny);
        const float aspect = render_aspect(cam, o);
        tan_y = std::tan(cam.yfov * 0.5f);
        tan_x = tan_y * aspect;
    }

    bool intersect(const v3& org, const v3& dir, float tfar, hit_info& h, thread_stats& st) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        rh.ray.org_x = org.x;
        rh.ray.org_y = org.y;
        rh.ray.org_z = org.z;
        rh.ray.dir_x = dir.x;
        rh.ray.dir_y = dir.y;
        rh.ray.dir_z = dir.z;
        rh.ray.tnear = 0.f;
        rh.ray.tfar = tfar;
        rh.ray.time = 0.f;
        rh.ray.mask = 0xffffffffu;
        rh.ray.id = 0;
        rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        const std::uint64_t t0 = ticks();
        rtcIntersect1(rtc, &ctx, &rh);
        st.tracing_ticks += ticks() - t0;
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
        const triangle& tri = s.triangles[rh.hit.primID];
        const v3 a = s.positions[tri.v[0]], b = s.positions[tri.v[1]], c = s.positions[tri.v[2]];
        const float u = rh.hit.u, v = rh.hit.v, w = 1.f - u - v;
        h.bu = u;
        h.bv = v;
        h.p = a * w + b * u + c * v;
        v3 ng = triangle_normal(a, b, c).n;  // front (counter-clockwise) geometric normal
        if (ng.x == 0.f && ng.y == 0.f && ng.z == 0.f) ng = {0.f, 0.f, 1.f};
        h.front = rectsample::dot(ng, dir) < 0.f;
        // shading normal on the front side (the normal map is applied there), then both normals
        // turned towards the ray's origin
        const v3 na = s.normals[tri.v[0]], nb = s.normals[tri.v[1]], nc = s.normals[tri.v[2]];
        v3 ns = na * w + nb * u + nc * v;
        const float ls = rectsample::length(ns);
        if (ls > 1e-6f && std::isfinite(ls)) {
            ns = ns / ls;
            if (rectsample::dot(ns, ng) < 0.f) ns = -ns;
        } else {
            ns = ng;
        }
        h.tri = &tri;
        h.mat = &s.materials[static_cast<size_t>(tri.material)];
        ns = s.normal_mapped(tri, u, v, ns, ng);
        h.ng = h.front ? ng : -ng;
        h.ns = h.front ? ns : -ns;
        // glTF base colour: factor x texture x COLOR_0
        h.albedo = mul(h.mat->base_color, s.colors[tri.v[0]] * w + s.colors[tri.v[1]] * u + s.colors[tri.v[2]] * v);
        if (h.mat->base_texture >= 0)
            h.albedo = mul(h.albedo, s.textures[static_cast<size_t>(h.mat->base_texture)].lookup(
                                         s.texcoord(tri, h.mat->base_texcoord, u, v), h.mat->base_sampler));
        if (opt.brdf == brdf_model::gltf) {  // the view direction; metallic / roughness: factor x texture (B, G)
            h.wo = -rectsample::normalize(dir);
            h.metallic = h.mat->metallic;
            h.roughness = h.mat->roughness;
            if (h.mat->mr_texture >= 0) {
                const v3 t = s.textures[static_cast<size_t>(h.mat->mr_texture)].lookup(
                    s.texcoord(tri, h.mat->mr_texcoord, u, v), h.mat->mr_sampler);
                h.metallic *= t.z;
                h.roughness *= t.y;
            }
        }
        return true;
    }

    /// Emitted radiance seen along a ray that hit h (front faces, or both for double-sided).
    v3 emitted(const hit_info& h) const {
        if (is_black(h.mat->emission)) return {0.f, 0.f, 0.f};
        if (!h.front && !h.mat->double_sided) return {0.f, 0.f, 0.f};
        return s.emission_at(*h.tri, h.bu, h.bv);
    }

    /// Can light k contribute at h at all? (front side of a one-sided light, some corner above the tangent plane)
    bool may_contribute(const rect_light& L, const hit_info& h) const {
        const auto& r = L.shape;
        if (!r.two_sided && !(rectsample::dot(h.p - r.s, r.n) > 0.f)) return false;  // facing away / behind
        for (int i = 0; i < 4; ++i)
            if (rectsample::dot(r.corner(i) - h.p, h.ng) > 0.f) return true;
        return false;  // entirely behind the receiver
    }

    /// How punctual light P reaches p: unit direction, the point a shadow ray from org runs to (the
    /// light, or far beyond the scene for a directional light) and the factor of its intensity
    /// (1 / d^2 and the spot's cone; 1 for directional), 0 where it sends nothing.
    struct punctual_arrival {
        v3 wi, point;
        float w0 = 0.f;
    };
    punctual_arrival arrive(const punctual_light& P, const v3& p, const v3& org) const {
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

    /// A point of mesh emitter E drawn uniformly by area with u in [0,1)^2 (a triangle by its share
    /// of the area, then the square-root warp), seen from p: direction, radiance and the density
    /// in solid angle d^2 / (|cos theta'| A); pdf 0 behind a one-sided triangle or where it is
    /// not finite (the sample is then not used).
    struct mesh_point {
        v3 point, wi, radiance;
        float pdf = 0.f;
    };
    mesh_point mesh_sample(const mesh_emitter& E, v2 u, const v3& p) const {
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
    float mesh_pdf(const mesh_emitter& E, const hit_info& e, const v3& p) const {
        const v3 d = e.p - p;
        const double d2 = double(rectsample::dot(d, d));
        return area_density(d2, double(rectsample::dot(e.ng, d)) / std::sqrt(d2), E.area);
    }
    /// Uniform density over area A in solid angle, d^2 / (|cos theta'| A), 0 where it is not a
    /// positive float.
    static float area_density(double d2, double cos_light, double area) {
        const double pdf = d2 / (std::abs(cos_light) * area);
        return pdf > 0 && pdf < double(std::numeric_limits<float>::max()) ? float(pdf) : 0.f;
    }

    /// Can mesh emitter E contribute at h? (some corner of its bounds above the tangent plane)
    bool may_contribute(const mesh_emitter& E, const hit_info& h) const {
        for (int i = 0; i < 8; ++i) {
            const v3 c{(i & 1) ? E.bounds_max.x : E.bounds_min.x, (i & 2) ? E.bounds_max.y : E.bounds_min.y,
                       (i & 4) ? E.bounds_max.z : E.bounds_min.z};
            if (rectsample::dot(c - h.p, h.ng) > 0.f) return true;
        }
        return false;
    }

    void flush(shadow_packet& pk, v3& acc, thread_stats& st) const {
        if (pk.n == 0) return;
        for (int k = pk.n; k < 16; ++k) pk.valid[k] = 0;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        const std::uint64_t t0 = ticks();
        rtcOccluded16(pk.valid, rtc, &ctx, &pk.ray);
        st.tracing_ticks += ticks() - t0;
        st.shadow_rays += static_cast<std::uint64_t>(pk.n);
        for (int k = 0; k < pk.n; ++k)
            if (pk.ray.tfar[k] >= 0.f) acc = acc + pk.contribution[k];
        pk.n = 0;
    }

    void push(shadow_packet& pk, const v3& org, const v3& dir, float tfar, const v3& c, v3& acc, thread_stats& st) const {
        const int k = pk.n;
        pk.ray.org_x[k] = org.x;
        pk.ray.org_y[k] = org.y;
        pk.ray.org_z[k] = org.z;
        pk.ray.dir_x[k] = dir.x;
        pk.ray.dir_y[k] = dir.y;
        pk.ray.dir_z[k] = dir.z;
        pk.ray.tnear[k] = 0.f;
        pk.ray.tfar[k] = tfar;
        pk.ray.time[k] = 0.f;
        pk.ray.mask[k] = 0xffffffffu;
        pk.ray.id[k] = static_cast<unsigned>(k);
        pk.ray.flags[k] = 0;
        pk.valid[k] = -1;
        pk.contribution[k] = c;
        if (++pk.n == 16) {
            const std::uint64_t t1 = ticks();
            flush(pk, acc, st);
            st.shading_ticks -= ticks() - t1;  // flushing is tracing, not shading
        }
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
};

template <class M>
struct integrator : integrator_base {
    using sampler = typename M::sampler;
    using integrator_base::integrator_base;

    struct scratch {
        std::vector<sampler> samplers;
        std::vector<int> sampler_of_light;
        methods::draws drawn;
        shadow_packet packet;
    };

    /// Direct lighting at h (reflected towards the camera), light sampling + optional MIS.
    v3 direct(const hit_info& h, pcg32& rng, scratch& sc, thread_stats& st) const {
        v3 acc{0.f, 0.f, 0.f};
        const shading_brdf bsdf(opt.brdf, h.albedo, h.metallic, h.roughness, h.ns, h.wo);
        if (bsdf.black()) return acc;
        const bool lambert = opt.brdf == brdf_model::lambert;
        const v3 f = h.albedo * (1.f / pi);  // the Lambertian BRDF (--brdf gltf: bsdf.eval per direction)
        const v3 org = h.p + h.ng * eps;
        const float n_light = float(opt.light_samples);
        sc.samplers.clear();
        // one light sample: BSDF x cosine x w0 (1 / (N pdf)), the MIS weight against the BSDF's
        // density (pdf 0: a punctual light, which no BSDF sample reaches), and a shadow ray only
        // for a non-zero contribution; emitted(fb) is the BSDF times the light's radiance
        // (--brdf gltf: fb holds f and the BSDF's density, together)
        const auto shade = [&](const v3& wi, const v3& point, float pdf, float w0, const auto& emitted_f) {
            const float cs = rectsample::dot(h.ns, wi), cg = rectsample::dot(h.ng, wi);
            if (!(cs > 0.f) || !(cg > 0.f)) return;
            float w = w0 * cs;
            const shading_brdf::value fb = lambert ? shading_brdf::value{f, 0.f} : bsdf.eval_pdf(wi);
            if (opt.mis && pdf > 0.f) {
                const float pb = lambert ? cs / pi : fb.pdf, pl = n_light * pdf;
                w *= pl / (pl + pb);
            }
            if (!(w > 0.f) || !std::isfinite(w)) return;
            // the shadow ray runs from the offset origin to the sampled point and stops eps
            // short of it (stopping short along wi instead misses at grazing incidence)
            const v3 d = point - org;
            const float len = rectsample::length(d);
            const float tfar = len - eps;
            if (!(tfar > 0.f)) return;
            const v3 c = emitted_f(fb) * w;
            if (is_black(c)) return;  // (a black texel: no shadow ray)
            push(sc.packet, org, d / len, tfar, c, acc, st);
        };
        std::uint64_t t0 = 0;
        for (size_t k = 0; k < s.lights.size(); ++k) {
            sc.sampler_of_light[k] = -1;
            const rect_light& L = s.lights[k];
            if (!may_contribute(L, h)) {
                ++st.lights_culled;
                continue;
            }
            // 1. light sampling proper: the method's setup and its N samples (timed alone)
            t0 = ticks();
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
            const v3 fl = mul(f, L.radiance);
            for (std::size_t q = 0; q < sc.drawn.n; ++q) {
                const methods::sample_t& ls = sc.drawn.ls[q];
                if (!ls.valid) continue;
                ++st.light_samples;
                shade(ls.wi, ls.point, ls.pdf, sc.drawn.w[q], [&](const shading_brdf::value& fb) {
                    return textured ? mul(fb.f, s.light_radiance_at(L, ls.point)) : (lambert ? fl : mul(fb.f, L.radiance));
                });
            }
            st.shading_ticks += ticks() - t1;
        }
        // emissive geometry that is not rectangles: the same N samples per emitter, by area
        for (const mesh_emitter& E : s.mesh_emitters) {
            if (!may_contribute(E, h)) {
                ++st.lights_culled;
                continue;
            }
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    const v2 xi = rng.uniform2();
                    const mesh_point m = mesh_sample(E, {(float(i) + xi.x) / float(nx), (float(j) + xi.y) / float(ny)}, h.p);
                    ++st.light_samples;
                    if (!(m.pdf > 0.f)) continue;  // behind a one-sided triangle, or degenerate
                    shade(m.wi, m.point, m.pdf, 1.f / (n_light * m.pdf),
                          [&](const shading_brdf::value& fb) { return mul(fb.f, m.radiance); });
                }
        }
        // KHR_lights_punctual: one shadow ray each (irradiance I / d^2, or E for directional)
        for (const punctual_light& P : s.punctual_lights) {
            const punctual_arrival a = arrive(P, h.p, org);
            if (!(a.w0 > 0.f)) continue;
            shade(a.wi, a.point, 0.f, a.w0, [&](const shading_brdf::value& fb) { return mul(fb.f, P.intensity); });
        }
        flush(sc.packet, acc, st);
        if (opt.mis) {
            v3 wi;
            const v2 ub = rng.uniform2();
            const bool drawn = bsdf.sample(ub, lambert ? 0.f : rng.uniform(), wi);
            const float cs = rectsample::dot(h.ns, wi);
            if (drawn && cs > 0.f && rectsample::dot(h.ng, wi) > 0.f) {
                ++st.bsdf_rays;
                hit_info e;
                if (intersect(org, wi, std::numeric_limits<float>::infinity(), e, st)) {
                    const v3 le = emitted(e);
                    if (!is_black(le)) {
                        const shading_brdf::value fb = lambert ? shading_brdf::value{f, cs / pi} : bsdf.eval_pdf(wi);
                        const float pb = fb.pdf;
                        if (!(pb > 0.f)) return acc;  // (a sampled direction has pb > 0 up to rounding)
                        float w = 1.f;
                        const int li = e.tri->light;
                        if (li >= 0 && sc.sampler_of_light[static_cast<size_t>(li)] >= 0) {
                            t0 = ticks();
                            const float pl = sc.samplers[static_cast<size_t>(sc.sampler_of_light[static_cast<size_t>(li)])].pdf(wi);
                            st.sampling_ticks += ticks() - t0;
                            w = pb / (pb + n_light * pl);
                        } else if (e.tri->emitter >= 0) {  // a mesh emitter's area density at the hit
                            const float pl = mesh_pdf(s.mesh_emitters[static_cast<size_t>(e.tri->emitter)], e, h.p);
                            w = pb / (pb + n_light * pl);
                        }
                        acc = acc + mul(fb.f, le) * (w * cs / pb);
                    }
                }
            }
        }
        return acc;
    }
};

/// The reference: unoccluded direct lighting from analytic.hpp (projected solid angle).
struct reference_integrator : integrator_base {
    using integrator_base::integrator_base;
    struct scratch {};
    v3 direct(const hit_info& h, pcg32&, scratch&, thread_stats&) const {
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
            const punctual_arrival a = arrive(P, h.p, h.p);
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

template <class I>
image run(const scene& s, const render_options& opt, const embree_scene& es, const camera& cam, render_stats& out) {
    const I in(s, opt, es.rtc, cam);
    image img;
    img.width = opt.width;
    img.height = opt.height;
    const size_t npix = static_cast<size_t>(opt.width) * static_cast<size_t>(opt.height);
    img.rgb.assign(npix * 3, 0.f);
    img.stderr_rgb.assign(npix * 3, 0.f);
    tbb::enumerable_thread_specific<thread_stats> tstats;
    tbb::enumerable_thread_specific<typename I::scratch> tscratch([&]() {
        typename I::scratch sc{};
        if constexpr (!std::is_same<I, reference_integrator>::value) {
            sc.sampler_of_light.assign(s.lights.size(), -1);
            sc.drawn.reserve(static_cast<size_t>(opt.light_samples));
            sc.samplers.reserve(s.lights.size());
        }
        return sc;
    });
    constexpr int tile = 16;
    const int tiles_x = (opt.width + tile - 1) / tile, tiles_y = (opt.height + tile - 1) / tile;
    std::atomic<int> tiles_done{0};
    std::atomic<bool> finished{false};
    auto cpu_seconds = []() {
        rusage ru{};
        getrusage(RUSAGE_SELF, &ru);
        return double(ru.ru_utime.tv_sec) + double(ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    };
    // the worker threads are started before the clock: thread creation is not rendering
    const int threads = opt.threads > 0 ? opt.threads : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    arena.initialize();
    arena.execute([&]() {
        tbb::parallel_for(0, threads, [&](int) { (void)tstats.local(); (void)tscratch.local(); });
    });
    const double cpu0 = cpu_seconds();
    const auto start = clock_type::now();
    const std::uint64_t tick0 = ticks();

    std::mutex mu;
    std::condition_variable cv;
    std::thread bar;
    if (opt.progress) {
        bar = std::thread([&]() {
            const int total = tiles_x * tiles_y;
            bool shown = false;
            std::unique_lock<std::mutex> lock(mu);
            while (!finished.load()) {
                cv.wait_for(lock, std::chrono::milliseconds(200));
                const double el = std::chrono::duration<double>(clock_type::now() - start).count();
                if (finished.load() || el < 1.0) continue;
                const int done = tiles_done.load();
                const int width = 40, fill = done * width / total;
                std::fprintf(stderr, "\r[%.*s%*s] %3d%%  %.1f s", fill, "========================================",
                             width - fill, "", done * 100 / total, el);
                std::fflush(stderr);
                shown = true;
            }
            if (shown) std::fprintf(stderr, "\r%*s\r", 60, "");
        });
    }

    auto body = [&](const tbb::blocked_range2d<int>& r) {
        thread_stats& st = tstats.local();
        auto& sc = tscratch.local();
        for (int ty = r.rows().begin(); ty != r.rows().end(); ++ty)
            for (int tx = r.cols().begin(); tx != r.cols().end(); ++tx) {
                for (int y = ty * tile; y < std::min(opt.height, (ty + 1) * tile); ++y)
                    for (int x = tx * tile; x < std::min(opt.width, (tx + 1) * tile); ++x) {
                        const std::uint64_t pix = static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(opt.width) +
                                                  static_cast<std::uint64_t>(x);
                        pcg32 cam_rng(opt.seed, pix, 1), light_rng(opt.seed, pix, 2);
                        double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
                        for (int k = 0; k < opt.spp; ++k) {
                            v3 org, dir;
                            in.camera_ray(x, y, cam_rng.uniform2(), org, dir);
                            ++st.camera_rays;
                            hit_info h;
                            v3 L{0.f, 0.f, 0.f};
                            if (in.intersect(org, dir, std::numeric_limits<float>::infinity(), h, st)) {
                                ++st.shading_points;
                                L = in.emitted(h) + in.direct(h, light_rng, sc, st);
                            }
                            const double c[3] = {L.x, L.y, L.z};
                            for (int ch = 0; ch < 3; ++ch) {
                                sum[ch] += c[ch];
                                sum2[ch] += c[ch] * c[ch];
                            }
                        }
                        const double n = opt.spp;
                        for (int ch = 0; ch < 3; ++ch) {
                            const double mean = sum[ch] / n;
                            const double var = n > 1 ? std::max(0.0, (sum2[ch] - n * mean * mean) / (n - 1)) : 0.0;
                            img.rgb[pix * 3 + static_cast<size_t>(ch)] = static_cast<float>(mean);
                            img.stderr_rgb[pix * 3 + static_cast<size_t>(ch)] = static_cast<float>(std::sqrt(var / n));
                        }
                    }
                tiles_done.fetch_add(1);
            }
    };
    arena.execute([&]() { tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 1, 0, tiles_x, 1), body); });
    const double wall = std::chrono::duration<double>(clock_type::now() - start).count();
    const std::uint64_t tick_span = ticks() - tick0;
    finished.store(true);
    if (bar.joinable()) {
        cv.notify_all();
        bar.join();
    }
    // convert ticks to seconds with the wall clock of the whole loop
    const double sec_per_tick = tick_span > 0 ? wall / static_cast<double>(tick_span) : 0.0;
    out.render_s = wall;
    out.render_cpu_s = cpu_seconds() - cpu0;
    out.threads = threads;
    out.thread_s = wall * threads;
    out.nx = in.nx;
    out.ny = in.ny;
    for (const thread_stats& st : tstats) {
        out.camera_rays += st.camera_rays;
        out.shadow_rays += st.shadow_rays;
        out.bsdf_rays += st.bsdf_rays;
        out.shading_points += st.shading_points;
        out.light_samples += st.light_samples;
        out.lights_culled += st.lights_culled;
        out.light_sampling_s += static_cast<double>(st.sampling_ticks) * sec_per_tick;
        out.shading_s += static_cast<double>(st.shading_ticks) * sec_per_tick;
        out.tracing_s += static_cast<double>(st.tracing_ticks) * sec_per_tick;
    }
    return img;
}

}  // namespace

bool is_reference_method(const std::string& name) { return name == "exact-unoccluded"; }

image render(const scene& s, const render_options& opt, render_stats& stats) {
    if (opt.width <= 0 || opt.height <= 0 || opt.spp <= 0 || opt.light_samples <= 0)
        throw std::runtime_error("image size, --spp and --light-samples must be positive");
    camera cam;
    if (opt.camera >= 0) {
        if (static_cast<size_t>(opt.camera) >= s.cameras.size())
            throw std::runtime_error("--camera " + std::to_string(opt.camera) + ": the scene has " +
                                     std::to_string(s.cameras.size()) + " camera(s)");
        cam = s.cameras[static_cast<size_t>(opt.camera)];
    } else if (!s.cameras.empty()) {
        cam = s.cameras[0];
    } else {
        cam = frame_bounds(s, float(opt.width) / float(opt.height));
    }
    stats.used_camera = cam;
    stats.aspect = render_aspect(cam, opt);
    const auto t0 = clock_type::now();
    const embree_scene es(s);
    stats.setup_s = std::chrono::duration<double>(clock_type::now() - t0).count();
    if (is_reference_method(opt.method)) return run<reference_integrator>(s, opt, es, cam, stats);
    image img;
    const bool found = methods::dispatch(opt.method, [&](auto tag) {
        using M = typename decltype(tag)::type;
        int nx, ny;
        strata(opt.light_samples, nx, ny);
        if (M::square_grid && nx != ny)
            throw std::runtime_error("--method " + opt.method + " draws an n x n grid: --light-samples must be a square (" +
                                     std::to_string(opt.light_samples) + " is not)");
        img = run<integrator<M>>(s, opt, es, cam, stats);
    });
    if (!found) {
        const std::string why = methods::unavailable_reason(opt.method);
        throw std::runtime_error("--method " + opt.method + ": " + why);
    }
    return img;
}

}  // namespace rsr
