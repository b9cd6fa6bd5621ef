"""A report is produced from small real runs: analytic mode, the fake renderer, and the real renderer
when one is given (RECTSAMPLE_STUDY_TEST_RENDERER); clear errors for missing inputs."""
import os
import unittest

from tests.util import ANALYTIC, FAKE, fake_scenes, study, tmpdir

RENDERER = os.environ.get("RECTSAMPLE_STUDY_TEST_RENDERER")
SCENES = os.environ.get("RECTSAMPLE_STUDY_SCENES", "")


class Report(unittest.TestCase):
    def check_report(self, rep, name, figures=("convergence", "per_scene", "error_vs_time", "cost")):
        md = os.path.join(rep, f"{name}.md")
        self.assertTrue(os.path.isfile(md))
        text = open(md).read()
        for section in ("Convergence (Table 1 analogue)", "Cost (Table 2 analogue)", "Side by side with the memo"):
            self.assertIn(section, text)
        for f in figures:
            p = os.path.join(rep, f"{name}-{f}.png")
            self.assertTrue(os.path.getsize(p) > 1000, p)
        return text

    @unittest.skipUnless(ANALYTIC, "RECTSAMPLE_STUDY_ANALYTIC not set")
    def test_analytic_run(self):
        d = tmpdir()
        study("--analytic", "--analytic-tool", ANALYTIC, "--counts", "1,4,16,64,256", "--repeats", "2",
              "--configs", "16", "--out", d, "--report-dir", os.path.join(d, "rep"))
        self.check_report(os.path.join(d, "rep"), "study-analytic")

    def test_fake_render_run_three_methods(self):
        d = tmpdir()
        study("--renderer", FAKE, "--scenes", fake_scenes(d, ("s1", "s2")), "--methods", "area,fast,slow",
              "--counts", "1,4,16,64,256", "--width", "8", "--height", "8", "--out", d, "--report-dir",
              os.path.join(d, "rep"), "--baseline", "area")
        text = self.check_report(os.path.join(d, "rep"), "study", figures=("convergence", "ratios", "per_scene"))
        self.assertIn("Lemma 4.1", text)
        self.assertIn("n̂", text)

    @unittest.skipUnless(RENDERER and os.path.isfile(RENDERER) and os.path.isdir(SCENES),
                         "no renderer given (RECTSAMPLE_STUDY_TEST_RENDERER) or no examples/scenes")
    def test_real_render_run(self):
        d = tmpdir()
        study("--renderer", RENDERER, "--scene-dir", SCENES, "--scenes", "size16,tiny", "--scale", "tiny",
              "--methods", "area", "--out", d, "--report-dir", os.path.join(d, "rep"), "--threads", "1")
        text = self.check_report(os.path.join(d, "rep"), "study")
        self.assertIn("References and their noise", text)

    def test_errors(self):
        d = tmpdir()
        r = study("--renderer", "/nonexistent/rectsample-render", "--out", d, check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("renderer not found", r.stderr)
        r = study("--renderer", FAKE, "--scenes", "/nonexistent/scene.gltf", "--out", d, check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("scene not found: /nonexistent/scene.gltf", r.stderr)
        r = study("--renderer", FAKE, "--methods", "sr", "--scenes", fake_scenes(d), "--out", d, check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("not available", r.stderr)
        ro = os.path.join(d, "ro")
        os.makedirs(ro)
        os.chmod(ro, 0o500)
        if not os.access(ro, os.W_OK):  # (root can write anywhere)
            r = study("--renderer", FAKE, "--scenes", fake_scenes(d), "--methods", "area", "--out", ro, check=False)
            self.assertEqual(r.returncode, 2)
            self.assertIn("not writable", r.stderr)
        r = study("--renderer", FAKE, "--scenes", fake_scenes(d), "--methods", "area", "--out", "/proc/nope",
                  check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("cannot create", r.stderr)


if __name__ == "__main__":
    unittest.main()
