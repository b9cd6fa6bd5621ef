// rectsample-render: what the renderer asks of a loaded scene at a point of a triangle: texture
// coordinates, emitted radiance (also of a textured rectangle light at a point), the
// normal-mapped shading normal and alpha coverage; and the camera framing the bounds.
#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace rsr {

v2 scene::texcoord(const triangle& t, int set, float u, float v) const {
    const auto& uvs = set == 1 ? uv1 : uv0;
    const v2 ta = uvs[t.v[0]], tb = uvs[t.v[1]], tc = uvs[t.v[2]];
    const float w = 1.f - u - v;
    return {ta.x * w + tb.x * u + tc.x * v, ta.y * w + tb.y * u + tc.y * v};
}

std::size_t mesh_emitter::pick(float& u) const {
    const double x = double(u);
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(cdf.begin(), cdf.end(), x) - cdf.begin());
    const std::size_t t = std::min(k, cdf.size() - 1);
    const double lo = t == 0 ? 0.0 : cdf[t - 1], w = cdf[t] - lo;
    const float r = w > 0 ? static_cast<float>((x - lo) / w) : 0.f;
    u = std::min(std::max(r, 0.f), 0x1.fffffep-1f);
    return t;
}

v3 scene::emission_at(const triangle& t, float u, float v) const {
    const material& mat = materials[static_cast<size_t>(t.material)];
    if (mat.emissive_texture < 0) return mat.emission;
    return mul(mat.emission, textures[static_cast<size_t>(mat.emissive_texture)].lookup(
                                 texcoord(t, mat.emissive_texcoord, u, v), mat.emissive_sampler));
}

v3 scene::light_radiance_at(const rect_light& L, const v3& point) const {
    if (L.textured_triangles.empty()) return L.radiance;
    // barycentrics in the light's plane; the triangle where the point is least outside, among
    // those of the point's cell (among all of them if none of those contains it)
    float best = -std::numeric_limits<float>::infinity(), bu = 0.f, bv = 0.f;
    const triangle* at = nullptr;
    auto scan = [&](const std::uint32_t* first, const std::uint32_t* last) {
        for (const std::uint32_t* it = first; it != last; ++it) {
            const triangle& t = triangles[*it];
            const v3 a = positions[t.v[0]], e1 = positions[t.v[1]] - a, e2 = positions[t.v[2]] - a, d = point - a;
            const float d11 = rectsample::dot(e1, e1), d12 = rectsample::dot(e1, e2), d22 = rectsample::dot(e2, e2);
            const float det = d11 * d22 - d12 * d12;
            if (!(det > 0.f)) continue;
            const float p1 = rectsample::dot(d, e1), p2 = rectsample::dot(d, e2);
            const float u = (d22 * p1 - d12 * p2) / det, v = (d11 * p2 - d12 * p1) / det;
            const float inside = std::min({u, v, 1.f - u - v});
            if (inside > best) best = inside, bu = u, bv = v, at = &t;
            if (inside >= 0.f) return;
        }
    };
    const v3 d0 = point - L.shape.s;
    const int n = L.cells;
    const auto c = static_cast<size_t>(grid_cell(rectsample::dot(d0, L.shape.uy) / L.shape.ly, n) * n +
                                       grid_cell(rectsample::dot(d0, L.shape.ux) / L.shape.lx, n));
    scan(L.cell_tris.data() + L.cell_start[c], L.cell_tris.data() + L.cell_start[c + 1]);
    if (!(best >= 0.f)) scan(L.textured_triangles.data(), L.textured_triangles.data() + L.textured_triangles.size());
    return at ? emission_at(*at, bu, bv) : L.radiance;
}

v3 scene::normal_mapped(const triangle& t, float u, float v, const v3& n, const v3& ng) const {
    const material& mat = materials[static_cast<size_t>(t.material)];
    if (mat.normal_texture < 0) return n;
    const v3 tx = textures[static_cast<size_t>(mat.normal_texture)].lookup(texcoord(t, mat.normal_texcoord, u, v),
                                                                           mat.normal_sampler);
    const v3 m{(2.f * tx.x - 1.f) * mat.normal_scale, (2.f * tx.y - 1.f) * mat.normal_scale, 2.f * tx.z - 1.f};
    // tangent frame: the TANGENT attribute (bitangent = n x t * w), else from the texture
    // coordinates' derivatives; +Y of a glTF normal map points up the image, i.e. along -dp/dv
    v3 T;
    float w;
    if (tangent_w[t.v[0]] != 0.f && tangent_w[t.v[1]] != 0.f && tangent_w[t.v[2]] != 0.f) {
        T = tangents[t.v[0]] * (1.f - u - v) + tangents[t.v[1]] * u + tangents[t.v[2]] * v;
        w = tangent_w[t.v[0]];
    } else {
        const auto& uvs = mat.normal_texcoord == 1 ? uv1 : uv0;
        const v3 e1 = positions[t.v[1]] - positions[t.v[0]], e2 = positions[t.v[2]] - positions[t.v[0]];
        const v2 d1{uvs[t.v[1]].x - uvs[t.v[0]].x, uvs[t.v[1]].y - uvs[t.v[0]].y};
        const v2 d2{uvs[t.v[2]].x - uvs[t.v[0]].x, uvs[t.v[2]].y - uvs[t.v[0]].y};
        const float det = d1.x * d2.y - d2.x * d1.y;
        if (!(std::abs(det) > 0.f) || !std::isfinite(det)) return n;  // no parametrisation: no map
        const v3 dpdu = (e1 * d2.y - e2 * d1.y) / det, dpdv = (e2 * d1.x - e1 * d2.x) / det;
        T = dpdu;
        w = rectsample::dot(rectsample::cross(n, T), dpdv) > 0.f ? -1.f : 1.f;
    }
    T = T - n * rectsample::dot(n, T);
    const float lt = rectsample::length(T);
    if (!(lt > 0.f) || !std::isfinite(lt)) return n;
    T = T / lt;
    v3 r = T * m.x + rectsample::cross(n, T) * (w * m.y) + n * m.z;
    const float lr = rectsample::length(r);
    if (!(lr > 0.f) || !std::isfinite(lr)) return n;
    r = r / lr;
    return rectsample::dot(r, ng) > 0.f ? r : n;  // (a normal tilted below the surface: not used)
}

bool scene::stops(const triangle& t, float u, float v, float xi) const {
    const material& mat = materials[static_cast<size_t>(t.material)];
    if (mat.alpha == material::alpha_mode::opaque) return true;
    const float w = 1.f - u - v;
    float a = mat.alpha_factor * (alphas[t.v[0]] * w + alphas[t.v[1]] * u + alphas[t.v[2]] * v);
    if (mat.base_texture >= 0)
        a *= textures[static_cast<size_t>(mat.base_texture)].alpha_lookup(texcoord(t, mat.base_texcoord, u, v),
                                                                           mat.base_sampler);
    return mat.alpha == material::alpha_mode::mask ? a >= mat.alpha_cutoff : xi < a;
}

camera frame_bounds(const scene& s, float aspect) {
    camera c;
    c.name = "(framing the bounds)";
    const v3 centre = (s.bounds_min + s.bounds_max) * 0.5f;
    const v3 half = (s.bounds_max - s.bounds_min) * 0.5f;
    const float ty = std::tan(c.yfov * 0.5f), tx = ty * aspect;
    const float d = std::max(half.y / ty, half.x / tx) * 1.05f + half.z;
    c.position = centre + v3{0.f, 0.f, std::max(d, 1e-3f)};
    return c;
}

}  // namespace rsr
