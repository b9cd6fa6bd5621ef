"""The analysis recovers known a, b (convergence) and c (per-sample cost) from synthetic data."""
import unittest

import numpy as np
import pandas as pd

import tests.util  # noqa: F401  (path)
from rsstudy import analysis

TRUE = {"aa": (0.09, 1.03, 1.00e-3), "as": (0.22, 1.72, 1.00e-3), "sr": (0.31, 1.515, 1.069e-3)}
SCENES = {f"scene{i}": (np.exp(0.3 * (i - 3.5)), 2.0 + 0.4 * i, 1e-4 * (i - 3.5)) for i in range(8)}
COUNTS = [k * k for k in (1, 2, 3, 4, 5, 6, 8, 10, 12, 14, 16, 18, 20, 23, 26, 29, 32)]


def synthetic(seed=7, repeats=3, noise=0.15, tnoise=0.02):
    rng = np.random.default_rng(seed)
    rows = []
    for m, (a, b, c) in TRUE.items():
        for s, (mult, t0, dslope) in SCENES.items():
            # scene multipliers average to 1 in the scene mean, so a is the scene-average amplitude
            for n in COUNTS:
                for r in range(repeats):
                    D = a * mult / np.mean([v[0] for v in SCENES.values()]) * n ** -b * np.exp(rng.normal(0, noise))
                    t = t0 + (c + dslope * c) * n + rng.normal(0, tnoise)
                    rows.append({"mode": "render", "scene": s, "method": m, "n": n, "repeat": r, "D": D,
                                 "render_s": t, "ref_noise_D": 0.0, "l2": np.sqrt(D), "rel_mse": D})
    return pd.DataFrame(rows)


class RecoversKnownParameters(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.res = analysis.analyse(synthetic(), baseline="aa")

    def test_rates_and_amplitudes_within_intervals(self):
        conv = self.res["conv"]
        for m, (a, b, _) in TRUE.items():
            r = conv.loc[m]
            self.assertLessEqual(r["b_lo"], b, m)
            self.assertGreaterEqual(r["b_hi"], b, m)
            self.assertLess(r["b_hi"] - r["b_lo"], 0.1, m)
            # amplitude: the scene average of D is a n^-b times E[exp(noise)] (lognormal): within 5%
            self.assertLess(abs(np.log(r["a"] / a)), 0.08, m)

    def test_cost_ratios_within_intervals(self):
        costs = self.res["cost"]["costs"]
        for m, (_, _, c) in TRUE.items():
            true_c = c * (1 + np.mean([v[2] for v in SCENES.values()]))
            self.assertLessEqual(costs.loc[m, "c_lo"], true_c, m)
            self.assertGreaterEqual(costs.loc[m, "c_hi"], true_c, m)
            ratio = true_c / (TRUE["aa"][2] * (1 + np.mean([v[2] for v in SCENES.values()])))
            self.assertLessEqual(costs.loc[m, "ratio_lo"], ratio + 1e-12, m)
            self.assertGreaterEqual(costs.loc[m, "ratio_hi"], ratio - 1e-12, m)

    def test_bic_keeps_scene_terms_and_method_slopes(self):
        terms = self.res["cost"]["best"]["terms"]
        self.assertIn("C(scene)", terms)
        self.assertIn("n:C(method)", terms)
        lr = self.res["cost"]["lr"].set_index("pair")
        self.assertGreater(lr.loc["aa vs as", "p"], 0.001)  # equal costs: not rejected
        self.assertLess(lr.loc["aa vs sr", "p"], 1e-6)      # 6.9% apart: rejected

    def test_per_scene_fits(self):
        per = self.res["per_scene"]
        self.assertEqual(len(per), 24)
        for m, (_, b, _) in TRUE.items():
            self.assertLess(abs(per[per["method"] == m]["b"].mean() - b), 0.03)

    def test_preference_and_n_star(self):
        pref = self.res["pref"].set_index("method")
        ns = self.res["n_star"].set_index(["prefer", "over"])
        for m in ("as", "sr"):
            a1, b1, c1 = TRUE[m]
            a2, b2, c2 = TRUE["aa"]
            true = analysis.n_star_brute(a1, b1, a2, b2, c1, c2, 10000)
            got = ns.loc[(m, "aa"), "n_star"]
            self.assertLess(abs(np.log(got / true)), 0.5, m)
            self.assertTrue(np.isfinite(pref.loc[m, "n_hat"]))
            self.assertGreaterEqual(pref.loc[m, "n_hat"], true * 0.7, m)


if __name__ == "__main__":
    unittest.main()
