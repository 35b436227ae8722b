"""Unit tests of the report scripts' own numerics (scripts/report/fingering_report), run without
the toolkit: the rounding of a value to its error's precision, the log axes' tick labels, the
fluidisation curve's fixed-bed fit with its U_mf error, and the Eq. (8) evaluation behind the
dispersion band. Expected values are worked out by hand or by an independent formula."""
import math
import os
import sys
import unittest

SRC = os.environ.get("FINGERING_SOURCE_DIR",
                     os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
sys.path.insert(0, os.path.join(SRC, "scripts", "report"))
sys.dont_write_bytecode = True

import numpy as np  # noqa: E402

from fingering_report import fluidisation, formatting, style, theory  # noqa: E402


class Rounding(unittest.TestCase):
    def test_value_rounded_to_the_errors_two_digits(self):
        cases = [((1.6991, 0.0424), "1.699 ± 0.042"),
                 ((1.7, 0.0996), "1.70 ± 0.10"),  # the error rounds up to a new digit
                 ((0.30000000000000004, 0.01), "0.300 ± 0.010"),
                 ((12.3456, 0.5), "12.35 ± 0.50"),
                 ((123456.0, 2345.0), "123500 ± 2300"),
                 ((-0.001, 0.05), "-0.001 ± 0.050"),
                 ((3.1e-6, 2.5e-7), "(3.10 ± 0.25)×10⁻⁶"),
                 ((4.2e7, 3.3e5), "(4.200 ± 0.033)×10⁷")]
        for (v, e), text in cases:
            self.assertEqual(formatting.pm(v, e), text, (v, e))
        self.assertEqual(formatting.pm(1.25, 0.031, "s⁻¹"), "1.250 ± 0.031 s⁻¹")

    def test_no_error_no_value(self):
        self.assertEqual(formatting.pm(0.30000000000000004, 0), "0.3")
        self.assertEqual(formatting.pm(0.30000000000000004, float("nan")), "0.3")
        self.assertEqual(formatting.pm(float("nan"), 0.1), "n/a")
        self.assertEqual(formatting.num(0.30000000000000004), "0.3")
        self.assertEqual(formatting.value_text(0.30000000000000004), "0.3")
        self.assertEqual(formatting.value_text("wall"), "wall")


class LogTicks(unittest.TestCase):
    def test_tick_text_is_a_plain_number(self):
        self.assertEqual([style.tick_text(v) for v in (0.01, 0.3, 1, 3, 20, 300)],
                         ["0.01", "0.3", "1", "3", "20", "300"])
        self.assertEqual(style.tick_text(1e-6), "10⁻⁶")
        self.assertEqual(style.tick_text(3e7), "3×10⁷")

    def labels(self, lo, hi):
        fig, axes = style.new_figure()
        ax = axes[0][0]
        ax.semilogy([1, 2], [lo, hi])
        ax.set_ylim(lo, hi)
        style.log_ticks(ax)
        fig.canvas.draw()
        shown = lambda ticks: [t.get_text() for t in ticks if t.get_text()  # noqa: E731
                               and lo <= t.get_position()[1] <= hi]
        major, minor = shown(ax.yaxis.get_majorticklabels()), shown(ax.yaxis.get_minorticklabels())
        style.plt.close(fig)
        return major, minor

    def test_a_short_axis_labels_2_and_5_plainly(self):
        major, minor = self.labels(0.15, 8.0)
        self.assertEqual(major, ["1"])
        self.assertEqual(minor, ["0.2", "0.5", "2", "5"])
        for text in major + minor:
            self.assertNotIn("10", text)  # no 3×10⁰, no mathtext powers

    def test_a_long_axis_labels_decades_only(self):
        major, minor = self.labels(1e-3, 100.0)
        self.assertEqual(major, ["0.001", "0.01", "0.1", "1", "10", "100"])
        self.assertEqual(minor, [])


class FixedBedFit(unittest.TestCase):
    def test_two_or_three_points_fit_darcy_with_its_error(self):
        u = np.array([0.1, 0.2, 0.3])
        dp = np.array([10.5, 19.0, 31.0])
        W = 80.0
        fit = fluidisation.fixed_bed_fit(u, dp, W)
        # Darcy by hand: a = Σu·dp / Σu², s² = RSS / (n − 1), σ_a² = s² / Σu², U = W/a.
        a = float(np.sum(u * dp) / np.sum(u * u))
        s2 = float(np.sum((dp - a * u) ** 2)) / 2
        sa = math.sqrt(s2 / float(np.sum(u * u)))
        self.assertEqual(fit["model"], "c U (Darcy)")
        self.assertEqual(fit["dof"], 2)
        self.assertAlmostEqual(fit["u_mf"], W / a, 12)
        self.assertAlmostEqual(fit["u_mf_err"], W * sa / a ** 2, 12)
        # Two points: still one degree of freedom, never an exact two-parameter fit.
        two = fluidisation.fixed_bed_fit(u[:2], dp[:2], W)
        self.assertEqual((two["model"], two["dof"]), ("c U (Darcy)", 1))
        self.assertGreater(two["u_mf_err"], 0)
        self.assertIsNone(fluidisation.fixed_bed_fit(u[:1], dp[:1], W))

    def test_few_points_with_the_gas_fit_ergun_s_shape(self):
        u = np.array([0.3, 0.6, 0.9])
        r, W = 2.25, 150.0
        dp = np.array([18.2, 47.9, 101.0])
        fit = fluidisation.fixed_bed_fit(u, dp, W, ratio=r)
        # By hand: x = U + rU², c = Σx·dp / Σx², c x(U_mf) = W, σ_U = σ_c x / (c x'(U)).
        x = u + r * u ** 2
        c = float(np.sum(x * dp) / np.sum(x * x))
        sc = math.sqrt(float(np.sum((dp - c * x) ** 2)) / 2 / float(np.sum(x * x)))
        umf = (-1 + math.sqrt(1 + 4 * r * W / c)) / (2 * r)
        self.assertTrue(fit["model"].startswith("c (U + r U²)"), fit["model"])
        self.assertAlmostEqual(fit["u_mf"], umf, 12)
        self.assertAlmostEqual(fit["u_mf_err"], sc * (umf + r * umf ** 2) / (c * (1 + 2 * r * umf)),
                               12)

    def test_ergun_ratio_from_the_gas_and_the_bed(self):
        class Fake:
            parameters = {"config_toml": "[gas]\ndensity_kg_per_m3 = 1.2\nviscosity_pa_s = 1.8e-5\n"}

            @staticmethod
            def attr(group, name):
                return {"diameter_mm": 1.7, "bed_void_fraction_grid": 0.4}[name]

        # 1.75 ρ d / (150 μ (1 − ε)) = 1.75·1.2·0.0017 / (150·1.8e-5·0.6)
        self.assertAlmostEqual(fluidisation.ergun_ratio(Fake), 0.00357 / 0.00162, 12)
        Fake.parameters = {}
        self.assertIsNone(fluidisation.ergun_ratio(Fake))

    def test_four_points_fit_ergun_and_meet_the_weight(self):
        a, b, W = 120.0, 900.0, 150.0
        u = np.array([0.05, 0.1, 0.15, 0.2, 0.25])
        exact = fluidisation.fixed_bed_fit(u, a * u + b * u ** 2, W)
        root = (-a + math.sqrt(a * a + 4 * b * W)) / (2 * b)
        self.assertEqual(exact["model"], "a U + b U² (Ergun, a and b fitted)")
        self.assertAlmostEqual(exact["u_mf"], root, 10)
        self.assertLess(exact["u_mf_err"], 1e-9)
        noisy = fluidisation.fixed_bed_fit(u, a * u + b * u ** 2 + [0.4, -0.3, 0.2, -0.5, 0.3], W)
        self.assertAlmostEqual(noisy["a"] * noisy["u_mf"] + noisy["b"] * noisy["u_mf"] ** 2, W, 9)
        self.assertGreater(noisy["u_mf_err"], 0)
        self.assertLess(abs(noisy["u_mf"] - root), 5 * noisy["u_mf_err"])


class Eq8(unittest.TestCase):
    def test_root_satisfies_the_printed_relation(self):
        # [−gΔK + S n²] M + 4nK = 0 with M of Eq. (9), evaluated here on its own.
        rho_h, rho_l, phi, g = 6000.0, 2500.0, 0.6, 9.81
        for eta_l, ratio in ((1.98, 1.0), (0.05, 3.0), (40.0, 0.5)):
            eta_h = ratio * eta_l
            k = np.array([0.002, 0.015, 0.05, 0.3])
            n = theory.eq8(k, eta_l, eta_h, rho_h, rho_l, phi, g)
            K = 2 * np.pi * 1e3 * k
            S, D = phi * (rho_h + rho_l), phi * (rho_h - rho_l)
            M = (1 / (eta_h * K + np.sqrt(eta_l ** 2 * K ** 2 + phi * rho_l * n * eta_l))
                 + 1 / (eta_l * K + np.sqrt(eta_h ** 2 * K ** 2 + phi * rho_h * n * eta_h)))
            residual = (-g * D * K + S * n ** 2) * M + 4 * n * K
            self.assertTrue(np.all(n > 0))
            self.assertLess(float(np.max(np.abs(residual) / (g * D * K * M))), 1e-10)
            self.assertTrue(np.all(n <= np.sqrt(D / S * g * K)))  # the inviscid bound


if __name__ == "__main__":
    unittest.main()
