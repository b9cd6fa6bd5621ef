// rectsample-render: reading values out of a tinygltf model, bounds-checked: accessors (strides,
// sparse substitution, normalized integers) as float vectors or indices, numbers of extension
// objects, and the labels that name a node or primitive in error messages.
#pragma once

#include "scene.hpp"

#include <tiny_gltf.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace rsr::gltf {

/// An accessor's elements in memory: element i, component c at data + i * stride + c * (component size).
struct accessor_view {
    const unsigned char* data = nullptr;
    size_t stride = 0, count = 0;
    int component_type = 0, components = 0;
    bool normalized = false;
    std::shared_ptr<std::vector<unsigned char>> dense;  ///< owns `data` when the accessor had to be built
};

/// Accessor `index`, checked against its bufferView and buffer; `what` names it in errors.
accessor_view view_accessor(const tinygltf::Model& m, int index, const std::string& what);
/// Component c of element i (normalized integers mapped to [0, 1] or [-1, 1]).
double read_component(const accessor_view& v, size_t i, int c);

std::vector<v3> read_vec3(const tinygltf::Model& m, int index, const std::string& what);
std::vector<v2> read_vec2(const tinygltf::Model& m, int index, const std::string& what);
/// COLOR_0: VEC3 or VEC4, float or normalized unsigned byte / short; linear RGB clamped to
/// [0, 1], and alpha (1 for VEC3).
std::vector<v3> read_color(const tinygltf::Model& m, int index, const std::string& what, std::vector<float>& alpha);
std::vector<std::uint32_t> read_indices(const tinygltf::Model& m, int index, const std::string& what);

/// v[key] when v is an object holding a number there, else fallback.
double number(const tinygltf::Value& v, const char* key, double fallback);

/// "node 'name'" or "node #index".
std::string node_label(const tinygltf::Node& n, int index);
/// "mesh 'name' primitive pi" or "mesh #mi primitive pi".
std::string mesh_label(const tinygltf::Mesh& mesh, int mi, size_t pi);

}  // namespace rsr::gltf
