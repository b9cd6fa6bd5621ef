"""The grid of a study, its record beside each CSV, and the checks of a merge against it.

A study is a grid of units (one render, or one analytic batch); `--shard K/N` runs a
deterministic part of it. Each run writes, beside its CSV (`study.csv` -> `study.grid.json`),
the record of the grid it belongs to: scale, scenes, methods, counts, repeats, seed, image and
reference settings, and the SHA-256 of the renderer (or analytic tool) binary, with the shard.
`rectsample-study report` and `progress` rebuild the grid's units from that record, so they can
tell which units of which shard are missing, duplicated, or come from another grid or build.
"""
import hashlib
import json
import os

from .common import StudyError
from .runner import ANALYTIC_KEY, RENDER_KEY

RECORD_FORMAT = 1
# fields of the record's "grid" that identify it (the tool's path is informational: it may
# differ between machines that run the same build)
INFORMATIONAL = {"tool_path", "scale"}


def units(g):
    """The canonical grid order: repeat, then n, then method, then scene (outermost first).

    `g` is a grid description (describe()) or any object with its fields as attributes; scenes
    are (label, path) pairs (the path may be empty when only the keys are needed)."""
    get = (lambda k: g[k]) if isinstance(g, dict) else (lambda k: getattr(g, k))
    out = []
    if get("analytic"):
        for r in range(get("repeats")):
            for n in get("counts"):
                for m in get("methods"):
                    out.append({"mode": "analytic", "method": m, "n": n, "repeat": r, "seed": get("seed"),
                                "configs": get("configs")})
    else:
        scenes = get("scenes")
        for r in range(get("repeats")):
            for n in get("counts"):
                for m in get("methods"):
                    for s in scenes:
                        label, path = (s, "") if isinstance(s, str) else s
                        out.append({"mode": "render", "scene": label, "scene_path": path, "method": m, "n": n,
                                    "repeat": r, "seed": get("seed") + r, "spp": get("spp"),
                                    "width": get("width"), "height": get("height"),
                                    "ref_method": get("ref_method"), "ref_n": get("ref_n")})
    return out


def key_columns(g):
    return ANALYTIC_KEY if g["analytic"] else RENDER_KEY


def unit_key(row, columns):
    return tuple(str(row[c]) for c in columns)


def rows_per_unit(g):
    return g["configs"] * len(g["categories"]) if g["analytic"] else 1


def describe(cfg, scale, tool_sha256):
    """The grid of a resolved configuration, as JSON-able data."""
    g = {"analytic": bool(cfg.analytic), "scale": scale, "methods": list(cfg.methods), "counts": list(cfg.counts),
         "repeats": cfg.repeats, "seed": cfg.seed}
    if cfg.analytic:
        g.update(configs=cfg.configs, categories=list(cfg.categories), tool_path=cfg.analytic_tool)
    else:
        g.update(scenes=[label for label, _ in cfg.scenes], spp=cfg.spp, width=cfg.width, height=cfg.height,
                 ref_method=cfg.ref_method, ref_n=cfg.ref_n, tool_path=cfg.renderer)
    g["tool_sha256"] = tool_sha256
    return g


def grid_id(g):
    ident = {k: v for k, v in g.items() if k not in INFORMATIONAL}
    return hashlib.sha256(json.dumps(ident, sort_keys=True).encode()).hexdigest()[:16]


def record_path(csv_path):
    return os.path.splitext(csv_path)[0] + ".grid.json"


def make_record(g, shard):
    all_units = units(g)
    k, n = shard
    return {"format": RECORD_FORMAT, "grid_id": grid_id(g), "shard": [k, n], "units_in_grid": len(all_units),
            "units_in_shard": sum(1 for i in range(len(all_units)) if i % n == k - 1), "grid": g}


