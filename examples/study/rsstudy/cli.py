"""rectsample-study: the command line."""
import argparse
import glob
import math
import os
import shlex
import sys
import tempfile

from .common import (DEFAULT_METHODS, MEMO_METHODS, MEMO_SCENES, Progress, ResumableCSV, StudyError,
                     light_sample_counts, parse_shard, select_shard)

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # examples/study
REPO = os.path.dirname(os.path.dirname(HERE))

SCALES = {  # --scale presets; every value can be overridden by its own flag
    "default": dict(width=96, height=96, spp=1, counts=10, repeats=1, ref_factor=16, methods=None, configs=64),
    "memo": dict(width=1000, height=1000, spp=4, counts=20, repeats=3, ref_factor=16, methods=MEMO_METHODS,
                 configs=256),
    "tiny": dict(width=24, height=24, spp=1, counts=4, repeats=1, ref_factor=4, methods=None, configs=8),
}


def find_binary(explicit, env, candidates):
    if explicit:
        return explicit
    if os.environ.get(env):
        return os.environ[env]
    for pattern in candidates:
        hits = sorted(glob.glob(os.path.join(REPO, pattern)), key=os.path.getmtime, reverse=True)
        if hits:
            return hits[0]
    return None


def build_parser():
    p = argparse.ArgumentParser(
        prog="rectsample-study",
        description="The memo's study: error and cost per method over a grid of methods x light-sample counts x "
                    "scenes x repeats, then the analysis (convergence, cost, Lemma 4.1, n-hat) and a report. "
                    "`rectsample-study report CSV... --out DIR` analyses existing (e.g. merged shard) CSVs.")
    p.add_argument("--scale", choices=sorted(SCALES), default="default",
                   help="presets: default (~10 min on 2 cores: 96x96, 1 spp, 10 counts, 1 repeat), memo (the memo's "
                        "full scale: 1000x1000, 4 spp, 20 counts, 3 repeats, all memo methods: hours), tiny (tests)")
    p.add_argument("--analytic", action="store_true",
                   help="no rendering: stress-bank configurations with exact irradiance (rectsample-study-analytic)")
    p.add_argument("--methods", help="comma list; default: aa,as,sr,sr-cos, those the build has (area if none)")
    p.add_argument("--counts", help="comma list of light-sample counts (default: K log-spaced squares in [1, 1024])")
    p.add_argument("--num-counts", type=int, help="K for the default counts")
    p.add_argument("--scenes", help="comma list of scene names (cornell-ball-<name>.gltf) or .gltf/.glb paths; "
                                    "default: the memo's 8")
    p.add_argument("--scene-dir", default=os.path.join(REPO, "examples", "scenes"))
    p.add_argument("--repeats", type=int)
    p.add_argument("--seed", type=int, default=1, help="base seed; repeat r renders with seed + r")
    p.add_argument("--width", type=int)
    p.add_argument("--height", type=int)
    p.add_argument("--spp", type=int, help="camera samples per pixel")
    p.add_argument("--threads", type=int, default=2, help="renderer threads (default 2)")
    p.add_argument("--ref-method", default="area", help="unbiased method of the references (default area)")
    p.add_argument("--ref-factor", type=int, help="reference light samples = factor x largest count (default 16)")
    p.add_argument("--configs", type=int, help="analytic mode: configurations per category")
    p.add_argument("--categories", default="typical,glancing-outside,glancing-over",
                   help="analytic mode: stress-bank categories")
    p.add_argument("--renderer", help="rectsample-render binary (default: $RECTSAMPLE_RENDER, else build/*/...)")
    p.add_argument("--analytic-tool", help="rectsample-study-analytic (default: $RECTSAMPLE_STUDY_ANALYTIC, else build/*/...)")
    p.add_argument("--out", default=os.path.join(REPO, "study-out"), help="output directory (CSV, work files)")
    p.add_argument("--cache", help="reference cache directory (default OUT/references; share it between shards)")
    p.add_argument("--csv", help="the CSV (default OUT/study.csv or OUT/study-analytic.csv)")
    p.add_argument("--shard", help="K/N: run the deterministic K-th of N parts of the grid (merge: concatenate CSVs)")
    p.add_argument("--report-dir", default=os.path.join(REPO, "docs", "results"))
    p.add_argument("--report-name", help="report file stem (default study or study-analytic)")
    p.add_argument("--no-report", action="store_true", help="run only (shards)")
    p.add_argument("--baseline", help="method the others are compared with (default aa if present)")
    p.add_argument("--alpha", type=float, default=0.05)
    p.add_argument("--dry-run", action="store_true", help="print the grid and exit")
    return p


