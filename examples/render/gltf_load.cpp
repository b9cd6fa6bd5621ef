// rectsample-render: glTF 2.0 loading (tinygltf) into the flattened world-space scene: the
// file, the node hierarchy and what its nodes carry (meshes' triangles and vertex attributes,
// cameras, lights), and the scene's bounds. Materials, emitters and lights are read by
// gltf_materials.cpp, emitters.cpp and gltf_lights.cpp.
//
// Everything that can be wrong with an input file is checked and reported as a scene_error
// naming the part at fault, so that the renderer never sees NaN geometry, out-of-range
// indices or reads outside a buffer.
#include "scene.hpp"

#include "emitters.hpp"
#include "gltf_lights.hpp"
#include "gltf_materials.hpp"
#include "gltf_read.hpp"
#include "transform.hpp"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace rsr {

namespace gltf {

namespace {

mat4 local_matrix(const tinygltf::Node& n, int index) {
    if (n.matrix.size() == 16) {
        mat4 m;
        for (size_t i = 0; i < 16; ++i) m[i] = n.matrix[i];
        return m;
    }
    if (!n.matrix.empty()) throw scene_error(node_label(n, index) + ": matrix must have 16 numbers");
    mat4 t = identity(), r = identity(), s = identity();
    if (!n.translation.empty()) {
        if (n.translation.size() != 3) throw scene_error(node_label(n, index) + ": translation must have 3 numbers");
        t[12] = n.translation[0];
        t[13] = n.translation[1];
        t[14] = n.translation[2];
    }
    if (!n.rotation.empty()) {
        if (n.rotation.size() != 4) throw scene_error(node_label(n, index) + ": rotation must have 4 numbers");
        double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
        const double len = std::sqrt(x * x + y * y + z * z + w * w);
        if (!(len > 0) || !std::isfinite(len)) throw scene_error(node_label(n, index) + ": invalid rotation quaternion");
        x /= len, y /= len, z /= len, w /= len;
        r = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),     0,
             2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),     0,
             2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y), 0,
             0,                       0,                       0,                       1};
    }
    if (!n.scale.empty()) {
        if (n.scale.size() != 3) throw scene_error(node_label(n, index) + ": scale must have 3 numbers");
        s[0] = n.scale[0];
        s[5] = n.scale[1];
        s[10] = n.scale[2];
    }
    return mul(t, mul(r, s));
}

bool read_file(const std::string& path, std::vector<unsigned char>& data) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return false;
    data.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    return !f.bad();
}

/// Walks the node hierarchy, appending each node's meshes, camera and lights to s.
struct node_walker {
    const tinygltf::Model& m;
    const load_options& opt;
    scene& s;
    emitter_builder emitters;

