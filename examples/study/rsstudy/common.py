"""Grid, shards, the resumable tidy CSV and the progress bar of rectsample-study."""
import csv
import io
import math
import os
import sys
import time


class StudyError(Exception):
    """A problem the user must fix (missing renderer, scene, unwritable output...): exit 2."""


MEMO_SCENES = ["close", "tiny", "size4", "size9", "size16", "size25", "size36", "size49"]
MEMO_METHODS = ["aa", "as", "sr", "sr-nofix", "area", "sr-cos"]
DEFAULT_METHODS = ["aa", "as", "sr", "sr-cos"]

# Columns that depend on the machine and the moment, not on the grid: excluded when two runs
# are compared for equality (killed-and-resumed vs uninterrupted, sharded vs not).
TIMING_COLUMNS = {
    "render_s", "render_cpu_s", "light_sampling_s", "shading_s", "tracing_s", "total_s",
    "s_per_sample", "ns_per_light_sample", "time_ns", "threads", "wall_s",
}


def light_sample_counts(k, lo=1, hi=1024):
    """k distinct perfect squares in [lo, hi], log-spaced (the memo's 20 counts in [1, 1024]).

    Squares, because stratified jittering (and the AA method) uses side x side strata. The
    sides are the distinct integers closest to a geometric progression from sqrt(lo) to
    sqrt(hi): when rounding collides at the low end the next free side is taken.
    """
    s_lo, s_hi = max(1, math.isqrt(lo) if math.isqrt(lo) ** 2 == lo else math.isqrt(lo) + 1), math.isqrt(hi)
    avail = s_hi - s_lo + 1
    if k > avail:
        raise StudyError(f"only {avail} perfect squares in [{lo}, {hi}], {k} counts asked")
    if k == 1:
        return [s_hi * s_hi]
    sides = []
    for i in range(k):
        target = s_lo * (s_hi / s_lo) ** (i / (k - 1))
        s = max(int(round(target)), sides[-1] + 1 if sides else s_lo)
        # leave room for the remaining ones
        s = min(s, s_hi - (k - 1 - i))
        sides.append(s)
    return [s * s for s in sides]


def parse_shard(text):
    if text is None:
        return 1, 1
    try:
        k, n = (int(v) for v in text.split("/"))
    except ValueError:
        raise StudyError(f"--shard wants K/N with 1 <= K <= N, got {text!r}")
    if not (1 <= k <= n):
        raise StudyError(f"--shard wants K/N with 1 <= K <= N, got {text!r}")
    return k, n


def select_shard(units, shard):
    """A deterministic 1/N of the grid: unit i (in canonical grid order) goes to shard i mod N + 1.

    Round-robin over the canonical order spreads sample counts, methods and scenes evenly, so
    the shards take about the same time; the union of the N shards is the grid, exactly once.
    """
    k, n = shard
    return [u for i, u in enumerate(units) if i % n == k - 1]


