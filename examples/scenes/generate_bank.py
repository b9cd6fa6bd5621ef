#!/usr/bin/env python3
"""Write the memo's scene bank (Pekelis & Hery 2014, sec. 5) as glTF 2.0.

A Cornell box with a ball and one one-sided rectangular light facing down from the
ceiling, in 8 variants: close, tiny, size4, size9, size16, size25, size36, size49.
The memo gives the light sizes in inches and keeps the total flux constant; it does
not give the box, so the box here is a 55.5 in cube (the classic Cornell box's 555
units read as tenths of an inch), which leaves room for the 49 in light.

Standard library only. Usage: generate_bank.py [OUTDIR]  (default: this directory)
Lengths in the files are metres (glTF); the README states them in inches too.
"""
import base64
import json
import math
import os
import struct
import sys

INCH = 0.0254                     # metres
BOX = 55.5 * INCH                 # interior width = height = depth
LIGHT_GAP = 0.05 * INCH           # the light hangs this far below the ceiling
BALL_RADIUS = 10.0 * INCH
BASE_SIDE = 16.0                  # inches: the memo's baseline light
BASE_RADIANCE = 25.0              # nits, for the 16 x 16 in light
YFOV = math.radians(39.3)

WHITE = [0.73, 0.73, 0.73]
RED = [0.63, 0.065, 0.05]
GREEN = [0.14, 0.45, 0.091]
BALL = [0.80, 0.55, 0.25]


def variants():
    """(name, side in inches, light height above the floor in inches, radiance)."""
    top = BOX / INCH - LIGHT_GAP / INCH
    out = [("close", BASE_SIDE, BOX / INCH / 2.0, BASE_RADIANCE),
           ("tiny", 0.1, top, BASE_RADIANCE * (BASE_SIDE / 0.1) ** 2)]
    for side in (4, 9, 16, 25, 36, 49):
        out.append(("size%d" % side, float(side), top, BASE_RADIANCE * (BASE_SIDE / side) ** 2))
    return out


class Builder:
    def __init__(self):
        self.blob = bytearray()
        self.views, self.accessors, self.meshes, self.nodes, self.materials = [], [], [], [], []

    def _view(self, data, target):
        while len(self.blob) % 4:
            self.blob.append(0)
        self.views.append({"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data), "target": target})
        self.blob.extend(data)
        return len(self.views) - 1

    def _accessor(self, values, ncomp, kind, ctype, target):
        flat = [c for v in values for c in (v if ncomp > 1 else [v])]
        fmt = "<%d%s" % (len(flat), "f" if ctype == 5126 else "I")
        view = self._view(struct.pack(fmt, *flat), target)
        acc = {"bufferView": view, "componentType": ctype, "count": len(values), "type": kind}
        if kind == "VEC3" and ctype == 5126:
            acc["min"] = [min(v[i] for v in values) for i in range(3)]
            acc["max"] = [max(v[i] for v in values) for i in range(3)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def material(self, name, color, emission=None, double_sided=True):
        m = {"name": name, "doubleSided": double_sided,
             "pbrMetallicRoughness": {"baseColorFactor": color + [1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}}
        if emission is not None:
            m["emissiveFactor"] = [1.0, 1.0, 1.0]
            m["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": emission}}
        self.materials.append(m)
        return len(self.materials) - 1

    def mesh(self, name, positions, normals, indices, material):
        p = self._accessor(positions, 3, "VEC3", 5126, 34962)
        n = self._accessor(normals, 3, "VEC3", 5126, 34962)
        i = self._accessor(indices, 1, "SCALAR", 5125, 34963)
        self.meshes.append({"name": name, "primitives": [
            {"attributes": {"POSITION": p, "NORMAL": n}, "indices": i, "material": material}]})
        self.nodes.append({"name": name, "mesh": len(self.meshes) - 1})

    def quad(self, name, corners, material):
        """corners counter-clockwise seen from the side the normal points to."""
        a, b, c = corners[0], corners[1], corners[2]
        u = [b[i] - a[i] for i in range(3)]
        v = [c[i] - a[i] for i in range(3)]
        n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        ln = math.sqrt(sum(x * x for x in n))
        n = [x / ln for x in n]
        self.mesh(name, corners, [n] * 4, [0, 1, 2, 0, 2, 3], material)

    def sphere(self, name, centre, radius, material, rings=24, segments=48):
        pos, nrm, idx = [], [], []
        for r in range(rings + 1):
            theta = math.pi * r / rings
            for s in range(segments + 1):
                phi = 2.0 * math.pi * s / segments
                n = [math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi)]
                nrm.append(n)
                pos.append([centre[i] + radius * n[i] for i in range(3)])
        for r in range(rings):
            for s in range(segments):
                a = r * (segments + 1) + s
                b = a + segments + 1
                if r != 0:
                    idx += [a, b, a + 1]
                if r != rings - 1:
                    idx += [a + 1, b, b + 1]
        self.mesh(name, pos, nrm, idx, material)

    def gltf(self, camera_translation):
        self.nodes.append({"name": "camera", "camera": 0, "translation": camera_translation})
        return {
            "asset": {"version": "2.0", "generator": "rectsample examples/scenes/generate_bank.py"},
            "extensionsUsed": ["KHR_materials_emissive_strength"],
            "scene": 0,
            "scenes": [{"name": "cornell-ball", "nodes": list(range(len(self.nodes)))}],
            "nodes": self.nodes,
            "cameras": [{"type": "perspective", "perspective": {"yfov": YFOV, "znear": 0.01}}],
            "meshes": self.meshes,
            "materials": self.materials,
            "accessors": self.accessors,
            "bufferViews": self.views,
            "buffers": [{"byteLength": len(self.blob),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.blob)).decode()}],
        }


