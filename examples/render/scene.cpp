// rectsample-render: glTF 2.0 loading (tinygltf) into the flattened world-space scene.
//
// Everything that can be wrong with an input file is checked here and reported as a
// scene_error naming the part at fault, so that the renderer never sees NaN geometry,
// out-of-range indices or reads outside a buffer.
#include "scene.hpp"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

namespace rsr {

namespace {

using mat4 = std::array<double, 16>;  // column-major, as glTF

mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

mat4 mul(const mat4& a, const mat4& b) {
    mat4 r{};
    for (int c = 0; c < 4; ++c)
        for (int rr = 0; rr < 4; ++rr) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a[static_cast<size_t>(k * 4 + rr)] * b[static_cast<size_t>(c * 4 + k)];
            r[static_cast<size_t>(c * 4 + rr)] = s;
        }
    return r;
}

std::string node_label(const tinygltf::Node& n, int index) {
    return n.name.empty() ? "node #" + std::to_string(index) : "node '" + n.name + "'";
}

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

v3 xform_point(const mat4& m, const v3& p) {
    return {static_cast<float>(m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12]),
            static_cast<float>(m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13]),
            static_cast<float>(m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14])};
}
v3 xform_vector(const mat4& m, const v3& p) {
    return {static_cast<float>(m[0] * p.x + m[4] * p.y + m[8] * p.z),
            static_cast<float>(m[1] * p.x + m[5] * p.y + m[9] * p.z),
            static_cast<float>(m[2] * p.x + m[6] * p.y + m[10] * p.z)};
}
double det3(const mat4& m) {
    return m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) + m[8] * (m[1] * m[6] - m[5] * m[2]);
}
/// Inverse transpose of the upper 3x3 (up to the determinant's magnitude): transforms normals.
mat4 normal_matrix(const mat4& m) {
    mat4 r = identity();
    // cofactor matrix of the 3x3 = det * inverse transpose
    auto a = [&](int row, int col) { return m[static_cast<size_t>(col * 4 + row)]; };
    auto set = [&](int row, int col, double v) { r[static_cast<size_t>(col * 4 + row)] = v; };
    set(0, 0, a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1));
    set(0, 1, a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2));
    set(0, 2, a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
    set(1, 0, a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2));
    set(1, 1, a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0));
    set(1, 2, a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1));
    set(2, 0, a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1));
    set(2, 1, a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2));
    set(2, 2, a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0));
    if (det3(m) < 0)
        for (double& x : r) x = -x;
    // divided by its largest entry (only directions matter): for a node scaled by 1e10 the
    // cofactors are 1e20, and a float normal of that length overflows when normalised
    double big = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) big = std::max(big, std::abs(r[static_cast<size_t>(j * 4 + i)]));
    if (big > 0 && std::isfinite(big))
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) r[static_cast<size_t>(j * 4 + i)] /= big;
    r[15] = 1;
    return r;
}

bool finite3(const v3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// ---------------------------------------------------------------------------
// bounds-checked accessor reads
struct accessor_view {
    const unsigned char* data = nullptr;
    size_t stride = 0, count = 0;
    int component_type = 0, components = 0;
    bool normalized = false;
    std::shared_ptr<std::vector<unsigned char>> dense;  ///< owns `data` when the accessor had to be built
};

int component_size(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

int type_components(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        default: return 0;
    }
}

double read_component(const accessor_view& v, size_t i, int c);

/// Bytes [offset, offset + need) of bufferView `index`, bounds-checked against the view and its buffer.
const unsigned char* view_bytes(const tinygltf::Model& m, int index, std::uint64_t offset, std::uint64_t need,
                                const std::string& name) {
    if (index < 0 || static_cast<size_t>(index) >= m.bufferViews.size())
        throw scene_error(name + ": bufferView " + std::to_string(index) + " missing or out of range");
    const tinygltf::BufferView& bv = m.bufferViews[static_cast<size_t>(index)];
    if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= m.buffers.size())
        throw scene_error(name + ": buffer " + std::to_string(bv.buffer) + " out of range");
    const tinygltf::Buffer& b = m.buffers[static_cast<size_t>(bv.buffer)];
    const std::uint64_t view_end = static_cast<std::uint64_t>(bv.byteOffset) + bv.byteLength;
    if (view_end > b.data.size())
        throw scene_error(name + ": bufferView #" + std::to_string(index) + " extends past the end of buffer #" +
                          std::to_string(bv.buffer) + " (" + std::to_string(view_end) + " > " +
                          std::to_string(b.data.size()) + " bytes)");
    if (offset + need > bv.byteLength)
        throw scene_error(name + ": needs " + std::to_string(offset + need) + " bytes but its bufferView has " +
                          std::to_string(bv.byteLength));
    return b.data.data() + bv.byteOffset + offset;
}

