// rectsample-render: the scene as the renderer sees it, loaded from glTF 2.0: flattened
// world-space triangles and their attributes, materials, lights and cameras.
#pragma once

#include "texture.hpp"
#include "vec.hpp"

#include <rectsample/rect.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace rsr {

/// Unit normal (counter-clockwise front) and twice the area of the triangle (a, b, c), in double:
/// in float the squared cross product overflows for triangles of ~5e9 units and underflows below
/// ~1e-10, and a scene's units are the author's choice. A degenerate triangle gives n = 0.
struct triangle_frame {
    v3 n;
    double twice_area;
};
inline triangle_frame triangle_normal(const v3& a, const v3& b, const v3& c) {
    using d3 = rectsample::vec3<double>;
    const d3 A = rectsample::vec_cast<double>(a);
    const d3 x = rectsample::cross(rectsample::vec_cast<double>(b) - A, rectsample::vec_cast<double>(c) - A);
    const double l = rectsample::length(x);
    if (!(l > 0) || !std::isfinite(l)) return {v3{0.f, 0.f, 0.f}, 0.0};
    return {rectsample::vec_cast<float>(x / l), l};
}
/// |b - a| in double (no overflow or underflow of the squares for any float positions).
inline double point_distance(const v3& a, const v3& b) {
    return rectsample::length(rectsample::vec_cast<double>(b) - rectsample::vec_cast<double>(a));
}

/// Any input the renderer refuses: the message names the file part at fault.
struct scene_error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// glTF pbrMetallicRoughness as the renderer shades it: a Lambertian diffuse of albedo
/// base_color (x texture x COLOR_0), or under --brdf gltf the specification's metallic-roughness
/// BRDF (brdf.hpp), plus emission (emissiveFactor x strength x emissiveTexture).
struct material {
    std::string name;
    v3 base_color{0.8f, 0.8f, 0.8f};
    int base_texture = -1;  ///< index into scene::textures
    int base_texcoord = 0;  ///< TEXCOORD_n set of the base colour texture
    texture_sampler base_sampler;
    /// glTF alphaMode: opaque; mask (a hit counts where alpha >= cutoff); blend (as coverage: a
    /// hit counts with probability alpha). alpha = baseColorFactor.a x texture alpha x COLOR_0.a.
    enum class alpha_mode { opaque, mask, blend };
    alpha_mode alpha = alpha_mode::opaque;
    float alpha_factor = 1.f, alpha_cutoff = 0.5f;
    v3 emission{0.f, 0.f, 0.f};
    int emissive_texture = -1;  ///< index into scene::textures (emission is then emission x texel)
    int normal_texture = -1;    ///< tangent-space normal map (linear), -1 if none
    int normal_texcoord = 0;
    texture_sampler normal_sampler;
    float normal_scale = 1.f;
    int emissive_texcoord = 0;
    texture_sampler emissive_sampler;
    bool double_sided = false;
    /// pbrMetallicRoughness metallicFactor, roughnessFactor (glTF defaults 1, 1) and the
    /// metallicRoughnessTexture (linear; B = metallic, G = roughness): shaded only under
    /// --brdf gltf, and the texture is decoded only then (load_options::metallic_roughness).
    float metallic = 1.f, roughness = 1.f;
    int mr_texture = -1;
    int mr_texcoord = 0;
    texture_sampler mr_sampler;
};

struct triangle {
    std::uint32_t v[3];
    std::int32_t material;
    std::int32_t light = -1;    ///< index of the rectangle light this triangle is part of, -1 if none
    std::int32_t emitter = -1;  ///< index of the mesh emitter (scene::mesh_emitters) it is part of, -1 if none
};

/// Emissive geometry that is not rectangles (any triangle mesh): light-sampled uniformly by area,
/// a triangle by its share of the area and a uniform point in it, so that the density in solid
/// angle is d^2 / (|cos theta'| A), A the mesh's area. Each triangle is one-sided along its
/// geometric normal (glTF's counter-clockwise front face), two-sided when the material is doubleSided.
struct mesh_emitter {
    std::string name;
    std::vector<std::uint32_t> tris;  ///< indices into scene::triangles (zero-area triangles left out)
    std::vector<double> cdf;          ///< cumulative area fractions, cdf.back() == 1
    std::vector<v3> normals;          ///< unit front normal of each triangle
    double area = 0;                  ///< total area (in double: scene units are the author's choice)
    bool two_sided = false;
    v3 bounds_min{0.f, 0.f, 0.f}, bounds_max{0.f, 0.f, 0.f};  ///< of its triangles' corners
    /// The triangle (an index into tris) holding fraction u in [0, 1) of the area; u becomes its
    /// position within that triangle's share, in [0, 1).
    std::size_t pick(float& u) const;
};

/// Cell of coordinate c in [0, 1] on a grid of n cells, clamped (as a float: no cast of a value
/// out of int's range): rect_light's bins of textured triangles.
inline int grid_cell(float c, int n) { return static_cast<int>(std::max(0.f, std::min(float(n - 1), std::floor(c * float(n))))); }

