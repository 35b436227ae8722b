"""Unit tests of the report's ensemble numbers (scripts/report/fingering_report/ensemble.py and
the sweep figure's use of them), run without the toolkit: the Student-t factor t_{N-1}(0.975)
against lib/ensemble's values (GSL) and an independent numerical integration, the 95 % interval
mean ± t s.e. against drawn ensembles, and the numbers taken from a `fingering ensemble` output
beside the replicates where there is one."""
import json
import math
import os
import shutil
import sys
import tempfile
import unittest

SRC = os.environ.get("FINGERING_SOURCE_DIR",
                     os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
sys.path.insert(0, os.path.join(SRC, "scripts", "report"))
sys.dont_write_bytecode = True

import numpy as np  # noqa: E402

from fingering_report import ensemble, sweep  # noqa: E402


def t_tail(t, v, steps=200000):
    """P(T > t) for Student's t with v degrees of freedom, by the midpoint rule on the density
    over u = atan(x) (a finite interval): independent of the module's incomplete beta."""
    c = math.exp(math.lgamma((v + 1) / 2) - math.lgamma(v / 2)) / math.sqrt(v * math.pi)
    a, b = math.atan(t), math.pi / 2
    h = (b - a) / steps
    total = 0.0
    for i in range(steps):
        x = math.tan(a + (i + 0.5) * h)
        total += c * (1 + x * x / v) ** (-(v + 1) / 2) * (1 + x * x)
    return total * h


class StudentT(unittest.TestCase):
    def test_quantiles_are_lib_ensembles(self):
        # lib/ensemble/tests/ensemble_test.cpp (gsl_cdf_tdist_Pinv).
        for dof, want in ((1, 12.706204736), (2, 4.302652730), (9, 2.262157163),
                          (30, 2.042272456)):
            self.assertAlmostEqual(ensemble.student_t95(dof), want, delta=1e-8)
        self.assertTrue(math.isnan(ensemble.student_t95(0)))

    def test_the_tail_beyond_the_quantile_is_2_5_percent(self):
        for dof in (3, 5, 100):
            self.assertAlmostEqual(t_tail(ensemble.student_t95(dof), dof), 0.025, delta=2e-6)


class Interval(unittest.TestCase):
    def test_group_has_the_t_interval(self):
        n = [3.68, 4.84, 4.10]
        g = ensemble.Group([(v, 0.3, 66.0, 0.005) for v in n])
        mean = sum(n) / 3
        sd = math.sqrt(sum((v - mean) ** 2 for v in n) / 2)
        self.assertAlmostEqual(g.n_se, sd / math.sqrt(3), places=12)
        self.assertAlmostEqual(g.t95, 4.302652730, delta=1e-8)
        self.assertAlmostEqual(g.n_half_width_95, 4.302652730 * sd / math.sqrt(3), delta=1e-8)
        one = ensemble.Group([(3.68, 0.3, 66.0, 0.005)])
        self.assertTrue(math.isnan(one.t95) and math.isnan(one.n_half_width_95))

    def test_t_interval_covers_95_percent_and_2_se_does_not(self):
        rng = np.random.default_rng(19)
        draws = 4000
        for count, low_2se in ((2, 0.75), (3, 0.86)):
            cover_t = cover_2se = 0
            for _ in range(draws):
                g = ensemble.Group([(4.0 + 0.5 * rng.standard_normal(), 0.5, 66.0, 0.005)
                                    for _ in range(count)])
                cover_t += abs(g.n_mean - 4.0) <= g.n_half_width_95
                cover_2se += abs(g.n_mean - 4.0) <= 2 * g.n_se
            # Binomial s.e. at 95 %: 0.34 %; 2 s.e. covers 70 % (N = 2), 82 % (N = 3).
            self.assertAlmostEqual(cover_t / draws, 0.95, delta=0.012)
            self.assertLess(cover_2se / draws, low_2se)


class FromTheEnsembleOutput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="fingering_report_ensemble_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    class Fake:
        def __init__(self, path):
            self.path = path
            self.name = os.path.basename(path)

    def write(self, name, files, **extra):
        e = {"format": "fingering-ensemble", "version": 1,
             "growth_rate_per_s": {"count": len(files), "mean": 4.2, "sd": 0.6, "stderr": 0.35,
                                   "t95": 4.302652730, "half_width_95": 1.5},
             "lambda_c_mm": {"count": len(files), "mean": 66.0, "sd": 1.0, "stderr": 0.5,
                             "t95": 4.302652730, "half_width_95": 2.2},
             "lambda_c_resolution_mm": 6.3, "chi2": 7.5, "chi2_reduced": 3.75,
             "chi2_p_value": 0.0235, "spread_exceeds_fit_errors": True,
             "replicate_results": [{"file": os.path.join("some", "dir", f)} for f in files]}
        e.update(extra)
        with open(os.path.join(self.tmp, name), "w", encoding="utf-8") as f:
            json.dump(e, f)

    def test_the_output_of_the_same_files_is_used(self):
        files = ["seed1.h5", "seed2.h5", "seed3.h5"]
        reps = [self.Fake(os.path.join(self.tmp, f)) for f in files]
        self.assertIsNone(sweep.ensemble_beside(reps))
        self.write("other.json", files[:2])  # another set of replicates: not these
        with open(os.path.join(self.tmp, "junk.json"), "w", encoding="utf-8") as f:
            f.write("{not json")
        self.assertIsNone(sweep.ensemble_beside(reps))
        self.write("ens.json", files)
        e = sweep.ensemble_beside(reps)
        self.assertIsNotNone(e)
        g = ensemble.Group([(3.7, 0.3, 65.0, 0.005), (4.8, 0.2, 67.0, 0.005),
                            (4.1, 0.3, 66.0, 0.005)]).use_ensemble_json(e)
        self.assertEqual((g.n_mean, g.n_se, g.t95, g.n_half_width_95), (4.2, 0.35, 4.302652730, 1.5))
        self.assertEqual((g.lambda_mean, g.lambda_se, g.lambda_resolution), (66.0, 0.5, 6.3))
        self.assertAlmostEqual(g.lambda_error, math.hypot(0.5, 6.3), places=12)
        self.assertTrue(g.spread_exceeds)

    def test_nulls_keep_the_computed_values(self):
        g = ensemble.Group([(3.7, 0.3, 65.0, 0.005), (4.8, 0.2, 67.0, 0.005)])
        t95, hw = g.t95, g.n_half_width_95
        g.use_ensemble_json({"growth_rate_per_s": {"t95": None, "half_width_95": None}})
        self.assertEqual((g.t95, g.n_half_width_95), (t95, hw))


if __name__ == "__main__":
    unittest.main()