accessor_view view_accessor(const tinygltf::Model& m, int index, const std::string& what) {
    if (index < 0 || static_cast<size_t>(index) >= m.accessors.size())
        throw scene_error(what + ": accessor index " + std::to_string(index) + " out of range (" +
                          std::to_string(m.accessors.size()) + " accessors)");
    const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(index)];
    const std::string name = what + " (accessor #" + std::to_string(index) + ")";
    const int csize = component_size(a.componentType), ncomp = type_components(a.type);
    if (csize == 0 || ncomp == 0) throw scene_error(name + ": unsupported component type or element type");
    const std::uint64_t elem = static_cast<std::uint64_t>(csize) * static_cast<std::uint64_t>(ncomp);
    const std::uint64_t count = a.count;
    if (count > (std::uint64_t(1) << 40) / elem) throw scene_error(name + ": absurd element count");
    accessor_view v;
    v.count = static_cast<size_t>(count);
    v.component_type = a.componentType;
    v.components = ncomp;
    v.normalized = a.normalized;
    if (a.bufferView >= 0) {
        if (static_cast<size_t>(a.bufferView) >= m.bufferViews.size())
            throw scene_error(name + ": bufferView " + std::to_string(a.bufferView) + " missing or out of range");
        const tinygltf::BufferView& bv = m.bufferViews[static_cast<size_t>(a.bufferView)];
        const std::uint64_t stride = bv.byteStride ? static_cast<std::uint64_t>(bv.byteStride) : elem;
        if (stride < elem) throw scene_error(name + ": byteStride smaller than the element");
        if (count > 0 && count > (std::uint64_t(1) << 40) / stride) throw scene_error(name + ": absurd element count");
        const std::uint64_t need = static_cast<std::uint64_t>(a.byteOffset) + (count > 0 ? stride * (count - 1) + elem : 0);
        if (need > bv.byteLength)
            throw scene_error(name + ": " + std::to_string(count) + " elements need " + std::to_string(need) +
                              " bytes but its bufferView has " + std::to_string(bv.byteLength));
        v.data = view_bytes(m, a.bufferView, 0, need, name) + a.byteOffset;
        v.stride = static_cast<size_t>(stride);
    }
    if (a.bufferView >= 0 && !a.sparse.isSparse) return v;
    // glTF: no bufferView means zeros; a sparse accessor replaces some elements of its base.
    // Either way the elements are copied into a dense array owned by the view.
    v.dense = std::make_shared<std::vector<unsigned char>>(static_cast<size_t>(count * elem), 0);
    unsigned char* out = v.dense->data();
    if (v.data)
        for (size_t i = 0; i < v.count; ++i) std::memcpy(out + i * elem, v.data + i * v.stride, static_cast<size_t>(elem));
    if (a.sparse.isSparse) {
        const auto n = static_cast<std::uint64_t>(a.sparse.count);
        const int itype = a.sparse.indices.componentType, isize = component_size(itype);
        if (a.sparse.count < 1 || n > count) throw scene_error(name + ": sparse count out of range");
        if (itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            throw scene_error(name + ": sparse indices must be unsigned integers");
        const unsigned char* ip = view_bytes(m, a.sparse.indices.bufferView, static_cast<std::uint64_t>(a.sparse.indices.byteOffset),
                                             n * static_cast<std::uint64_t>(isize), name + " sparse indices");
        const unsigned char* vp = view_bytes(m, a.sparse.values.bufferView, static_cast<std::uint64_t>(a.sparse.values.byteOffset),
                                             n * elem, name + " sparse values");
        accessor_view iv;
        iv.data = ip;
        iv.stride = static_cast<size_t>(isize);
        iv.count = static_cast<size_t>(n);
        iv.component_type = itype;
        iv.components = 1;
        for (size_t k = 0; k < iv.count; ++k) {
            const double at = read_component(iv, k, 0);
            if (!(at < double(count)))
                throw scene_error(name + ": sparse index " + std::to_string(static_cast<std::uint64_t>(at)) + " out of range (" +
                                  std::to_string(count) + " elements)");
            std::memcpy(out + static_cast<size_t>(at) * elem, vp + k * elem, static_cast<size_t>(elem));
        }
    }
    v.data = out;
    v.stride = static_cast<size_t>(elem);
    return v;
}

double read_component(const accessor_view& v, size_t i, int c) {
    const unsigned char* p = v.data + i * v.stride + static_cast<size_t>(c * component_size(v.component_type));
    switch (v.component_type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return v.normalized ? p[0] / 255.0 : p[0];
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const auto x = static_cast<signed char>(p[0]);
            return v.normalized ? std::max(x / 127.0, -1.0) : x;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t x;
            std::memcpy(&x, p, 2);
            return v.normalized ? x / 65535.0 : x;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t x;
            std::memcpy(&x, p, 2);
            return v.normalized ? std::max(x / 32767.0, -1.0) : x;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t x;
            std::memcpy(&x, p, 4);
            return x;
        }
        case TINYGLTF_COMPONENT_TYPE_INT: {
            std::int32_t x;
            std::memcpy(&x, p, 4);
            return x;
        }
        default: return 0;
    }
}

std::vector<v3> read_vec3(const tinygltf::Model& m, int index, const std::string& what) {
    const accessor_view v = view_accessor(m, index, what);
    if (v.components != 3) throw scene_error(what + ": expected a VEC3 accessor");
    std::vector<v3> out(v.count);
    for (size_t i = 0; i < v.count; ++i)
        out[i] = {static_cast<float>(read_component(v, i, 0)), static_cast<float>(read_component(v, i, 1)),
                  static_cast<float>(read_component(v, i, 2))};
    return out;
}

std::vector<v2> read_vec2(const tinygltf::Model& m, int index, const std::string& what) {
    const accessor_view v = view_accessor(m, index, what);
    if (v.components != 2) throw scene_error(what + ": expected a VEC2 accessor");
    std::vector<v2> out(v.count);
    for (size_t i = 0; i < v.count; ++i)
        out[i] = {static_cast<float>(read_component(v, i, 0)), static_cast<float>(read_component(v, i, 1))};
    return out;
}

