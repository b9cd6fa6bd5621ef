"""rectsample-study: the command line."""
import argparse
import glob
import math
import os
import shlex
import sys
import tempfile

from . import grid as gridmod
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
                    "`rectsample-study report CSV|DIR... --out DIR` analyses existing (e.g. shard) CSVs, checked against "
                    "their grid; `rectsample-study progress DIR...` counts the units done per shard.")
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
    p.add_argument("--no-report", action="store_true", help="run only (a shard's run never reports: merge the "
                                                            "shards' CSVs with `rectsample-study report`)")
    p.add_argument("--allow-partial", action="store_true",
                   help="report even when the CSV is not the whole grid (the report says so at its top)")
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
    cfg.scale = args.scale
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
    """The canonical grid order (rsstudy.grid.units)."""
    return gridmod.units(cfg)


def record(cfg):
    """The grid record of this run (written beside its CSV)."""
    from .runner import sha256_file
    tool = cfg.analytic_tool if cfg.analytic else cfg.renderer
    return gridmod.make_record(gridmod.describe(cfg, cfg.scale, sha256_file(os.path.abspath(tool))), cfg.shard)


def run(cfg):
    from . import runner
    units = select_shard(grid(cfg), cfg.shard)
    rec = record(cfg)
    if cfg.analytic:
        store = ResumableCSV(cfg.csv, runner.ANALYTIC_COLUMNS, runner.ANALYTIC_KEY,
                             rows_per_unit=cfg.configs * len(cfg.categories))
    else:
        store = ResumableCSV(cfg.csv, runner.RENDER_COLUMNS, runner.RENDER_KEY)
    try:
        gridmod.write_record(cfg.csv, rec)
    except StudyError:
        store.close()
        raise
    if not cfg.analytic:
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
        frames.append(pd.read_csv(p, dtype=str, keep_default_na=False))
    return frames


def check_inputs(csv_paths, allow_partial):
    """Check the CSVs against their grid; refuse (StudyError) unless whole or allow_partial.

    Returns (dataframe of all rows, the Check)."""
    import pandas as pd
    frames = load_csvs(csv_paths)
    chk = gridmod.check(csv_paths, frames)
    if not chk.complete and not allow_partial:
        raise StudyError("these CSVs are not one whole study; no report written:\n" + chk.text() +
                         "\nrun the missing units (resubmit their shards: the CSVs resume, docs/study.md "
                         "\"Running on a cluster\"), or pass --allow-partial to report anyway (the report says so)")
    if all(f.empty for f in frames):
        raise StudyError("no rows to analyse" + ("" if chk.complete else ":\n" + chk.text()))
    df = pd.concat([pd.read_csv(p) for p in csv_paths], ignore_index=True)  # typed, for the analysis
    return df, chk


def write_merged(csv_paths, chk, path):
    """The merged CSV, in the grid's order, with its grid record (as a single 1/1 run would write)."""
    import csv as csvmod
    order = chk.order
    if order is None:
        raise StudyError("--merged-csv needs CSVs with grid records")
    rows, columns = [], None
    for p in csv_paths:
        with open(p, newline="") as f:
            r = csvmod.DictReader(f)
            if columns is None:
                columns = r.fieldnames
            elif r.fieldnames != columns:
                raise StudyError(f"{p} has other columns than {csv_paths[0]}")
            rows += list(r)
    rows.sort(key=lambda row: order.get(gridmod.unit_key(row, chk.key_cols), len(order)))  # stable: configs stay
    path = os.path.abspath(path)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w", newline="") as f:
        w = csvmod.DictWriter(f, fieldnames=columns, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)
    rec = gridmod.make_record(chk.grid, (1, 1))
    rp = gridmod.record_path(path)
    if os.path.exists(rp):
        os.remove(rp)
    gridmod.write_record(path, rec)
    return path


def analyse_and_report(csv_paths, report_dir, name, command, settings, baseline=None, alpha=0.05,
                       allow_partial=False, merged_csv=None):
    from . import analysis, report
    df, chk = check_inputs(csv_paths, allow_partial)
    if merged_csv:
        if not chk.complete:
            print("rectsample-study: note: no merged CSV written (the CSVs are not the whole grid)", file=sys.stderr)
        else:
            print(f"rectsample-study: merged CSV ({chk.present} units) written to "
                  f"{write_merged(csv_paths, chk, merged_csv)}", file=sys.stderr)
    try:
        os.makedirs(report_dir, exist_ok=True)
    except OSError as e:
        raise StudyError(f"cannot create the report directory {report_dir}: {e.strerror}")
    if not os.access(report_dir, os.W_OK):
        raise StudyError(f"the report directory {report_dir} is not writable")
    res = analysis.analyse(df, baseline=baseline, alpha=alpha)
    if not settings and chk.grid is not None:
        settings = {"grid": f"{chk.record['grid_id']}: {gridmod.summary(chk.grid)}",
                    "units": f"{chk.present} of {chk.expected}"
                             + (f", from {chk.nshards} shards" if chk.nshards > 1 else "")}
    title = f"rectsample-study results: {name}"
    if not chk.complete:
        title += f" (PARTIAL: {chk.present} of {chk.expected or '?'} units)"
        print("rectsample-study: warning: --allow-partial: the report is not of the whole grid:\n" + chk.text(),
              file=sys.stderr)
    meta = {"title": title, "name": name, "command": command, "settings": settings,
            "intro": report.intro(csv_paths, report_dir), "reference": report.reference_note(df, res),
            "discussion": report.discussion(res), "partial": None if chk.complete else chk.text(limit_per_shard=20)}
    path = report.write_report(res, report_dir, meta)
    return path, res


