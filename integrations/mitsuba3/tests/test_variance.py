"""Per-pixel variance at equal spp against Mitsuba's `area` emitter, on smooth pixels.

Cornell box 48 x 48. Per-pixel variance from 16 renders at 4 spp with independent seeds.
Smooth pixels: not the light, and within 10 % of their four neighbours in a low-noise
reference (sr-cos, 1024 spp), i.e. away from geometric edges and penumbrae, where the camera's
footprint and visibility (which no light sampler changes) would dominate. Ratios are printed and
written to mitsuba_variance_<variant>.json in the working directory."""
import json

import numpy as np
import pytest

import rectsample_mitsuba as rm
import mitsuba as mi

SIZE, SEEDS, SPP = 48, 16, 4
CASES = {"nee": ("direct", {"bsdf_samples": 0}), "direct": ("direct", {}), "path": ("path", {})}
_results = {}


def smooth_mask(integrator, props):
    ref = rm.render(mi.load_dict(rm.cornell("sr-cos", integrator, SIZE, **props)), 1024, seed=999).mean(axis=2)
    p = np.pad(ref, 1, mode="edge")
    c = p[1:-1, 1:-1]
    g = np.max([np.abs(c - p[:-2, 1:-1]), np.abs(c - p[2:, 1:-1]), np.abs(c - p[1:-1, :-2]), np.abs(c - p[1:-1, 2:])], axis=0)
    return (g < 0.1 * c) & (c > 0) & (c < 1.0), c < 2.0  # smooth pixels; pixels that are not the light


def variance(method, integrator, props):
    scene = mi.load_dict(rm.cornell(method, integrator, SIZE, **props))
    imgs = np.array([rm.render(scene, SPP, seed=s).mean(axis=2) for s in range(SEEDS)])
    return imgs.var(axis=0, ddof=1)


def ratios(variant, case):
    key = (variant, case)
    if key not in _results:
        integrator, props = CASES[case]
        smooth, room = smooth_mask(integrator, props)
        base = variance(None, integrator, props)
        out = {"smooth_pixels": int(smooth.sum()), "pixels": SIZE * SIZE}
        for m in rm.METHODS:
            v = variance(m, integrator, props)
            out[m] = {"smooth": float(v[smooth].mean() / base[smooth].mean()),
                      "room": float(v[room].mean() / base[room].mean()),
                      "image": float(v.mean() / base.mean())}
        _results[key] = out
        print(f"\n{variant} {case}: variance / area's at {SPP} spp ({out['smooth_pixels']} smooth pixels of {out['pixels']}): "
              + ", ".join(f"{m} {out[m]['smooth']:.3f} (room {out[m]['room']:.3f}, image {out[m]['image']:.3f})" for m in rm.METHODS))
        with open(f"mitsuba_variance_{variant}.json", "w") as f:
            json.dump({f"{v}/{c}": r for (v, c), r in _results.items() if v == variant}, f, indent=1)
    return _results[key]


@pytest.mark.parametrize("case", ["nee", "direct"])
def test_sr_lower_variance_than_area(variant, case):
    r = ratios(variant, case)
    assert r["smooth_pixels"] >= 50
    assert r["area"]["smooth"] == pytest.approx(1.0, abs=1e-3)  # the plugin's area is Mitsuba's map
    assert r["sr"]["smooth"] < 0.5
    assert r["sr-cos"]["smooth"] < 0.5
    assert r["sr-cos"]["smooth"] < r["sr"]["smooth"] * 1.1
    assert r["as-progressive"]["smooth"] < 1.0


def test_path_variance_not_higher(variant):
    """With indirect light the emitter's share of the variance is smaller; sr still helps."""
    r = ratios(variant, "path")
    assert r["sr"]["smooth"] < 1.0
    assert r["sr-cos"]["smooth"] < 1.0
