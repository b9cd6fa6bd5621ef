#!/usr/bin/env python3
"""An independent reference for rectsample-render: the same glTF scene rendered by Mitsuba 3.

The scene is read here with its own small glTF reader (not the renderer's loader), turned
into a Mitsuba 3 scene with the renderer's documented conventions (docs/renderer.md):
two-sided Lambertian surfaces of the base colour factor, emitters of radiance emissiveFactor
x KHR_materials_emissive_strength (one-sided along the triangles' front normal unless the
material is doubleSided), a box pixel filter, direct lighting only (Mitsuba's `direct`
integrator, emitter and BSDF samples combined by MIS). Then, with --compare, the two images
are compared block by block (and, with --compare-err, the difference of the image means is
given in our standard errors).

  mitsuba_reference.py SCENE -o REF.exr [--width W --height H --spp N] [--camera-json SIDECAR]
                       [--compare OURS.exr [--compare-err OURS_err.exr]] [--block 8]

The camera is the scene's first perspective or orthographic camera, or (for scenes without one) the one the
renderer used, read from its JSON sidecar (`camera_used`). Base colour textures are
translated when their factor is 1 and they have no transform; varying vertex colours,
emissive textures, alpha from textures or vertex colours (a constant alphaMode MASK / BLEND
factor is: Mitsuba's mask BSDF), normal maps with a scale or TANGENT (plain ones are: Mitsuba's
normalmap), KHR_texture_transform, EXT_lights_area and KHR_lights_punctual spot lights are not translated
(point and directional lights are: Mitsuba's point and directional emitters) (the script refuses
scenes that use them rather than render something else). Run it with the Python that has
Mitsuba 3 (integrations/mitsuba3/setup.sh installs one into build/mitsuba-venv).
"""
import argparse
import base64
import json
import math
import os
import struct
import sys
import tempfile

import numpy as np

COMPONENT = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
NCOMP = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def load_gltf(path):
    data = open(path, "rb").read()
    bin_chunk = None
    if data[:4] == b"glTF":
        jlen = struct.unpack("<I", data[12:16])[0]
        doc = json.loads(data[20:20 + jlen])
        off = 20 + jlen
        if off + 8 <= len(data):
            blen = struct.unpack("<I", data[off:off + 4])[0]
            bin_chunk = data[off + 8:off + 8 + blen]
    else:
        doc = json.loads(data)
    buffers = []
    for b in doc.get("buffers", []):
        uri = b.get("uri")
        if uri is None:
            buffers.append(bin_chunk)
        elif uri.startswith("data:"):
            buffers.append(base64.b64decode(uri.split(",", 1)[1]))
        else:
            buffers.append(open(os.path.join(os.path.dirname(path), uri), "rb").read())
    return doc, buffers


def accessor(doc, buffers, i):
    a = doc["accessors"][i]
    if "sparse" in a or "bufferView" not in a:
        raise SystemExit("mitsuba_reference: sparse or view-less accessors are not supported")
    v = doc["bufferViews"][a["bufferView"]]
    dt = np.dtype(COMPONENT[a["componentType"]])
    n = NCOMP[a["type"]]
    stride = v.get("byteStride", dt.itemsize * n)
    start = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    buf = buffers[v["buffer"]]
    out = np.empty((a["count"], n), dtype=np.float64)
    for k in range(a["count"]):
        out[k] = np.frombuffer(buf, dtype=dt, count=n, offset=start + k * stride)
    if a.get("normalized"):
        out /= float(np.iinfo(dt).max)
    return out


def local_matrix(node):
    if "matrix" in node:
        return np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T  # column-major in glTF
    t = np.array(node.get("translation", [0, 0, 0]), dtype=np.float64)
    x, y, z, w = node.get("rotation", [0, 0, 0, 1])
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    s = np.diag(node.get("scale", [1, 1, 1]))
    m = np.eye(4)
    m[:3, :3] = r @ s
    m[:3, 3] = t
    return m


def walk(doc):
    """(node, world matrix) for every node of the default scene."""
    scenes = doc.get("scenes", [])
    roots = scenes[doc.get("scene", 0)]["nodes"] if scenes else range(len(doc.get("nodes", [])))
    stack = [(i, np.eye(4)) for i in roots]
    while stack:
        i, parent = stack.pop()
        node = doc["nodes"][i]
        world = parent @ local_matrix(node)
        yield node, world
        stack.extend((c, world) for c in node.get("children", []))