    void primitive(const tinygltf::Mesh& mesh, int mi, size_t pi, const mat4& world) {
        const tinygltf::Primitive& p = mesh.primitives[pi];
        const std::string label = mesh_label(mesh, mi, pi);
        if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            p.mode != TINYGLTF_MODE_TRIANGLE_FAN && p.mode != -1) {
            s.warnings.push_back(label + ": points/lines primitive skipped");
            return;
        }
        auto pos_it = p.attributes.find("POSITION");
        if (pos_it == p.attributes.end()) throw scene_error(label + ": no POSITION attribute");
        std::vector<v3> pos = read_vec3(m, pos_it->second, label + " POSITION");
        std::vector<v3> nrm;
        if (auto it = p.attributes.find("NORMAL"); it != p.attributes.end()) {
            nrm = read_vec3(m, it->second, label + " NORMAL");
            if (nrm.size() != pos.size()) throw scene_error(label + ": NORMAL count differs from POSITION count");
        }
        std::vector<v2> uv[2];
        for (int k = 0; k < 2; ++k)
            if (auto it = p.attributes.find("TEXCOORD_" + std::to_string(k)); it != p.attributes.end()) {
                uv[k] = read_vec2(m, it->second, label + " TEXCOORD_" + std::to_string(k));
                if (uv[k].size() != pos.size()) throw scene_error(label + ": TEXCOORD count differs from POSITION count");
            }
        std::vector<v3> tan;
        std::vector<float> tan_w;
        if (auto it = p.attributes.find("TANGENT"); it != p.attributes.end()) {
            const accessor_view tv = view_accessor(m, it->second, label + " TANGENT");
            if (tv.components != 4 || tv.count != pos.size())
                throw scene_error(label + ": TANGENT must be VEC4 with one element per vertex");
            for (size_t i = 0; i < tv.count; ++i) {
                tan.push_back({static_cast<float>(read_component(tv, i, 0)), static_cast<float>(read_component(tv, i, 1)),
                               static_cast<float>(read_component(tv, i, 2))});
                tan_w.push_back(read_component(tv, i, 3) < 0 ? -1.f : 1.f);
            }
        }
        std::vector<v3> col;
        std::vector<float> col_alpha;
        if (auto it = p.attributes.find("COLOR_0"); it != p.attributes.end()) {
            col = read_color(m, it->second, label + " COLOR_0", col_alpha);
            if (col.size() != pos.size()) throw scene_error(label + ": COLOR_0 count differs from POSITION count");
        }
        std::vector<std::uint32_t> idx;
        if (p.indices >= 0) {
            idx = read_indices(m, p.indices, label + " indices");
        } else {
            idx.resize(pos.size());
            for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
        }
        for (std::uint32_t i : idx)
            if (i >= pos.size())
                throw scene_error(label + ": index " + std::to_string(i) + " out of range (" + std::to_string(pos.size()) +
                                  " vertices)");
        int material_index = p.material;
        if (material_index < -1 || material_index >= static_cast<int>(m.materials.size()))
            throw scene_error(label + ": material index " + std::to_string(material_index) + " out of range");
        if (material_index < 0) material_index = static_cast<int>(m.materials.size());  // the default material

