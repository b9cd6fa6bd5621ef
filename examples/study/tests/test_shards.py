"""N shards merged equal one unsharded run; shards are disjoint and cover the grid."""
import os
import unittest

from tests.util import ANALYTIC, FAKE, deterministic, fake_scenes, study, tmpdir


class Shards(unittest.TestCase):
    def check(self, args, csv_name, n=3):
        d = tmpdir()
        study(*args, "--out", os.path.join(d, "all"), "--no-report")
        parts = []
        for k in range(1, n + 1):
            out = os.path.join(d, f"shard{k}")
            # the shards share one reference cache, as on a cluster's shared file system
            study(*args, "--out", out, "--cache", os.path.join(d, "refs"), "--shard", f"{k}/{n}", "--no-report")
            parts.append(os.path.join(out, csv_name))
        merged = deterministic(parts)
        whole = deterministic([os.path.join(d, "all", csv_name)])
        self.assertGreater(len(whole), 0)
        self.assertEqual(merged.to_csv(), whole.to_csv())
        dry = [study(*args, "--out", d, "--shard", f"{k}/{n}", "--dry-run").stdout.splitlines() for k in range(1, n + 1)]
        alls = study(*args, "--out", d, "--dry-run").stdout.splitlines()
        self.assertEqual(sorted(sum(dry, [])), sorted(alls))
        self.assertEqual(max(map(len, dry)) - min(map(len, dry)) <= 1, True)

    @unittest.skipUnless(ANALYTIC, "RECTSAMPLE_STUDY_ANALYTIC not set")
    def test_analytic(self):
        self.check(["--analytic", "--analytic-tool", ANALYTIC, "--counts", "1,4,16,64", "--repeats", "2",
                    "--configs", "4"], "study-analytic.csv")

    def test_render_fake_renderer(self):
        d = tmpdir()
        self.check(["--renderer", FAKE, "--scenes", fake_scenes(d), "--methods", "area,fast,slow", "--counts",
                    "1,16", "--width", "8", "--height", "8"], "study.csv")

    def test_bad_shard(self):
        r = study("--analytic", "--shard", "4/3", check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("--shard wants K/N", r.stderr)


if __name__ == "__main__":
    unittest.main()
