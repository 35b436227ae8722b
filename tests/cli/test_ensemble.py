"""`fingering ensemble` and replicates in `fingering report` (issue 19, item 5).

The results files are made with h5py where the numbers must be known exactly (the ensemble's
statistics are checked against an independent evaluation here), and by `fingering images` on the
sample frames where the report needs a whole file. The binary comes from FINGERING_BIN.
"""
import json
import math
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import h5py
import numpy as np

BIN = os.environ.get("FINGERING_BIN", "fingering")
SAMPLES = os.path.join(os.environ.get("FINGERING_SOURCE_DIR",
                                      os.path.join(os.path.dirname(__file__), "..", "..")),
                       "data_samples")


def pm_text(value, error):
    """value ± error as the report rounds it (docs/reports.md): the error to 2 significant
    digits, the value to the same decimal place; computed here with Decimal."""
    from decimal import ROUND_HALF_EVEN, Decimal
    e = Decimal(format(error, ".1e"))
    q = Decimal(1).scaleb(e.adjusted() - 1)
    return (f"{Decimal(value).quantize(q, rounding=ROUND_HALF_EVEN)} ± "
            f"{e.quantize(q, rounding=ROUND_HALF_EVEN)}")


def run(*args, check=True):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def fake_results(path, k_per_mm, kc, n, ne, onset, kind="images"):
    """A results.h5 with the /growth datasets the ensemble reads: n and ne at index kc, NaN
    elsewhere (status != grew), kc = -1 for a run where no mode grew."""
    m = len(k_per_mm)
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "fingering-results"
        f.attrs["format_version"] = 1
        f.attrs["kind"] = kind
        if kind == "fluidisation":
            f.create_group("fluidisation")
            return path
        g = f.create_group("growth")
        g.attrs["kc_index"] = np.int64(kc)
        g["k_per_mm"] = np.asarray(k_per_mm, dtype=float)
        for name, v in (("growth_rate_per_s", n), ("growth_rate_stderr_per_s", ne),
                        ("onset_s", onset), ("onset_stderr_s", 0.05)):
            a = np.full(m, np.nan)
            if kc >= 0:
                a[kc] = v
            g[name] = a
        g["status"] = np.array(["grew" if i == kc else "no growth" for i in range(m)],
                               dtype=h5py.string_dtype())
    return path


K = [0.005, 0.01, 0.015, 0.02, 0.025]  # wall modes of a 100 mm box: dk = 0.005 1/mm