class Config:
    pass


def resolve(args):
    sc = SCALES[args.scale]
    cfg = Config()
    cfg.analytic = args.analytic
    for k in ("width", "height", "spp", "repeats", "ref_factor", "configs"):
        v = getattr(args, k)
        setattr(cfg, k, sc[k] if v is None else v)
    if args.counts:
        try:
            cfg.counts = sorted({int(x) for x in args.counts.split(",") if x})
        except ValueError:
            raise StudyError(f"--counts wants integers, got {args.counts!r}")
        if not cfg.counts or min(cfg.counts) < 1:
            raise StudyError("--counts must be positive")
    else:
        cfg.counts = light_sample_counts(args.num_counts or sc["counts"])
    if cfg.repeats < 1 or cfg.width < 1 or cfg.height < 1 or cfg.spp < 1 or cfg.configs < 1:
        raise StudyError("repeats, width, height, spp and configs must be positive")
    cfg.threads, cfg.seed, cfg.ref_method = args.threads, args.seed, args.ref_method
    cfg.ref_n = cfg.ref_factor * max(cfg.counts)
    r = math.isqrt(cfg.ref_n)
    if r * r != cfg.ref_n:
        cfg.ref_n = (r + 1) ** 2  # a square: stratified
    cfg.categories = [c for c in args.categories.split(",") if c]
    cfg.shard = parse_shard(args.shard)
    cfg.out = os.path.abspath(args.out)
    wished = args.methods.split(",") if args.methods else (sc["methods"] or DEFAULT_METHODS)
    explicit = bool(args.methods) or sc["methods"] is not None

    if cfg.analytic:
        from .runner import analytic_methods
        cfg.analytic_tool = find_binary(args.analytic_tool, "RECTSAMPLE_STUDY_ANALYTIC",
                                        ["build/*/examples/study/rectsample-study-analytic"])
        have = analytic_methods(cfg.analytic_tool)
        where = f"the method registry of {cfg.analytic_tool}"
    else:
        from .runner import renderer_methods
        cfg.renderer = find_binary(args.renderer, "RECTSAMPLE_RENDER",
                                   ["build/*/examples/render/rectsample-render"])
        if cfg.renderer is None:
            raise StudyError("no renderer: build rectsample-render (scripts/run.sh does), or pass --renderer PATH "
                             "or set RECTSAMPLE_RENDER; --analytic runs without one")
        cfg.renderer = os.path.abspath(cfg.renderer)
        avail = renderer_methods(cfg.renderer)
        have = [m for m, ok in avail.items() if ok]
        where = cfg.renderer
        if cfg.ref_method not in have:
            raise StudyError(f"reference method {cfg.ref_method} is not available in {where} (has: {', '.join(have)})")
    missing = [m for m in wished if m not in have]
    if missing and explicit:
        raise StudyError(f"method(s) {', '.join(missing)} not available in {where} (has: {', '.join(have)})")
    cfg.methods = [m for m in wished if m in have]
    if missing:
        print(f"rectsample-study: note: {', '.join(missing)} not in this build yet; running "
              f"{', '.join(cfg.methods) or 'area'}", file=sys.stderr)
    if not cfg.methods:
        if "area" not in have:
            raise StudyError(f"no method to run in {where}")
        cfg.methods = ["area"]

    if not cfg.analytic:
        names = args.scenes.split(",") if args.scenes else MEMO_SCENES
        cfg.scenes = []
        for s in names:
            path = s if s.endswith((".gltf", ".glb")) else os.path.join(args.scene_dir, f"cornell-ball-{s}.gltf")
            if not os.path.isfile(path):
                raise StudyError(f"scene not found: {path}" + ("" if args.scenes else
                                 " (the memo's bank comes with the renderer: examples/scenes/, or --scene-dir)"))
            label = s if not s.endswith((".gltf", ".glb")) else os.path.splitext(os.path.basename(s))[0]
            cfg.scenes.append((label, os.path.abspath(path)))
        cfg.cache = os.path.abspath(args.cache or os.path.join(cfg.out, "references"))
    cfg.csv = os.path.abspath(args.csv or os.path.join(cfg.out, "study-analytic.csv" if cfg.analytic else "study.csv"))
    return cfg