def find_csvs(paths):
    """CSV paths from arguments that are CSVs or run directories (DIR/shard-*/study*.csv, else DIR/study*.csv)."""
    out = []
    for p in paths:
        if os.path.isdir(p):
            hits = sorted(glob.glob(os.path.join(p, "shard-*", "study*.csv")),
                          key=lambda q: (len(q), q)) or sorted(glob.glob(os.path.join(p, "study*.csv")))
            if not hits:
                raise StudyError(f"no study CSV in {p} (looked for shard-*/study*.csv and study*.csv)")
            out += hits
        else:
            out.append(p)
    return [os.path.abspath(p) for p in out]


def progress(paths, stream=sys.stdout):
    """How many units are done of how many, per shard, from the CSVs and their grid records."""
    csvs = find_csvs(paths)
    frames = load_csvs(csvs)
    chk = gridmod.check(csvs, frames)
    if chk.grid is None:
        raise StudyError("no grid record beside " + ", ".join(csvs))
    rec = chk.record
    print(f"grid {rec['grid_id']}: {gridmod.summary(chk.grid)}", file=stream)
    by_shard = {}
    for p in csvs:
        rp = gridmod.record_path(p)
        if os.path.exists(rp):
            r = gridmod.read_record(rp)
            by_shard.setdefault(r["shard"][0], []).append(p)
    for k in sorted(chk.per_shard):
        done, total = chk.per_shard[k]
        where = by_shard.get(k)
        state = "complete" if done == total else ("no CSV yet" if not where else "incomplete")
        note = f"  {os.path.relpath(where[0])}" if where else ""
        print(f"shard {k:>{len(str(chk.nshards))}}/{chk.nshards}: {done:>{len(str(total))}}/{total} units  "
              f"{state}{note}", file=stream)
    pct = 100.0 * chk.present / chk.expected if chk.expected else 0.0
    print(f"total: {chk.present}/{chk.expected} units ({pct:.0f}%)"
          + ("" if chk.complete else "; " + "; ".join(x.splitlines()[0] for x in chk.problems)), file=stream)
    return 0 if chk.complete else 1


def report_main(argv):
    rp = argparse.ArgumentParser(
        prog="rectsample-study report",
        description="Analyse existing CSVs (e.g. a sharded study's) and write the report. The CSVs are checked "
                    "against the grid recorded beside them (STEM.grid.json): a report is refused when units are "
                    "missing, duplicated, or come from different grids or renderer builds.")
    rp.add_argument("csv", nargs="+", help="CSVs, or run directories (their shard-*/study*.csv)")
    rp.add_argument("--out", default=os.path.join(REPO, "docs", "results"), help="report directory")
    rp.add_argument("--name", default="study")
    rp.add_argument("--baseline")
    rp.add_argument("--alpha", type=float, default=0.05)
    rp.add_argument("--allow-partial", action="store_true",
                    help="report CSVs that are not one whole study anyway; the report says so at its top")
    rp.add_argument("--merged-csv", help="also write the merged CSV (grid order) and its grid record there")
    a = rp.parse_args(argv[1:])
    path, _ = analyse_and_report(find_csvs(a.csv), os.path.abspath(a.out), a.name,
                                 "rectsample-study " + " ".join(shlex.quote(x) for x in argv), {},
                                 a.baseline, a.alpha, a.allow_partial, a.merged_csv)
    print(f"rectsample-study: report written to {path}")
    return 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        if argv and argv[0] == "report":
            return report_main(argv)
        if argv and argv[0] == "progress":
            pp = argparse.ArgumentParser(
                prog="rectsample-study progress",
                description="Units done of the grid's, per shard, from the CSVs and their grid records (no Slurm "
                            "accounting needed). Exit 0 when the grid is complete, 1 otherwise.")
            pp.add_argument("path", nargs="+", help="run directories (their shard-*/study*.csv) or CSVs")
            a = pp.parse_args(argv[1:])
            return progress(a.path)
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
        if cfg.shard != (1, 1) and not args.allow_partial:
            print(f"rectsample-study: rows in {csv_path}; no report: shard {cfg.shard[0]}/{cfg.shard[1]} is a part "
                  "of the grid (merge the shards with `rectsample-study report CSV...`)")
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
                                     args.baseline, args.alpha, args.allow_partial)
        print(f"rectsample-study: report written to {path}")
        return 0
    except StudyError as e:
        print(f"rectsample-study: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\nrectsample-study: interrupted; rerun the same command to resume", file=sys.stderr)
        return 130
