// rectsample-render: reading the lights of a glTF node (EXT_lights_area, KHR_lights_punctual).
#pragma once

#include "emitters.hpp"
#include "scene.hpp"
#include "transform.hpp"

#include <tiny_gltf.h>

namespace rsr::gltf {

/// Node ni's EXT_lights_area light, if any, placed by `world`: a rect_light with its triangles
/// (through `emitters`); a type other than 'rect' is a warning. Throws scene_error on invalid values.
void read_area_light(const tinygltf::Model& m, const tinygltf::Node& node, int ni, const mat4& world, const load_options& opt,
                     emitter_builder& emitters, scene& s);

/// Node ni's KHR_lights_punctual light, if any, placed by `world`, into scene::punctual_lights.
void read_punctual_light(const tinygltf::Model& m, const tinygltf::Node& node, int ni, const mat4& world, scene& s);

}  // namespace rsr::gltf