/// A rectangle light: the library's definition plus its radiance.
struct rect_light {
    rectsample::rect<float> shape;
    v3 radiance;  ///< constant radiance (the material's emission; its factor when textured)
    std::string name;
    /// With an emissive texture: the light's triangles, where the radiance at a point is
    /// looked up (scene::emission_at); empty when the radiance is constant. They are binned in
    /// a grid of cells x cells over the rectangle (cell_tris[cell_start[c] .. cell_start[c + 1]]:
    /// the triangles whose bounds overlap cell c), so that a lookup scans a few of them.
    std::vector<std::uint32_t> textured_triangles;
    int cells = 0;
    std::vector<std::uint32_t> cell_start, cell_tris;
};

/// A KHR_lights_punctual light: point or spot (intensity in candela: at distance d the
/// irradiance normal to the light is I / d^2) or directional (intensity in lux: irradiance E).
/// No area: one shadow ray per shading point, and no BSDF sample can reach it (no MIS). `range`
/// is not applied (the inverse square law holds; the extension's window is a real-time cut-off).
struct punctual_light {
    enum class kind { point, spot, directional };
    kind type = kind::point;
    std::string name;
    v3 position{0.f, 0.f, 0.f};    ///< world position (point, spot)
    v3 direction{0.f, 0.f, -1.f};  ///< unit world direction the light points along (spot, directional: node -Z)
    v3 intensity{1.f, 1.f, 1.f};   ///< color x intensity
    /// spot: the extension's smooth cone, attenuation = clamp(cos * angle_scale + angle_offset, 0, 1)^2
    float angle_scale = 0.f, angle_offset = 1.f;
};

/// glTF perspective camera in world space (looks along -Z of its node, +Y up).
struct camera {
    std::string name;
    v3 position{0.f, 0.f, 0.f};
    v3 right{1.f, 0.f, 0.f}, up{0.f, 1.f, 0.f}, forward{0.f, 0.f, -1.f};  ///< orthonormal
    float yfov = 0.6911f;       ///< vertical field of view [rad] (perspective)
    float aspect = 0.f;         ///< 0: from the image size
    float xmag = 0.f, ymag = 0.f;  ///< orthographic: half width and half height of the view (0: perspective)
    bool orthographic() const { return ymag > 0.f; }
};

struct scene {
    std::string path;
    // flattened geometry, world space
    std::vector<v3> positions;
    std::vector<v3> normals;      ///< per vertex, may be empty per vertex range (then (0,0,0))
    std::vector<v2> uv0, uv1;     ///< per vertex, (0,0) where absent
    std::vector<v3> colors;       ///< per vertex COLOR_0 (linear RGB), (1,1,1) where absent
    std::vector<float> alphas;    ///< per vertex COLOR_0 alpha, 1 where absent
    std::vector<v3> tangents;     ///< per vertex TANGENT (unit, world space), 0 where absent
    std::vector<float> tangent_w; ///< its handedness (+-1), 0 where absent
    std::vector<triangle> triangles;
    std::vector<material> materials;
    std::vector<texture> textures;
    std::vector<rect_light> lights;
    std::vector<mesh_emitter> mesh_emitters;  ///< emissive geometry that is not rectangles
    std::vector<punctual_light> punctual_lights;  ///< KHR_lights_punctual
    std::vector<camera> cameras;
    v3 bounds_min{0.f, 0.f, 0.f}, bounds_max{0.f, 0.f, 0.f};
    std::vector<std::string> warnings;
    int emitters_not_rectangles = 0;  ///< emissive primitives (or parts) that became mesh emitters

    /// The shading normal n (unit, on the side of the front geometric normal ng) perturbed by the
    /// material's normal map at barycentric (u, v); n itself without one.
    v3 normal_mapped(const triangle& t, float u, float v, const v3& n, const v3& ng) const;
    /// Whether a ray hitting triangle t at barycentric (u, v) stops there (glTF alphaMode; `xi` in
    /// [0,1) decides blend's coverage); true for opaque materials.
    bool stops(const triangle& t, float u, float v, float xi) const;
    bool has_alpha = false;  ///< some material is not opaque (the ray queries then test each hit)
    /// Texture coordinates (set 0 or 1) of triangle t at barycentric (u, v).
    v2 texcoord(const triangle& t, int set, float u, float v) const;
    /// Emitted radiance of triangle t's material at barycentric (u, v) (weights of corners 1, 2).
    v3 emission_at(const triangle& t, float u, float v) const;
    /// Radiance of a textured light at a point on it (in the triangle nearest to containing it).
    v3 light_radiance_at(const rect_light& L, const v3& point) const;
};

struct load_options {
    float rect_tolerance = 1e-3f;  ///< relative: planarity / closing error of a rectangle's corners
    bool metallic_roughness = false;  ///< decode metallicRoughnessTexture (for --brdf gltf)
};

/// Load a .gltf or .glb. Throws scene_error with a clear message on any invalid input.
scene load_gltf(const std::string& path, const load_options& opt = {});

/// A camera framing the scene bounds, looking along -Z (used when the file has none).
camera frame_bounds(const scene& s, float aspect);

}  // namespace rsr
