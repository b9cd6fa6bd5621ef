// rectsample-render: bounds-checked reads from a tinygltf model (gltf_read.hpp). Everything that
// can be wrong with an accessor is reported as a scene_error naming it.
#include "gltf_read.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rsr::gltf {

namespace {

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

}  // namespace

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

std::string node_label(const tinygltf::Node& n, int index) {
    return n.name.empty() ? "node #" + std::to_string(index) : "node '" + n.name + "'";
}

std::string mesh_label(const tinygltf::Mesh& mesh, int mi, size_t pi) {
    std::string s = mesh.name.empty() ? "mesh #" + std::to_string(mi) : "mesh '" + mesh.name + "'";
    return s + " primitive " + std::to_string(pi);
}

}  // namespace rsr::gltf
