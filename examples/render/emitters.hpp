// rectsample-render: emitter extraction: turning emissive triangles of a scene into rectangle
// lights (rect_light) where they form rectangles, else into mesh emitters (mesh_emitter), with
// a warning saying which; and EXT_lights_area rectangles into lights with triangles of their own.
#pragma once

#include "scene.hpp"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace rsr {

class emitter_builder {
public:
    emitter_builder(const load_options& o, scene& sc) : opt(o), s(sc) {}

    /// The emissive primitive `label`: triangles [first_tri, first_tri + tri_count) of s, of
    /// material material_index. Two triangles are checked as one quad (a broken quad is an
    /// error); any other triangulation is cut into planar pieces, each of which becomes a light
    /// if it tiles a rectangle. Throws scene_error for zero area or an impossible quad.
    void primitive(const std::string& label, size_t first_tri, size_t tri_count, int material_index);

    /// An EXT_lights_area rectangle: the light, and two triangles (a material of its own) that
    /// camera and BSDF rays can hit.
    void add_area_light(const rect_light& rl);

private:
    void add_light_triangles(const rect_light& L, int light_index);
    void add_mesh_emitter(const std::string& label, const std::vector<size_t>& tris, const material& mat);
    bool add_rect_light(const std::string& name, std::array<v3, 4> c, const v3& normal, const material& mat,
                        const std::vector<size_t>& tris);
    void bin_triangles(rect_light& L, const std::vector<size_t>& tris) const;
    void planar_pieces(const std::string& label, size_t first_tri, size_t tri_count, int material_index, double extent);
    bool rect_piece(const std::string& name, const std::vector<size_t>& tris, const material& mat);

    const load_options& opt;
    scene& s;
};

}  // namespace rsr
