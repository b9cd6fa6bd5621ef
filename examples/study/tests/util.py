"""Shared helpers of the study's tests."""
import os
import subprocess
import sys
import tempfile

import pandas as pd

HERE = os.path.dirname(os.path.abspath(__file__))
STUDY = os.path.join(os.path.dirname(HERE), "rectsample-study")
FAKE = os.path.join(HERE, "fake_render.py")
sys.path.insert(0, os.path.dirname(HERE))

from rsstudy.common import TIMING_COLUMNS  # noqa: E402

ANALYTIC = os.environ.get("RECTSAMPLE_STUDY_ANALYTIC")


def tmpdir():
    base = os.environ.get("RECTSAMPLE_STUDY_TMP")
    if base:
        os.makedirs(base, exist_ok=True)
    return tempfile.mkdtemp(prefix="study-test-", dir=base)


def fake_scenes(d, names=("s1", "s2")):
    paths = []
    for s in names:
        p = os.path.join(d, f"{s}.gltf")
        with open(p, "w") as f:
            f.write('{"asset": {"version": "2.0"}, "name": "%s"}' % s)
        paths.append(p)
    return ",".join(paths)


def study(*args, check=True):
    r = subprocess.run([sys.executable, STUDY] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"rectsample-study {' '.join(args)} failed ({r.returncode}):\n{r.stderr}")
    return r


def deterministic(csv_paths, sort=True):
    df = pd.concat([pd.read_csv(p, dtype=str, keep_default_na=False) for p in csv_paths], ignore_index=True)
    df = df[[c for c in df.columns if c not in TIMING_COLUMNS]]
    if sort:
        df = df.sort_values(list(df.columns)).reset_index(drop=True)
    return df