def grid(cfg):
    """The canonical grid order: repeat, then n, then method, then scene (outermost first)."""
    units = []
    if cfg.analytic:
        for r in range(cfg.repeats):
            for n in cfg.counts:
                for m in cfg.methods:
                    units.append({"mode": "analytic", "method": m, "n": n, "repeat": r, "seed": cfg.seed,
                                  "configs": cfg.configs})
    else:
        for r in range(cfg.repeats):
            for n in cfg.counts:
                for m in cfg.methods:
                    for label, path in cfg.scenes:
                        units.append({"mode": "render", "scene": label, "scene_path": path, "method": m, "n": n,
                                      "repeat": r, "seed": cfg.seed + r, "spp": cfg.spp, "width": cfg.width,
                                      "height": cfg.height, "ref_method": cfg.ref_method, "ref_n": cfg.ref_n})
    return units


def run(cfg):
    from . import runner
    units = select_shard(grid(cfg), cfg.shard)
    if cfg.analytic:
        store = ResumableCSV(cfg.csv, runner.ANALYTIC_COLUMNS, runner.ANALYTIC_KEY,
                             rows_per_unit=cfg.configs * len(cfg.categories))
    else:
        store = ResumableCSV(cfg.csv, runner.RENDER_COLUMNS, runner.RENDER_KEY)
        refs = runner.References(cfg.renderer, cfg.cache, cfg.ref_method, cfg.ref_n, cfg.spp, cfg.width, cfg.height,
                                 cfg.threads)
        work = os.path.join(cfg.out, "work")
        os.makedirs(work, exist_ok=True)
    todo = [u for u in units if store.key(u) not in store.done]
    print(f"rectsample-study: {len(units)} units in this shard ({cfg.shard[0]}/{cfg.shard[1]}), "
          f"{len(units) - len(todo)} already in {cfg.csv}, {len(todo)} to run", file=sys.stderr)
    weights = [u["n"] + 16 for u in todo]
    if not cfg.analytic:
        # references not cached yet cost ref_n each: count them in the ETA
        seen = set()
        for i, u in enumerate(todo):
            k = (u["scene_path"], u["seed"])
            if k not in seen:
                seen.add(k)
                weights[i] += cfg.ref_n
    prog = Progress(weights, label="study ")
    try:
        for i, u in enumerate(todo):
            rows = runner.analytic_unit(u, cfg) if cfg.analytic else runner.render_unit(u, cfg, refs, work)
            store.append(rows)
            prog.step(i, f"{u['method']} n={u['n']} {u.get('scene', '')}")
    finally:
        store.close()
    return cfg.csv


def load_csvs(paths):
    import pandas as pd
    frames = []
    for p in paths:
        if not os.path.isfile(p):
            raise StudyError(f"no such CSV: {p}")
        frames.append(pd.read_csv(p))
    df = pd.concat(frames, ignore_index=True)
    if df.empty:
        raise StudyError("no rows to analyse")
    return df


def reference_note(df, res):
    if "ref_noise_D" not in df.columns or (df["mode"] != "render").all():
        return ("Analytic mode: the exact irradiance of `analytic.hpp` (long double) is the reference; D is the "
                "mean over configurations of the squared relative error.")
    r = df[df["mode"] == "render"]
    noise = r.groupby("scene")["ref_noise_D"].first()
    dmin = r.groupby("scene")["D"].min()
    lines = [f"One reference per scene and seed, common to every method: `{r['ref_method'].iloc[0]}` with "
             f"{int(r['ref_n'].iloc[0])} light samples per point, same size, spp and seed (hence the same hit "
             "points) as the renders. Its noise, as its expected contribution to D (bounded from a check render at a "
             "quarter of its samples, assuming a rate >= 1), against the smallest D measured:", "",
             "| scene | reference noise D | smallest D | ratio |", "|---|---|---|---|"]
    for s in noise.index:
        lines.append(f"| {s} | {noise[s]:.3g} | {dmin[s]:.3g} | {noise[s] / dmin[s]:.3f} |")
    ref_m = r["ref_method"].iloc[0]
    if ref_m in res["conv"].index:
        c = res["conv"].loc[ref_m]
        n_ref = float(r["ref_n"].iloc[0])
        lines += ["", f"Extrapolating the fitted `{ref_m}` curve to n = {int(n_ref)}: D ≈ "
                      f"{c['a'] * n_ref ** -c['b']:.3g} (scene average)."]
    return "\n".join(lines)


