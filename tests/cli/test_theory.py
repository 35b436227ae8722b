"""End-to-end tests of `fingering theory` (Python 3 standard library only).

The binary comes from $FINGERING_BIN. Expected values are computed here from the paper's
formulas, independently of the C++ library, where a closed form exists (Eq. 12, the correlation,
Eqs. 17-18, the inviscid rate); Eq. (8) is checked by evaluating its residual here.
"""
import json
import math
import os
import subprocess
import unittest

BIN = os.environ.get("FINGERING_BIN", "fingering")

RHO_H, RHO_L, PHI, G = 6000.0, 2500.0, 0.6, 9.81


def run(*args):
    return subprocess.run([BIN, "theory", *args], capture_output=True, text=True, timeout=120)


def run_json(*args):
    p = run(*args, "--json")
    if p.returncode != 0:
        raise AssertionError(f"exit {p.returncode}: {p.stderr}")
    return json.loads(p.stdout)


def eq12_eta(lambda_m, phi=PHI, rho_h=RHO_H, rho_l=RHO_L, g=G):
    """Inverse of Eq. (12) for eta_H = eta_L."""
    r = lambda_m / (2 * math.pi)
    eta_sum = math.sqrt(r ** 3 * phi ** 2 * (rho_h ** 2 - rho_l ** 2) * g / 8)
    return eta_sum / 2


def eq8_residual(n, K, eta_h, eta_l, phi=PHI, rho_h=RHO_H, rho_l=RHO_L, g=G):
    """Eq. (8)-(9) as printed, relative to g*phi*(rho_H - rho_L)*K*M."""
    M = 1 / (eta_h * K + math.sqrt(eta_l ** 2 * K ** 2 + phi * rho_l * n * eta_l)) + 1 / (
        eta_l * K + math.sqrt(eta_h ** 2 * K ** 2 + phi * rho_h * n * eta_h))
    drive = g * phi * (rho_h - rho_l) * K
    return abs((-drive + phi * (rho_h + rho_l) * n ** 2) * M + 4 * n * K) / (drive * M)


class Viscosity(unittest.TestCase):
    def test_paper_value_and_keys(self):
        j = run_json("viscosity", "--lambda-mm", "66.7")
        for key in ("eta_pa_s", "eta_eq8_pa_s", "lambda_mm", "phi", "rho_heavy_kg_m3",
                    "rho_light_kg_m3", "g_m_s2", "eta_ratio"):
            self.assertIn(key, j)
        self.assertAlmostEqual(j["eta_pa_s"], eq12_eta(66.7e-3), delta=1e-12)
        self.assertAlmostEqual(j["eta_pa_s"], 1.98, delta=0.005)  # the paper rounds to 1.95
        self.assertEqual(j["lambda_mm"], 66.7)
        # Eq. (8)'s fastest mode lies at a larger k than Eq. (10)'s, so it needs a larger eta.
        self.assertGreater(j["eta_eq8_pa_s"], j["eta_pa_s"])
        self.assertLess(j["eta_eq8_pa_s"], 1.2 * j["eta_pa_s"])
        # n(k_c) from Eq. (8) with that eta is several times the measured 1.67 1/s; check it is a
        # root of Eq. (8).
        K = 2 * math.pi / 66.7e-3
        self.assertLess(eq8_residual(j["n_eq8_at_kc_per_s"], K, j["eta_pa_s"], j["eta_pa_s"]), 1e-10)
        self.assertGreater(j["n_eq8_at_kc_per_s"], 3 * 1.67)

    def test_inputs_change_the_answer(self):
        j = run_json("viscosity", "--lambda-mm", "100", "--phi", "0.55", "--rho-heavy", "7000",
                     "--rho-light", "2000", "--g", "9.8", "--eta-ratio", "3")
        sum_ = 2 * eq12_eta(0.1, phi=0.55, rho_h=7000, rho_l=2000, g=9.8)
        self.assertAlmostEqual(j["eta_heavy_pa_s"] + j["eta_light_pa_s"], sum_, delta=1e-12 * sum_)
        self.assertAlmostEqual(j["eta_heavy_pa_s"] / j["eta_light_pa_s"], 3.0, delta=1e-12)
        self.assertAlmostEqual(j["eta_pa_s"], sum_ / 2, delta=1e-12)
        self.assertAlmostEqual(j["eta_eq8_heavy_pa_s"] / j["eta_eq8_light_pa_s"], 3.0, delta=1e-9)

    def test_table_output(self):
        p = run("viscosity", "--lambda-mm", "66.7")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("Eq. (12)", p.stdout)
        self.assertIn("1.982", p.stdout)