class ResumableCSV:
    """A tidy CSV, appended and flushed (fsync'd) per unit; a rerun skips the units it holds.

    A unit is one render (one row) or, in analytic mode, one (method, n, repeat) batch (one
    row per configuration, written with a single write). On opening, a torn last line (a run
    killed mid-write) and units with fewer rows than expected are removed, so a killed run
    loses at most the unit it was working on and resumes where it stopped.
    """

    def __init__(self, path, columns, key_columns, rows_per_unit=None):
        self.path, self.columns, self.key_columns = path, list(columns), list(key_columns)
        self.rows_per_unit = rows_per_unit
        self.done = set()
        directory = os.path.dirname(os.path.abspath(path))
        try:
            os.makedirs(directory, exist_ok=True)
        except OSError as e:
            raise StudyError(f"cannot create the output directory {directory}: {e.strerror}")
        if not os.access(directory, os.W_OK):
            raise StudyError(f"the output directory {directory} is not writable")
        if os.path.exists(path):
            self._recover()
        else:
            self._write_atomic([])
        try:
            self.f = open(path, "a", newline="")
        except OSError as e:
            raise StudyError(f"cannot append to {path}: {e.strerror}")

    def key(self, row):
        return tuple(str(row[c]) for c in self.key_columns)

    def _write_atomic(self, rows):
        tmp = f"{self.path}.tmp-{os.getpid()}"
        try:
            with open(tmp, "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=self.columns, lineterminator="\n")
                w.writeheader()
                w.writerows(rows)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, self.path)
        except OSError as e:
            raise StudyError(f"cannot write {self.path}: {e.strerror}")

    def _recover(self):
        with open(self.path, newline="") as f:
            text = f.read()
        if not text:
            self._write_atomic([])
            return
        torn = not text.endswith("\n")
        if torn:
            text = text[: text.rfind("\n") + 1]
        reader = csv.DictReader(io.StringIO(text))
        if reader.fieldnames != self.columns:
            raise StudyError(
                f"{self.path} has other columns than this run writes (another mode or version?):\n"
                f"  file: {reader.fieldnames}\n  this: {self.columns}\nuse another --out or remove it")
        rows = list(reader)
        counts = {}
        for r in rows:
            counts[self.key(r)] = counts.get(self.key(r), 0) + 1
        complete = {k for k, c in counts.items() if self.rows_per_unit is None or c == self.rows_per_unit}
        kept = [r for r in rows if self.key(r) in complete]
        if torn or len(kept) != len(rows):
            self._write_atomic(kept)
        self.done = complete

    def append(self, rows):
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=self.columns, lineterminator="\n", extrasaction="ignore")
        w.writerows(rows)
        self.f.write(buf.getvalue())  # one write per unit
        self.f.flush()
        os.fsync(self.f.fileno())
        if rows:
            self.done.add(self.key(rows[0]))

    def close(self):
        self.f.close()


def fmt_duration(s):
    if s is None or not math.isfinite(s):
        return "--:--"
    s = int(round(s))
    h, rem = divmod(s, 3600)
    m, sec = divmod(rem, 60)
    return f"{h}:{m:02d}:{sec:02d}" if h else f"{m:02d}:{sec:02d}"


class Progress:
    """A progress bar with an ETA on stderr when it is a terminal (else a line every 10%).

    The ETA weighs each unit by its expected cost (overhead + light samples), learnt from the
    units done so far in this run, so it is not fooled by the grid's cheap first counts.
    """

    def __init__(self, weights, label="", stream=None, force=None):
        self.weights, self.total = list(weights), float(sum(weights)) or 1.0
        self.done_w, self.count, self.t0 = 0.0, 0, time.monotonic()
        self.label = label
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty() if force is None else force
        self.last_decile = -1

    def step(self, i, note=""):
        self.done_w += self.weights[i]
        self.count += 1
        elapsed = time.monotonic() - self.t0
        frac = self.done_w / self.total
        eta = elapsed * (1 - frac) / frac if frac > 0 else None
        if self.tty:
            width = 30
            filled = int(round(width * frac))
            bar = "#" * filled + "." * (width - filled)
            self.stream.write(f"\r{self.label}[{bar}] {self.count}/{len(self.weights)} "
                              f"{100 * frac:5.1f}%  elapsed {fmt_duration(elapsed)}  ETA {fmt_duration(eta)}  "
                              f"{note[:30]:30s}")
            if self.count == len(self.weights):
                self.stream.write("\n")
            self.stream.flush()
        else:
            dec = int(10 * frac)
            if dec != self.last_decile or self.count == len(self.weights):
                self.last_decile = dec
                self.stream.write(f"{self.label}{self.count}/{len(self.weights)} units, {100 * frac:.0f}%, "
                                  f"elapsed {fmt_duration(elapsed)}, ETA {fmt_duration(eta)}\n")
                self.stream.flush()
