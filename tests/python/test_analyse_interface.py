"""fingering.analyse_interface: a constructed z(x, t) with a known growth rate is measured right;
the interface of a CLI run gives the CLI's summary; bad arrays raise InputError naming the
keyword (run by ctest: python.test_analyse_interface)."""
import json
import math
import os
import subprocess
import tempfile
import unittest

import numpy as np

import fingering

BIN = os.environ["FINGERING_BIN"]
SRC = os.environ["FINGERING_SOURCE_DIR"]


def growing_interface(n_per_s=1.5, m=6, L_mm=200.0, columns=200, frames=80, dt=0.05, seed=1):
    """z(x, t) = 50 mm + A0 e^{n t} cos(pi m x / L) + white noise: wall mode m, k = m / (2L)."""
    rng = np.random.default_rng(seed)
    x = (np.arange(columns) + 0.5) * L_mm / columns
    t = np.arange(frames) * dt
    # Noise 0.02 mm rms puts ~0.02 sqrt(2/N) = 0.002 mm in each mode: A0 = 0.0005 mm leaves
    # that plateau after ln(4)/n ~ 0.9 s and grows ~5 e-folds more.
    A0 = 0.0005
    z = 50 + A0 * np.exp(n_per_s * t)[:, None] * np.cos(math.pi * m * x / L_mm)[None, :]
    z += rng.normal(0, 0.02, z.shape)
    return z, x, t, L_mm


class GroundTruth(unittest.TestCase):
    def test_growth_rate_and_wavenumber(self):
        z, x, t, L = growing_interface()
        r = fingering.analyse_interface(z, x, t, basis="wall", box_width_mm=L)
        self.assertAlmostEqual(r.k_c_per_mm, 6 / (2 * L), places=12)
        # The constructed rate within three of its standard errors, and the error is sane.
        self.assertLess(abs(r.growth_rate_per_s - 1.5), 3 * r.growth_rate_stderr_per_s)
        self.assertLess(r.growth_rate_stderr_per_s, 0.2)
        # Onset: ln(plateau / A0) / n, so after t = 0 and before the end.
        self.assertGreater(r.onset_s, 0)
        self.assertLess(r.onset_s, t[-1])
        s = r.summary()
        self.assertEqual(s["k_c_per_mm"], r.k_c_per_mm)
        self.assertEqual(s["growth_rate_per_s"], r.growth_rate_per_s)
        self.assertEqual(s["frames"], len(t))
        self.assertEqual(s["spectrum_basis_name"], "wall")
        # The modes as arrays: k_c's row is the one with the summary's rate.
        modes = r.modes
        i = int(np.argmin(abs(modes["k_per_mm"] - r.k_c_per_mm)))
        self.assertEqual(modes["status"][i], "grew")
        self.assertEqual(modes["growth_rate_per_s"][i], r.growth_rate_per_s)
        self.assertEqual(r.spectra["amplitude_mm"].shape,
                         (len(r.spectra["k_per_mm"]), len(t)))

    def test_default_box_width_is_the_cell_centred_extent(self):
        z, x, t, L = growing_interface()
        a = fingering.analyse_interface(z, x, t, basis="wall").summary()
        b = fingering.analyse_interface(z, x, t, basis="wall", box_width_mm=L).summary()
        self.assertAlmostEqual(a["k_c_per_mm"], b["k_c_per_mm"], places=12)

    def test_missing_columns_are_interpolated(self):
        z, x, t, L = growing_interface()
        # Columns missing in every frame (a column missing later would end the linear regime:
        # the interface leaving the region, docs/theory.md).
        z[:, 10] = np.nan
        z[:, 120:123] = np.nan
        r = fingering.analyse_interface(z, x, t, basis="wall", box_width_mm=L)
        self.assertAlmostEqual(r.k_c_per_mm, 0.015, places=12)
        self.assertLess(abs(r.growth_rate_per_s - 1.5), 3 * r.growth_rate_stderr_per_s)

    def test_flat_interface_grows_nothing(self):
        z, x, t, L = growing_interface(n_per_s=0.0)
        r = fingering.analyse_interface(z, x, t, basis="wall")
        self.assertIsNone(r.k_c_per_mm)
        self.assertIsNone(r.summary()["growth_rate_per_s"])