def write_ply(path, pos, nrm, tris, uv=None):
    with open(path, "wb") as f:
        has_n = nrm is not None
        f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % len(pos))
        f.write(b"property float x\nproperty float y\nproperty float z\n")
        if has_n:
            f.write(b"property float nx\nproperty float ny\nproperty float nz\n")
        if uv is not None:
            f.write(b"property float u\nproperty float v\n")
        f.write(b"element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(tris))
        v = np.hstack([pos] + ([nrm] if has_n else []) + ([uv] if uv is not None else []))
        f.write(v.astype("<f4").tobytes())
        faces = np.hstack([np.full((len(tris), 1), 3, dtype=np.uint8).view(np.uint8),
                           np.ascontiguousarray(tris, dtype="<i4").view(np.uint8).reshape(len(tris), 12)])
        f.write(faces.tobytes())


def texture(doc, buffers, tmp, info, prim, factor, count, suffix=""):
    """A base colour texture as a Mitsuba bitmap (sRGB, the glTF sampler's wrap and filter) and the
    primitive's texture coordinates. glTF's uv origin is the image's top-left, like Mitsuba's
    bitmap lookup of PLY texture coordinates (no flip)."""
    if "extensions" in info or any(abs(c - 1.0) > 0 for c in factor):
        raise SystemExit("mitsuba_reference: only plain base colour textures (factor 1, no transform) are translated")
    tex = doc["textures"][info["index"]]
    img = doc["images"][tex["source"]]
    if "bufferView" in img:
        v = doc["bufferViews"][img["bufferView"]]
        data = buffers[v["buffer"]][v.get("byteOffset", 0):v.get("byteOffset", 0) + v["byteLength"]]
    elif img["uri"].startswith("data:"):
        data = base64.b64decode(img["uri"].split(",", 1)[1])
    else:
        raise SystemExit("mitsuba_reference: external image files are not translated")
    ext = ".png" if img.get("mimeType", "image/png") == "image/png" or data[:4] == b"\x89PNG" else ".jpg"
    path = os.path.join(tmp, "t%d%s%s" % (count, suffix, ext))
    open(path, "wb").write(data)
    smp = doc.get("samplers", [{}])[tex["sampler"]] if "sampler" in tex else {}
    wraps = {33071: "clamp", 33648: "mirror", 10497: "repeat"}
    if wraps.get(smp.get("wrapS", 10497)) != wraps.get(smp.get("wrapT", 10497)):
        raise SystemExit("mitsuba_reference: different wrap modes per axis are not translated")
    bitmap = {"type": "bitmap", "filename": path, "raw": False, "wrap_mode": wraps.get(smp.get("wrapS", 10497), "repeat"),
              "filter_type": "nearest" if smp.get("magFilter") == 9728 else "bilinear"}
    uv = accessor(doc, buffers, prim["attributes"]["TEXCOORD_%d" % info.get("texCoord", 0)])
    return bitmap, uv


def scene_dict(doc, buffers, tmp, cam, width, height, spp):
    used = set(doc.get("extensionsUsed", [])) - {"KHR_materials_emissive_strength", "KHR_lights_punctual"}
    if used:
        raise SystemExit("mitsuba_reference: extensions not translated: %s" % ", ".join(sorted(used)))
    mats = doc.get("materials", [])
    d = {"type": "scene", "integrator": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 1}}
    sizes = []
    count = 0
    for node, world in walk(doc):
        if "mesh" not in node:
            continue
        nm = np.linalg.inv(world[:3, :3]).T
        for prim in doc["meshes"][node["mesh"]]["primitives"]:
            mode = prim.get("mode", 4)
            if mode not in (4, 5, 6):
                continue
            colour = np.ones(3)
            if "COLOR_0" in prim["attributes"]:  # only a constant COLOR_0 (it multiplies the base colour)
                c = accessor(doc, buffers, prim["attributes"]["COLOR_0"])[:, :3]
                if np.ptp(c, axis=0).max() > 0:
                    raise SystemExit("mitsuba_reference: a varying COLOR_0 is not translated")
                colour = np.clip(c[0], 0.0, 1.0)
            pos = accessor(doc, buffers, prim["attributes"]["POSITION"])
            pos = (world[:3, :3] @ pos.T).T + world[:3, 3]
            nrm = None
            if "NORMAL" in prim["attributes"]:
                nrm = (nm @ accessor(doc, buffers, prim["attributes"]["NORMAL"]).T).T
                nrm /= np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-30)
            idx = (accessor(doc, buffers, prim["indices"])[:, 0].astype(np.int64) if "indices" in prim
                   else np.arange(len(pos)))
            if mode == 4:
                tris = idx.reshape(-1, 3)
            elif mode == 5:
                tris = np.array([(idx[i], idx[i + 1], idx[i + 2]) if i % 2 == 0 else (idx[i + 1], idx[i], idx[i + 2])
                                 for i in range(len(idx) - 2)])
            else:
                tris = np.array([(idx[0], idx[i], idx[i + 1]) for i in range(1, len(idx) - 1)])
            if np.linalg.det(world[:3, :3]) < 0:
                tris = tris[:, [0, 2, 1]]
            sizes.append(np.ptp(pos, axis=0).max())
            m = mats[prim["material"]] if "material" in prim else {}
            pbr = m.get("pbrMetallicRoughness", {})
            base = [min(max(c, 0.0), 1.0) * k for c, k in zip(pbr.get("baseColorFactor", [1, 1, 1, 1])[:3], colour)]
            reflectance = {"type": "rgb", "value": base}
            uv = None
            if "baseColorTexture" in pbr:
                reflectance, uv = texture(doc, buffers, tmp, pbr["baseColorTexture"], prim, base, count)
            strength = m.get("extensions", {}).get("KHR_materials_emissive_strength", {}).get("emissiveStrength", 1.0)
            emission = [c * strength for c in m.get("emissiveFactor", [0, 0, 0])]
            if max(emission) > 0 and "emissiveTexture" in m:
                raise SystemExit("mitsuba_reference: emissive textures are not translated")
            if max(emission) > 0:
                # the renderer's emitters face along their triangles' geometric normals; Mitsuba's area
                # emitter on a mesh with vertex normals weights its emission by the interpolated
                # normal instead (measured: 0.7% and 1.7% more light from low-poly smooth spheres)
                nrm = None
            bsdf = {"type": "diffuse", "reflectance": reflectance}
            if "normalTexture" in m:  # tangent space of dp/du (as ours without TANGENT), linear texels
                nt = m["normalTexture"]
                if nt.get("scale", 1.0) != 1.0 or "TANGENT" in prim["attributes"] or "extensions" in nt:
                    raise SystemExit("mitsuba_reference: only plain normal maps (scale 1, no TANGENT) are translated")
                nmap, nuv = texture(doc, buffers, tmp, nt, prim, [1, 1, 1], count, suffix="n")
                if uv is not None and not np.array_equal(uv, nuv):
                    raise SystemExit("mitsuba_reference: normal and base colour textures on different uv sets")
                uv = nuv
                bsdf = {"type": "normalmap", "normalmap": dict(nmap, raw=True), "bsdf": bsdf}
            bsdf = {"type": "twosided", "bsdf": bsdf}
            mode = m.get("alphaMode", "OPAQUE")
            if mode != "OPAQUE":  # glTF alpha as coverage: Mitsuba's mask (a constant alpha only)
                if "baseColorTexture" in pbr or "COLOR_0" in prim["attributes"]:
                    raise SystemExit("mitsuba_reference: alpha from textures or vertex colours is not translated")
                alpha = min(max(pbr.get("baseColorFactor", [1, 1, 1, 1])[3], 0.0), 1.0)
                if mode == "MASK":
                    alpha = 1.0 if alpha >= m.get("alphaCutoff", 0.5) else 0.0
                if alpha <= 0.0:
                    continue
                if alpha < 1.0:
                    bsdf = {"type": "mask", "opacity": {"type": "rgb", "value": [alpha] * 3}, "bsdf": bsdf}
                    # direct's shadow rays stop at any shape; volpath's pass masked surfaces with
                    # their opacity (depth 2: still direct lighting only)
                    d["integrator"] = {"type": "volpath", "max_depth": 2}
            ply = os.path.join(tmp, "m%d.ply" % count)
            write_ply(ply, pos, nrm, tris, uv)
            shape = {"type": "ply", "filename": ply, "face_normals": nrm is None, "bsdf": bsdf}
            if max(emission) > 0:
                shape["emitter"] = {"type": "area", "radiance": {"type": "rgb", "value": emission}}
                if m.get("doubleSided"):  # Mitsuba's area emitter is one-sided: a flipped copy behind
                    # each triangle moved along its own back normal (so that on a closed mesh the copy
                    # stays inside: one offset for the whole mesh put half of a sphere's copy in front)
                    e = np.cross(pos[tris[:, 1]] - pos[tris[:, 0]], pos[tris[:, 2]] - pos[tris[:, 0]])
                    back = -e / np.maximum(np.linalg.norm(e, axis=1, keepdims=True), 1e-30)
                    corners = pos[tris] + back[:, None, :] * (1e-5 * sizes[-1])  # (triangles, 3, 3)
                    ply2 = os.path.join(tmp, "m%d_back.ply" % count)
                    write_ply(ply2, corners.reshape(-1, 3), None if nrm is None else -nrm[tris].reshape(-1, 3),
                              np.arange(3 * len(tris)).reshape(-1, 3)[:, [0, 2, 1]])
                    d["shape%d_back" % count] = dict(shape, filename=ply2)
            d["shape%d" % count] = shape
            count += 1
    # KHR_lights_punctual: point (candela) and directional (lux) lights as Mitsuba's point and
    # directional emitters; a spot is refused (Mitsuba's spot falloff is not the extension's cone)
    lights = doc.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
    for k, (node, world) in enumerate(walk(doc)):
        ref = node.get("extensions", {}).get("KHR_lights_punctual")
        if ref is None:
            continue
        L = lights[ref["light"]]
        value = [c * L.get("intensity", 1.0) for c in L.get("color", [1.0, 1.0, 1.0])]
        if L["type"] == "point":
            d["punctual%d" % k] = {"type": "point", "position": world[:3, 3].tolist(),
                                   "intensity": {"type": "rgb", "value": value}}
        elif L["type"] == "directional":
            direction = world[:3, :3] @ np.array([0.0, 0.0, -1.0])
            d["punctual%d" % k] = {"type": "directional", "direction": (direction / np.linalg.norm(direction)).tolist(),
                                   "irradiance": {"type": "rgb", "value": value}}
        else:
            raise SystemExit("mitsuba_reference: a KHR_lights_punctual %s light is not translated" % L["type"])
    # camera: Mitsuba looks along +Z with +X to the image's left
    to_world = np.eye(4)
    to_world[:3, 0] = -np.asarray(cam["right"])
    to_world[:3, 1] = cam["up"]
    to_world[:3, 2] = cam["forward"]
    to_world[:3, 3] = cam["position"]
    import mitsuba as mi
    d["sensor"] = {"type": "perspective", "fov_axis": "y", "fov": math.degrees(cam.get("yfov", 0.69)),
                   "near_clip": 1e-4 * max(sizes), "far_clip": 1e4 * max(sizes),
                   "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": {"type": "box"},
                            "pixel_format": "rgb"},
                   "sampler": {"type": "independent", "sample_count": spp}}
    if cam.get("ymag", 0) > 0:  # orthographic: Mitsuba's view is [-1, 1] x [-1/aspect, 1/aspect] before to_world
        d["sensor"] = dict(d["sensor"], type="orthographic", near_clip=1e-6 * max(sizes))
        del d["sensor"]["fov_axis"], d["sensor"]["fov"]
        to_world = to_world @ np.diag([cam["xmag"], cam["ymag"] * width / height, 1.0, 1.0])
    d["sensor"]["to_world"] = mi.ScalarTransform4f(to_world.tolist())
    return d


