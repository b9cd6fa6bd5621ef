// rectsample-render: emitter extraction. Emissive glTF primitives become rectangle lights where
// they are rectangles (two triangles checked as one quad; any other triangulation cut into
// planar pieces, each a light if its triangles tile a rectangle), the rest mesh emitters sampled
// by area; EXT_lights_area rectangles get triangles of their own.
#include "emitters.hpp"

#include "convex_hull.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <utility>

namespace rsr {

void emitter_builder::add_area_light(const rect_light& rl) {
    const int index = static_cast<int>(s.lights.size());
    s.lights.push_back(rl);
    add_light_triangles(rl, index);
}

void emitter_builder::add_light_triangles(const rect_light& L, int light_index) {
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

/// Emissive primitive -> rectangle light(s), or a warning for what is not a rectangle (emitters.hpp).
void emitter_builder::primitive(const std::string& label, size_t first_tri, size_t tri_count, int material_index) {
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
void emitter_builder::add_mesh_emitter(const std::string& label, const std::vector<size_t>& tris, const material& mat) {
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
bool emitter_builder::add_rect_light(const std::string& name, std::array<v3, 4> c, const v3& normal, const material& mat,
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
void emitter_builder::bin_triangles(rect_light& L, const std::vector<size_t>& tris) const {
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
void emitter_builder::planar_pieces(const std::string& label, size_t first_tri, size_t tri_count, int material_index, double extent) {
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
bool emitter_builder::rect_piece(const std::string& name, const std::vector<size_t>& tris, const material& mat) {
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
    std::vector<hull_point> q;
    double size = 0, off_plane = 0;
    for (std::uint32_t v : verts) {
        const d3 d = rectsample::vec_cast<double>(s.positions[v] - o);
        q.push_back({rectsample::dot(d, e1), rectsample::dot(d, e2), v});
        off_plane = std::max(off_plane, std::abs(rectsample::dot(d, n)));
        size = std::max(size, rectsample::length(d));
    }
    const double tol = double(opt.rect_tolerance) * size;
    if (!(off_plane <= tol)) return false;
    // its convex hull, corners on the line of their neighbours (a subdivided edge's midpoints) dropped
    const std::vector<hull_point> hull = convex_hull(std::move(q), tol);
    if (hull.size() != 4) return false;
    double hull_area = 0;
    for (size_t i = 0; i < 4; ++i) hull_area += 0.5 * hull_turn(hull[0], hull[i], hull[(i + 1) % 4]);
    // the triangles tile the hull: no hole (less area), no overlap or fold (more)
    if (!(std::abs(area - hull_area) <= 4.0 * double(opt.rect_tolerance) * hull_area)) return false;
    return add_rect_light(name, {s.positions[hull[0].v], s.positions[hull[1].v], s.positions[hull[2].v], s.positions[hull[3].v]},
                          rectsample::vec_cast<float>(n), mat, tris);
}

}  // namespace rsr
