"""fingering.theory against `fingering theory ... --json`: the same numbers to the last bit, and
the Python errors carry the library's one-line messages (run by ctest: python.test_theory)."""
import json
import math
import os
import subprocess
import unittest

import numpy as np

import fingering
from fingering import theory

BIN = os.environ["FINGERING_BIN"]


def cli_json(*args):
    p = subprocess.run([BIN, "theory", *args, "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


class Dispersion(unittest.TestCase):
    K = [0.005, 0.0123, 0.015, 0.03, 0.05, 0.1]

    def check_model(self, model, cli_flags, **kwargs):
        ks = ",".join(repr(k) for k in self.K)
        j = cli_json("dispersion", "--model", model, "--k-per-mm", ks, *cli_flags)
        c = theory.dispersion(np.array(self.K), model, **kwargs)
        self.assertEqual(c.model, j["model"])
        self.assertEqual(list(c.k_per_mm), [p["k_per_mm"] for p in j["points"]])
        # Bit for bit: the same library call on the same doubles.
        self.assertEqual(list(c.n_per_s), [p["n_per_s"] for p in j["points"]])
        self.assertEqual(c.status, [p["status"] for p in j["points"]])
        self.assertEqual(c.k_max_per_mm, j["k_max_per_mm"])
        self.assertEqual(c.lambda_max_mm, j["lambda_max_mm"])
        self.assertEqual(c.n_max_per_s, j["n_max_per_s"])
        self.assertEqual(c.max_status, j["max_status"])
        self.assertEqual(c.note, j["note"])
        return c

    def test_eq8(self):
        c = self.check_model("eq8", ["--eta", "1.98"], eta=1.98)
        self.assertTrue(all(n > 0 for n in c.n_per_s))

    def test_eq10_separate_viscosities_and_bed(self):
        self.check_model("eq10", ["--eta-heavy", "1", "--eta-light", "3", "--phi", "0.55",
                                  "--rho-heavy", "7000", "--g", "9.8"],
                         eta_heavy=1, eta_light=3, phi=0.55, rho_heavy=7000, g=9.8)

    def test_chandrasekhar_with_surface_tension(self):
        self.check_model("chandrasekhar", ["--eta", "0.5", "--surface-tension", "0.07"],
                         eta=0.5, surface_tension=0.07)

    def test_inviscid_has_no_maximum(self):
        c = self.check_model("inviscid", [])
        self.assertIsNone(c.k_max_per_mm)
        # Closed form, independently: n = sqrt(A g K), K = 2 pi k (per m).
        A = (6000 - 2500) / (6000 + 2500)
        for k, n in zip(self.K, c.n_per_s):
            self.assertAlmostEqual(n, math.sqrt(A * 9.81 * 2 * math.pi * k * 1e3), places=12)

    def test_shorthands_keep_the_shape(self):
        k = np.array([[0.01, 0.02], [0.03, 0.04]])
        n = theory.eq8(k, eta=2.0)
        self.assertEqual(n.shape, (2, 2))
        self.assertEqual(n[1, 0], theory.eq8(0.03, eta=2.0))
        self.assertIsInstance(theory.eq10(0.03, eta=2.0), float)
        self.assertEqual(list(theory.chandrasekhar(self.K, eta=1.0)),
                         list(theory.dispersion(self.K, "chandrasekhar", eta=1.0).n_per_s))

    def test_eq8_without_surface_tension_agrees_with_chandrasekhar(self):
        # docs/theory.md: without surface tension Eq. (8) is the exact relation to round-off.
        k = np.linspace(0.005, 0.1, 7)
        np.testing.assert_allclose(theory.eq8(k, eta=1.5), theory.chandrasekhar(k, eta=1.5),
                                   rtol=1e-9)


class Viscosity(unittest.TestCase):
    def test_viscosity_matches_cli(self):
        j = cli_json("viscosity", "--lambda-mm", "66.7")
        v = theory.viscosity(66.7)
        for key, value in j.items():
            if key != "note":
                self.assertEqual(v[key], value, key)
        self.assertAlmostEqual(v["eta_pa_s"], 1.982, places=3)  # docs/theory.md
        self.assertEqual(theory.eta_from_lambda(66.7), j["eta_pa_s"])
        np.testing.assert_array_equal(theory.eta_from_lambda([66.7, 66.7]), [j["eta_pa_s"]] * 2)

    def test_ratio_matches_cli(self):
        j = cli_json("viscosity", "--lambda-mm", "40", "--eta-ratio", "2", "--phi", "0.5")
        v = theory.viscosity(40, 2, phi=0.5)
        self.assertEqual(v["eta_heavy_pa_s"], j["eta_heavy_pa_s"])
        self.assertEqual(v["n_eq8_at_kc_per_s"], j["n_eq8_at_kc_per_s"])

    def test_lambda_from_eta_inverts_eq12(self):
        eta = theory.eta_from_lambda(66.7)
        self.assertAlmostEqual(theory.lambda_from_eta(eta), 66.7, places=9)

    def test_yield_matches_cli(self):
        j = cli_json("yield", "--pressure-pa", "800", "--lambda-mm", "66.7", "--critical", "15.7")
        y = theory.yield_parameter(800, 66.7, critical=15.7)
        for key, value in j.items():
            self.assertEqual(y[key], value, key)
        self.assertEqual(y["tau_y_pa"], 0.38 * 800)  # Eq. (17), tau_y = mu_s P

    def test_correlation_matches_cli(self):
        j = cli_json("correlation", "--shear-rate", "1.67")
        self.assertEqual(theory.correlation(1.67), j["eta_pa_s"])


class Errors(unittest.TestCase):
    def test_input_error_is_a_value_error_with_one_line(self):
        self.assertTrue(issubclass(fingering.InputError, ValueError))
        with self.assertRaises(fingering.InputError) as e:
            theory.dispersion([0.01], "eq9", eta=1)
        self.assertEqual(str(e.exception),
                         "model: expected one of eq8, eq10, inviscid, chandrasekhar, got 'eq9'")

    def test_missing_viscosity(self):
        with self.assertRaisesRegex(fingering.InputError, "^eta: the eq8 model needs a viscosity"):
            theory.eq8([0.01])

    def test_bad_wavenumber(self):
        with self.assertRaisesRegex(fingering.InputError, "^k_per_mm: expected wavenumbers > 0"):
            theory.eq8([0.01, -1.0], eta=1)

    def test_library_message_for_a_stable_bed(self):
        # rho_heavy < rho_light: the library's Bed::validate message, as the CLI prints it.
        p = subprocess.run([BIN, "theory", "dispersion", "--eta", "1", "--k-per-mm", "0.01",
                            "--rho-heavy", "2000"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        with self.assertRaises(fingering.InputError) as e:
            theory.eq8(0.01, eta=1, rho_heavy=2000)
        # The library's line; the CLI names its flags where Python names the keywords.
        self.assertIn("stable, no mode grows", p.stderr)
        self.assertTrue(str(e.exception).startswith("rho_heavy = 2000 <= rho_light = 2500"))
        self.assertNotIn("\n", str(e.exception))

    def test_version(self):
        p = subprocess.run([BIN, "--version"], capture_output=True, text=True)
        self.assertEqual(fingering.__version__, p.stdout.strip().split()[-1])


if __name__ == "__main__":
    unittest.main()
