#!/usr/bin/env python3
"""Equal-spp and equal-time comparison of rectsample_rect's methods against Mitsuba's `area`.

    build/mitsuba-venv/bin/python integrations/mitsuba3/compare.py [--variant scalar_rgb]
        [--size 64] [--seeds 16] [--spp 4] [--light-scale 1] [--image out.png]

Cornell box (mi.cornell_box()), `direct` integrator (one emitter and one BSDF sample, MIS) and
`path` (max_depth 4). Variance per pixel from --seeds renders at --spp with independent seeds,
averaged over smooth pixels (see tests/test_variance.py) and over all pixels; time per spp
is the best of five renders at 64 spp, timed in interleaved rounds (after a warm-up render,
so JIT compilation is excluded). Equal-time efficiency = 1 / (variance x time), relative to `area`.
"""
import argparse
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import rectsample_mitsuba as rm  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--variant", default="scalar_rgb")
ap.add_argument("--size", type=int, default=64)
ap.add_argument("--seeds", type=int, default=16)
ap.add_argument("--spp", type=int, default=4)
ap.add_argument("--light-scale", type=float, default=1.0)
ap.add_argument("--integrators", default="direct,path")
ap.add_argument("--image", help="write a PNG strip: area | sr | sr-cos at --spp (direct)")
a = ap.parse_args()
rm.use(a.variant)
import mitsuba as mi  # noqa: E402


def scene(method, integrator):
    return mi.load_dict(rm.cornell(method, integrator, a.size, a.light_scale))


def ms_per_spp(scenes, rounds=5, spp=64):
    """Best time per spp of each scene, timed in interleaved rounds (the machine is shared)."""
    for sc in scenes:
        rm.render(sc, 4, seed=123)  # warm-up (JIT compilation in the llvm variant)
    best = [1e9] * len(scenes)
    for r in range(rounds):
        for k, sc in enumerate(scenes):
            t = time.perf_counter()
            rm.render(sc, spp, seed=200 + r)
            best[k] = min(best[k], time.perf_counter() - t)
    return [b / spp * 1e3 for b in best]


print(f"variant {a.variant}, {a.size}x{a.size}, light scale {a.light_scale}, {a.seeds} seeds x {a.spp} spp")
strip = []
for integrator in a.integrators.split(","):
    ref = rm.render(scene("sr-cos", integrator), 1024, seed=999).mean(axis=2)
    p = np.pad(ref, 1, mode="edge")
    c = p[1:-1, 1:-1]
    g = np.max([np.abs(c - p[:-2, 1:-1]), np.abs(c - p[2:, 1:-1]), np.abs(c - p[1:-1, :-2]), np.abs(c - p[1:-1, 2:])], axis=0)
    smooth = (g < 0.1 * c) & (c > 0) & (c < 1.0)
    rows = []
    scenes = [scene(m, integrator) for m in [None] + rm.METHODS]
    times = ms_per_spp(scenes)
    for m, sc, t in zip([None] + rm.METHODS, scenes, times):
        imgs = np.array([rm.render(sc, a.spp, seed=s) for s in range(a.seeds)])
        if a.image and integrator == "direct" and m in (None, "sr", "sr-cos"):
            strip.append(imgs[0])
        v = imgs.mean(axis=3).var(axis=0, ddof=1)
        rows.append((m or "area (Mitsuba)", imgs.mean(), v[smooth].mean(), v.mean(), t))
    base = rows[0]
    print(f"\n{integrator}: {int(smooth.sum())} smooth pixels of {a.size * a.size}")
    print("| emitter | mean | var ratio, smooth px | var ratio, all px | ms/spp | equal-time efficiency, smooth px |")
    print("|---|---|---|---|---|---|")
    for name, mean, vs, va, t in rows:
        print(f"| {name} | {mean:.4f} | {vs / base[2]:.3f} | {va / base[3]:.3f} | {t:.2f} | "
              f"{(base[2] * base[4]) / (vs * t):.2f}x |")
if a.image and strip:
    img = np.concatenate([np.pad(s, ((0, 0), (0, 2), (0, 0)), constant_values=1) for s in strip], axis=1)[:, :-2]
    bmp = mi.Bitmap(img.astype(np.float32), mi.Bitmap.PixelFormat.RGB)
    bmp.convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.UInt8, srgb_gamma=True).write(a.image)
    print(f"\nwrote {a.image}: area | sr | sr-cos, direct, {a.spp} spp")
