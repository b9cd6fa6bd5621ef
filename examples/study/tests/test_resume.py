"""A killed and restarted study ends with the same CSV as an uninterrupted one."""
import os
import signal
import subprocess
import sys
import time
import unittest

from tests.util import ANALYTIC, FAKE, STUDY, deterministic, fake_scenes, study, tmpdir


def run_killed(args, csv, min_lines):
    """Start the study, SIGKILL it once the CSV has min_lines lines, return."""
    p = subprocess.Popen([sys.executable, STUDY] + args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.monotonic()
    while p.poll() is None and time.monotonic() - t0 < 60:
        if os.path.exists(csv):
            with open(csv) as f:
                if sum(1 for _ in f) >= min_lines:
                    p.send_signal(signal.SIGKILL)
                    break
        time.sleep(0.005)
    p.wait()
    return p.returncode


class KillAndResume(unittest.TestCase):
    def check(self, args, csv_name, min_lines):
        d = tmpdir()
        full, broken = os.path.join(d, "full"), os.path.join(d, "broken")
        study(*args, "--out", full, "--no-report")
        rc = run_killed(args + ["--out", broken, "--no-report"], os.path.join(broken, csv_name), min_lines)
        self.assertEqual(rc, -signal.SIGKILL, "the run finished before it could be killed")
        # tear the last line as a kill in the middle of a write would
        with open(os.path.join(broken, csv_name), "a") as f:
            f.write("render,s1,area,9")
        r = study(*args, "--out", broken, "--no-report")
        self.assertRegex(r.stderr, r"[1-9][0-9]* already in")
        a = deterministic([os.path.join(full, csv_name)], sort=False)
        b = deterministic([os.path.join(broken, csv_name)], sort=False)
        self.assertEqual(a.to_csv(), b.to_csv())
        # and a third run has nothing left to do
        r = study(*args, "--out", broken, "--no-report")
        self.assertRegex(r.stderr, r", 0 to run")

    @unittest.skipUnless(ANALYTIC, "RECTSAMPLE_STUDY_ANALYTIC not set")
    def test_analytic(self):
        self.check(["--analytic", "--analytic-tool", ANALYTIC, "--counts", "1,4,9,16,25,36,49,64", "--repeats", "3",
                    "--configs", "4"], "study-analytic.csv", 30)

    def test_render_fake_renderer(self):
        d = tmpdir()
        self.check(["--renderer", FAKE, "--scenes", fake_scenes(d), "--methods", "area,fast", "--counts", "1,4",
                    "--repeats", "2", "--width", "8", "--height", "8"], "study.csv", 4)


if __name__ == "__main__":
    unittest.main()
