"""`fingering dumps` on a coupled `fingering simulate` run: the gas void fraction of every
snapshot (particles.h5 `gas/`) reaches results.h5 as /fields/gas, averaged over y on the gas
grid, and the report's void-fraction figure draws it instead of the particles' coarse-grained
map. A DEM-only run has no /fields/gas."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

BIN = os.environ["FINGERING_BIN"]
SRC = os.environ.get("FINGERING_SOURCE_DIR",
                     os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))

# A bed of a few hundred particles in a 20 x 10 mm column of 5 mm cells (4 x 2 x 8): ny = 2,
# so the y average is not trivial. Seconds per run.
GAS = """
duration_s = 0.02
dt_s = 2e-5
snapshot_interval_s = 0.01
checkpoint_interval_s = 1.0
log_interval_s = 0.005
seed = 3
threads = 1
[container]
width_m = 0.02
depth_m = 0.01
height_m = 0.04
[vibration]
amplitude_m = 0.0005
frequency_hz = 25.0
[light]
layer_height_m = 0.01
[heavy]
layer_height_m = 0.01
[insertion]
settle_time_s = 0.1
[gas]
enabled = true
inlet_velocity_m_per_s = 0.6
"""


def run(*args, check=True):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def dumps(run_dir, out):
    run("dumps", os.path.join(run_dir, "particles.h5"), "--heavy-type", 2, "--light-type", 1,
        "--render-px-per-mm", 4, "--out", out, "--quiet")


class DumpsOnACoupledRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_dumps_gas_")
        cfg = os.path.join(cls.tmp, "gas.toml")
        with open(cfg, "w") as f:
            f.write(GAS)
        cls.run_dir = os.path.join(cls.tmp, "run")
        run("simulate", "--config", cfg, "--out", cls.run_dir, "--quiet")
        cls.out = os.path.join(cls.tmp, "r.h5")
        dumps(cls.run_dir, cls.out)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_gas_void_fraction_is_the_y_mean_of_the_runs_gas(self):
        with h5py.File(os.path.join(self.run_dir, "particles.h5"), "r") as p, \
                h5py.File(self.out, "r") as r:
            names = sorted(p["snapshots"])
            self.assertEqual(len(names), 3)
            g = r["fields/gas"]
            eps = g["void_fraction"][()]
            self.assertEqual(eps.shape, (3, 8, 4))
            np.testing.assert_allclose(r["fields/time_s"][()],
                                       [p["snapshots"][n].attrs["time_s"] for n in names])
            for s, n in enumerate(names):
                src = p["snapshots"][n]["gas"]
                self.assertEqual(list(src.attrs["cells"]), [4, 2, 8])
                # Written independently: the plain mean over the ny = 2 cells of each column.
                np.testing.assert_allclose(eps[s], src["void_fraction"][()].mean(axis=1),
                                           rtol=0, atol=1e-15)
                self.assertAlmostEqual(g["grid_bottom_z_mm"][s],
                                       1e3 * src.attrs["origin_m"][2], places=9)
            np.testing.assert_allclose(g["x_mm"][()], [2.5, 7.5, 12.5, 17.5])
            np.testing.assert_allclose(g["z_mm"][()], 2.5 + 5.0 * np.arange(8))
            self.assertEqual(g["void_fraction"].attrs["units"], "1")
            # The bed at the bottom, empty gas above it.
            self.assertLess(eps[:, 0].mean(), 0.7)
            self.assertTrue((eps[:, -1] > 0.99).all())

    def test_report_figure_draws_the_gas(self):
        sys.path.insert(0, os.path.join(SRC, "scripts", "report"))
        try:
            from fingering_report import figures, results
        except ImportError as e:  # the report's own dependencies (matplotlib) are missing
            self.skipTest(f"report modules not importable: {e}")
        r = results.open_results(self.out)
        try:
            fig, caption = figures.fig_void_fraction(r)
        finally:
            r.close()
        self.assertIn("gas", caption)
        self.assertIn("5 × 5 mm cells", caption)
        self.assertIn("gas void fraction", fig.axes[-1].get_ylabel())

    def test_dem_only_run_has_no_gas_group(self):
        cfg = os.path.join(self.tmp, "dem.toml")
        with open(cfg, "w") as f:
            f.write(GAS.replace("enabled = true", "enabled = false"))
        dem = os.path.join(self.tmp, "dem")
        run("simulate", "--config", cfg, "--out", dem, "--quiet")
        out = os.path.join(self.tmp, "dem.h5")
        dumps(dem, out)
        with h5py.File(out, "r") as r:
            self.assertNotIn("gas", r["fields"])
            self.assertIn("map", r["fields"])


if __name__ == "__main__":
    unittest.main()