        const mat4 nm = normal_matrix(world);
        const bool mirrored = det3(world) < 0;
        const auto base = static_cast<std::uint32_t>(s.positions.size());
        for (size_t i = 0; i < pos.size(); ++i) {
            const v3 wp = xform_point(world, pos[i]);
            if (!finite3(pos[i]) || !finite3(wp))
                throw scene_error(label + ": vertex " + std::to_string(i) + " has a NaN or infinite position");
            s.positions.push_back(wp);
            v3 n{0.f, 0.f, 0.f};
            if (!nrm.empty() && finite3(nrm[i])) {
                n = xform_vector(nm, nrm[i]);
                const float l = rectsample::length(n);
                n = l > 0.f && std::isfinite(l) ? n / l : v3{0.f, 0.f, 0.f};
            }
            s.normals.push_back(n);
            s.uv0.push_back(uv[0].empty() ? v2{0.f, 0.f} : uv[0][i]);
            s.uv1.push_back(uv[1].empty() ? v2{0.f, 0.f} : uv[1][i]);
            s.colors.push_back(col.empty() ? v3{1.f, 1.f, 1.f} : col[i]);
            s.alphas.push_back(col_alpha.empty() ? 1.f : col_alpha[i]);
            // tangents move with the node (not as normals); a mirroring transform flips the handedness
            v3 tw{0.f, 0.f, 0.f};
            float ww = 0.f;
            if (!tan.empty() && finite3(tan[i])) {
                tw = xform_vector(world, tan[i]);
                const float l = rectsample::length(tw);
                if (l > 0.f && std::isfinite(l)) tw = tw / l, ww = mirrored ? -tan_w[i] : tan_w[i];
                else tw = {0.f, 0.f, 0.f};
            }
            s.tangents.push_back(tw);
            s.tangent_w.push_back(ww);
        }
        const size_t first = s.triangles.size();
        auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
            if (mirrored) std::swap(b, c);  // glTF: a negative determinant flips the winding
            s.triangles.push_back({{base + a, base + b, base + c}, material_index, -1});
        };
        const int mode = p.mode == -1 ? TINYGLTF_MODE_TRIANGLES : p.mode;
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (idx.size() % 3 != 0) throw scene_error(label + ": triangle index count is not a multiple of 3");
            for (size_t i = 0; i + 2 < idx.size(); i += 3) add(idx[i], idx[i + 1], idx[i + 2]);
        } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            for (size_t i = 0; i + 2 < idx.size(); ++i)
                if (i % 2 == 0) add(idx[i], idx[i + 1], idx[i + 2]);
                else add(idx[i + 1], idx[i], idx[i + 2]);
        } else {
            for (size_t i = 1; i + 1 < idx.size(); ++i) add(idx[0], idx[i], idx[i + 1]);
        }
        const size_t count = s.triangles.size() - first;
        if (count > 0 && !is_black(s.materials[static_cast<size_t>(material_index)].emission))
            emitters.primitive(label, first, count, material_index);
    }

    void camera_node(const tinygltf::Node& node, int ni, const mat4& world) {
        if (node.camera < 0) return;
        if (static_cast<size_t>(node.camera) >= m.cameras.size())
            throw scene_error(node_label(node, ni) + ": camera index out of range");
        const tinygltf::Camera& c = m.cameras[static_cast<size_t>(node.camera)];
        if (c.type != "perspective" && c.type != "orthographic") {
            s.warnings.push_back(node_label(node, ni) + ": camera '" + c.name + "' of type '" + c.type + "' ignored");
            return;
        }
        camera cam;
        cam.name = c.name.empty() ? node.name : c.name;
        cam.position = xform_point(world, {0.f, 0.f, 0.f});
        cam.forward = rectsample::normalize(xform_vector(world, {0.f, 0.f, -1.f}));
        v3 up = xform_vector(world, {0.f, 1.f, 0.f});
        cam.right = rectsample::normalize(rectsample::cross(cam.forward, up));
        cam.up = rectsample::cross(cam.right, cam.forward);
        if (!finite3(cam.position) || !finite3(cam.forward) || !finite3(cam.right))
            throw scene_error(node_label(node, ni) + ": invalid camera transform");
        if (c.type == "orthographic") {  // glTF: xmag, ymag are the half extents of the view (not zero)
            cam.xmag = std::abs(static_cast<float>(c.orthographic.xmag));
            cam.ymag = std::abs(static_cast<float>(c.orthographic.ymag));
            if (!(cam.xmag > 0.f && cam.ymag > 0.f && std::isfinite(cam.xmag) && std::isfinite(cam.ymag)))
                throw scene_error(node_label(node, ni) + ": invalid orthographic camera (xmag, ymag)");
            cam.aspect = cam.xmag / cam.ymag;
        } else {
            cam.yfov = static_cast<float>(c.perspective.yfov);
            cam.aspect = static_cast<float>(c.perspective.aspectRatio);
            if (!(cam.yfov > 0.f && cam.yfov < 3.14f)) throw scene_error(node_label(node, ni) + ": invalid camera (yfov)");
        }
        s.cameras.push_back(cam);
    }

    void traverse(int ni, const mat4& parent, std::vector<char>& on_path, int depth) {
        if (ni < 0 || static_cast<size_t>(ni) >= m.nodes.size())
            throw scene_error("node index " + std::to_string(ni) + " out of range");
        if (on_path[static_cast<size_t>(ni)] || depth > 256) throw scene_error("node hierarchy has a cycle");
        on_path[static_cast<size_t>(ni)] = 1;
        const tinygltf::Node& node = m.nodes[static_cast<size_t>(ni)];
        const mat4 world = mul(parent, local_matrix(node, ni));
        for (double x : world)
            if (!std::isfinite(x)) throw scene_error(node_label(node, ni) + ": transform is not finite");
        if (node.mesh >= 0) {
            if (static_cast<size_t>(node.mesh) >= m.meshes.size())
                throw scene_error(node_label(node, ni) + ": mesh index out of range");
            const tinygltf::Mesh& mesh = m.meshes[static_cast<size_t>(node.mesh)];
            for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) primitive(mesh, node.mesh, pi, world);
        }
        camera_node(node, ni, world);
        read_area_light(m, node, ni, world, opt, emitters, s);
        read_punctual_light(m, node, ni, world, s);
        for (int c : node.children) traverse(c, world, on_path, depth + 1);
        on_path[static_cast<size_t>(ni)] = 0;
    }
};

}  // namespace

}  // namespace gltf