def analyse_and_report(csv_paths, report_dir, name, command, settings, baseline=None, alpha=0.05):
    from . import analysis, report
    df = load_csvs(csv_paths)
    try:
        os.makedirs(report_dir, exist_ok=True)
    except OSError as e:
        raise StudyError(f"cannot create the report directory {report_dir}: {e.strerror}")
    if not os.access(report_dir, os.W_OK):
        raise StudyError(f"the report directory {report_dir} is not writable")
    res = analysis.analyse(df, baseline=baseline, alpha=alpha)
    meta = {"title": f"rectsample-study results: {name}", "name": name, "command": command, "settings": settings,
            "intro": "Generated by `rectsample-study` (examples/study, docs/study.md) from "
                     + ", ".join(f"`{os.path.relpath(p, report_dir)}`" for p in csv_paths) + ".",
            "reference": reference_note(df, res), "discussion": discussion(res)}
    path = report.write_report(res, report_dir, meta)
    return path, res


def discussion(res):
    conv = res["conv"]
    out = ["**Reading.** "]
    present = [m for m in ("aa", "as", "sr") if m in conv.index]
    if not present:
        out.append("None of the memo's three methods was in this run (only " + ", ".join(conv.index) +
                   "), so the side-by-side table has no 'ours' column yet; rerun when they are registered. ")
    for m in conv.index:
        out.append(f"`{m}` converges at rate {conv.loc[m, 'b']:.3f} "
                   f"({conv.loc[m, 'b_lo']:.3f}, {conv.loc[m, 'b_hi']:.3f}). ")
    out.append("Where ours differ from the memo, the known causes are: our references are common to all methods "
               "(the memo's were per method, which hides bias: AA's bias shows here as a floor and a falling rate); "
               "our D is measured against the same hit points (camera jitter fixed by the seed), so it isolates "
               "light-sampling error; our scenes, image size, spp and renderer differ from RenderMan 18; and the "
               "cost of a light sample here is a small part of a frame that is mostly ray tracing and shading, so "
               "per-sample cost ratios are closer to 1 and noisier on a shared machine.")
    return "".join(out)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        if argv and argv[0] == "report":
            rp = argparse.ArgumentParser(prog="rectsample-study report")
            rp.add_argument("csv", nargs="+")
            rp.add_argument("--out", default=os.path.join(REPO, "docs", "results"))
            rp.add_argument("--name", default="study")
            rp.add_argument("--baseline")
            rp.add_argument("--alpha", type=float, default=0.05)
            a = rp.parse_args(argv[1:])
            path, _ = analyse_and_report([os.path.abspath(p) for p in a.csv], os.path.abspath(a.out), a.name,
                                         "rectsample-study " + " ".join(shlex.quote(x) for x in argv), {},
                                         a.baseline, a.alpha)
            print(f"rectsample-study: report written to {path}")
            return 0
        args = build_parser().parse_args(argv)
        cfg = resolve(args)
        if args.dry_run:
            for u in select_shard(grid(cfg), cfg.shard):
                print(" ".join(f"{k}={v}" for k, v in u.items() if k != "scene_path"))
            return 0
        csv_path = run(cfg)
        if args.no_report:
            print(f"rectsample-study: rows in {csv_path}")
            return 0
        name = args.report_name or ("study-analytic" if cfg.analytic else "study")
        settings = {"methods": ", ".join(cfg.methods), "light-sample counts": ", ".join(map(str, cfg.counts)),
                    "repeats": cfg.repeats, "seed": cfg.seed}
        if cfg.analytic:
            settings.update({"categories": ", ".join(cfg.categories), "configurations per category": cfg.configs})
        else:
            settings.update({"scenes": ", ".join(s for s, _ in cfg.scenes),
                             "image": f"{cfg.width} x {cfg.height}, {cfg.spp} spp, {cfg.threads} threads",
                             "reference": f"{cfg.ref_method}, {cfg.ref_n} light samples",
                             "renderer": cfg.renderer})
        path, _ = analyse_and_report([csv_path], os.path.abspath(args.report_dir), name,
                                     "rectsample-study " + " ".join(shlex.quote(x) for x in argv), settings,
                                     args.baseline, args.alpha)
        print(f"rectsample-study: report written to {path}")
        return 0
    except StudyError as e:
        print(f"rectsample-study: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\nrectsample-study: interrupted; rerun the same command to resume", file=sys.stderr)
        return 130
