#!/usr/bin/env python3
"""Write the small glTF fixtures of rectsample-render's tests into tests/data/.

Standard library only; the outputs are committed, so the tests do not need Python.
"""
import base64
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data")


def doc(meshes_spec, camera=None, extra=None):
    """meshes_spec: list of (name, positions, indices, material dict, node extras)."""
    blob = bytearray()
    views, accessors, meshes, nodes, materials = [], [], [], [], []

    def view(data, target):
        while len(blob) % 4:
            blob.append(0)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": target})
        blob.extend(data)
        return len(views) - 1

    for spec in meshes_spec:
        name, pos, idx, mat = spec[:4]
        flat = [c for p in pos for c in p]
        pv = view(struct.pack("<%df" % len(flat), *flat), 34962)
        iv = view(struct.pack("<%dI" % len(idx), *idx), 34963)
        accessors.append({"bufferView": pv, "componentType": 5126, "count": len(pos), "type": "VEC3"})
        accessors.append({"bufferView": iv, "componentType": 5125, "count": len(idx), "type": "SCALAR"})
        attributes = {"POSITION": len(accessors) - 2}
        indices = len(accessors) - 1
        # optional fifth element: more float attributes, {"COLOR_0": (type, [per-vertex tuples])}
        for attr, (typ, values) in (spec[4] if len(spec) > 4 else {}).items():
            fl = [c for v in values for c in v]
            av = view(struct.pack("<%df" % len(fl), *fl), 34962)
            accessors.append({"bufferView": av, "componentType": 5126, "count": len(values), "type": typ})
            attributes[attr] = len(accessors) - 1
        materials.append(mat)
        meshes.append({"name": name, "primitives": [{"attributes": attributes,
                                                      "indices": indices, "material": len(materials) - 1}]})
        nodes.append({"name": name, "mesh": len(meshes) - 1})
    d = {"asset": {"version": "2.0", "generator": "rectsample-render tests/make_fixtures.py"},
         "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes, "meshes": meshes,
         "materials": materials, "accessors": accessors, "bufferViews": views,
         "buffers": [{"byteLength": len(blob),
                      "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}]}
    if camera is not None:
        d["cameras"] = [{"type": "perspective", "perspective": {"yfov": camera["yfov"], "znear": 0.01}}]
        d["nodes"].append({"name": "camera", "camera": 0, "translation": camera["t"], "rotation": camera["r"]})
        d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)
    if extra:
        extra(d)
    return d


def diffuse(c, double_sided=True):
    return {"doubleSided": double_sided, "pbrMetallicRoughness": {"baseColorFactor": [c[0], c[1], c[2], 1.0],
                                                                   "metallicFactor": 0.0}}


def emitter(strength, double_sided=False):
    return {"doubleSided": double_sided, "emissiveFactor": [1.0, 1.0, 1.0],
            "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": strength}},
            "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0.0}}


def quad(y, x0, x1, z0, z1, down):
    """Horizontal quad at height y; normal -y if down else +y (glTF counter-clockwise front)."""
    p = [[x0, y, z0], [x1, y, z0], [x1, y, z1], [x0, y, z1]]
    return p, ([0, 1, 2, 0, 2, 3] if down else [0, 2, 1, 0, 3, 2])


def grid(y, x0, x1, z0, z1, nx, nz, down):
    """quad() cut into nx x nz cells sharing their corners (a subdivided panel), same winding."""
    p = [[x0 + (x1 - x0) * i / nx, y, z0 + (z1 - z0) * k / nz] for k in range(nz + 1) for i in range(nx + 1)]
    idx = []
    for k in range(nz):
        for i in range(nx):
            a, b, c, e = k * (nx + 1) + i, k * (nx + 1) + i + 1, (k + 1) * (nx + 1) + i + 1, (k + 1) * (nx + 1) + i
            idx += [a, b, c, a, c, e] if down else [a, c, b, a, e, c]
    return p, idx


def box_faces(lo, hi):
    """The six faces of an axis-aligned box as (corner, e1, e2) with e1 x e2 pointing outwards."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    dx, dy, dz = [x1 - x0, 0, 0], [0, y1 - y0, 0], [0, 0, z1 - z0]
    return [([x0, y0, z0], dz, dy), ([x1, y0, z0], dy, dz), ([x0, y0, z0], dx, dz),
            ([x0, y1, z0], dz, dx), ([x0, y0, z0], dy, dx), ([x0, y0, z1], dx, dy)]


def face_quad(corner, e1, e2):
    c = corner
    return ([c, [c[i] + e1[i] for i in range(3)], [c[i] + e1[i] + e2[i] for i in range(3)],
             [c[i] + e2[i] for i in range(3)]], [0, 1, 2, 0, 2, 3])


def merged(quads):
    """Quads as one primitive with shared corners (one vertex per distinct position)."""
    pos, idx = [], []
    for p, q in quads:
        for i in q:
            key = [round(c, 9) for c in p[i]]
            if key not in pos:
                pos.append(key)
            idx.append(pos.index(key))
    return pos, idx


def sphere(centre, radius, n_lat, n_lon):
    """A UV sphere, its triangles wound counter-clockwise seen from outside (front face outwards)."""
    pos = [[centre[0], centre[1] + radius, centre[2]], [centre[0], centre[1] - radius, centre[2]]]
    for i in range(1, n_lat):
        th = math.pi * i / n_lat
        for j in range(n_lon):
            ph = 2 * math.pi * j / n_lon
            pos.append([centre[0] + radius * math.sin(th) * math.cos(ph), centre[1] + radius * math.cos(th),
                        centre[2] + radius * math.sin(th) * math.sin(ph)])

    def ring(i, j):  # vertex of latitude ring i (1 .. n_lat - 1), longitude j
        return 2 + (i - 1) * n_lon + j % n_lon
    tris = []
    for j in range(n_lon):
        tris.append((0, ring(1, j), ring(1, j + 1)))
        tris.append((1, ring(n_lat - 1, j + 1), ring(n_lat - 1, j)))
        for i in range(1, n_lat - 1):
            a, b, c, e = ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)
            tris += [(a, e, c), (a, c, b)]
    idx = []
    for t in tris:  # orient each outwards: (b - a) x (c - a) along (centroid - centre)
        a, b, c = (pos[k] for k in t)
        u = [b[k] - a[k] for k in range(3)]
        v = [c[k] - a[k] for k in range(3)]
        n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        out = sum(n[k] * ((a[k] + b[k] + c[k]) / 3 - centre[k]) for k in range(3))
        idx += list(t) if out > 0 else [t[0], t[2], t[1]]
    return pos, idx


def polygon(centre, radius, sides, e1, e2):
    """A regular polygon in the plane of unit vectors e1, e2 as a fan, front face along e1 x e2."""
    pos = [list(centre)] + [[centre[k] + radius * (math.cos(2 * math.pi * i / sides) * e1[k] +
                                                   math.sin(2 * math.pi * i / sides) * e2[k]) for k in range(3)]
                            for i in range(sides)]
    return pos, [i for s in range(sides) for i in (0, 1 + s, 1 + (s + 1) % sides)]


def add_view(d, data):
    """Append bytes to buffer 0 (a data URI) as a new bufferView; returns its index."""
    blob = bytearray(base64.b64decode(d["buffers"][0]["uri"].split(",", 1)[1]))
    while len(blob) % 4:
        blob.append(0)
    d["bufferViews"].append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data)})
    blob.extend(data)
    d["buffers"][0] = {"byteLength": len(blob),
                       "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}
    return len(d["bufferViews"]) - 1


def look_down(angle_deg):
    """Quaternion rotating -Z (glTF camera forward) down by angle about +X."""
    a = math.radians(-angle_deg) / 2.0
    return [math.sin(a), 0.0, 0.0, math.cos(a)]


def png_rgb(width, height, texels):
    """A minimal 8-bit RGB (or RGBA, for 4-tuples) PNG (no filtering), as a data URI."""
    raw = b"".join(b"\x00" + bytes(c for t in texels[r * width:(r + 1) * width] for c in t) for r in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
    colour_type = 6 if len(texels[0]) == 4 else 2
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0)) +
           chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    return "data:image/png;base64," + base64.b64encode(png).decode()


def srgb_to_linear(c):
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def write(name, d):
    with open(os.path.join(DATA, name), "w") as f:
        json.dump(d, f, indent=1)
        f.write("\n")


def main():
    os.makedirs(DATA, exist_ok=True)
    cam = {"yfov": 0.9, "t": [0.0, 1.2, 2.6], "r": look_down(30.0)}
    plane = quad(0.0, -3.0, 3.0, -3.0, 3.0, down=False)
    light = quad(1.5, -0.4, 0.4, -0.7, 0.3, down=True)
    # an unoccluded diffuse plane under one one-sided rectangle light (emissive geometry)
    write("plane_emissive.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                      ("light", light[0], light[1], emitter(10.0))], cam))

    # the same plane lit by an EXT_lights_area rect light: 0.8 x 1.0 m, 10 nits, pointing down
    def ext(d):
        d["extensionsUsed"] = ["EXT_lights_area"]
        d["extensions"] = {"EXT_lights_area": {"lights": [
            {"type": "rect", "color": [1.0, 0.9, 0.8], "intensity": 10.0, "size": 0.8, "rect": {"aspect": 0.8}}]}}
        # node's -Z must point down (-y): rotating -90 deg about +X maps -Z to -Y
        a = math.radians(-90.0) / 2.0
        d["nodes"].append({"name": "area light", "translation": [0.0, 1.5, -0.2],
                           "rotation": [math.sin(a), 0.0, 0.0, math.cos(a)],
                           "extensions": {"EXT_lights_area": {"light": 0}}})
        d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)
    write("plane_ext_lights_area.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9]))], cam, ext))

    # base colour = factor x COLOR_0 (x texture): a white plane with a constant vertex colour,
    # against plane_emissive.gltf's factor (0.5, 0.7, 0.9)
    colours = ("VEC4", [(0.5, 0.7, 0.9, 1.0)] * 4)
    write("plane_vertex_colors.gltf", doc([("plane", plane[0], plane[1], diffuse([1.0, 1.0, 1.0]), {"COLOR_0": colours}),
                                           ("light", light[0], light[1], emitter(10.0))], cam))

    # texture sampling: a 2x1 sRGB texture (texel A | texel B) looked up at one uv for the whole
    # plane (KHR_texture_transform scale 0, offset = that uv): CLAMP_TO_EDGE at u = 5 gives B;
    # MIRRORED_REPEAT at u = 1.6 (mirrored: 0.4) with NEAREST gives A (bilinear would mix in B)
    tex_a, tex_b = (200, 120, 40), (30, 160, 220)
    uvs = ("VEC2", [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)])

    def textured(wrap, mag, offset):
        def add(d):
            d["extensionsUsed"] = ["KHR_texture_transform"]
            d["extensionsRequired"] = ["KHR_texture_transform"]
            d["images"] = [{"uri": png_rgb(2, 1, [tex_a, tex_b])}]
            d["samplers"] = [{"magFilter": mag, "minFilter": mag, "wrapS": wrap, "wrapT": wrap}]
            d["textures"] = [{"source": 0, "sampler": 0}]
            d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {
                "index": 0, "extensions": {"KHR_texture_transform": {"offset": offset, "scale": [0.0, 0.0]}}}
        return add
    plane_uv = ("plane", plane[0], plane[1], diffuse([1.0, 1.0, 1.0]), {"TEXCOORD_0": uvs})
    lamp = ("light", light[0], light[1], emitter(10.0))
    write("plane_texture_clamp.gltf", doc([plane_uv, lamp], cam, textured(33071, 9729, [5.0, 0.5])))
    write("plane_texture_mirror_nearest.gltf", doc([plane_uv, lamp], cam, textured(33648, 9728, [1.6, 0.5])))
    for label, t in (("a", tex_a), ("b", tex_b)):
        write("plane_albedo_%s.gltf" % label, doc([("plane", plane[0], plane[1],
                                                    diffuse([srgb_to_linear(c / 255.0) for c in t])), lamp], cam))

    # emissive geometry that is not two triangles: the same light as a 3 x 2 subdivided panel
    # (one rectangle light, as plane_emissive.gltf's), an emissive box in one primitive (six
    # one-sided lights, as the same box in six two-triangle quads) and an L of three cells (no light)
    panel = grid(1.5, -0.4, 0.4, -0.7, 0.3, 3, 2, down=True)
    write("plane_emissive_subdivided.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                                 ("subdivided light", panel[0], panel[1], emitter(10.0))], cam))
    faces = [face_quad(*f) for f in box_faces([-0.3, 1.1, -0.5], [0.3, 1.5, 0.1])]
    box = merged(faces)
    write("plane_emissive_box.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                         ("light box", box[0], box[1], emitter(4.0))], cam))
    write("plane_emissive_box_faces.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9]))] +
                                               [("light box face %d" % k, f[0], f[1], emitter(4.0))
                                                for k, f in enumerate(faces)], cam))
    cells = [face_quad([x, 1.5, z], [0, 0, 0.3], [0.3, 0, 0]) for x, z in ((-0.3, -0.6), (0.0, -0.6), (0.0, -0.3))]
    ell = merged(cells)
    write("plane_emissive_l_shape.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                             ("L light", ell[0], ell[1], emitter(10.0)),
                                             ("light", light[0], light[1], emitter(10.0))], cam))
    # ... the L alone and facing down (it faces up above: one-sided, it lights nothing below), in
    # one primitive (not a rectangle: a mesh emitter, sampled by area) and as three quads (three
    # rectangle lights), which must give the same light
    def down(q):
        return q[0], [i for t in range(0, len(q[1]), 3) for i in (q[1][t], q[1][t + 2], q[1][t + 1])]
    ell_down = down(ell)
    write("plane_emissive_l_down.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                            ("L light", ell_down[0], ell_down[1], emitter(10.0))], cam))
    write("plane_emissive_l_cells_down.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9]))] +
                                                  [("L cell %d" % k, down(q)[0], down(q)[1], emitter(10.0))
                                                   for k, q in enumerate(cells)], cam))

    # emissive geometry of no rectangle at all (mesh emitters, sampled by area): a one-sided
    # sphere (front faces outwards) and a double-sided hexagon tilted 60 degrees, over the plane
    # (against Mitsuba 3 in integrations/mitsuba3/tests/test_render_reference.py)
    ball = sphere([0.3, 0.7, -0.4], 0.3, 8, 12)
    c60, s60 = math.cos(math.radians(60)), math.sin(math.radians(60))
    hexagon = polygon([-0.7, 0.9, 0.1], 0.35, 6, [1.0, 0.0, 0.0], [0.0, s60, c60])
    write("plane_emissive_meshes.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                            ("ball light", ball[0], ball[1], emitter(3.0)),
                                            ("hexagon light", hexagon[0], hexagon[1], emitter(6.0, double_sided=True))],
                                           cam))

    # emissive textures (sRGB, x emissiveFactor x strength): a 1x1 texture against the same light
    # with the texel as its factor, and a 2x1 NEAREST texture against the light cut into two
    # lights of the two texels
    def emissive_texture(texels, mag):
        def add(d):
            d["images"] = [{"uri": png_rgb(len(texels), 1, texels)}]
            d["samplers"] = [{"magFilter": mag, "minFilter": mag, "wrapS": 33071, "wrapT": 33071}]
            d["textures"] = [{"source": 0, "sampler": 0}]
            d["materials"][1]["emissiveTexture"] = {"index": 0}
        return add
    lit_uv = ("light", light[0], light[1], emitter(10.0), {"TEXCOORD_0": uvs})
    tint = [srgb_to_linear(c / 255.0) for c in tex_a]
    write("plane_emissive_texture.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])), lit_uv], cam,
                                            emissive_texture([tex_a], 9729)))
    tinted = emitter(10.0)
    tinted["emissiveFactor"] = tint
    write("plane_emissive_tinted.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                            ("light", light[0], light[1], tinted)], cam))
    write("plane_emissive_texture_halves.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])), lit_uv],
                                                   cam, emissive_texture([tex_a, tex_b], 9728)))
    panel_uv = ("subdivided light", panel[0], panel[1], emitter(10.0),
                {"TEXCOORD_0": ("VEC2", [((p[0] + 0.4) / 0.8, (p[2] + 0.7) / 1.0) for p in panel[0]])})
    write("plane_emissive_texture_subdivided.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                                        panel_uv], cam, emissive_texture([tex_a, tex_b], 9728)))
    halves = []
    for k, (xa, xb, t) in enumerate(((-0.4, 0.0, tex_a), (0.0, 0.4, tex_b))):
        m = emitter(10.0)
        m["emissiveFactor"] = [srgb_to_linear(c / 255.0) for c in t]
        q = quad(1.5, xa, xb, -0.7, 0.3, down=True)
        halves.append(("light half %d" % k, q[0], q[1], m))
    write("plane_emissive_halves.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9]))] + halves, cam))

    # plane_emissive.gltf's geometry through other accessor forms: sparse accessors (the plane's
    # positions: a base with one wrong corner, corrected by a sparse element; the light's: no
    # bufferView, i.e. zeros, and all four corners sparse) and KHR_mesh_quantization (positions
    # as shorts in millimetres, the nodes scaled by 1/1000)
    def sparse(d):
        wrong = [list(v) for v in plane[0]]
        wrong[2] = [9.0, 9.0, 9.0]
        d["accessors"][0]["bufferView"] = add_view(d, struct.pack("<12f", *[c for v in wrong for c in v]))
        d["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": add_view(d, struct.pack("<H", 2)),
                                                               "componentType": 5123},
                                       "values": {"bufferView": add_view(d, struct.pack("<3f", *plane[0][2]))}}
        del d["accessors"][2]["bufferView"]
        d["accessors"][2]["sparse"] = {"count": 4, "indices": {"bufferView": add_view(d, bytes([3, 1, 0, 2])),
                                                               "componentType": 5121},
                                       "values": {"bufferView": add_view(d, struct.pack(
                                           "<12f", *[c for k in (3, 1, 0, 2) for c in light[0][k]]))}}
    write("plane_sparse.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                    ("light", light[0], light[1], emitter(10.0))], cam, sparse))

    def quantized(d):
        d["extensionsUsed"] = ["KHR_mesh_quantization"]
        d["extensionsRequired"] = ["KHR_mesh_quantization"]
        for acc, pos in ((0, plane[0]), (2, light[0])):
            mm = [int(round(c * 1000)) for v in pos for c in v]
            d["accessors"][acc] = {"bufferView": add_view(d, struct.pack("<%dh" % len(mm), *mm)), "componentType": 5122,
                                   "count": len(pos), "type": "VEC3", "min": [min(mm[i::3]) for i in range(3)],
                                   "max": [max(mm[i::3]) for i in range(3)]}
        for node in d["nodes"][:2]:
            node["scale"] = [0.001, 0.001, 0.001]
    write("plane_quantized.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                       ("light", light[0], light[1], emitter(10.0))], cam, quantized))

    # plane_emissive.gltf seen through an orthographic camera (half extents 2.4 x 1.8, tilted 50
    # degrees down), for the camera convention (tests/, and against Mitsuba 3)
    def ortho(d):
        d["cameras"] = [{"type": "orthographic", "orthographic": {"xmag": 2.4, "ymag": 1.8, "znear": 0.01, "zfar": 100.0}}]
        d["nodes"][-1]["translation"] = [0.0, 3.0, 2.5]
        d["nodes"][-1]["rotation"] = look_down(50.0)
    write("plane_emissive_ortho.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                           ("light", light[0], light[1], emitter(10.0))], cam, ortho))

    # plane_emissive.gltf in other units: every node (camera included) under a root scaled by k;
    # radiance does not depend on units, so the image must not either
    def scaled(k):
        def add(d):
            roots = d["scenes"][0]["nodes"]
            d["nodes"].append({"name": "units", "children": roots, "scale": [k, k, k]})
            d["scenes"][0]["nodes"] = [len(d["nodes"]) - 1]
        return add
    for label, k in (("1e10", 1e10), ("1e-10", 1e-10)):
        write("plane_emissive_scaled_%s.gltf" % label, doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                                            ("light", light[0], light[1], emitter(10.0))], cam,
                                                           scaled(k)))

    # --brdf gltf (metallic-roughness): a glossy dielectric and a coloured metal under the light of
    # plane_emissive.gltf (its reflection is in view), and the metal's factors through a 1x1
    # metallicRoughnessTexture (G = roughness 102/255 = 0.4, B = metallic 255) with factors 1
    def pbr(c, metallic, roughness):
        return {"doubleSided": True, "pbrMetallicRoughness": {"baseColorFactor": [c[0], c[1], c[2], 1.0],
                                                              "metallicFactor": metallic, "roughnessFactor": roughness}}
    write("plane_glossy.gltf", doc([("plane", plane[0], plane[1], pbr([0.5, 0.7, 0.9], 0.0, 0.4)),
                                    ("light", light[0], light[1], emitter(10.0))], cam))
    write("plane_metal.gltf", doc([("plane", plane[0], plane[1], pbr([0.9, 0.6, 0.3], 1.0, 0.4)),
                                   ("light", light[0], light[1], emitter(10.0))], cam))

    def mr_texture(d):
        d["images"] = [{"uri": png_rgb(1, 1, [(0, 102, 255)])}]
        d["samplers"] = [{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}]
        d["textures"] = [{"source": 0, "sampler": 0}]
        d["materials"][0]["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {"index": 0}
    write("plane_metal_texture.gltf", doc([("plane", plane[0], plane[1], pbr([0.9, 0.6, 0.3], 1.0, 1.0)),
                                           ("light", light[0], light[1], emitter(10.0))], cam, mr_texture))
    d = doc([("plane", plane[0], plane[1], pbr([0.9, 0.6, 0.3], 1.0, 1.0)),
             ("light", light[0], light[1], emitter(10.0))], cam, mr_texture)
    d["materials"][0]["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {"index": 7}
    write("bad_mr_texture.gltf", d)  # texture 7 of 1: refused under --brdf gltf (unused otherwise)

    # glTF alphaMode: a screen between the light and the plane, its left half cut out by a 2x1 RGBA
    # texture (alpha 0 | 255, NEAREST) under MASK, against the screen's right half alone; BLEND
    # with a factor alpha of 0 (no screen) and of 1 (an opaque screen); and 0.5 (coverage)
    screen = quad(0.6, -3.0, 3.0, -3.0, 3.0, down=False)
    right = quad(0.6, 0.0, 3.0, -3.0, 3.0, down=False)
    lamp_plane = [("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])), ("light", light[0], light[1], emitter(10.0))]

    def screen_mat(mode, alpha):
        m = diffuse([0.9, 0.6, 0.3])
        m["pbrMetallicRoughness"]["baseColorFactor"][3] = alpha
        m["alphaMode"] = mode
        return m

    def cutout(d):
        d["images"] = [{"uri": png_rgb(2, 1, [(200, 120, 40, 0), (30, 160, 220, 255)])}]
        d["samplers"] = [{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}]
        d["textures"] = [{"source": 0, "sampler": 0}]
        d["materials"][2]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
        d["materials"][2]["pbrMetallicRoughness"]["baseColorFactor"] = [1.0, 1.0, 1.0, 1.0]
    write("plane_alpha_mask.gltf", doc(lamp_plane + [("screen", screen[0], screen[1], screen_mat("MASK", 1.0),
                                                      {"TEXCOORD_0": uvs})], cam, cutout))
    write("plane_alpha_half.gltf", doc(lamp_plane + [("screen half", right[0], right[1],
                                                      diffuse([srgb_to_linear(c / 255.0) for c in (30, 160, 220)]))], cam))
    for name, alpha in (("0", 0.0), ("1", 1.0), ("05", 0.5)):
        write("plane_alpha_blend%s.gltf" % name, doc(lamp_plane + [("screen", screen[0], screen[1],
                                                                    screen_mat("BLEND", alpha))], cam))
    write("plane_alpha_opaque.gltf", doc(lamp_plane + [("screen", screen[0], screen[1], screen_mat("OPAQUE", 1.0))], cam))

    # normal maps: a constant texel tilting the plane's shading normal (+X of the map along u,
    # +Y up the image, i.e. towards -v), against the plane with that normal as its NORMAL; and
    # with a TANGENT attribute of handedness -1 (+Y along +v)
    texel = [int(round((c + 1.0) / 2.0 * 255.0)) for c in (0.3, 0.4, math.sqrt(1.0 - 0.25))]
    mx, my, mz = [2.0 * c / 255.0 - 1.0 for c in texel]

    def unit(v):
        n = math.sqrt(sum(c * c for c in v))
        return [c / n for c in v]

    def normal_map(d):
        d["images"] = [{"uri": png_rgb(1, 1, [tuple(texel)])}]
        d["textures"] = [{"source": 0}]
        d["materials"][0]["normalTexture"] = {"index": 0}
    for suffix, w in (("", None), ("_tangent", -1.0)):
        attrs = {"TEXCOORD_0": uvs}
        if w is not None:
            attrs["TANGENT"] = ("VEC4", [(1.0, 0.0, 0.0, w)] * 4)
        write("plane_normalmap%s.gltf" % suffix, doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9]), attrs),
                                                     ("light", light[0], light[1], emitter(10.0))], cam, normal_map))
        # world normal: tangent +x, normal +y, bitangent n x t * w = -z * (w or +1)
        nrm = unit([mx, mz, -my * (w or 1.0)])
        write("plane_normal_tilted%s.gltf" % suffix, doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9]),
                                                          {"NORMAL": ("VEC3", [tuple(nrm)] * 4)}),
                                                         ("light", light[0], light[1], emitter(10.0))], cam))

    # a KHR_lights_punctual point light next to the rectangle light: ignored, with a warning
    def punctual(d):
        d["extensionsUsed"] = ["KHR_lights_punctual"]
        d["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 5.0}]}}
        d["nodes"].append({"name": "point light", "translation": [0.0, 1.0, 0.0],
                           "extensions": {"KHR_lights_punctual": {"light": 0}}})
        d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)
    write("plane_punctual.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                     ("light", light[0], light[1], emitter(10.0))], cam, punctual))

    # KHR_lights_punctual of every type, alone over the plane (no occluder: against exact-unoccluded),
    # and a point and a directional light with the rectangle light and a box casting shadows
    # (against Mitsuba 3 in integrations/mitsuba3/tests/test_render_reference.py)
    def punctual_lights(specs):
        def add(d):
            d["extensionsUsed"] = ["KHR_lights_punctual"]
            d["extensions"] = {"KHR_lights_punctual": {"lights": [light for light, _ in specs]}}
            for k, (_, node) in enumerate(specs):
                d["nodes"].append(dict(node, name="punctual %d" % k, extensions={"KHR_lights_punctual": {"light": k}}))
                d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)
        return add
    tilt = look_down(55.0)  # the node's -Z, 55 degrees below the horizon
    point = ({"type": "point", "color": [1.0, 0.8, 0.6], "intensity": 4.0}, {"translation": [-0.6, 1.2, -0.3]})
    spot = ({"type": "spot", "color": [0.6, 0.8, 1.0], "intensity": 12.0,
             "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.5}}, {"translation": [0.8, 1.6, 0.9], "rotation": tilt})
    sun = ({"type": "directional", "color": [1.0, 1.0, 0.9], "intensity": 0.8}, {"rotation": tilt})
    write("plane_punctual_lights.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9]))], cam,
                                            punctual_lights([point, spot, sun])))
    blocker = merged([face_quad(*f) for f in box_faces([-0.5, 0.0, -0.6], [-0.1, 0.5, -0.2])])
    write("plane_punctual_shadow.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.7, 0.9])),
                                             ("box", blocker[0], blocker[1], diffuse([0.8, 0.8, 0.8])),
                                             ("light", light[0], light[1], emitter(10.0))], cam,
                                            punctual_lights([point, sun])))

    # bad inputs -----------------------------------------------------------------------
    write("zero_area_emitter.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.5, 0.5])),
                                         ("flat light", [[0, 1, 0], [1, 1, 0], [2, 1, 0], [3, 1, 0]],
                                          [0, 1, 2, 0, 2, 3], emitter(5.0))], cam))
    np = [list(v) for v in light[0]]
    np[2][1] += 0.2  # lift one corner: not planar
    write("nonplanar_emitter.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.5, 0.5])),
                                         ("bent light", np, light[1], emitter(5.0))], cam))
    bad_spot = ({"type": "spot", "intensity": 5.0, "spot": {"innerConeAngle": 0.6, "outerConeAngle": 0.4}},
                {"translation": [0.0, 1.0, 0.0], "rotation": tilt})
    write("bad_spot.gltf", doc([("plane", plane[0], plane[1], diffuse([0.5, 0.5, 0.5]))], cam,
                               punctual_lights([bad_spot])))
    nan = [list(v) for v in plane[0]]
    nan[1][0] = float("nan")
    write("nan_vertices.gltf", doc([("plane with NaN", nan, plane[1], diffuse([0.5, 0.5, 0.5])),
                                    ("light", light[0], light[1], emitter(5.0))], cam))
    d = doc([("plane", plane[0], plane[1], diffuse([0.5, 0.5, 0.5]))], cam)
    d["accessors"][0]["count"] = 1000  # more elements than its bufferView holds
    write("bad_accessor.gltf", d)
    d = doc([("plane", plane[0], plane[1], diffuse([0.5, 0.5, 0.5]))], cam)
    d["buffers"][0]["uri"] = "missing.bin"
    write("missing_buffer.gltf", d)
    d = doc([("plane", plane[0], plane[1], diffuse([0.5, 0.5, 0.5]))], cam)
    d["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": add_view(d, struct.pack("<H", 7)),
                                                           "componentType": 5123},
                                   "values": {"bufferView": add_view(d, struct.pack("<3f", 0.0, 0.0, 0.0))}}
    write("bad_sparse.gltf", d)  # sparse index 7 of a 4-element accessor
    with open(os.path.join(DATA, "malformed.gltf"), "w") as f:
        f.write('{"asset": {"version": "2.0"}, "meshes": [ {"primitives": [}\n')


if __name__ == "__main__":
    main()