def summary(g):
    what = (f"{len(g['scenes'])} scene(s) {','.join(g['scenes'])}, {g['width']}x{g['height']}, {g['spp']} spp"
            if not g["analytic"] else f"analytic, {g['configs']} configs x {','.join(g['categories'])}")
    return (f"scale {g.get('scale')}, {what}, methods {','.join(g['methods'])}, counts "
            f"{','.join(map(str, g['counts']))}, {g['repeats']} repeat(s), seed {g['seed']}, "
            f"{'tool' if g['analytic'] else 'renderer'} {g['tool_sha256'][:12]}")


def differences(a, b):
    keys = sorted((set(a) | set(b)) - INFORMATIONAL)
    out = []
    for k in keys:
        if a.get(k) != b.get(k):
            va, vb = a.get(k), b.get(k)
            if k == "tool_sha256":
                k = f"{'tool' if a.get('analytic') else 'renderer'} build (SHA-256)"
                va, vb = f"{va[:12]} ({a.get('tool_path')})", f"{vb[:12]} ({b.get('tool_path')})"
            out.append(f"{k}: {va} vs {vb}")
    return out


def write_record(csv_path, record):
    """Write the record beside the CSV; refuse when one is there for another grid or shard."""
    path = record_path(csv_path)
    if os.path.exists(path):
        old = read_record(path)
        if old["grid_id"] != record["grid_id"] or old["shard"] != record["shard"]:
            diff = differences(old["grid"], record["grid"])
            if old["shard"] != record["shard"]:
                diff.append(f"shard: {old['shard'][0]}/{old['shard'][1]} vs {record['shard'][0]}/{record['shard'][1]}")
            raise StudyError(f"{csv_path} holds units of another grid or shard than this run's:\n  "
                             + "\n  ".join(diff) + "\n(its record: " + path + "); use another --out, or remove both")
        return
    tmp = f"{path}.tmp-{os.getpid()}"
    try:
        with open(tmp, "w") as f:
            json.dump(record, f, indent=1)
            f.write("\n")
        os.replace(tmp, path)
    except OSError as e:
        raise StudyError(f"cannot write {path}: {e.strerror}")


def read_record(path):
    try:
        with open(path) as f:
            rec = json.load(f)
    except OSError as e:
        raise StudyError(f"cannot read the grid record {path}: {e.strerror}")
    except ValueError as e:
        raise StudyError(f"the grid record {path} is not valid JSON: {e}")
    if rec.get("format") != RECORD_FORMAT or "grid" not in rec:
        raise StudyError(f"{path} is not a rectsample-study grid record (format {RECORD_FORMAT})")
    return rec


def unit_label(u):
    parts = [f"{k}={u[k]}" for k in ("scene", "method", "n", "repeat") if k in u]
    return " ".join(parts)


class Check:
    """What a set of CSVs holds against the grid their records name."""

    def __init__(self):
        self.problems = []      # lines: why a report would not be of the whole grid
        self.missing = {}       # shard "k/n" -> [unit labels]
        self.duplicated = []    # unit labels
        self.foreign = []       # unit labels not in the grid
        self.grid = None
        self.record = None
        self.expected = 0
        self.present = 0
        self.per_shard = {}     # k -> (done, total, csv paths)
        self.nshards = 1
        self.order = None       # unit key -> index in the grid's order
        self.key_cols = None

    @property
    def complete(self):
        return not self.problems

    def text(self, limit_per_shard=None):
        return "\n".join(self.problems + self.detail_lines(limit_per_shard))

    def detail_lines(self, limit=None):
        lines = []
        for shard, labels in sorted(self.missing.items(), key=lambda kv: int(kv[0].split("/")[0])):
            total = self.per_shard.get(int(shard.split("/")[0]), (0, len(labels)))[1]
            lines.append(f"  shard {shard}: {len(labels)} of {total} unit(s) missing")
            shown = labels if limit is None else labels[:limit]
            lines += [f"    {x}" for x in shown]
            if len(shown) < len(labels):
                lines.append(f"    ... and {len(labels) - len(shown)} more")
        for what, labels in (("duplicated", self.duplicated), ("not in the grid", self.foreign)):
            if labels:
                lines.append(f"  {len(labels)} unit(s) {what}:")
                lines += [f"    {x}" for x in (labels if limit is None else labels[:limit])]
        return lines


