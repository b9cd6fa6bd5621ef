// rectsample-render: what the integrator knows about the surface a ray hit: position, normals
// (shading normal interpolated and normal-mapped), side, material inputs of the BRDF, and the
// radiance the surface emits along the ray.
#pragma once

#include "brdf.hpp"
#include "embree_scene.hpp"
#include "scene.hpp"

#include <cmath>

namespace rsr {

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

/// The surface at hit rh of a ray along dir: fills h.
inline void surface_at(const scene& s, const ray_hit& rh, const v3& dir, brdf_model brdf, hit_info& h) {
    const triangle& tri = s.triangles[rh.prim];
    const v3 a = s.positions[tri.v[0]], b = s.positions[tri.v[1]], c = s.positions[tri.v[2]];
    const float u = rh.u, v = rh.v, w = 1.f - u - v;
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
    if (brdf == brdf_model::gltf) {  // the view direction; metallic / roughness: factor x texture (B, G)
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
}

/// Emitted radiance seen along a ray that hit h (front faces, or both for double-sided).
inline v3 emitted(const scene& s, const hit_info& h) {
    if (is_black(h.mat->emission)) return {0.f, 0.f, 0.f};
    if (!h.front && !h.mat->double_sided) return {0.f, 0.f, 0.f};
    return s.emission_at(*h.tri, h.bu, h.bv);
}

}  // namespace rsr
