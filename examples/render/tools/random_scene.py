#!/usr/bin/env python3
"""A random direct-lighting scene in glTF, from a seed: for checking rectsample-render against an
independent renderer on scenes nobody picked (integrations/mitsuba3/tests/test_render_reference.py).

  random_scene.py SEED OUT.gltf [--all-lights]

What it draws (docs/renderer.md, "Random scenes"): a 10 x 10 grey floor (double-sided), one to
four boxes or quads of random colour, size, orientation and position above it (half of them
double-sided), one to three emissive quads (one-sided unless double-sided is drawn, 40%) of side
0.05 to 2.5, most facing a random point of the floor and some in a random orientation (so that
some face away from everything), with KHR_materials_emissive_strength, and a perspective camera
looking at the middle of the scene from a random side. Lambertian base colours only (metallic
0): what both renderers share. Embedded buffer, so the file stands alone.

With --all-lights, the same scene (the same draws) plus, from a second stream of the seed, one or
two emissive meshes that are not rectangles (UV spheres or regular polygons of 3 to 8 sides, of
radius 0.05 to 1, one-sided or double-sided) and zero to two KHR_lights_punctual point or
directional lights (what mitsuba_reference.py translates): the renderer's mesh emitters and
punctual lights on scenes nobody picked.
"""
import base64
import json
import math
import random
import sys

import numpy as np


def random_rotation(rng):
    """A uniformly random rotation as a glTF quaternion (x, y, z, w)."""
    q = np.array([rng.gauss(0, 1) for _ in range(4)])
    return [float(v) for v in q / np.linalg.norm(q)]


def quaternion(m):
    """The unit quaternion (x, y, z, w) of the rotation matrix m (Shepperd's method)."""
    t = np.trace(m)
    if t > 0:
        s = 2 * math.sqrt(t + 1)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4]
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2 * math.sqrt(1 + m[i, i] - m[j, j] - m[k, k])
        q = [0.0] * 4
        q[i] = s / 4
        q[j] = (m[j, i] + m[i, j]) / s
        q[k] = (m[k, i] + m[i, k]) / s
        q[3] = (m[k, j] - m[j, k]) / s
    return [float(v) for v in q]


def facing(eye, target):
    """The rotation that turns a node's -Z axis (a glTF camera's view direction) from eye towards target."""
    f = np.asarray(target, float) - np.asarray(eye, float)
    f /= np.linalg.norm(f)
    up = np.array([0.0, 1.0, 0.0]) if abs(f[1]) < 0.99 else np.array([1.0, 0.0, 0.0])
    z = -f
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    return quaternion(np.stack([x, np.cross(z, x), z], axis=1))


