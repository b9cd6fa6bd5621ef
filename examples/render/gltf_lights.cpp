// rectsample-render: the lights a glTF node carries: EXT_lights_area rectangles and
// KHR_lights_punctual point, spot and directional lights, in world space.
#include "gltf_lights.hpp"

#include "gltf_read.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace rsr::gltf {

void read_area_light(const tinygltf::Model& m, const tinygltf::Node& node, int ni, const mat4& world, const load_options& opt,
                     emitter_builder& emitters, scene& s) {
    auto ext = node.extensions.find("EXT_lights_area");
    if (ext == node.extensions.end()) return;
    const int li = static_cast<int>(number(ext->second, "light", -1));
    auto root = m.extensions.find("EXT_lights_area");
    const std::string label = node_label(node, ni) + " EXT_lights_area light " + std::to_string(li);
    if (root == m.extensions.end() || !root->second.Has("lights") || !root->second.Get("lights").IsArray())
        throw scene_error(label + ": the root EXT_lights_area.lights array is missing");
    const tinygltf::Value& lights = root->second.Get("lights");
    if (li < 0 || static_cast<size_t>(li) >= lights.ArrayLen()) throw scene_error(label + ": light index out of range");
    const tinygltf::Value& L = lights.Get(li);
    const std::string type = L.Has("type") && L.Get("type").IsString() ? L.Get("type").Get<std::string>() : "";
    if (type != "rect") {
        s.warnings.push_back(label + ": type '" + type + "' not supported (only 'rect'), ignored");
        return;
    }
    v3 color{1.f, 1.f, 1.f};
    if (L.Has("color") && L.Get("color").IsArray() && L.Get("color").ArrayLen() == 3)
        color = {float(L.Get("color").Get(0).GetNumberAsDouble()), float(L.Get("color").Get(1).GetNumberAsDouble()),
                 float(L.Get("color").Get(2).GetNumberAsDouble())};
    const double intensity = number(L, "intensity", number(L, "luminance", 1.0));
    const double size = number(L, "size", 1.0);
    double aspect = 1.0;
    if (L.Has("rect")) aspect = number(L.Get("rect"), "aspect", 1.0);
    aspect = number(L, "aspect", aspect);
    double w = number(L, "width", size), h = number(L, "height", size / aspect);
    if (L.Has("rect")) {
        w = number(L.Get("rect"), "width", w);
        h = number(L.Get("rect"), "height", h);
    }
    const bool two = L.Has("doubleSided") && L.Get("doubleSided").IsBool() && L.Get("doubleSided").Get<bool>();
    if (!(w > 0) || !(h > 0) || !std::isfinite(w) || !std::isfinite(h) || !(intensity >= 0) || !std::isfinite(intensity))
        throw scene_error(label + ": size, aspect and intensity must be finite and positive");
    // edges: local Y then local X, so that cross(edge_x, edge_y) is local -Z (the emitting side)
    const v3 ex = xform_vector(world, {0.f, float(h), 0.f}), ey = xform_vector(world, {float(w), 0.f, 0.f});
    const v3 centre = xform_point(world, {0.f, 0.f, 0.f});
    const v3 corner = centre - ex * 0.5f - ey * 0.5f;
    auto r = rectsample::make_rect(corner, ex, ey,
                                   two ? rectsample::sidedness::two_sided : rectsample::sidedness::one_sided,
                                   opt.rect_tolerance);
    if (!r.ok()) throw scene_error(label + ": " + r.message());
    // with a mirroring transform the cross product flips: keep emitting along the node's -Z
    const v3 minus_z = xform_vector(normal_matrix(world), {0.f, 0.f, -1.f});
    if (rectsample::dot(minus_z, r.value.n) < 0) {
        r = rectsample::make_rect(corner, ey, ex, r.value.two_sided ? rectsample::sidedness::two_sided
                                                                      : rectsample::sidedness::one_sided,
                                  opt.rect_tolerance);
    }
    rect_light rl;
    rl.shape = r.value;
    rl.radiance = color * float(intensity);
    rl.name = label;
    emitters.add_area_light(rl);
}

/// KHR_lights_punctual: a node's point, spot or directional light (tinygltf reads the root's
/// lights into model.lights; the node's reference stays in its extensions).
void read_punctual_light(const tinygltf::Model& m, const tinygltf::Node& node, int ni, const mat4& world, scene& s) {
    auto ext = node.extensions.find("KHR_lights_punctual");
    if (ext == node.extensions.end()) return;
    const int li = static_cast<int>(number(ext->second, "light", -1));
    const std::string label = node_label(node, ni) + " KHR_lights_punctual light " + std::to_string(li);
    if (li < 0 || static_cast<size_t>(li) >= m.lights.size()) throw scene_error(label + ": light index out of range");
    const tinygltf::Light& L = m.lights[static_cast<size_t>(li)];
    punctual_light P;
    P.name = L.name.empty() ? label : label + " '" + L.name + "'";
    if (L.type == "point") P.type = punctual_light::kind::point;
    else if (L.type == "spot") P.type = punctual_light::kind::spot;
    else if (L.type == "directional") P.type = punctual_light::kind::directional;
    else {
        s.warnings.push_back(label + ": type '" + L.type + "' not supported (point, spot, directional), ignored");
        return;
    }
    v3 color{1.f, 1.f, 1.f};
    if (L.color.size() == 3) color = {float(L.color[0]), float(L.color[1]), float(L.color[2])};
    P.intensity = color * float(L.intensity);
    if (!finite3(P.intensity) || !(std::min({P.intensity.x, P.intensity.y, P.intensity.z}) >= 0.f) ||
        !(std::max(L.intensity, 0.0) < double(std::numeric_limits<float>::max())))
        throw scene_error(label + ": color and intensity must be finite and not negative");
    P.position = xform_point(world, {0.f, 0.f, 0.f});
    if (!finite3(P.position)) throw scene_error(label + ": invalid light transform");
    const v3 minus_z = xform_vector(world, {0.f, 0.f, -1.f});
    const float len = rectsample::length(minus_z);
    if (!(len > 0.f) || !std::isfinite(len)) {  // (a node scaled to zero: no direction)
        if (P.type != punctual_light::kind::point) {
            s.warnings.push_back(label + ": the node's transform gives the light no direction, ignored");
            return;
        }
    } else {
        P.direction = minus_z / len;
    }
    if (P.type == punctual_light::kind::spot) {
        const double inner = L.spot.innerConeAngle, outer = L.spot.outerConeAngle;
        if (!(inner >= 0) || !(inner < outer) || !(outer <= 1.5707963267948966))
            throw scene_error(label + ": spot cone angles need 0 <= innerConeAngle < outerConeAngle <= pi/2");
        // the extension's recommended falloff (its README, "Inner and Outer Cone Angles")
        const double scale = 1.0 / std::max(0.001, std::cos(inner) - std::cos(outer));
        P.angle_scale = float(scale);
        P.angle_offset = float(-std::cos(outer) * scale);
    }
    s.punctual_lights.push_back(P);
}

}  // namespace rsr::gltf