class SameAsTheCli(unittest.TestCase):
    """The interface of `fingering images` on the committed frames (as scripts/run-samples.sh
    runs it), analysed again from Python, gives the summary the CLI wrote."""

    def test_images_sample(self):
        with tempfile.TemporaryDirectory() as tmp:
            out, summary = os.path.join(tmp, "r.h5"), os.path.join(tmp, "s.json")
            subprocess.run([BIN, "images", os.path.join(SRC, "data_samples/frames"),
                            "--px-per-mm", "2", "--fps", "10", "--roi", "4,0,400,240",
                            "--max-k-per-mm", "0.05", "--basis", "box", "--out", out,
                            "--summary", summary, "--quiet"], check=True)
            cli = json.load(open(summary))
            res = fingering.read_results(out)
            z, x, t, L = res.interface_arrays()
        r = fingering.analyse_interface(z, x, t, basis="box", box_width_mm=L, max_k_per_mm=0.05)
        s = r.summary()
        # Every analysis key the library writes, with the CLI's value. z is stored in mm (the
        # run's z_m * 1e3) and a double does not always survive * 1e3 / 1e3, so numbers agree to
        # round-off (1e-6 relative: the eta fit's optimiser stops on a tolerance, the rest agrees to
        # ~1e-15); texts, counts and flags exactly.
        def same(a, b, key):
            if isinstance(a, float) and isinstance(b, float):
                self.assertLessEqual(abs(a - b), 1e-6 * max(abs(a), abs(b)), key)
            elif isinstance(a, list) and isinstance(b, list):
                self.assertEqual(len(a), len(b), key)
                for x, y in zip(a, b):
                    same(x, y, key)
            elif isinstance(a, dict) and isinstance(b, dict):
                self.assertEqual(sorted(a), sorted(b), key)
                for k in a:
                    same(a[k], b[k], key + "." + k)
            else:
                self.assertEqual(a, b, key)
        for key, value in s.items():
            self.assertIn(key, cli)
            same(value, cli[key], key)
        self.assertEqual(r.k_c_per_mm, cli["k_c_per_mm"])  # a mode's k: exact


class Errors(unittest.TestCase):
    def test_shapes(self):
        z, x, t, L = growing_interface()
        with self.assertRaises(fingering.InputError) as e:
            fingering.analyse_interface(z, x, t[:-1])
        self.assertEqual(str(e.exception), "t_s: 79 times for 80 frames (rows of z_mm)")
        with self.assertRaisesRegex(fingering.InputError, "^x_mm: 199 positions for 200 columns"):
            fingering.analyse_interface(z, x[1:], t, box_width_mm=L)
        with self.assertRaisesRegex(fingering.InputError, "^z_mm: expected a 2-D array"):
            fingering.analyse_interface(z[0], x, t)

    def test_order_and_options(self):
        z, x, t, L = growing_interface()
        with self.assertRaisesRegex(fingering.InputError, "^t_s: expected increasing times"):
            fingering.analyse_interface(z, x, t[::-1])
        with self.assertRaisesRegex(fingering.InputError, "^basis: expected one of auto"):
            fingering.analyse_interface(z, x, t, basis="sine")
        with self.assertRaisesRegex(fingering.InputError, "^window 'hann': only with basis"):
            fingering.analyse_interface(z, x, t, window="hann")
        with self.assertRaisesRegex(fingering.InputError, "^fit_window: expected"):
            fingering.analyse_interface(z, x, t, fit_window=(2, 1))
        with self.assertRaisesRegex(fingering.InputError, "^rho_heavy/rho_light/phi/g: "):
            fingering.analyse_interface(z, x, t, rho_heavy=1000)

    def test_a_frame_without_interface_is_the_librarys_error(self):
        z, x, t, L = growing_interface()
        z[3, :] = np.nan
        with self.assertRaises(fingering.InputError) as e:
            fingering.analyse_interface(z, x, t)
        self.assertNotIn("\n", str(e.exception))


if __name__ == "__main__":
    unittest.main()
