"""rectsample-render against an independent renderer: the same glTF scenes rendered by Mitsuba 3
(examples/render/tools/mitsuba_reference.py reads the glTF itself and builds a Mitsuba scene of
the renderer's documented conventions). Needs the renderer binary: RECTSAMPLE_RENDER (set by
this directory's CMakeLists.txt when build/ci has one); skipped otherwise."""
import json
import os
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
TOOL = ROOT / "examples" / "render" / "tools" / "mitsuba_reference.py"
RENDER = os.environ.get("RECTSAMPLE_RENDER", "")
SHARED = ROOT.parent / "shared" / "scenes"
BEVY = SHARED / "cornell_box_bevy" / "CornellBox.glb"
# five emissive cubes of one primitive each, light-sampled as 30 rectangle lights (planar pieces);
# its camera's aspect ratio is 2
EMISSIVE = SHARED / "EmissiveStrengthTest" / "glTF-Binary" / "EmissiveStrengthTest.glb"
# an orthographic glTF camera (xmag 2.4, ymag 1.8); a screen of alphaMode BLEND, alpha 0.5, between
# the light and the plane (coverage for camera and shadow rays: Mitsuba's volpath through a mask)
DATA = ROOT / "examples" / "render" / "tests" / "data"
ORTHO = DATA / "plane_emissive_ortho.gltf"
# emissive meshes that are not rectangles (a one-sided sphere, a double-sided hexagon): the
# renderer light-samples them by area (scene.hpp's mesh_emitter), Mitsuba as its area emitters
MESHES = DATA / "plane_emissive_meshes.gltf"
# KHR_lights_punctual point and directional lights beside the rectangle light, a box casting shadows
PUNCTUAL = DATA / "plane_punctual_shadow.gltf"
SCENES = [ROOT / "examples" / "scenes" / "cornell-ball-close.gltf", ROOT / "examples" / "scenes" / "cornell-ball-size16.gltf",
          ORTHO, DATA / "plane_alpha_blend05.gltf", MESHES, PUNCTUAL]
SCENES += [s for s in (BEVY, EMISSIVE) if s.exists()]
SIZE = {EMISSIVE.name: ("96", "48"), ORTHO.name: ("64", "48")}


@pytest.mark.skipif(not (RENDER and os.path.exists(RENDER)), reason="no rectsample-render (RECTSAMPLE_RENDER)")
@pytest.mark.parametrize("scene", SCENES, ids=lambda p: p.name)
@pytest.mark.parametrize("method", ["sr", "as"])
def test_render_matches_mitsuba(scene, method, tmp_path):
    ours = tmp_path / "ours.exr"
    w, h = SIZE.get(scene.name, ("64", "64"))
    subprocess.run([RENDER, str(scene), "-o", str(ours), "--stderr-out", str(tmp_path / "ours_err.exr"), "--width", w,
                    "--height", h, "--spp", "64", "--method", method, "--seed", "3", "--quiet", "--no-png"], check=True)
    assert json.load(open(tmp_path / "ours.json"))["camera_used"]["yfov"] > 0
    r = subprocess.run([sys.executable, str(TOOL), str(scene), "-o", str(tmp_path / "ref.exr"), "--camera-json",
                        str(tmp_path / "ours.json"), "--width", w, "--height", h, "--spp", "1024", "--variant",
                        "scalar_rgb", "--compare", str(ours)], check=True, capture_output=True, text=True)
    print(r.stdout)
    ratio = float(re.search(r"\(ratio ([0-9.]+)\)", r.stdout).group(1))
    median, p95 = map(float, re.search(r"median \|diff\|/ref ([0-9.]+), 95th ([0-9.]+)", r.stdout).groups())
    # measured (64x64, these sample counts): means within 0.2%, block medians 0.3%, 95th 1-2%;
    # a convention error (camera, orientation, sidedness, units, filter) is off by far more
    assert abs(ratio - 1.0) < 0.01, r.stdout
    assert median < 0.01 and p95 < 0.05, r.stdout


RANDOM_SCENE = ROOT / "examples" / "render" / "tools" / "random_scene.py"


@pytest.mark.skipif(not (RENDER and os.path.exists(RENDER)), reason="no rectsample-render (RECTSAMPLE_RENDER)")
@pytest.mark.parametrize("seed", [1, 2, 3, 4])
@pytest.mark.parametrize("method", ["sr", "as"])
@pytest.mark.parametrize("lights", [[], ["--all-lights"]], ids=["rect-lights", "all-lights"])
def test_random_scene_matches_mitsuba(seed, method, lights, tmp_path):
    """Scenes nobody picked (random_scene.py): boxes, quads and 1-3 rectangle lights of any size and
    orientation, some seen directly, some facing away; with --all-lights also emissive spheres and
    polygons (mesh emitters) and punctual point and directional lights."""
    scene = tmp_path / ("random%d.gltf" % seed)
    subprocess.run([sys.executable, str(RANDOM_SCENE), str(seed), str(scene)] + lights, check=True)
    ours = tmp_path / "ours.exr"
    subprocess.run([RENDER, str(scene), "-o", str(ours), "--stderr-out", str(tmp_path / "ours_err.exr"), "--width", "64",
                    "--height", "64", "--spp", "64", "--method", method, "--seed", "3", "--quiet", "--no-png"], check=True)
    r = subprocess.run([sys.executable, str(TOOL), str(scene), "-o", str(tmp_path / "ref.exr"), "--width", "64",
                        "--height", "64", "--spp", "1024", "--variant", "scalar_rgb", "--compare", str(ours),
                        "--compare-err", str(tmp_path / "ours_err.exr")], check=True, capture_output=True, text=True)
    print(r.stdout)
    ratio = float(re.search(r"\(ratio ([0-9.]+)\)", r.stdout).group(1))
    median = float(re.search(r"median \|diff\|/ref ([0-9.]+)", r.stdout).group(1))
    z = float(re.search(r"differ by ([0-9.]+) of ours' standard errors", r.stdout).group(1))
    # a small light seen directly makes the image mean noisy (pixel coverage): the means must agree
    # within 5 of our standard errors, or within 0.5% (the reference's own noise at 1024 spp,
    # which our standard error does not include: measured 0.2% on smooth scenes)
    assert z < 5 or abs(ratio - 1.0) < 0.005, r.stdout
    assert median < 0.01, r.stdout