def build(side_in, height_in, radiance):
    b = Builder()
    w, h, d = BOX / 2.0, BOX, BOX
    white, red, green = b.material("white", WHITE), b.material("red", RED), b.material("green", GREEN)
    ball = b.material("ball", BALL)
    # box open towards +z; the camera looks along -z
    b.quad("floor", [[-w, 0, 0], [w, 0, 0], [w, 0, -d], [-w, 0, -d]], white)
    b.quad("ceiling", [[-w, h, -d], [w, h, -d], [w, h, 0], [-w, h, 0]], white)
    b.quad("back", [[-w, 0, -d], [w, 0, -d], [w, h, -d], [-w, h, -d]], white)
    b.quad("left", [[-w, 0, 0], [-w, 0, -d], [-w, h, -d], [-w, h, 0]], red)
    b.quad("right", [[w, 0, -d], [w, 0, 0], [w, h, 0], [w, h, -d]], green)
    b.sphere("ball", [0.0, BALL_RADIUS, -d / 2.0], BALL_RADIUS, ball)
    # the light: one-sided, emitting downwards (-y), centred over the box
    s = side_in * INCH / 2.0
    y = height_in * INCH
    cz = -d / 2.0
    light = b.material("light", [0.0, 0.0, 0.0], emission=radiance, double_sided=False)
    b.quad("light", [[-s, y, cz - s], [s, y, cz - s], [s, y, cz + s], [-s, y, cz + s]], light)
    dist = (h / 2.0) / math.tan(YFOV / 2.0)
    return b.gltf([0.0, h / 2.0, dist])


def main():
    outdir = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    rows = []
    for name, side, height, radiance in variants():
        doc = build(side, height, radiance)
        path = os.path.join(outdir, "cornell-ball-%s.gltf" % name)
        with open(path, "w") as f:
            json.dump(doc, f, indent=1, sort_keys=True)
            f.write("\n")
        area_m2 = (side * INCH) ** 2
        rows.append((name, side, height, radiance, math.pi * radiance * area_m2))
        print("wrote", path)
    return rows


if __name__ == "__main__":
    main()