class Dispersion(unittest.TestCase):
    def test_eq8_points_are_roots_and_max_is_interior(self):
        ks = [0.005, 0.01, 0.015, 0.03, 0.1]
        j = run_json("dispersion", "--model", "eq8", "--eta-heavy", "1.5", "--eta-light", "2.5",
                     "--k-per-mm", ",".join(map(str, ks)))
        self.assertEqual(j["model"], "eq8")
        self.assertEqual([p["k_per_mm"] for p in j["points"]], ks)
        for p in j["points"]:
            K = 2 * math.pi * p["k_per_mm"] * 1e3
            self.assertLess(eq8_residual(p["n_per_s"], K, 1.5, 2.5), 1e-10)
            self.assertEqual(p["status"], "converged")
        # the maximum beats every point given and is near 0.015 1/mm for eta ~ 2 Pa s
        self.assertGreater(j["n_max_per_s"], max(p["n_per_s"] for p in j["points"]))
        self.assertGreater(j["k_max_per_mm"], 0.01)
        self.assertLess(j["k_max_per_mm"], 0.03)

    def test_range_and_models_agree_where_they_should(self):
        rng = "0.005:0.2:9"
        e8 = run_json("dispersion", "--model", "eq8", "--eta", "1.98", "--k-range-per-mm", rng)
        ch = run_json("dispersion", "--model", "chandrasekhar", "--eta", "1.98",
                      "--k-range-per-mm", rng)
        e10 = run_json("dispersion", "--model", "eq10", "--eta", "1.98", "--k-range-per-mm", rng)
        self.assertEqual(len(e8["points"]), 9)
        for a, b, c in zip(e8["points"], ch["points"], e10["points"]):
            self.assertAlmostEqual(a["n_per_s"], b["n_per_s"], delta=1e-10 * b["n_per_s"])
            self.assertGreaterEqual(c["n_per_s"], a["n_per_s"])
        self.assertAlmostEqual(e8["k_max_per_mm"], ch["k_max_per_mm"], delta=1e-6)
        # Eq. (10)'s maximum is Eq. (12): lambda_max = 2 pi (8 (2 eta)^2 / (phi^2 (rho_H^2 - rho_L^2) g))^(1/3)
        lam = 2 * math.pi * (8 * (2 * 1.98) ** 2 / (PHI ** 2 * (RHO_H ** 2 - RHO_L ** 2) * G)) ** (1 / 3)
        self.assertAlmostEqual(e10["lambda_max_mm"], lam * 1e3, delta=1e-5 * lam * 1e3)

    def test_inviscid_has_null_maximum_with_note(self):
        j = run_json("dispersion", "--model", "inviscid", "--k-per-mm", "0.01,0.1")
        A = (RHO_H - RHO_L) / (RHO_H + RHO_L)
        for p in j["points"]:
            K = 2 * math.pi * p["k_per_mm"] * 1e3
            self.assertAlmostEqual(p["n_per_s"], math.sqrt(A * G * K), delta=1e-12 * p["n_per_s"])
        self.assertIsNone(j["k_max_per_mm"])
        self.assertIsNone(j["n_max_per_s"])
        self.assertIn("no fastest-growing mode", j["note"])

    def test_surface_tension_cutoff_is_reported_as_stable(self):
        # Capillary cut-off K^2 = g Delta / T; 0.2 1/mm is beyond it for T = 1 N/m.
        j = run_json("dispersion", "--model", "chandrasekhar", "--eta", "0.5",
                     "--surface-tension", "1", "--k-per-mm", "0.005,0.2")
        self.assertGreater(j["points"][0]["n_per_s"], 0)
        self.assertEqual(j["points"][1]["status"], "stable")
        self.assertEqual(j["points"][1]["n_per_s"], 0)
        self.assertIsNotNone(j["k_max_per_mm"])