def scene_camera(doc, width, height):
    for node, world in walk(doc):
        if "camera" in node:
            c = doc["cameras"][node["camera"]]
            if c.get("type") not in ("perspective", "orthographic"):
                continue
            r = world[:3, :3]
            right, up, fwd = r @ [1, 0, 0], r @ [0, 1, 0], -(r @ [0, 0, 1])
            n = lambda v: (v / np.linalg.norm(v)).tolist()
            frame = {"position": world[:3, 3].tolist(), "right": n(right), "up": n(up), "forward": n(fwd)}
            if c["type"] == "orthographic":  # half extents xmag, ymag (the image is stretched to them)
                return dict(frame, xmag=abs(c["orthographic"]["xmag"]), ymag=abs(c["orthographic"]["ymag"]))
            p = c["perspective"]
            aspect = p.get("aspectRatio", width / height)
            if abs(aspect - width / height) > 1e-3:
                raise SystemExit("mitsuba_reference: the camera's aspectRatio differs from the image's")
            return dict(frame, yfov=p["yfov"])
    return None


def compare(ref, ours, ours_err, block):
    h, w = ref.shape[:2]
    hb, wb = h // block, w // block
    r = ref[:hb * block, :wb * block].reshape(hb, block, wb, block, 3).mean(axis=(1, 3))
    o = ours[:hb * block, :wb * block].reshape(hb, block, wb, block, 3).mean(axis=(1, 3))
    scale = max(float(ref.mean()), 1e-30)
    rel = np.abs(o - r) / (np.abs(r) + 0.05 * scale)  # relative, with a floor in dark blocks
    print("image means: reference %.6g, ours %.6g (ratio %.5f)" % (ref.mean(), ours.mean(), ours.mean() / scale))
    print("blocks %dx%d of %d px: median |diff|/ref %.4f, 95th %.4f, max %.4f" %
          (hb, wb, block, np.median(rel), np.percentile(rel, 95), rel.max()))
    if ours_err is not None:
        e = np.sqrt((ours_err[:hb * block, :wb * block] ** 2).reshape(hb, block, wb, block, 3).sum(axis=(1, 3))) / block ** 2
        z = np.abs(o - r) / np.maximum(e, 1e-30)
        print("ours' own noise per block: median z %.2f (the reference's noise is not included)" % np.median(z))
        # the image mean's standard error, channels taken as fully correlated (an upper bound)
        se = math.sqrt(float((ours_err.mean(axis=2) ** 2).sum())) / (h * w)
        print("image means differ by %.2f of ours' standard errors (%.3g)" %
              (abs(float(ours.mean()) - float(ref.mean())) / max(se, 1e-30), se))
    return float(np.median(rel)), float(ours.mean() / scale)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--width", type=int, default=128)
    ap.add_argument("--height", type=int, default=128)
    ap.add_argument("--spp", type=int, default=256)
    ap.add_argument("--camera-json", help="the renderer's JSON sidecar (its camera_used), for scenes without a camera")
    ap.add_argument("--compare", help="rectsample-render's EXR of the same scene and size")
    ap.add_argument("--compare-err", help="its --stderr-out EXR")
    ap.add_argument("--block", type=int, default=8)
    ap.add_argument("--variant", default="")
    a = ap.parse_args()
    out_dir = os.path.dirname(os.path.abspath(a.output))
    if not os.path.isdir(out_dir) or not os.access(out_dir, os.W_OK):
        raise SystemExit("mitsuba_reference: %s: cannot write there" % a.output)
    import mitsuba as mi
    variant = a.variant or ("llvm_ad_rgb" if "llvm_ad_rgb" in mi.variants() else "scalar_rgb")
    mi.set_variant(variant)
    try:
        doc, buffers = load_gltf(a.scene)
    except (OSError, ValueError, KeyError, IndexError, struct.error) as e:  # missing, truncated, malformed
        raise SystemExit("mitsuba_reference: %s: cannot read the glTF (%s)" % (a.scene, e))
    cam = scene_camera(doc, a.width, a.height)
    if cam is None:
        if not a.camera_json:
            raise SystemExit("mitsuba_reference: the scene has no camera: pass --camera-json SIDECAR")
        cam = json.load(open(a.camera_json))["camera_used"]
        if cam.get("ymag", 0) <= 0 and abs(cam["aspect"] - a.width / a.height) > 1e-3:
            raise SystemExit("mitsuba_reference: the sidecar's aspect differs from the image's")
    with tempfile.TemporaryDirectory() as tmp:
        try:  # out-of-range accessors, NaN vertices (Mitsuba refuses the mesh), ...
            scene = mi.load_dict(scene_dict(doc, buffers, tmp, cam, a.width, a.height, a.spp))
        except (ValueError, KeyError, IndexError, RuntimeError) as e:
            raise SystemExit("mitsuba_reference: %s: cannot build the Mitsuba scene (%s)" % (a.scene, e))
        img = np.array(mi.render(scene, spp=a.spp), dtype=np.float64)[:, :, :3]
    mi.Bitmap(img.astype(np.float32)).write(a.output)
    print("mitsuba_reference: %s (%s, %dx%d, %d spp)" % (a.output, variant, a.width, a.height, a.spp))
    if a.compare:
        ours = np.array(mi.Bitmap(a.compare), dtype=np.float64)[:, :, :3]
        err = np.array(mi.Bitmap(a.compare_err), dtype=np.float64)[:, :, :3] if a.compare_err else None
        if ours.shape != img.shape:
            raise SystemExit("mitsuba_reference: image sizes differ")
        compare(img, ours, err, a.block)


if __name__ == "__main__":
    sys.exit(main())
