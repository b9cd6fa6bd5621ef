"""Helpers shared by the tests and compare.py: find the plugin, pick variants, build scenes.

The plugin is found through RECTSAMPLE_MITSUBA_PLUGIN_DIR (the CMake build folder that holds
plugins/rectsample_rect.so; CTest sets it) or build/mitsuba next to the repository root.
"""
import os
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]

# llvm_ad_rgb needs Dr.Jit pointed at LLVM >= 16 before it first loads LLVM
_LLVM_CANDIDATES = ["/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so",
                    "/usr/lib/x86_64-linux-gnu/libLLVM.so.18.1", "/usr/lib/x86_64-linux-gnu/libLLVM-18.so",
                    "/usr/lib/x86_64-linux-gnu/libLLVM-17.so", "/usr/lib/x86_64-linux-gnu/libLLVM-16.so"]
if "DRJIT_LIBLLVM_PATH" not in os.environ:
    for c in _LLVM_CANDIDATES:
        if os.path.exists(c):
            os.environ["DRJIT_LIBLLVM_PATH"] = c
            break

import mitsuba as mi  # noqa: E402

PLUGIN_DIR = pathlib.Path(os.environ.get("RECTSAMPLE_MITSUBA_PLUGIN_DIR", ROOT / "build" / "mitsuba"))


def _methods():
    """The plugin's methods: the registry's entries that run on JIT arrays (rectsample/methods.hpp),
    as the plugin's build lists them in <build>/methods.txt."""
    f = PLUGIN_DIR / "methods.txt"
    if not f.is_file():
        raise RuntimeError(f"{f} is missing: build the plugin first (integrations/mitsuba3/test.sh)")
    return [line.strip() for line in f.read_text().splitlines() if line.strip()]


METHODS = _methods()
_resolver_done = False


def plugin_dir():
    return PLUGIN_DIR


def llvm_built():
    return os.environ.get("RECTSAMPLE_MITSUBA_LLVM", "1") not in ("0", "OFF", "FALSE", "")


def llvm_usable():
    """llvm_ad_rgb is built and Dr.Jit has an LLVM >= 16 to run it on."""
    if not llvm_built() or "DRJIT_LIBLLVM_PATH" not in os.environ:
        return False
    try:
        mi.set_variant("llvm_ad_rgb")
        import drjit as dr
        return bool(dr.has_backend(dr.JitBackend.LLVM))
    except Exception:
        return False


def variants():
    v = ["scalar_rgb"]
    if llvm_usable():
        v.append("llvm_ad_rgb")
    return v


def use(variant):
    """Select a variant and make the plugin folder known to Mitsuba's file resolver."""
    global _resolver_done
    mi.set_variant(variant)
    if not _resolver_done:
        if not (PLUGIN_DIR / "plugins" / "rectsample_rect.so").exists():
            raise RuntimeError(f"no plugin at {PLUGIN_DIR}/plugins/rectsample_rect.so: build integrations/mitsuba3")
        mi.file_resolver().prepend(str(PLUGIN_DIR))
        _resolver_done = True


def emitter(method, radiance=None):
    """The light's emitter: Mitsuba's own `area` for method None, else rectsample_rect."""
    rad = {"type": "rgb", "value": radiance or [18.387, 13.9873, 6.75357]}
    if method is None:
        return {"type": "area", "radiance": rad}
    return {"type": "rectsample_rect", "method": method, "radiance": rad}


def cornell(method, integrator="direct", size=32, light_scale=1.0, **integrator_props):
    """Mitsuba's Cornell box (mi.cornell_box()) at size x size, box filter, light emitter replaced.

    light_scale > 1 enlarges the ceiling light (the default is Mitsuba's 0.46 x 0.38)."""
    d = mi.cornell_box()
    d["sensor"]["film"]["width"] = size
    d["sensor"]["film"]["height"] = size
    d["sensor"]["film"]["rfilter"] = {"type": "box"}
    d["integrator"] = {"type": integrator, **integrator_props}
    if integrator == "path":
        d["integrator"].setdefault("max_depth", 4)
    d["light"]["emitter"] = emitter(method)
    if light_scale != 1.0:
        T = mi.ScalarTransform4f
        d["light"]["to_world"] = (T().translate([0, 0.99, 0.01]) @ T().rotate([1, 0, 0], 90)
                                  @ T().scale([0.23 * light_scale, 0.19 * light_scale, 1]))
    return d


def render(scene, spp, seed=0):
    import numpy as np
    return np.array(mi.render(scene, spp=spp, seed=seed), dtype=np.float64)