class YieldAndCorrelation(unittest.TestCase):
    def test_yield(self):
        j = run_json("yield", "--pressure-pa", "800", "--lambda-mm", "66.7", "--critical", "15.7")
        tau = 0.38 * 800
        Y = (RHO_H - RHO_L) * PHI * G * 66.7e-3 / tau
        self.assertAlmostEqual(j["tau_y_pa"], tau, delta=1e-9)
        self.assertAlmostEqual(j["Y"], Y, delta=1e-12 * Y)
        Pc = (RHO_H - RHO_L) * PHI * G * 66.7e-3 / (0.38 * 15.7)
        self.assertAlmostEqual(j["critical_pressure_pa"], Pc, delta=1e-9 * Pc)
        self.assertFalse(j["fingering_expected"])  # P = 800 Pa > P_c: Y < Y_c
        j2 = run_json("yield", "--pressure-pa", "100", "--lambda-mm", "66.7", "--mu-s", "0.3")
        self.assertAlmostEqual(j2["tau_y_pa"], 30.0, delta=1e-12)
        self.assertNotIn("critical_pressure_pa", j2)

    def test_correlation(self):
        j = run_json("correlation", "--shear-rate", "1.67")
        self.assertAlmostEqual(j["eta_pa_s"], 1.8e-5 * math.exp(2 - 1.78 * 1.67 + 20.20 * 0.6),
                               delta=1e-12)
        self.assertAlmostEqual(j["eta_pa_s"], 1.25, delta=0.005)
        j2 = run_json("correlation", "--shear-rate", "1.67", "--phi", "0.58")
        self.assertLess(j2["eta_pa_s"], j["eta_pa_s"])


class BadInput(unittest.TestCase):
    def check(self, args, flag, fragment):
        p = run(*args)
        self.assertEqual(p.returncode, 2, f"{args}: {p.stdout} {p.stderr}")
        self.assertEqual(p.stdout, "")
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertIn(flag, lines[0])
        self.assertIn(fragment, lines[0])

    def test_messages(self):
        self.check(["viscosity", "--lambda-mm", "abc"], "--lambda-mm", "expected a finite number")
        self.check(["viscosity", "--lambda-mm", "-5"], "--lambda-mm", "in [0.001, 1e+06] mm")
        # Issue 10: 1e308 printed "eta_heavy = -nan"; now a bound with its reason.
        self.check(["viscosity", "--lambda-mm", "1e308"], "--lambda-mm 1e+308",
                   "expected a value in [0.001, 1e+06] mm (the characteristic wavelength")
        self.check(["viscosity", "--lambda-mm", "66.7", "--g", "1e5"], "--g 100000",
                   "(0, 10000] m/s^2")
        self.check(["yield", "--pressure-pa", "1e300", "--lambda-mm", "66.7"], "--pressure-pa",
                   "(0, 1e+09] Pa")
        self.check(["viscosity", "--lambda-mm", "66.7", "--phi", "1.5"], "--phi", "(0, 1]")
        self.check(["viscosity", "--lambda-mm", "66.7", "--phi", "0"], "--phi", "(0, 1]")
        self.check(["viscosity", "--lambda-mm", "66.7", "--rho-light", "-2500"], "--rho-light",
                   "(0, 100000] kg/m^3")
        self.check(["viscosity", "--lambda-mm", "66.7", "--rho-heavy", "2500"], "--rho-heavy",
                   "stable, no mode grows")
        self.check(["viscosity"], "--lambda-mm", "required")
        self.check(["dispersion", "--eta", "-1", "--k-per-mm", "0.01"], "--eta", "[0, 1e+09] Pa s")
        self.check(["dispersion", "--eta-heavy", "1", "--eta-light", "x", "--k-per-mm", "0.01"],
                   "--eta-light", "expected a finite number")
        self.check(["dispersion", "--k-per-mm", "0.01"], "--eta", "needs a viscosity")
        self.check(["dispersion", "--eta", "1", "--k-per-mm", "0.01", "--model", "eq9"],
                   "--model", "eq8, eq10, inviscid, chandrasekhar")
        self.check(["dispersion", "--eta", "1", "--k-per-mm", "0,0.01"], "--k-per-mm", "> 0")
        self.check(["dispersion", "--eta", "1", "--k-per-mm", "0.01,nan"], "--k-per-mm",
                   "expected a finite number")
        self.check(["dispersion", "--eta", "1", "--k-per-mm", "0.01", "--surface-tension", "0.1"],
                   "--surface-tension", "no surface tension")
        self.check(["dispersion", "--model", "inviscid", "--eta", "1", "--k-per-mm", "0.01"],
                   "--eta", "no viscosity")
        self.check(["dispersion", "--eta", "1", "--rho-heavy", "2000", "--k-per-mm", "0.01"],
                   "--rho-heavy", "stable")
        self.check(["yield", "--pressure-pa", "0", "--lambda-mm", "66.7"], "--pressure-pa",
                   "(0, 1e+09] Pa")
        self.check(["yield", "--pressure-pa", "100", "--lambda-mm", "66.7", "--critical", "-1"],
                   "--critical", "(0, 1e+09]")
        self.check(["correlation", "--shear-rate", "-1"], "--shear-rate", "[0, 1000] 1/s")
        self.check(["correlation", "--shear-rate", "1", "--phi", "2"], "--phi", "(0, 1]")


if __name__ == "__main__":
    unittest.main()