scene load_gltf(const std::string& path, const load_options& opt) {
    std::vector<unsigned char> bytes;
    if (!gltf::read_file(path, bytes)) throw scene_error(path + ": cannot open file");
    if (bytes.empty()) throw scene_error(path + ": file is empty");
    tinygltf::TinyGLTF parser;
    tinygltf::Model model;
    std::string err, warn;
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    std::string base_dir = path.substr(0, path.find_last_of("/\\") == std::string::npos ? 0 : path.find_last_of("/\\"));
    if (base_dir.empty()) base_dir = ".";
    bool ok;
    if (binary)
        ok = parser.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), base_dir);
    else
        ok = parser.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                      static_cast<unsigned>(bytes.size()), base_dir);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
        throw scene_error(path + ": not a valid glTF 2.0 file: " + (err.empty() ? std::string("parse error") : err));
    }
    scene s;
    s.path = path;
    if (!warn.empty()) {
        std::istringstream ws(warn);
        for (std::string line; std::getline(ws, line);)
            if (!line.empty()) s.warnings.push_back("tinygltf: " + line);
    }
    for (const std::string& e : model.extensionsRequired)
        if (e != "KHR_materials_emissive_strength" && e != "EXT_lights_area" && e != "KHR_texture_transform" &&
            e != "KHR_mesh_quantization" && e != "KHR_lights_punctual")
            throw scene_error(path + ": requires unsupported extension " + e);
    for (const auto& b : model.buffers)
        if (b.data.empty() && !b.uri.empty()) throw scene_error(path + ": buffer '" + b.uri + "' could not be loaded");

    gltf::load_materials(model, opt, s);
    gltf::node_walker ld{model, opt, s, emitter_builder(opt, s)};
    std::vector<char> on_path(model.nodes.size(), 0);
    std::vector<int> roots;
    if (model.defaultScene >= 0 && static_cast<size_t>(model.defaultScene) < model.scenes.size())
        roots = model.scenes[static_cast<size_t>(model.defaultScene)].nodes;
    else if (!model.scenes.empty())
        roots = model.scenes[0].nodes;
    else {  // no scene: every node that is nobody's child
        std::vector<char> child(model.nodes.size(), 0);
        for (const auto& n : model.nodes)
            for (int c : n.children)
                if (c >= 0 && static_cast<size_t>(c) < child.size()) child[static_cast<size_t>(c)] = 1;
        for (size_t i = 0; i < model.nodes.size(); ++i)
            if (!child[i]) roots.push_back(static_cast<int>(i));
    }
    for (int r : roots) ld.traverse(r, gltf::identity(), on_path, 0);
    if (s.triangles.empty()) throw scene_error(path + ": the scene has no triangles");
    if (s.positions.size() >= (std::size_t(1) << 31)) throw scene_error(path + ": too many vertices");
    s.bounds_min = s.bounds_max = s.positions[s.triangles[0].v[0]];
    for (const auto& t : s.triangles)
        for (auto v : t.v) {
            s.bounds_min = vmin3(s.bounds_min, s.positions[v]);
            s.bounds_max = vmax3(s.bounds_max, s.positions[v]);
        }
    return s;
}

}  // namespace rsr
