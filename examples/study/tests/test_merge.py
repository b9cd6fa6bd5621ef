"""A merge is checked against the grid recorded beside each CSV (issue 24): missing, duplicated and
foreign units are refused with the shard they belong to, --allow-partial says so at the top of the
report, a complete merge writes the merged CSV equal to a single run, and `progress` counts units."""
import os
import shutil
import unittest

from tests.util import FAKE, deterministic, fake_scenes, study, tmpdir


class Merge(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.d = d = tmpdir()
        cls.args = ["--renderer", FAKE, "--scenes", fake_scenes(d), "--methods", "area,fast,slow", "--counts",
                    "1,4,16,64", "--width", "8", "--height", "8"]
        study(*cls.args, "--out", os.path.join(d, "all"), "--no-report")
        cls.run_dir = os.path.join(d, "run")
        for k in (1, 2, 3):
            study(*cls.args, "--shard", f"{k}/3", "--out", os.path.join(cls.run_dir, f"shard-{k}"), "--cache",
                  os.path.join(cls.run_dir, "references"), "--no-report")
        cls.shards = [os.path.join(cls.run_dir, f"shard-{k}", "study.csv") for k in (1, 2, 3)]

    def rep(self, name):
        return os.path.join(self.d, "rep-" + name)

    def test_complete_merge_and_merged_csv(self):
        merged = os.path.join(self.d, "merged.csv")
        r = study("report", *self.shards, "--out", self.rep("ok"), "--merged-csv", merged)
        self.assertIn("report written", r.stdout)
        text = open(os.path.join(self.rep("ok"), "study.md")).read()
        self.assertNotIn("PARTIAL", text)
        self.assertIn("24 of 24, from 3 shards", text)
        # the merged CSV: every unit once, in the grid's order, equal to the single run's
        whole = deterministic([os.path.join(self.d, "all", "study.csv")], sort=False)
        self.assertEqual(deterministic([merged], sort=False).to_csv(), whole.to_csv())
        self.assertTrue(os.path.isfile(os.path.join(self.d, "merged.grid.json")))
        # and it is itself a whole study; a run directory works as an argument too
        study("report", merged, "--out", self.rep("ok2"))
        study("report", self.run_dir, "--out", self.rep("ok3"))

    def test_missing_shard_refused(self):
        out = self.rep("missing")
        r = study("report", *self.shards[:2], "--out", out, check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("8 of the grid's 24 units are missing", r.stderr)
        self.assertIn("shard 3/3: 8 of 8 unit(s) missing", r.stderr)
        self.assertIn("scene=s1 method=fast n=1 repeat=0", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "study.md")))

    def test_partial_shard_refused(self):
        d = tmpdir()
        part = os.path.join(d, "shard-2")
        shutil.copytree(os.path.dirname(self.shards[1]), part)
        with open(os.path.join(part, "study.csv")) as f:
            lines = f.readlines()
        with open(os.path.join(part, "study.csv"), "w") as f:
            f.writelines(lines[:-3])
        r = study("report", self.shards[0], os.path.join(part, "study.csv"), self.shards[2], "--out", d, check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("shard 2/3: 3 of 8 unit(s) missing", r.stderr)
        self.assertNotIn("shard 1/3", r.stderr)

    def test_allow_partial_says_so(self):
        out = self.rep("partial")
        r = study("report", *self.shards[:2], "--out", out, "--allow-partial")
        self.assertIn("not of the whole grid", r.stderr)
        text = open(os.path.join(out, "study.md")).read()
        self.assertTrue(text.startswith("# rectsample-study results: study (PARTIAL: 16 of 24 units)"), text[:200])
        self.assertIn("Partial study: not the whole grid", text.split("## Run")[0])
        self.assertIn("shard 3/3: 8 of 8 unit(s) missing", text.split("## Run")[0])

    def test_duplicates_refused(self):
        r = study("report", *self.shards, self.shards[0], "--out", self.rep("dup"), check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("is given twice", r.stderr)
        self.assertIn("appear more than once", r.stderr)
        r = study("report", *self.shards, os.path.join(self.d, "all", "study.csv"), "--out", self.rep("dup"),
                  check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("24 unit(s) appear more than once", r.stderr)

    def test_other_grid_refused(self):
        d = tmpdir()
        args = list(self.args)
        args[args.index("--counts") + 1] = "1,4,16"
        study(*args, "--shard", "3/3", "--out", d, "--no-report")
        r = study("report", *self.shards[:2], os.path.join(d, "study.csv"), "--out", d, check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("comes from another grid", r.stderr)
        self.assertIn("counts: [1, 4, 16, 64] vs [1, 4, 16]", r.stderr)

    def test_other_renderer_build_refused(self):
        d = tmpdir()
        other = os.path.join(d, "fake_render_rebuilt.py")
        shutil.copy(FAKE, other)
        with open(other, "a") as f:
            f.write("# another build\n")
        os.chmod(other, 0o755)
        args = list(self.args)
        args[args.index("--renderer") + 1] = other
        study(*args, "--shard", "3/3", "--out", d, "--no-report")
        r = study("report", *self.shards[:2], os.path.join(d, "study.csv"), "--out", d, check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("renderer build (SHA-256)", r.stderr)
        # resuming a CSV with another build is refused too: its units would mix two builds
        r = study(*args, "--shard", "3/3", "--out", os.path.dirname(self.shards[2]), "--no-report", check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("another grid or shard", r.stderr)

    def test_no_record_refused(self):
        d = tmpdir()
        shutil.copy(self.shards[0], os.path.join(d, "study.csv"))
        r = study("report", os.path.join(d, "study.csv"), "--out", d, check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("no grid record", r.stderr)

    def test_shard_run_does_not_report(self):
        d = tmpdir()
        r = study(*self.args, "--shard", "1/3", "--out", d, "--cache", os.path.join(self.run_dir, "references"),
                  "--report-dir", os.path.join(d, "rep"))
        self.assertIn("no report: shard 1/3 is a part", r.stdout)
        self.assertFalse(os.path.exists(os.path.join(d, "rep")))

    def test_progress(self):
        d = tmpdir()
        run = os.path.join(d, "run")
        shutil.copytree(os.path.dirname(self.shards[0]), os.path.join(run, "shard-1"))
        part = os.path.join(run, "shard-2")
        shutil.copytree(os.path.dirname(self.shards[1]), part)
        with open(os.path.join(part, "study.csv")) as f:
            lines = f.readlines()
        with open(os.path.join(part, "study.csv"), "w") as f:
            f.writelines(lines[:4])  # header + 3 units
        r = study("progress", run, check=False)
        self.assertEqual(r.returncode, 1)
        self.assertRegex(r.stdout, r"shard 1/3: 8/8 units  complete")
        self.assertRegex(r.stdout, r"shard 2/3: 3/8 units  incomplete")
        self.assertRegex(r.stdout, r"shard 3/3: 0/8 units  no CSV yet")
        self.assertIn("total: 11/24 units (46%)", r.stdout)
        r = study("progress", self.run_dir)
        self.assertIn("total: 24/24 units (100%)", r.stdout)


if __name__ == "__main__":
    unittest.main()