/// COLOR_0: VEC3 or VEC4 (alpha ignored), float or normalized unsigned byte / short; linear RGB.
std::vector<v3> read_color(const tinygltf::Model& m, int index, const std::string& what, std::vector<float>& alpha) {
    const accessor_view v = view_accessor(m, index, what);
    const bool type_ok = v.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                         (v.normalized && (v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                           v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
    if ((v.components != 3 && v.components != 4) || !type_ok)
        throw scene_error(what + ": expected a VEC3 or VEC4 accessor of floats or normalized unsigned bytes/shorts");
    std::vector<v3> out(v.count);
    for (size_t i = 0; i < v.count; ++i) {
        v3 c{static_cast<float>(read_component(v, i, 0)), static_cast<float>(read_component(v, i, 1)),
             static_cast<float>(read_component(v, i, 2))};
        if (!finite3(c)) throw scene_error(what + ": colour " + std::to_string(i) + " is not finite");
        out[i] = vmax3(vmin3(c, {1.f, 1.f, 1.f}), {0.f, 0.f, 0.f});
    }
    alpha.assign(v.count, 1.f);
    if (v.components == 4)
        for (size_t i = 0; i < v.count; ++i) {
            const float a = static_cast<float>(read_component(v, i, 3));
            alpha[i] = std::isfinite(a) ? std::max(0.f, std::min(1.f, a)) : 1.f;
        }
    return out;
}

std::vector<std::uint32_t> read_indices(const tinygltf::Model& m, int index, const std::string& what) {
    const accessor_view v = view_accessor(m, index, what);
    if (v.components != 1 || v.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT || v.normalized)
        throw scene_error(what + ": indices must be unsigned integer scalars");
    std::vector<std::uint32_t> out(v.count);
    for (size_t i = 0; i < v.count; ++i) {
        const double x = read_component(v, i, 0);
        if (x < 0) throw scene_error(what + ": negative index");
        out[i] = static_cast<std::uint32_t>(x);
    }
    return out;
}

double number(const tinygltf::Value& v, const char* key, double fallback) {
    if (!v.IsObject() || !v.Has(key)) return fallback;
    const tinygltf::Value& x = v.Get(key);
    return x.IsNumber() ? x.GetNumberAsDouble() : fallback;
}

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

/// The image as a texture: colour channels from sRGB (base colour, emission) or as stored (srgb
/// false: normal maps), alpha as stored.
texture decode_texture(const tinygltf::Image& img, const std::string& what, bool srgb) {
    if (img.width <= 0 || img.height <= 0 || img.component < 1 || img.component > 4 ||
        (img.bits != 8 && img.bits != 16))
        throw scene_error(what + ": image could not be decoded (unsupported format)");
    const size_t bpc = static_cast<size_t>(img.bits / 8);
    const size_t n = static_cast<size_t>(img.width) * static_cast<size_t>(img.height);
    if (img.image.size() < n * static_cast<size_t>(img.component) * bpc) throw scene_error(what + ": image data truncated");
    texture t;
    t.width = img.width;
    t.height = img.height;
    t.rgb.resize(n * 3);
    const auto comps = static_cast<size_t>(img.component);
    auto stored = [&](size_t i, size_t ch) {  // channel ch of texel i as stored, in [0, 1]
        const size_t off = (i * comps + ch) * bpc;
        if (bpc == 1) return static_cast<float>(img.image[off]) / 255.f;
        std::uint16_t x;
        std::memcpy(&x, &img.image[off], 2);
        return static_cast<float>(x) / 65535.f;
    };
    // colour through a 256-entry table for 8-bit images
    std::array<float, 256> lut{};
    auto transfer = [srgb](float x) { return srgb ? srgb_to_linear(x) : x; };
    for (int i = 0; i < 256; ++i) lut[static_cast<size_t>(i)] = transfer(static_cast<float>(i) / 255.f);
    for (size_t i = 0; i < n; ++i)
        for (size_t c = 0; c < 3; ++c) {
            // 1 or 2 components: grey (+ alpha): replicate the grey channel
            const size_t ch = comps <= 2 ? 0 : std::min(c, comps - 1);
            t.rgb[i * 3 + c] = bpc == 1 ? lut[img.image[(i * comps + ch) * bpc]] : transfer(stored(i, ch));
        }
    if (comps == 2 || comps == 4) {  // alpha is linear
        t.alpha.resize(n);
        for (size_t i = 0; i < n; ++i) t.alpha[i] = stored(i, comps - 1);
    }
    return t;
}

/// Cell of coordinate c in [0, 1] on a grid of n cells, clamped (as a float: no cast of a value
/// out of int's range).
int grid_cell(float c, int n) { return static_cast<int>(std::max(0.f, std::min(float(n - 1), std::floor(c * float(n))))); }

std::string mesh_label(const tinygltf::Mesh& mesh, int mi, size_t pi) {
    std::string s = mesh.name.empty() ? "mesh #" + std::to_string(mi) : "mesh '" + mesh.name + "'";
    return s + " primitive " + std::to_string(pi);
}

struct loader {
    const tinygltf::Model& m;
    const load_options& opt;
    scene& s;
    std::map<std::pair<int, bool>, int> texture_of_image;  ///< (image, decoded from sRGB) -> texture
    std::vector<int> camera_nodes;

    int texture_for(int tex_index, const std::string& what, bool srgb = true) {
        if (tex_index < 0) return -1;
        if (static_cast<size_t>(tex_index) >= m.textures.size())
            throw scene_error(what + ": texture index " + std::to_string(tex_index) + " out of range");
        const int src = m.textures[static_cast<size_t>(tex_index)].source;
        if (src < 0 || static_cast<size_t>(src) >= m.images.size())
            throw scene_error(what + ": texture #" + std::to_string(tex_index) + " has no valid image source");
        auto it = texture_of_image.find({src, srgb});
        if (it != texture_of_image.end()) return it->second;
        s.textures.push_back(decode_texture(m.images[static_cast<size_t>(src)], what + " image #" + std::to_string(src), srgb));
        const int id = static_cast<int>(s.textures.size()) - 1;
        texture_of_image[{src, srgb}] = id;
        return id;
    }

    /// The glTF sampler of texture reference `ti` and its KHR_texture_transform (whose texCoord,
    /// when present, overrides the reference's).
    texture_sampler sampler_for(const tinygltf::TextureInfo& ti, int& texcoord, const std::string& what) const {
        texture_sampler r;
        const int si = m.textures[static_cast<size_t>(ti.index)].sampler;
        if (si >= 0) {
            if (static_cast<size_t>(si) >= m.samplers.size())
                throw scene_error(what + ": sampler index " + std::to_string(si) + " out of range");
            const tinygltf::Sampler& smp = m.samplers[static_cast<size_t>(si)];
            auto wrap = [](int w) {
                if (w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return texture_sampler::wrap::clamp;
                if (w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return texture_sampler::wrap::mirror;
                return texture_sampler::wrap::repeat;
            };
            r.wrap_s = wrap(smp.wrapS);
            r.wrap_t = wrap(smp.wrapT);
            r.nearest = smp.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
        }
        auto ext = ti.extensions.find("KHR_texture_transform");
        if (ext != ti.extensions.end()) {
            const tinygltf::Value& x = ext->second;
            auto pair = [&](const char* key, double a, double b) {
                std::array<double, 2> v{a, b};
                if (x.Has(key)) {
                    const tinygltf::Value& arr = x.Get(key);
                    if (!arr.IsArray() || arr.ArrayLen() != 2 || !arr.Get(0).IsNumber() || !arr.Get(1).IsNumber())
                        throw scene_error(what + ": KHR_texture_transform." + key + " must be two numbers");
                    v = {arr.Get(0).GetNumberAsDouble(), arr.Get(1).GetNumberAsDouble()};
                }
                return v;
            };
            const std::array<double, 2> off = pair("offset", 0.0, 0.0), sc = pair("scale", 1.0, 1.0);
            const double rot = number(x, "rotation", 0.0);
            if (!std::isfinite(off[0]) || !std::isfinite(off[1]) || !std::isfinite(sc[0]) || !std::isfinite(sc[1]) ||
                !std::isfinite(rot))
                throw scene_error(what + ": KHR_texture_transform has a non-finite value");
            // the extension's matrix: translation(offset) x rotation(rotation) x scale(scale),
            // rotation = ((cos, sin), (-sin, cos)) acting on (u, v)
            const double c = std::cos(rot), sn = std::sin(rot);
            const double mm[6] = {c * sc[0], sn * sc[1], off[0], -sn * sc[0], c * sc[1], off[1]};
            for (int k = 0; k < 6; ++k) r.m[k] = static_cast<float>(mm[k]);
            if (x.Has("texCoord") && x.Get("texCoord").IsInt()) texcoord = x.Get("texCoord").GetNumberAsInt();
        }
        return r;
    }

    void load_materials() {
        for (size_t i = 0; i < m.materials.size(); ++i) {
            const tinygltf::Material& gm = m.materials[i];
            material mat;
            mat.name = gm.name.empty() ? "material #" + std::to_string(i) : gm.name;
            const auto& bc = gm.pbrMetallicRoughness.baseColorFactor;
            if (bc.size() >= 3) mat.base_color = {float(bc[0]), float(bc[1]), float(bc[2])};
            mat.base_color = vmax3(vmin3(mat.base_color, {1.f, 1.f, 1.f}), {0.f, 0.f, 0.f});
            if (bc.size() >= 4) mat.alpha_factor = std::max(0.f, std::min(1.f, float(bc[3])));
            if (!std::isfinite(mat.alpha_factor)) throw scene_error("material '" + mat.name + "': baseColorFactor alpha is not finite");
            if (gm.alphaMode == "MASK") mat.alpha = material::alpha_mode::mask;
            else if (gm.alphaMode == "BLEND") mat.alpha = material::alpha_mode::blend;
            mat.alpha_cutoff = static_cast<float>(gm.alphaCutoff);
            if (!std::isfinite(mat.alpha_cutoff)) throw scene_error("material '" + mat.name + "': alphaCutoff is not finite");
            s.has_alpha = s.has_alpha || mat.alpha != material::alpha_mode::opaque;
            const tinygltf::TextureInfo& bt = gm.pbrMetallicRoughness.baseColorTexture;
            mat.base_texture = texture_for(bt.index, "material '" + mat.name + "'");
            mat.base_texcoord = bt.texCoord;
            if (mat.base_texture >= 0)
                mat.base_sampler = sampler_for(bt, mat.base_texcoord, "material '" + mat.name + "' baseColorTexture");
            double strength = 1.0;
            auto ext = gm.extensions.find("KHR_materials_emissive_strength");
            if (ext != gm.extensions.end()) strength = number(ext->second, "emissiveStrength", 1.0);
            if (gm.emissiveFactor.size() == 3)
                mat.emission = {float(gm.emissiveFactor[0] * strength), float(gm.emissiveFactor[1] * strength),
                                float(gm.emissiveFactor[2] * strength)};
            if (!finite3(mat.emission) || !finite3(mat.base_color) || mat.emission.x < 0 || mat.emission.y < 0 ||
                mat.emission.z < 0)
                throw scene_error("material '" + mat.name + "': emission or base colour is not finite and >= 0");
            const auto& pmr = gm.pbrMetallicRoughness;
            mat.metallic = static_cast<float>(pmr.metallicFactor);
            mat.roughness = static_cast<float>(pmr.roughnessFactor);
            if (!std::isfinite(mat.metallic) || !std::isfinite(mat.roughness))
                throw scene_error("material '" + mat.name + "': metallicFactor or roughnessFactor is not finite");
            mat.metallic = std::max(0.f, std::min(1.f, mat.metallic));
            mat.roughness = std::max(0.f, std::min(1.f, mat.roughness));
            if (opt.metallic_roughness && pmr.metallicRoughnessTexture.index >= 0) {  // (linear)
                const std::string mt = "material '" + mat.name + "' metallicRoughnessTexture";
                mat.mr_texture = texture_for(pmr.metallicRoughnessTexture.index, mt, false);
                mat.mr_texcoord = pmr.metallicRoughnessTexture.texCoord;
                mat.mr_sampler = sampler_for(pmr.metallicRoughnessTexture, mat.mr_texcoord, mt);
            }
            if (gm.normalTexture.index >= 0) {  // (linear: not decoded from sRGB)
                const std::string nt = "material '" + mat.name + "' normalTexture";
                mat.normal_texture = texture_for(gm.normalTexture.index, nt, false);
                mat.normal_texcoord = gm.normalTexture.texCoord;
                tinygltf::TextureInfo ti;
                ti.index = gm.normalTexture.index;
                ti.texCoord = gm.normalTexture.texCoord;
                ti.extensions = gm.normalTexture.extensions;
                mat.normal_sampler = sampler_for(ti, mat.normal_texcoord, nt);
                mat.normal_scale = static_cast<float>(gm.normalTexture.scale);
                if (!std::isfinite(mat.normal_scale)) throw scene_error(nt + ": scale is not finite");
            }
            if (gm.emissiveTexture.index >= 0 && !is_black(mat.emission)) {  // (sRGB, like the base colour)
                mat.emissive_texture = texture_for(gm.emissiveTexture.index, "material '" + mat.name + "' emissiveTexture");
                mat.emissive_texcoord = gm.emissiveTexture.texCoord;
                mat.emissive_sampler =
                    sampler_for(gm.emissiveTexture, mat.emissive_texcoord, "material '" + mat.name + "' emissiveTexture");
            }
            mat.double_sided = gm.doubleSided;
            s.materials.push_back(mat);
        }
        // default material for primitives without one (glTF: white-ish diffuse)
        material def;
        def.name = "(default)";
        s.materials.push_back(def);
    }

    void add_light_triangles(const rect_light& L, int light_index) {
        material mat;
        mat.name = "(EXT_lights_area " + L.name + ")";
        mat.base_color = {0.f, 0.f, 0.f};
        mat.emission = L.radiance;
        mat.double_sided = L.shape.two_sided;
        s.materials.push_back(mat);
        const auto base = static_cast<std::uint32_t>(s.positions.size());
        for (int i = 0; i < 4; ++i) {
            s.positions.push_back(L.shape.corner(i));
            s.normals.push_back(L.shape.n);
            s.uv0.push_back({0.f, 0.f});
            s.uv1.push_back({0.f, 0.f});
            s.colors.push_back({1.f, 1.f, 1.f});
            s.alphas.push_back(1.f);
            s.tangents.push_back({0.f, 0.f, 0.f});
            s.tangent_w.push_back(0.f);
        }
        const auto mi = static_cast<std::int32_t>(s.materials.size() - 1);
        s.triangles.push_back({{base, base + 1, base + 2}, mi, light_index});
        s.triangles.push_back({{base, base + 2, base + 3}, mi, light_index});
    }

    /// Emissive primitive -> rectangle light(s), or a warning for what is not a rectangle. Two
    /// triangles are checked as one quad (a broken quad is an error); any other triangulation is
    /// cut into planar pieces, each of which becomes a light if it tiles a rectangle.
    void emitter(const std::string& label, size_t first_tri, size_t tri_count, int material_index) {
        const material& mat = s.materials[static_cast<size_t>(material_index)];
        double area = 0, extent = 0;
        for (size_t t = first_tri; t < first_tri + tri_count; ++t) {
            const auto& tr = s.triangles[t];
            const v3 a = s.positions[tr.v[0]], b = s.positions[tr.v[1]], c = s.positions[tr.v[2]];
            area += 0.5 * triangle_normal(a, b, c).twice_area;
            extent = std::max({extent, point_distance(a, b), point_distance(a, c)});
        }
        // relative to the primitive's own size (collinear or coincident corners), not in scene
        // units: a light of a millionth of a unit is a light
        if (!(area > 1e-12 * extent * extent) || !(area > 0))
            throw scene_error(label + ": emissive geometry has zero area");
        if (tri_count != 2) {
            planar_pieces(label, first_tri, tri_count, material_index, extent);
            return;
        }
        // the two triangles must share one edge and have 4 distinct corners
        const float tol = opt.rect_tolerance * static_cast<float>(extent);
        const auto& A = s.triangles[first_tri];
        const auto& B = s.triangles[first_tri + 1];
        auto same = [&](std::uint32_t i, std::uint32_t j) {
            return rectsample::length(s.positions[i] - s.positions[j]) <= tol;
        };
        auto in_b = [&](std::uint32_t i) { return same(i, B.v[0]) || same(i, B.v[1]) || same(i, B.v[2]); };
        int shared_edge = -1;
        for (int e = 0; e < 3; ++e)
            if (in_b(A.v[e]) && in_b(A.v[(e + 1) % 3]) && !in_b(A.v[(e + 2) % 3])) shared_edge = e;
        int d = -1;
        for (int k = 0; k < 3; ++k)
            if (!same(B.v[k], A.v[0]) && !same(B.v[k], A.v[1]) && !same(B.v[k], A.v[2])) d = k;
        if (shared_edge < 0 || d < 0) {
            s.warnings.push_back(label + ": emissive triangles do not form a quad: light-sampled by area as a mesh");
            add_mesh_emitter(label, {first_tri, first_tri + 1}, mat);
            return;
        }
        const auto e = static_cast<size_t>(shared_edge);
        // cycle A[e], d, A[e+1], A[e+2] keeps A's winding (its geometric front face)
        const v3 c0 = s.positions[A.v[e]], c1 = s.positions[B.v[static_cast<size_t>(d)]],
                 c2 = s.positions[A.v[(e + 1) % 3]], c3 = s.positions[A.v[(e + 2) % 3]];
        const rectsample::sidedness sides =
            mat.double_sided ? rectsample::sidedness::two_sided : rectsample::sidedness::one_sided;
        const auto r = rectsample::make_rect_from_corners(c0, c1, c2, c3, sides, opt.rect_tolerance);
        if (r.status == rectsample::rect_status::not_planar || r.status == rectsample::rect_status::degenerate ||
            r.status == rectsample::rect_status::not_finite)
            throw scene_error(label + ": emissive quad cannot be a rectangle light: " + r.message());
        if (!r.ok()) {
            s.warnings.push_back(label + ": emissive quad is not a rectangle (" + r.message() +
                                 "): light-sampled by area as a mesh");
            add_mesh_emitter(label, {first_tri, first_tri + 1}, mat);
            return;
        }
        // the rectangle's normal must agree with triangle A's geometric normal
        const v3 na = rectsample::cross(s.positions[A.v[1]] - s.positions[A.v[0]], s.positions[A.v[2]] - s.positions[A.v[0]]);
        if (!add_rect_light(label, {c0, c1, c2, c3}, na, mat, {first_tri, first_tri + 1}))
            throw scene_error(label + ": internal error: rectangle orientation");
    }

    /// Emissive triangles that are not rectangles -> one mesh emitter, sampled by area (scene.hpp).
    void add_mesh_emitter(const std::string& label, const std::vector<size_t>& tris, const material& mat) {
        mesh_emitter E;
        E.name = label;
        E.two_sided = mat.double_sided;
        const float inf = std::numeric_limits<float>::infinity();
        E.bounds_min = {inf, inf, inf};
        E.bounds_max = {-inf, -inf, -inf};
        double acc = 0;
        for (size_t t : tris) {
            const auto& tr = s.triangles[t];
            const triangle_frame f = triangle_normal(s.positions[tr.v[0]], s.positions[tr.v[1]], s.positions[tr.v[2]]);
            if (!(f.twice_area > 0)) continue;  // (emits nothing)
            acc += 0.5 * f.twice_area;
            for (std::uint32_t v : tr.v) {
                E.bounds_min = vmin3(E.bounds_min, s.positions[v]);
                E.bounds_max = vmax3(E.bounds_max, s.positions[v]);
            }
            E.tris.push_back(static_cast<std::uint32_t>(t));
            E.cdf.push_back(acc);
            E.normals.push_back(f.n);
        }
        ++s.emitters_not_rectangles;
        if (!(acc > 0) || !std::isfinite(acc)) return;
        for (double& c : E.cdf) c /= acc;
        E.cdf.back() = 1;
        E.area = acc;
        const auto ei = static_cast<std::int32_t>(s.mesh_emitters.size());
        for (std::uint32_t t : E.tris) s.triangles[t].emitter = ei;
        s.mesh_emitters.push_back(std::move(E));
    }

    /// A light from corners c0..c3 in cycle order, facing the side of `normal`; false if they do
    /// not make one within the tolerance.
    bool add_rect_light(const std::string& name, std::array<v3, 4> c, const v3& normal, const material& mat,
                        const std::vector<size_t>& tris) {
        const rectsample::sidedness sides =
            mat.double_sided ? rectsample::sidedness::two_sided : rectsample::sidedness::one_sided;
        auto r = rectsample::make_rect_from_corners(c[0], c[1], c[2], c[3], sides, opt.rect_tolerance);
        if (r.ok() && rectsample::dot(r.value.n, normal) < 0)  // the other cycle: the triangles' front face
            r = rectsample::make_rect_from_corners(c[0], c[3], c[2], c[1], sides, opt.rect_tolerance);
        if (!r.ok() || !(rectsample::dot(r.value.n, normal) > 0)) return false;
        rect_light L;
        L.shape = r.value;
        L.radiance = mat.emission;
        L.name = name;
        if (mat.emissive_texture >= 0) bin_triangles(L, tris);
        const auto li = static_cast<std::int32_t>(s.lights.size());
        s.lights.push_back(L);
        for (size_t t : tris) s.triangles[t].light = li;
        return true;
    }

    /// A textured light's triangles, binned over its rectangle (rect_light::cell_start).
    void bin_triangles(rect_light& L, const std::vector<size_t>& tris) const {
        for (size_t t : tris) L.textured_triangles.push_back(static_cast<std::uint32_t>(t));
        const int n = std::max(1, std::min(64, static_cast<int>(std::sqrt(double(tris.size())))));
        L.cells = n;
        std::vector<std::vector<std::uint32_t>> bins(static_cast<size_t>(n * n));
        for (size_t t : tris) {
            float lo[2] = {1.f, 1.f}, hi[2] = {0.f, 0.f};
            for (std::uint32_t v : s.triangles[t].v) {
                const v3 d = s.positions[v] - L.shape.s;
                const float c[2] = {rectsample::dot(d, L.shape.ux) / L.shape.lx, rectsample::dot(d, L.shape.uy) / L.shape.ly};
                for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
            }
            const float pad = 1e-4f;  // triangles on a cell's border belong to both
            for (int j = grid_cell(lo[1] - pad, n); j <= grid_cell(hi[1] + pad, n); ++j)
                for (int i = grid_cell(lo[0] - pad, n); i <= grid_cell(hi[0] + pad, n); ++i)
                    bins[static_cast<size_t>(j * n + i)].push_back(static_cast<std::uint32_t>(t));
        }
        L.cell_start.push_back(0);
        for (const auto& b : bins) {
            L.cell_tris.insert(L.cell_tris.end(), b.begin(), b.end());
            L.cell_start.push_back(static_cast<std::uint32_t>(L.cell_tris.size()));
        }
    }

    /// Any triangulation of emissive geometry: triangles joined where they share a corner and
    /// face the same way (a subdivided panel, several panels, the faces of a box); each such
    /// planar piece is a light if its triangles tile their convex hull and that hull is a rectangle.
    void planar_pieces(const std::string& label, size_t first_tri, size_t tri_count, int material_index, double extent) {
        const material& mat = s.materials[static_cast<size_t>(material_index)];
        const double tol = double(opt.rect_tolerance) * extent;  // corners closer than this are one
        // 1. merge corners within tol (a hash grid of cell tol: neighbours are in the 27 cells around)
        std::map<std::array<long long, 3>, std::vector<std::uint32_t>> grid;
        std::map<std::uint32_t, std::uint32_t> rep;  // vertex -> its representative
        auto cell = [&](const v3& q, int dx, int dy, int dz) {  // (clamped: far from the origin, cells merge)
            auto c = [&](float x) { return static_cast<long long>(std::max(-4e18, std::min(4e18, std::floor(double(x) / tol)))); };
            return std::array<long long, 3>{c(q.x) + dx, c(q.y) + dy, c(q.z) + dz};
        };
        auto representative = [&](std::uint32_t v) {
            const auto it = rep.find(v);
            if (it != rep.end()) return it->second;
            const v3 q = s.positions[v];
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dz = -1; dz <= 1; ++dz) {
                        const auto g = grid.find(cell(q, dx, dy, dz));
                        if (g == grid.end()) continue;
                        for (std::uint32_t w : g->second)
                            if (double(rectsample::length(s.positions[w] - q)) <= tol) return rep[v] = w;
                    }
            grid[cell(q, 0, 0, 0)].push_back(v);
            return rep[v] = v;
        };
        // 2. unit normals (zero-area triangles emit nothing and join nothing)
        std::vector<v3> normal(tri_count);
        std::vector<bool> flat(tri_count, false);
        std::map<std::uint32_t, std::vector<size_t>> at;  // representative corner -> triangles
        for (size_t k = 0; k < tri_count; ++k) {
            const auto& tr = s.triangles[first_tri + k];
            const v3 a = s.positions[tr.v[0]], b = s.positions[tr.v[1]], c = s.positions[tr.v[2]];
            const triangle_frame f = triangle_normal(a, b, c);
            flat[k] = !(f.twice_area > 1e-12 * extent * extent);
            normal[k] = flat[k] ? v3{0.f, 0.f, 0.f} : f.n;
            if (flat[k]) continue;
            for (int e = 0; e < 3; ++e) at[representative(tr.v[e])].push_back(k);
        }
        // 3. pieces: union of triangles sharing a corner with parallel normals of the same orientation
        std::vector<size_t> parent(tri_count);
        for (size_t k = 0; k < tri_count; ++k) parent[k] = k;
        auto root = [&](size_t k) {  // (iterative, halving the path: no recursion depth on big meshes)
            while (parent[k] != k) k = parent[k] = parent[parent[k]];
            return k;
        };
        const float parallel = 1.f - opt.rect_tolerance;
        for (const auto& corner : at)
            for (size_t i = 0; i < corner.second.size(); ++i)
                for (size_t j = i + 1; j < corner.second.size(); ++j) {
                    const size_t a = corner.second[i], b = corner.second[j];
                    if (rectsample::dot(normal[a], normal[b]) >= parallel) parent[root(a)] = root(b);
                }
        std::map<size_t, std::vector<size_t>> pieces;  // root -> triangles (in file order)
        for (size_t k = 0; k < tri_count; ++k)
            if (!flat[k]) pieces[root(k)].push_back(k);
        // 4. each piece: planar, tiling its convex hull, and the hull a rectangle
        size_t not_rect = 0, index = 0;
        std::vector<size_t> rest;  // the triangles of the pieces that are not rectangles
        for (const auto& piece : pieces) {
            ++index;
            std::vector<size_t> tris;
            for (size_t k : piece.second) tris.push_back(first_tri + k);
            const std::string name = pieces.size() == 1 ? label : label + " piece " + std::to_string(index);
            if (!rect_piece(name, tris, mat)) {
                ++not_rect;
                rest.insert(rest.end(), tris.begin(), tris.end());
            }
        }
        if (not_rect > 0) {
            s.warnings.push_back(label + ": emissive but not a rectangle (" + std::to_string(tri_count) + " triangles" +
                                 (pieces.size() > 1 ? ", " + std::to_string(not_rect) + " of " +
                                                          std::to_string(pieces.size()) + " planar pieces"
                                                    : std::string()) +
                                 "): light-sampled by area as a mesh");
            add_mesh_emitter(label, rest, mat);
        }
    }

    /// One planar piece -> a rectangle light, if it is one (see planar_pieces).
    bool rect_piece(const std::string& name, const std::vector<size_t>& tris, const material& mat) {
        // the piece's plane: area-weighted normal through its first corner (in double)
        using d3 = rectsample::vec3<double>;
        d3 nsum{0, 0, 0};
        double area = 0;
        std::vector<std::uint32_t> verts;
        for (size_t t : tris) {
            const auto& tr = s.triangles[t];
            const v3 a = s.positions[tr.v[0]], b = s.positions[tr.v[1]], c = s.positions[tr.v[2]];
            const d3 n = rectsample::vec_cast<double>(rectsample::cross(b - a, c - a));
            nsum = nsum + n;
            area += 0.5 * rectsample::length(n);
            verts.insert(verts.end(), {tr.v[0], tr.v[1], tr.v[2]});
        }
        if (!(rectsample::length(nsum) > 0)) return false;
        const d3 n = rectsample::normalize(nsum);
        // an in-plane basis (e1, e2) with e1 x e2 = n: counter-clockwise in it is the front face
        const d3 t0 = std::abs(n.x) < 0.6 ? d3{1, 0, 0} : d3{0, 1, 0};
        const d3 e1 = rectsample::normalize(t0 - n * rectsample::dot(t0, n)), e2 = rectsample::cross(n, e1);
        const v3 o = s.positions[verts[0]];
        struct pt {
            double x, y;
            std::uint32_t v;
        };
        std::vector<pt> q;
        double size = 0, off_plane = 0;
        for (std::uint32_t v : verts) {
            const d3 d = rectsample::vec_cast<double>(s.positions[v] - o);
            q.push_back({rectsample::dot(d, e1), rectsample::dot(d, e2), v});
            off_plane = std::max(off_plane, std::abs(rectsample::dot(d, n)));
            size = std::max(size, rectsample::length(d));
        }
        const double tol = double(opt.rect_tolerance) * size;
        if (!(off_plane <= tol)) return false;
        // convex hull, counter-clockwise (Andrew's monotone chain), then drop corners that lie
        // on the line of their neighbours (the midpoints of a subdivided edge)
        std::sort(q.begin(), q.end(), [](const pt& a, const pt& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
        auto turn = [](const pt& a, const pt& b, const pt& c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); };
        std::vector<pt> hull(2 * q.size());
        size_t k = 0;
        for (size_t i = 0; i < q.size(); ++i) {
            while (k >= 2 && turn(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
            hull[k++] = q[i];
        }
        for (size_t i = q.size() - 1, lo = k + 1; i-- > 0;) {
            while (k >= lo && turn(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
            hull[k++] = q[i];
        }
        hull.resize(k > 0 ? k - 1 : 0);
        for (bool dropped = true; dropped && hull.size() > 3;) {
            dropped = false;
            for (size_t i = 0; i < hull.size(); ++i) {
                const pt& a = hull[(i + hull.size() - 1) % hull.size()];
                const pt& c = hull[(i + 1) % hull.size()];
                const double base = std::hypot(c.x - a.x, c.y - a.y);
                if (std::abs(turn(a, hull[i], c)) <= tol * base) {  // distance to the line a-c <= tol
                    hull.erase(hull.begin() + static_cast<std::ptrdiff_t>(i));
                    dropped = true;
                    break;
                }
            }
        }
        if (hull.size() != 4) return false;
        double hull_area = 0;
        for (size_t i = 0; i < 4; ++i) hull_area += 0.5 * turn(hull[0], hull[i], hull[(i + 1) % 4]);
        // the triangles tile the hull: no hole (less area), no overlap or fold (more)
        if (!(std::abs(area - hull_area) <= 4.0 * double(opt.rect_tolerance) * hull_area)) return false;
        return add_rect_light(name, {s.positions[hull[0].v], s.positions[hull[1].v], s.positions[hull[2].v], s.positions[hull[3].v]},
                              rectsample::vec_cast<float>(n), mat, tris);
    }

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
            emitter(label, first, count, material_index);
    }

    void area_light(const tinygltf::Node& node, int ni, const mat4& world) {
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
        const int index = static_cast<int>(s.lights.size());
        s.lights.push_back(rl);
        add_light_triangles(rl, index);
    }

    /// KHR_lights_punctual: a node's point, spot or directional light (tinygltf reads the root's
    /// lights into model.lights; the node's reference stays in its extensions).
    void punctual_node(const tinygltf::Node& node, int ni, const mat4& world) {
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
        area_light(node, ni, world);
        punctual_node(node, ni, world);
        for (int c : node.children) traverse(c, world, on_path, depth + 1);
        on_path[static_cast<size_t>(ni)] = 0;
    }
};

bool read_file(const std::string& path, std::vector<unsigned char>& data) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return false;
    data.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    return !f.bad();
}

/// Texel index i of an axis of n texels under a wrap mode.
size_t wrap_texel(long i, long n, texture_sampler::wrap w) {
    switch (w) {
        case texture_sampler::wrap::clamp: return static_cast<size_t>(std::min(std::max(i, 0L), n - 1));
        case texture_sampler::wrap::mirror: {
            const long k = ((i % (2 * n)) + 2 * n) % (2 * n);
            return static_cast<size_t>(k < n ? k : 2 * n - 1 - k);
        }
        default: return static_cast<size_t>(((i % n) + n) % n);
    }
}
/// A coordinate brought into a small range that the wrap mode maps the same way (so that the
/// texel index fits a long whatever the uv): one period for repeat, two for mirror.
float reduce_coord(float t, texture_sampler::wrap w) {
    switch (w) {
        case texture_sampler::wrap::clamp: return std::min(std::max(t, -1.f), 2.f);
        case texture_sampler::wrap::mirror: return t - 2.f * std::floor(0.5f * t);
        default: return t - std::floor(t);
    }
}
}  // namespace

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

/// The sampler's wrap and filter over texel values fetch(k) (k: texel index), `one` where the
/// lookup has no texels or a non-finite uv.
template <class V, class Fetch>
V filtered(const texture& t, v2 uv, const texture_sampler& smp, V one, Fetch fetch) {
    if (t.width <= 0 || t.height <= 0) return one;
    uv = smp.transform(uv);
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return one;
    const float x = reduce_coord(uv.x, smp.wrap_s) * float(t.width), y = reduce_coord(uv.y, smp.wrap_t) * float(t.height);
    const long w = t.width, h = t.height;
    auto at = [&](long i, long j) {
        return fetch(wrap_texel(j, h, smp.wrap_t) * static_cast<size_t>(t.width) + wrap_texel(i, w, smp.wrap_s));
    };
    if (smp.nearest) return at(static_cast<long>(std::floor(x)), static_cast<long>(std::floor(y)));
    const float fx = std::floor(x - 0.5f), fy = std::floor(y - 0.5f);
    const float tx = x - 0.5f - fx, ty = y - 0.5f - fy;
    const long ix = static_cast<long>(fx), iy = static_cast<long>(fy);
    return (at(ix, iy) * (1 - tx) + at(ix + 1, iy) * tx) * (1 - ty) + (at(ix, iy + 1) * (1 - tx) + at(ix + 1, iy + 1) * tx) * ty;
}

v3 texture::lookup(v2 uv, const texture_sampler& smp) const {
    return filtered(*this, uv, smp, v3{1.f, 1.f, 1.f}, [&](size_t k) { return v3{rgb[3 * k], rgb[3 * k + 1], rgb[3 * k + 2]}; });
}

float texture::alpha_lookup(v2 uv, const texture_sampler& smp) const {
    if (alpha.empty()) return 1.f;
    return filtered(*this, uv, smp, 1.f, [&](size_t k) { return alpha[k]; });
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

scene load_gltf(const std::string& path, const load_options& opt) {
    std::vector<unsigned char> bytes;
    if (!read_file(path, bytes)) throw scene_error(path + ": cannot open file");
    if (bytes.empty()) throw scene_error(path + ": file is empty");
    tinygltf::TinyGLTF gltf;
    tinygltf::Model model;
    std::string err, warn;
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    std::string base_dir = path.substr(0, path.find_last_of("/\\") == std::string::npos ? 0 : path.find_last_of("/\\"));
    if (base_dir.empty()) base_dir = ".";
    bool ok;
    if (binary)
        ok = gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), base_dir);
    else
        ok = gltf.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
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

    loader ld{model, opt, s, {}, {}};
    ld.load_materials();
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
    for (int r : roots) ld.traverse(r, identity(), on_path, 0);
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