def check(csv_paths, frames):
    """Check CSVs (paths and their pandas frames, read as strings) against their grid records."""
    c = Check()
    records = []
    seen_paths = {}
    for p in csv_paths:
        rp = os.path.realpath(p)
        if rp in seen_paths:
            c.problems.append(f"{p} is given twice")
        seen_paths[rp] = p
        rec_path = record_path(p)
        if not os.path.exists(rec_path):
            c.problems.append(f"{p} has no grid record beside it ({os.path.basename(rec_path)}): cannot tell "
                              "whether it is a whole study (made by an older rectsample-study?)")
            records.append(None)
            continue
        records.append(read_record(rec_path))
    known = [r for r in records if r is not None]
    if not known:
        return c
    first = known[0]
    for p, r in zip(csv_paths, records):
        if r is not None and r["grid_id"] != first["grid_id"]:
            c.problems.append(f"{p} comes from another grid than {csv_paths[records.index(first)]}:\n    "
                              + "\n    ".join(differences(first["grid"], r["grid"])))
    g = first["grid"]
    c.grid, c.record = g, first
    ns = {r["shard"][1] for r in known if r["grid_id"] == first["grid_id"] and r["shard"][1] > 1}
    c.nshards = ns.pop() if len(ns) == 1 else 1
    cols = key_columns(g)
    per = rows_per_unit(g)
    grid_units = units(g)
    index = {unit_key(u, cols): i for i, u in enumerate(grid_units)}
    c.expected = len(grid_units)
    counts, where = {}, {}
    for p, r, df in zip(csv_paths, records, frames):
        if r is not None and r["grid_id"] != first["grid_id"]:
            continue
        if df is None or df.empty:
            continue
        missing_cols = [k for k in cols if k not in df.columns]
        if missing_cols:
            c.problems.append(f"{p} lacks the column(s) {', '.join(missing_cols)}")
            continue
        for key, n in df.groupby(cols, sort=False).size().items():
            key = tuple(str(v) for v in (key if isinstance(key, tuple) else (key,)))
            counts[key] = counts.get(key, 0) + int(n)
            where.setdefault(key, []).append(p)
    label = {unit_key(u, cols): unit_label(u) for u in grid_units}
    for key, n in counts.items():
        if key not in index:
            c.foreign.append(" ".join(f"{col}={v}" for col, v in zip(cols, key)) + f" (in {', '.join(where[key])})")
        elif n > per or len(where[key]) > 1:
            c.duplicated.append(f"{label[key]} ({n // per if n >= per else n} times, in {', '.join(where[key])})")
    for k in range(1, c.nshards + 1):
        c.per_shard[k] = [0, 0]
    for key, i in index.items():
        k = i % c.nshards + 1
        c.per_shard[k][1] += 1
        if counts.get(key, 0) >= per:
            c.per_shard[k][0] += 1
            c.present += 1
        else:
            c.missing.setdefault(f"{k}/{c.nshards}", []).append(label[key])
    c.per_shard = {k: tuple(v) for k, v in c.per_shard.items()}
    if c.missing:
        n_missing = sum(len(v) for v in c.missing.values())
        c.problems.append(f"{n_missing} of the grid's {c.expected} units are missing "
                          f"(grid {first['grid_id']}: {summary(g)})")
    if c.duplicated:
        c.problems.append(f"{len(c.duplicated)} unit(s) appear more than once")
    if c.foreign:
        c.problems.append(f"{len(c.foreign)} unit(s) are not in the grid the records name")
    c.order = index
    c.key_cols = cols
    return c