class EnsembleCommand(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_ensemble_")
        t = cls.tmp
        # The two seeds (3.68 +- 0.33, 4.84 +- 0.21 at k_c = 0.015), a third at 0.02 and
        # a run where no mode grew.
        cls.reps = [(2, 3.68, 0.33, 3.1), (2, 4.84, 0.21, 2.9), (3, 4.10, 0.25, 3.0)]
        cls.files = [fake_results(os.path.join(t, f"seed{i}.h5"), K, kc, n, ne, on)
                     for i, (kc, n, ne, on) in enumerate(cls.reps)]
        cls.flat = fake_results(os.path.join(t, "flat.h5"), K, -1, 0, 0, 0)
        cls.out = os.path.join(t, "ens.json")
        cls.result = run("ensemble", *cls.files, cls.flat, "--out", cls.out)
        with open(cls.out) as f:
            cls.ens = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_numbers_match_an_independent_evaluation(self):
        e = self.ens
        n = np.array([r[1] for r in self.reps])
        s = np.array([r[2] for r in self.reps])
        self.assertEqual(e["format"], "fingering-ensemble")
        self.assertEqual(e["replicates"], 4)
        self.assertEqual(e["replicates_with_growth"], 3)
        self.assertEqual(e["without_growth"], [self.flat])
        g = e["growth_rate_per_s"]
        self.assertAlmostEqual(g["mean"], n.mean(), 12)
        self.assertAlmostEqual(g["sd"], n.std(ddof=1), 12)
        self.assertAlmostEqual(g["stderr"], n.std(ddof=1) / math.sqrt(3), 12)
        w = 1 / s ** 2
        nw = (w * n).sum() / w.sum()
        self.assertAlmostEqual(e["growth_rate_weighted_mean_per_s"], nw, 12)
        self.assertAlmostEqual(e["growth_rate_weighted_stderr_per_s"], 1 / math.sqrt(w.sum()), 12)
        chi2 = (((n - nw) / s) ** 2).sum()
        self.assertAlmostEqual(e["chi2"], chi2, 10)
        self.assertEqual(e["chi2_dof"], 2)
        self.assertAlmostEqual(e["chi2_p_value"], math.exp(-chi2 / 2), 12)  # 2 dof: closed form
        self.assertEqual(e["spread_exceeds_fit_errors"], math.exp(-chi2 / 2) < 0.05)
        self.assertTrue(e["spread_exceeds_fit_errors"])  # 3.68 vs 4.84: the case
        dist = e["k_c_distribution"]
        self.assertEqual([d["count"] for d in dist], [2, 1])
        self.assertAlmostEqual(dist[0]["k_per_mm"], 0.015, 15)
        self.assertAlmostEqual(dist[1]["k_per_mm"], 0.02, 15)
        lam = 1 / np.array([0.015, 0.015, 0.02])
        self.assertAlmostEqual(e["lambda_c_mm"]["mean"], lam.mean(), 10)
        self.assertAlmostEqual(e["lambda_c_mm"]["stderr"], lam.std(ddof=1) / math.sqrt(3), 10)
        res = (lam ** 2 * 0.005 / math.sqrt(12)).mean()
        self.assertAlmostEqual(e["lambda_c_resolution_mm"], res, 10)
        self.assertAlmostEqual(e["lambda_c_error_mm"],
                               math.hypot(lam.std(ddof=1) / math.sqrt(3), res), 10)
        self.assertAlmostEqual(e["onset_s"]["mean"], 3.0, 12)
        self.assertIn("exceeds the fit errors", e["note"])
        self.assertEqual([r["grew"] for r in e["replicate_results"]], [True, True, True, False])

    def test_account_on_stdout(self):
        out = self.result.stdout
        self.assertIn("replicates             4 (a mode grew in 3)", out)
        self.assertIn(f"n(k_c)                 {self.ens['growth_rate_per_s']['mean']:.4g} +- ",
                      out)
        self.assertIn("(spread exceeds the fit errors)", out)

    def test_spread_the_fit_errors_explain_is_not_flagged(self):
        a = fake_results(os.path.join(self.tmp, "a.h5"), K, 2, 4.00, 0.2, 3.0)
        b = fake_results(os.path.join(self.tmp, "b.h5"), K, 2, 4.10, 0.2, 3.0)
        out = os.path.join(self.tmp, "ab.json")
        run("ensemble", a, b, "--out", out, "--quiet")
        with open(out) as f:
            e = json.load(f)
        chi2 = 0.1 ** 2 / (0.2 ** 2 + 0.2 ** 2)
        self.assertAlmostEqual(e["chi2"], chi2, 12)
        self.assertAlmostEqual(e["chi2_p_value"], math.erfc(math.sqrt(chi2 / 2)), 12)
        self.assertFalse(e["spread_exceeds_fit_errors"])

    def assert_bad(self, p, *needles):
        self.assertEqual(p.returncode, 2, p.stderr)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertTrue(lines[0].startswith("fingering: error: "), lines[0])
        for n in needles:
            self.assertIn(n, lines[0])

    def test_bad_input_exits_2_and_writes_nothing(self):
        out = os.path.join(self.tmp, "bad.json")
        self.assert_bad(run("ensemble", self.files[0], "--out", out, check=False), "at least 2")
        text = os.path.join(self.tmp, "not.h5")
        with open(text, "w") as f:
            f.write("hello\n")
        self.assert_bad(run("ensemble", self.files[0], text, "--out", out, check=False),
                        text, "not an HDF5 file")
        fl = fake_results(os.path.join(self.tmp, "fl.h5"), K, 0, 0, 0, 0, kind="fluidisation")
        self.assert_bad(run("ensemble", self.files[0], fl, "--out", out, check=False),
                        fl, "fluidisation")
        missing = os.path.join(self.tmp, "nope.h5")
        self.assert_bad(run("ensemble", self.files[0], missing, "--out", out, check=False),
                        missing)
        self.assertFalse(os.path.exists(out))
        # An existing output needs --force.
        self.assert_bad(run("ensemble", *self.files, "--out", self.out, check=False), "--force")
        run("ensemble", *self.files, "--out", self.out, "--force", "--quiet")
        with open(self.out) as f:
            self.assertEqual(json.load(f)["replicates"], 3)
        run("ensemble", *self.files, self.flat, "--out", self.out, "--force", "--quiet")

    def test_a_fifo_and_a_status_that_is_not_text_are_refused(self):
        # A FIFO was reported as "no such file"; an integer /growth/status went through, exit 0
        # (issue 23, last session's notes). Both: one line naming the file, nothing written.
        out = os.path.join(self.tmp, "refused.json")
        fifo = os.path.join(self.tmp, "fifo.h5")
        os.mkfifo(fifo)
        self.assert_bad(run("ensemble", self.files[0], fifo, "--out", out, check=False),
                        fifo, "is a FIFO (named pipe), not a regular file")
        for name, status in (("int_status.h5", np.arange(len(K), dtype=np.int64)),
                             ("short_status.h5", np.array(["grew"], dtype=h5py.string_dtype()))):
            bad = os.path.join(self.tmp, name)
            shutil.copy(self.files[0], bad)
            with h5py.File(bad, "a") as f:
                del f["growth/status"]
                f["growth/status"] = status
            self.assert_bad(run("ensemble", self.files[1], bad, "--out", out, check=False),
                            bad, "/growth/status")
        no_status = os.path.join(self.tmp, "no_status.h5")
        shutil.copy(self.files[0], no_status)
        with h5py.File(no_status, "a") as f:
            del f["growth/status"]
        self.assert_bad(run("ensemble", self.files[1], no_status, "--out", out, check=False),
                        no_status, "status")
        self.assertFalse(os.path.exists(out))


class ReportReplicates(unittest.TestCase):
    """`fingering report` over replicates: the sweep figure's point at a value with replicates
    is their mean +- the s.e. of their spread; a value where no mode grew is no point at 0."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_ensemble_report_")
        t = cls.tmp
        base = os.path.join(t, "base.h5")
        run("images", os.path.join(SAMPLES, "frames"), "--px-per-mm", 2, "--fps", 10, "--roi",
            "4,0,400,240", "--max-k-per-mm", 0.05, "--basis", "box", "--out", base, "--quiet")
        # Three "replicates" of one system: the sample's result with n(k_c) moved per copy (in
        # the summary the report reads and in /growth, which `ensemble` reads).
        cls.copies = []
        for i, dn in enumerate((-0.3, 0.0, 0.45)):
            path = os.path.join(t, f"rep{i}.h5")
            shutil.copy(base, path)
            with h5py.File(path, "a") as f:
                s = json.loads(f.attrs["summary_json"])
                s["growth_rate_per_s"] += dn
                f.attrs["summary_json"] = json.dumps(s)
                kc = int(f["growth"].attrs["kc_index"])
                f["growth/growth_rate_per_s"][kc] = s["growth_rate_per_s"]
            cls.copies.append((path, s))
        # A run where no mode grew, at another value.
        cls.flat = os.path.join(t, "flat.h5")
        shutil.copy(base, cls.flat)
        with h5py.File(cls.flat, "a") as f:
            s = json.loads(f.attrs["summary_json"])
            for key in ("k_c_per_mm", "lambda_c_mm", "growth_rate_per_s",
                        "growth_rate_stderr_per_s"):
                s[key] = None
            f.attrs["summary_json"] = json.dumps(s)
        cls.out = os.path.join(t, "report")
        args = [f"{p}:0.1" for p, _ in cls.copies] + [f"{cls.flat}:0.3"]
        run("report", *args, "--out", cls.out, "--sweep-key", "mu_p", "--quiet")
        with open(os.path.join(cls.out, "index.html"), encoding="utf-8") as f:
            cls.html = f.read()
        cls.ens = os.path.join(t, "ens.json")
        run("ensemble", *[p for p, _ in cls.copies], "--out", cls.ens, "--quiet")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def caption(self):
        m = re.search(r'<figure id="sweep_kc".*?<figcaption>(.*?)</figcaption>', self.html, re.S)
        self.assertIsNotNone(m, "no sweep_kc figure")
        return m.group(1)

    def test_replicates_show_mean_and_ensemble_error_as_ensemble_computes(self):
        with open(self.ens) as f:
            e = json.load(f)
        n = np.array([s["growth_rate_per_s"] for _, s in self.copies])
        self.assertAlmostEqual(e["growth_rate_per_s"]["mean"], n.mean(), 12)
        cap = self.caption()
        mean, se = e["growth_rate_per_s"]["mean"], e["growth_rate_per_s"]["stderr"]
        t95, hw = e["growth_rate_per_s"]["t95"], e["growth_rate_per_s"]["half_width_95"]
        self.assertAlmostEqual(hw, t95 * se, 12)
        self.assertAlmostEqual(t95, 4.302652730, 8)  # t_2(0.975)
        # The 95 % interval as `fingering ensemble` writes it (the report computes it the same
        # way: scripts/report/fingering_report/ensemble.py, student_t95).
        self.assertIn(f"3 replicates, mean n(k_c) = {pm_text(mean, se)} s⁻¹ (ensemble s.e.; "
                      f"95 %: ± {hw:.2g} = t_2 {t95:.3g} s.e.)", cap)
        self.assertIn(f"χ²/dof {e['chi2_reduced']:.3g}", cap)
        lam, lerr = e["lambda_c_mm"]["mean"], e["lambda_c_error_mm"]
        self.assertIn(f"λ_c = {pm_text(lam, lerr)} mm", cap)

    def test_an_ensemble_output_beside_the_replicates_is_read(self):
        # The replicates in a folder of their own with their ensemble.json, its 95 % half-width
        # set to a value no recomputation gives: the caption quotes it.
        d = os.path.join(self.tmp, "with_json")
        os.makedirs(d, exist_ok=True)
        paths = []
        for p, _ in self.copies:
            paths.append(os.path.join(d, os.path.basename(p)))
            shutil.copy(p, paths[-1])
        with open(self.ens) as f:
            e = json.load(f)
        e["growth_rate_per_s"]["half_width_95"] = 0.777
        with open(os.path.join(d, "ensemble.json"), "w") as f:
            json.dump(e, f)
        out = os.path.join(d, "report")
        run("report", *[f"{p}:0.1" for p in paths], f"{self.flat}:0.3", "--out", out,
            "--sweep-key", "mu_p", "--quiet")
        with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
            html = f.read()
        m = re.search(r'<figure id="sweep_kc".*?<figcaption>(.*?)</figcaption>', html, re.S)
        self.assertIn("95 %: ± 0.78 = t_2 4.3 s.e.", m.group(1))
        self.assertNotIn("95 %: ± 0.78", self.caption())

    def test_no_mode_grew_is_no_point_at_zero(self):
        cap = self.caption()
        self.assertIn("No mode grew in: flat.h5", cap)
        self.assertIn("dotted where no file of a value grew", cap)
        self.assertNotIn('class="error"', self.html)


if __name__ == "__main__":
    unittest.main()
