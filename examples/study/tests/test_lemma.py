"""Lemma 4.1's n* (search) equals a brute-force scan over the integers."""
import math
import unittest

import numpy as np

import tests.util  # noqa: F401
from rsstudy import analysis


class NStarMatchesBruteForce(unittest.TestCase):
    def test_random_parameters(self):
        rng = np.random.default_rng(3)
        n_max = 200000
        checked = finite = 0
        for _ in range(400):
            a1, a2 = np.exp(rng.uniform(-4, 1, 2))
            b1, b2 = rng.uniform(0.5, 2.2, 2)
            c1, c2 = rng.uniform(0.5, 1.5, 2)
            got, forall = analysis.n_star(a1, b1, a2, b2, c1, c2)
            brute = analysis.n_star_brute(a1, b1, a2, b2, c1, c2, n_max)
            if math.isinf(brute) and (math.isinf(got) or got > n_max):
                checked += 1
                continue
            self.assertEqual(got, brute, (a1, b1, a2, b2, c1, c2))
            finite += 1
            checked += 1
            if forall:  # the condition then holds for every larger n (checked up to n_max)
                n = np.arange(int(got), n_max + 1)
                self.assertTrue((analysis.lemma_gap(n, a1, b1, a2, b2, c1, c2) <= 0).all())
        self.assertEqual(checked, 400)
        self.assertGreater(finite, 100)

    def test_memo_example(self):
        # equal costs and amplitudes: a faster rate wins from n = 3 on (n = 1 never: (n-1)/n = 0)
        self.assertEqual(analysis.n_star(1, 1.7, 1, 1.0, 1, 1)[0], analysis.n_star_brute(1, 1.7, 1, 1.0, 1, 1, 100))
        self.assertEqual(analysis.n_star(1, 1.7, 1, 1.0, 1, 1)[0], 3)
        # a method that is never better
        self.assertTrue(math.isinf(analysis.n_star(2, 1.0, 1, 1.0, 1, 1)[0]))


if __name__ == "__main__":
    unittest.main()
