// rectsample-render: reading a glTF model's materials into scene::materials (and the textures
// they use into scene::textures).
#pragma once

#include "scene.hpp"

#include <tiny_gltf.h>

namespace rsr::gltf {

/// scene::materials[i] from the model's material i, then one default material (glTF: for
/// primitives without one) at index m.materials.size(). Throws scene_error on invalid values.
void load_materials(const tinygltf::Model& m, const load_options& opt, scene& s);

}  // namespace rsr::gltf
