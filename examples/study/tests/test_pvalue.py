"""The sec. 7 test has its stated false-positive rate on simulated data."""
import unittest

import numpy as np
import pandas as pd
from scipy import stats

import tests.util  # noqa: F401
from rsstudy import analysis

COUNTS = np.array([k * k for k in (1, 2, 3, 4, 6, 8, 11, 16, 22, 32)])


def sim(rng, a_m, b_m, a_b=0.1, b_b=1.0, noise=0.2):
    rows = []
    for m, a, b in (("m", a_m, b_m), ("base", a_b, b_b)):
        for n in COUNTS:
            rows.append({"method": m, "n": n, "D": a * n ** -b * np.exp(rng.normal(0, noise))})
    return pd.DataFrame(rows)


class FalsePositiveRate(unittest.TestCase):
    sims = 300

    def test_rate_at_the_boundary(self):
        # r_n = c exactly at every n (same rate, amplitude ratio c): P(p_n < alpha) = alpha at each n
        rng = np.random.default_rng(11)
        c, alpha = 0.93, 0.05
        grid = np.array([1, 30, 1024])
        rej = np.zeros(len(grid))
        for _ in range(self.sims):
            d = sim(rng, 0.1 * c, 1.0)
            res, _, _ = analysis.ratio_test(d, "m", "base", c, grid, alpha)
            rej += res["p"].values < alpha
        lo, hi = stats.binom.ppf([0.0005, 0.9995], self.sims, alpha) / self.sims
        for k, n in enumerate(grid):
            self.assertTrue(lo <= rej[k] / self.sims <= hi, f"n={n}: rate {rej[k] / self.sims} not in [{lo}, {hi}]")

    def test_n_hat_false_positives(self):
        # a crossing: r_n = c at n* = 30, above it before. A false positive is n-hat < n*.
        rng = np.random.default_rng(12)
        c, alpha, nstar = 1.0, 0.05, 30
        b_m = 1.5
        a_m = 0.1 * nstar ** (b_m - 1.0)  # a_m n*^-b_m = 0.1 n*^-1
        grid = np.arange(1, 2049)
        fp = 0
        for _ in range(self.sims):
            _, n_hat, _ = analysis.ratio_test(sim(rng, a_m, b_m), "m", "base", c, grid, alpha)
            fp += n_hat < nstar
        rate = fp / self.sims
        hi = stats.binom.ppf(0.9995, self.sims, alpha) / self.sims
        self.assertLessEqual(rate, hi, f"P(n-hat < n*) = {rate}")


if __name__ == "__main__":
    unittest.main()
