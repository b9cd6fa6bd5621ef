#!/usr/bin/python3
"""A stand-in for rectsample-render in the study's tests: same command line, EXR + JSON sidecar, with
known error D = a_m n^-b_m (per pixel noise) and render time c_m n + 0.01 s, deterministic in the seed."""
import json
import os
import subprocess
import sys
import tempfile
import zlib

import numpy as np

METHODS = {"area": (0.05, 1.0, 1e-5), "fast": (0.2, 1.7, 1e-5), "slow": (0.3, 1.5, 1.07e-5)}


def main(a):
    if "--list-methods" in a:
        for m in METHODS:
            print(f"{m:16s} available")
        print("sr               needs rectsample/sr.hpp, which is not in the library yet")
        return 0
    opt = {a[i]: a[i + 1] for i in range(1, len(a) - 1) if a[i].startswith("-") and not a[i + 1].startswith("--")}
    scene, out = a[0], opt["-o"]
    if not os.path.isfile(scene):
        print(f"cannot read {scene}", file=sys.stderr)
        return 1
    m, n, w, h, seed = opt["--method"], int(opt["--light-samples"]), int(opt["--width"]), int(opt["--height"]), int(opt["--seed"])
    am, bm, cm = METHODS[m]
    tag = zlib.crc32(f"{scene}|{m}|{n}|{seed}".encode())
    rng = np.random.default_rng(tag)
    yy, xx = np.mgrid[0:h, 0:w]
    truth = np.stack([0.5 + 0.3 * np.sin(xx / 5.0 + seed), 0.4 + 0.2 * np.cos(yy / 7.0), 0.3 + 0.0 * xx], axis=2)
    scale = 1.0 + (zlib.crc32(scene.encode()) % 5) / 10.0
    img = truth + rng.normal(0, np.sqrt(scale * am * n ** -bm / 3), truth.shape)
    if True:  # FITS bytes under the .exr name: read_exr recognises them (no oiiotool round trip)
        fits = out
        data = img.astype(">f4").tobytes()
        cards = ["SIMPLE  =                    T", "BITPIX  =                  -32", "NAXIS   =                    3",
                 "NAXIS1  =                    3", f"NAXIS2  = {w:20d}", f"NAXIS3  = {h:20d}", "END"]
        hdr = "".join(c.ljust(80) for c in cards).ljust(2880).encode()
        with open(fits, "wb") as f:
            f.write(hdr + data + b"\0" * ((-len(data)) % 2880))
    t = cm * n * w * h / 576 + 0.01 * scale
    with open(os.path.splitext(out)[0] + ".json", "w") as f:
        json.dump({"method": m, "light_samples": n, "timings_s": {"render": t, "light_sampling": t / 2, "total": t + 0.01},
                   "light_samples_drawn": n * w * h, "shading_points": w * h}, f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