class Builder:
    """Meshes, accessors and one embedded buffer."""

    def __init__(self):
        self.blob = bytearray()
        self.views, self.accessors, self.meshes, self.materials, self.nodes = [], [], [], [], []

    def accessor(self, array, target, kind, component):
        while len(self.blob) % 4:
            self.blob += b"\0"
        data = array.tobytes()
        self.views.append({"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data), "target": target})
        self.blob += data
        acc = {"bufferView": len(self.views) - 1, "componentType": component, "count": int(array.shape[0]), "type": kind}
        if kind == "VEC3":
            acc["min"] = [float(v) for v in array.min(0)]
            acc["max"] = [float(v) for v in array.max(0)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def mesh(self, positions, normals, indices, material):
        attributes = {"POSITION": self.accessor(np.asarray(positions, np.float32), 34962, "VEC3", 5126),
                      "NORMAL": self.accessor(np.asarray(normals, np.float32), 34962, "VEC3", 5126)}
        idx = self.accessor(np.asarray(indices, np.uint32), 34963, "SCALAR", 5125)
        self.meshes.append({"primitives": [{"attributes": attributes, "indices": idx, "material": material}]})
        return len(self.meshes) - 1

    def material(self, m):
        self.materials.append(m)
        return len(self.materials) - 1

    def node(self, n):
        self.nodes.append(n)


def quad(sx, sy):
    """An sx x sy quad in the xy plane, front face +z, centred at the origin."""
    p = [[-sx / 2, -sy / 2, 0], [sx / 2, -sy / 2, 0], [sx / 2, sy / 2, 0], [-sx / 2, sy / 2, 0]]
    return p, [[0, 0, 1]] * 4, [0, 1, 2, 0, 2, 3]


def box(size):
    """An axis-aligned box of the given size, centred at the origin, faces outward."""
    positions, normals, indices = [], [], []
    half = np.asarray(size, float) / 2
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u = np.zeros(3)
            u[(axis + 1) % 3] = 1
            v = np.cross(n, u)  # (u, v, n) right-handed: counter-clockwise seen from outside
            base = len(positions)
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                positions.append(list((n + a * u + b * v) * half))
                normals.append(list(n))
            indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    return positions, normals, indices


def sphere(radius, n_lat, n_lon):
    """A UV sphere centred at the origin, counter-clockwise seen from outside."""
    positions = [[0, radius, 0], [0, -radius, 0]]
    for i in range(1, n_lat):
        th = math.pi * i / n_lat
        for j in range(n_lon):
            ph = 2 * math.pi * j / n_lon
            positions.append([radius * math.sin(th) * math.cos(ph), radius * math.cos(th),
                              radius * math.sin(th) * math.sin(ph)])
    ring = lambda i, j: 2 + (i - 1) * n_lon + j % n_lon
    tris = []
    for j in range(n_lon):
        tris += [(0, ring(1, j), ring(1, j + 1)), (1, ring(n_lat - 1, j + 1), ring(n_lat - 1, j))]
        for i in range(1, n_lat - 1):
            tris += [(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)), (ring(i, j), ring(i + 1, j + 1), ring(i, j + 1))]
    indices = []
    for t in tris:  # each outwards: (b - a) x (c - a) along the centroid
        a, bb, c = (np.asarray(positions[k], float) for k in t)
        indices += list(t) if np.dot(np.cross(bb - a, c - a), a + bb + c) > 0 else [t[0], t[2], t[1]]
    normals = [list(np.asarray(q) / radius) for q in positions]
    return positions, normals, indices


def polygon(radius, sides):
    """A regular polygon in the xy plane as a fan, front face +z."""
    positions = [[0, 0, 0]] + [[radius * math.cos(2 * math.pi * i / sides), radius * math.sin(2 * math.pi * i / sides), 0]
                               for i in range(sides)]
    return positions, [[0, 0, 1]] * len(positions), [i for k in range(sides) for i in (0, 1 + k, 1 + (k + 1) % sides)]


def emissive(b, rng, strength, size):
    """An emissive material (black base): a random colour, 40% double-sided, emissive strength
    uniform in [1, strength] / size (smaller emitters brighter)."""
    return b.material({"emissiveFactor": [rng.uniform(0.3, 1) for _ in range(3)],
                       "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0},
                       "doubleSided": rng.random() < 0.4,
                       "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": rng.uniform(1, strength) / size}}})


def other_lights(seed, b):
    """--all-lights: emissive meshes that are not rectangles and punctual lights, from their own stream."""
    rng = random.Random(seed * 7919 + 1)
    for _ in range(rng.randint(1, 2)):
        radius = rng.choice([0.05, 0.2, 0.5, 1.0])
        m = emissive(b, rng, 10, radius)
        shape = sphere(radius, rng.randint(4, 10), rng.randint(6, 16)) if rng.random() < 0.5 else \
            polygon(radius, rng.randint(3, 8))
        b.node({"mesh": b.mesh(*shape, m), "rotation": random_rotation(rng),
                "translation": [rng.uniform(-2.5, 2.5), rng.uniform(radius + 0.1, 3.5), rng.uniform(-2.5, 2.5)]})
    lights = []
    for _ in range(rng.randint(0, 2)):
        colour = [rng.uniform(0.3, 1) for _ in range(3)]
        if rng.random() < 0.6:
            lights.append({"type": "point", "color": colour, "intensity": rng.uniform(0.5, 10)})
            node = {"translation": [rng.uniform(-2.5, 2.5), rng.uniform(0.3, 3.5), rng.uniform(-2.5, 2.5)]}
        else:
            lights.append({"type": "directional", "color": colour, "intensity": rng.uniform(0.2, 2)})
            aim = [rng.uniform(-1, 1), -rng.uniform(0.3, 1), rng.uniform(-1, 1)]  # downwards
            node = {"rotation": facing([0, 0, 0], aim)}
        b.node(dict(node, extensions={"KHR_lights_punctual": {"light": len(lights) - 1}}))
    return lights


