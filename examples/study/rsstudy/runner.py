"""Running the grid: renders (rectsample-render) and analytic batches (rectsample-study-analytic)."""
import csv
import hashlib
import io
import json
import math
import os
import shutil
import subprocess
import tempfile

import numpy as np

from .common import StudyError

# ---------------------------------------------------------------------------------- images


def read_exr(path, oiiotool="oiiotool"):
    """Linear RGB float image (H, W, 3) from an EXR, through oiiotool -> FITS (no Python EXR module
    is packaged in Debian 12; FITS is a trivial float container that OpenImageIO writes)."""
    with open(path, "rb") as f:
        if f.read(9) == b"SIMPLE  =":  # already FITS (the tests' stand-in renderer writes it)
            f.seek(0)
            return parse_fits(f.read())
    exe = shutil.which(oiiotool)
    if exe is None:
        raise StudyError("oiiotool not found (Debian package openimageio-tools): needed to read the EXRs")
    with tempfile.TemporaryDirectory(prefix="rsstudy-") as d:
        fits = os.path.join(d, "img.fits")
        r = subprocess.run([exe, path, "--ch", "R,G,B", "-d", "float", "-o", fits],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise StudyError(f"oiiotool could not read {path}: {r.stderr.strip()}")
        with open(fits, "rb") as f:
            data = f.read()
    return parse_fits(data)


def parse_fits(data):
    cards, off = {}, 0
    while True:
        block = data[off:off + 2880]
        off += 2880
        if len(block) < 2880:
            raise StudyError("truncated FITS header")
        end = False
        for i in range(0, 2880, 80):
            card = block[i:i + 80].decode("ascii", "replace")
            key = card[:8].strip()
            if key == "END":
                end = True
                break
            if card[8:10] == "= ":
                cards[key] = card[10:].split("/")[0].strip()
        if end:
            break
    if int(cards["BITPIX"]) != -32:
        raise StudyError("unexpected FITS pixel type")
    naxis = int(cards["NAXIS"])
    shape = [int(cards[f"NAXIS{i}"]) for i in range(naxis, 0, -1)]
    count = int(np.prod(shape))
    arr = np.frombuffer(data, dtype=">f4", count=count, offset=off).astype(np.float64).reshape(shape)
    if naxis == 2:
        arr = arr[:, :, None]
    return arr


def image_errors(img, ref):
    """The memo's D and companions, per render, against the reference image.

    D        = mean over pixels of the squared L2 distance in RGB, ||I - R||^2 (the memo's
               "L2 loss"; its sec. 4 notes that D = E Var for it, and its fitted rates
               1.03 / 1.72 / 1.515 are rates of this squared error).
    l2       = mean over pixels of the L2 distance ||I - R|| (not squared).
    rel_mse  = mean over pixels and channels of (I - R)^2 / (R^2 + 1e-2).
    """
    if img.shape != ref.shape:
        raise StudyError(f"image {img.shape} and reference {ref.shape} differ in size")
    diff = img - ref
    bad = ~np.isfinite(diff)
    nonfinite = int(bad.any(axis=2).sum())
    diff = np.where(bad, 0.0, diff)
    sq = (diff ** 2).sum(axis=2)
    return {
        "D": float(sq.mean()),
        "l2": float(np.sqrt(sq).mean()),
        "rel_mse": float((diff ** 2 / (ref ** 2 + 1e-2)).mean()),
        "nonfinite_pixels": nonfinite,
    }


def sha256_file(path, cache={}):
    st = os.stat(path)
    k = (path, st.st_size, st.st_mtime_ns)
    if k not in cache:
        h = hashlib.sha256()
        with open(path, "rb") as f:
            for chunk in iter(lambda: f.read(1 << 20), b""):
                h.update(chunk)
        cache[k] = h.hexdigest()
    return cache[k]


# ---------------------------------------------------------------------------------- renderer


def renderer_methods(renderer):
    """{method: available?} from rectsample-render --list-methods."""
    if renderer is None or not os.path.isfile(renderer):
        raise StudyError(f"renderer not found: {renderer!r} (build rectsample-render, then pass --renderer "
                         f"PATH or set RECTSAMPLE_RENDER)")
    if not os.access(renderer, os.X_OK):
        raise StudyError(f"renderer {renderer} is not executable")
    r = subprocess.run([renderer, "--list-methods"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise StudyError(f"{renderer} --list-methods failed: {r.stderr.strip()}")
    out = {}
    for line in r.stdout.splitlines():
        parts = line.split(None, 1)
        if parts:
            out[parts[0]] = len(parts) > 1 and parts[1].strip().startswith("available")
    return out


def run_render(renderer, scene, out_exr, method, n, spp, width, height, seed, threads, stderr_out=None):
    cmd = [renderer, scene, "-o", out_exr, "--method", method, "--spp", str(spp), "--light-samples", str(n),
           "--width", str(width), "--height", str(height), "--seed", str(seed), "--threads", str(threads),
           "--quiet", "--no-png"]
    if stderr_out:
        cmd += ["--stderr-out", stderr_out]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise StudyError(f"render failed (exit {r.returncode}): {' '.join(cmd)}\n{r.stderr.strip()}")
    with open(os.path.splitext(out_exr)[0] + ".json") as f:
        return json.load(f)


class References:
    """One reference per (scene, seed, image settings), common to every method, cached on disk.

    Rendered with an unbiased method (default area) at ref_n light samples per point, with the
    same spp, size and seed as the study's renders, so that it sees the same camera jitter (the
    renderer draws it from the seed), i.e. the same hit points: the reference converges to the
    exact direct light of the very image each render estimates, and D -> 0 as n grows.
    The cache key is a hash of everything that determines the image: the renderer binary's and
    the scene file's contents, method, light samples, spp, size, seed.
    Its noise: a check image with the same method at q = ref_n / 4 samples gives
    D_check = D(q) + D(ref_n) (independent errors); with a rate b >= 1, D(ref_n) <= D(q) q / ref_n,
    so noise_D = D_check q / (ref_n + q) bounds the reference's own contribution to every D.
    (The renderer's --stderr-out is not used: the spread of the spp camera samples of a pixel
    includes its footprint, which is common to the reference and the renders.)
    """

    def __init__(self, renderer, cache_dir, method, ref_n, spp, width, height, threads):
        self.renderer, self.cache_dir, self.method, self.ref_n = renderer, cache_dir, method, ref_n
        self.spp, self.width, self.height, self.threads = spp, width, height, threads
        self.mem = {}
        try:
            os.makedirs(cache_dir, exist_ok=True)
        except OSError as e:
            raise StudyError(f"cannot create the reference cache {cache_dir}: {e.strerror}")
        if not os.access(cache_dir, os.W_OK):
            raise StudyError(f"the reference cache {cache_dir} is not writable")

    def key(self, scene, seed):
        d = {"renderer_sha256": sha256_file(self.renderer), "scene_sha256": sha256_file(scene),
             "method": self.method, "light_samples": self.ref_n, "spp": self.spp, "width": self.width,
             "height": self.height, "seed": seed, "camera": "default", "mis": False}
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:20], d

    def get(self, scene, seed):
        """(image, info) for the scene and seed, rendering and caching it when missing."""
        k, desc = self.key(scene, seed)
        if k in self.mem:
            return self.mem[k]
        stem = os.path.join(self.cache_dir, f"ref-{os.path.splitext(os.path.basename(scene))[0]}-{k}")
        if not (os.path.exists(stem + ".npy") and os.path.exists(stem + ".info.json")):
            with tempfile.TemporaryDirectory(prefix="ref-", dir=self.cache_dir) as d:
                exr, chk = os.path.join(d, "ref.exr"), os.path.join(d, "check.exr")
                side = run_render(self.renderer, scene, exr, self.method, self.ref_n, self.spp, self.width,
                                  self.height, seed, self.threads)
                img = read_exr(exr)
                # its noise: the same method at a quarter of the samples, against it
                q = max(1, (math.isqrt(self.ref_n) // 2) ** 2)
                run_render(self.renderer, scene, chk, self.method, q, self.spp, self.width, self.height, seed,
                           self.threads)
                d_check = image_errors(read_exr(chk), img)["D"]
                info = dict(desc, key=k, scene=scene, render_s=side.get("timings_s", {}).get("render"),
                            check_light_samples=q, check_D=d_check, noise_D=d_check * q / (self.ref_n + q),
                            mean_radiance=float(img.mean()))
                np.save(stem + ".tmp.npy", img)
                os.replace(stem + ".tmp.npy", stem + ".npy")
                shutil.copyfile(exr, stem + ".exr.tmp")
                os.replace(stem + ".exr.tmp", stem + ".exr")
                with open(stem + ".info.json.tmp", "w") as f:
                    json.dump(info, f, indent=1)
                os.replace(stem + ".info.json.tmp", stem + ".info.json")
        with open(stem + ".info.json") as f:
            info = json.load(f)
        img = np.load(stem + ".npy")
        self.mem = {k: (img, info)}  # keep one in memory (large at full scale)
        return img, info


def render_unit(u, cfg, refs, work_dir):
    """One render of the grid -> one CSV row."""
    ref, rinfo = refs.get(u["scene_path"], u["seed"])
    out = os.path.join(work_dir, f"r-{os.getpid()}.exr")
    side = run_render(cfg.renderer, u["scene_path"], out, u["method"], u["n"], cfg.spp, cfg.width, cfg.height,
                      u["seed"], cfg.threads)
    img = read_exr(out)
    for ext in (".exr", ".json"):
        try:
            os.remove(os.path.splitext(out)[0] + ext)
        except OSError:
            pass
    err = image_errors(img, ref)
    t = side.get("timings_s", {})
    drawn = side.get("light_samples_drawn") or 0
    row = dict(u)
    row.pop("scene_path")
    row.update(err)
    row.update({
        "mode": "render", "spp": cfg.spp, "width": cfg.width, "height": cfg.height, "threads": cfg.threads,
        "ref_method": cfg.ref_method, "ref_n": cfg.ref_n, "ref_key": rinfo["key"], "ref_noise_D": rinfo["noise_D"],
        "render_s": t.get("render"), "render_cpu_s": t.get("render_cpu", ""),
        "light_sampling_s": t.get("light_sampling", ""), "shading_s": t.get("shading", ""),
        "tracing_s": t.get("tracing", ""), "total_s": t.get("total", ""),
        "light_samples_drawn": drawn, "shading_points": side.get("shading_points", ""),
        "s_per_sample": (t.get("render") / drawn) if drawn else "",
        "ns_per_light_sample": (1e9 * t["light_sampling"] / drawn) if drawn and "light_sampling" in t else "",
    })
    return [row]


RENDER_COLUMNS = ["mode", "scene", "method", "n", "repeat", "seed", "spp", "width", "height", "ref_method",
                  "ref_n", "ref_key", "D", "l2", "rel_mse", "nonfinite_pixels", "ref_noise_D", "render_s",
                  "render_cpu_s", "light_sampling_s", "shading_s", "tracing_s", "total_s", "threads",
                  "light_samples_drawn", "shading_points", "s_per_sample", "ns_per_light_sample"]
RENDER_KEY = ["mode", "scene", "method", "n", "repeat", "seed", "spp", "width", "height", "ref_method", "ref_n"]

# ---------------------------------------------------------------------------------- analytic

ANALYTIC_COLUMNS = ["mode", "scene", "config", "method", "n", "repeat", "seed", "configs", "estimate", "exact",
                    "error", "rel_error", "time_ns"]
ANALYTIC_KEY = ["mode", "method", "n", "repeat", "seed", "configs"]


def analytic_methods(tool):
    if tool is None or not os.path.isfile(tool) or not os.access(tool, os.X_OK):
        raise StudyError(f"analytic tool not found: {tool!r} (build the target rectsample-study-analytic, then pass "
                         f"--analytic-tool PATH or set RECTSAMPLE_STUDY_ANALYTIC)")
    r = subprocess.run([tool, "--list-methods"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise StudyError(f"{tool} --list-methods failed: {r.stderr.strip()}")
    return r.stdout.split()


def analytic_unit(u, cfg):
    cmd = [cfg.analytic_tool, "--methods", u["method"], "--counts", str(u["n"]), "--repeat-index", str(u["repeat"]),
           "--configs", str(cfg.configs), "--categories", ",".join(cfg.categories), "--seed", str(u["seed"])]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise StudyError(f"analytic tool failed (exit {r.returncode}): {' '.join(cmd)}\n{r.stderr.strip()}")
    rows = []
    for rec in csv.DictReader(io.StringIO(r.stdout)):
        rows.append({"mode": "analytic", "scene": rec["category"], "config": rec["config"], "method": rec["method"],
                     "n": int(rec["n"]), "repeat": int(rec["repeat"]), "seed": u["seed"], "configs": cfg.configs,
                     "estimate": rec["estimate"], "exact": rec["exact"], "error": rec["error"],
                     "rel_error": rec["rel_error"], "time_ns": rec["time_ns"]})
    return rows
