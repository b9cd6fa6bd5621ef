#!/usr/bin/env python3
"""Measure rectsample-render on the scene bank and the bevy Cornell box.

For each scene and method: `--repeat` runs at the given size, keep the fastest (the machine
is shared: the minimum is the least disturbed run). Prints a Markdown table of shadow rays
per second and the split of thread time into light sampling / shading / tracing / other.

  bench.py RENDERER [--methods area,sr,...] [--size 256] [--spp 16] [--light-samples 16]
           [--threads 2] [--repeat 3] [--scenes a.gltf,b.glb] [--mis]
Standard library only.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
BANK = os.path.normpath(os.path.join(HERE, "..", "..", "scenes"))
BEVY = os.path.normpath(os.path.join(HERE, "..", "..", "..", "..", "shared", "scenes", "cornell_box_bevy",
                                     "CornellBox.glb"))
VARIANTS = ["close", "tiny", "size4", "size9", "size16", "size25", "size36", "size49"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("renderer")
    ap.add_argument("--methods", default="area")
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--spp", type=int, default=16)  # (docs/performance.md: 4 spp is mostly fixed costs)
    ap.add_argument("--light-samples", type=int, default=16)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--scenes", default="")
    ap.add_argument("--mis", action="store_true")
    a = ap.parse_args()
    scenes = a.scenes.split(",") if a.scenes else \
        [os.path.join(BANK, "cornell-ball-%s.gltf" % v) for v in VARIANTS] + [BEVY]
    print("| scene | method | shadow rays | best render [s] | shadow rays/s [M] | light sampling | shading | tracing | other |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "bench.exr")
        for scene in scenes:
            for m in a.methods.split(","):
                best = None
                for _ in range(a.repeat):
                    cmd = [a.renderer, scene, "-o", out, "--method", m, "--spp", str(a.spp), "--light-samples",
                           str(a.light_samples), "--width", str(a.size), "--height", str(a.size), "--threads",
                           str(a.threads), "--quiet", "--no-png"] + (["--mis"] if a.mis else [])
                    r = subprocess.run(cmd, capture_output=True, text=True)
                    if r.returncode != 0:
                        print("| %s | %s | failed: %s |" % (os.path.basename(scene), m, r.stderr.strip().splitlines()[-1]))
                        break
                    with open(os.path.join(tmp, "bench.json")) as f:
                        d = json.load(f)
                    if best is None or d["timings_s"]["render"] < best["timings_s"]["render"]:
                        best = d
                if best is None:
                    continue
                fr = best["fractions"]
                print("| %s | %s | %d | %.3f | %.1f | %.0f%% | %.0f%% | %.0f%% | %.0f%% |" % (
                    os.path.basename(scene), m, best["rays"]["shadow"], best["timings_s"]["render"],
                    best["shadow_rays_per_s"] / 1e6, 100 * fr["light_sampling"], 100 * fr["shading"],
                    100 * fr["tracing"], 100 * fr["other"]))
                sys.stdout.flush()


if __name__ == "__main__":
    main()