def scene(seed, all_lights=False):
    rng = random.Random(seed)
    b = Builder()
    floor = b.material({"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0},
                        "doubleSided": True})
    b.node({"mesh": b.mesh(*quad(10, 10), floor), "rotation": [-math.sqrt(0.5), 0, 0, math.sqrt(0.5)]})
    for _ in range(rng.randint(1, 4)):
        colour = [rng.uniform(0.1, 0.9) for _ in range(3)] + [1]
        m = b.material({"pbrMetallicRoughness": {"baseColorFactor": colour, "metallicFactor": 0},
                        "doubleSided": rng.random() < 0.5})
        shape = box([rng.uniform(0.3, 1.5) for _ in range(3)]) if rng.random() < 0.6 else \
            quad(rng.uniform(0.5, 3), rng.uniform(0.5, 3))
        b.node({"mesh": b.mesh(*shape, m), "rotation": random_rotation(rng),
                "translation": [rng.uniform(-2, 2), rng.uniform(0.3, 2), rng.uniform(-2, 2)]})
    for _ in range(rng.randint(1, 3)):
        side = rng.choice([0.05, 0.3, 1.0, 2.5])
        m = emissive(b, rng, 20, side)
        position = [rng.uniform(-2.5, 2.5), rng.uniform(0.2, 3.5), rng.uniform(-2.5, 2.5)]
        # the quad's front (+z) faces the floor point: facing() turns -z towards it, so aim away
        target = [rng.uniform(-1, 1), 0, rng.uniform(-1, 1)]
        rotation = facing(position, 2 * np.asarray(position) - target) if rng.random() < 0.7 else random_rotation(rng)
        b.node({"mesh": b.mesh(*quad(side * rng.uniform(0.5, 2), side * rng.uniform(0.5, 2)), m),
                "rotation": rotation, "translation": position})
    eye = [rng.uniform(-5, 5), rng.uniform(1, 5), rng.uniform(4, 7) * rng.choice([-1, 1])]
    b.node({"camera": 0, "translation": eye, "rotation": facing(eye, [0, 0.5, 0])})
    used = ["KHR_materials_emissive_strength"]
    extensions = {}
    if all_lights:
        lights = other_lights(seed, b)
        if lights:
            used.append("KHR_lights_punctual")
            extensions = {"KHR_lights_punctual": {"lights": lights}}
    d = {"asset": {"version": "2.0", "generator": "rectsample random_scene.py, seed %d" % seed},
            "extensionsUsed": used, "scene": 0,
            "scenes": [{"nodes": list(range(len(b.nodes)))}], "nodes": b.nodes,
            "cameras": [{"type": "perspective", "perspective": {"yfov": rng.uniform(0.5, 1.0), "znear": 0.01}}],
            "materials": b.materials, "meshes": b.meshes, "accessors": b.accessors, "bufferViews": b.views,
            "buffers": [{"byteLength": len(b.blob),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(b.blob)).decode()}]}
    if extensions:
        d["extensions"] = extensions
    return d


def main():
    all_lights = "--all-lights" in sys.argv[3:]
    if len(sys.argv) != 3 + all_lights or any(a != "--all-lights" for a in sys.argv[3:]):
        sys.exit("usage: random_scene.py SEED OUT.gltf [--all-lights]")
    try:
        seed = int(sys.argv[1])
    except ValueError:
        sys.exit("random_scene.py: the seed must be an integer, not %r" % sys.argv[1])
    try:
        with open(sys.argv[2], "w") as f:
            json.dump(scene(seed, all_lights), f)
    except OSError as e:
        sys.exit("random_scene.py: cannot write %s: %s" % (sys.argv[2], e.strerror))


if __name__ == "__main__":
    main()
