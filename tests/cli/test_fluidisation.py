"""End-to-end test of `fingering simulate fluidisation` (docs/gas.md, "Minimum fluidisation"):
the coupled generator's fluidisation curve of the paper's light particles in the test column,
written as a results file (kind "fluidisation") and a summary, checked against the bed's own
weight (computed here from the summary's particle count, size and density, independently of
the program's sum) and drawn by `fingering report`; and its bad input."""
import json
import math
import os
import re
import shutil
import subprocess
import tempfile
import tomllib
import unittest

import h5py
import numpy as np

BIN = os.environ["FINGERING_BIN"]


def run(*args, check=True, timeout=600):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=timeout)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


class Fluidisation(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_fluid_")
        cls.h5 = os.path.join(cls.tmp, "fl.h5")
        cls.json = os.path.join(cls.tmp, "fl.json")
        # Two fixed-bed points and one just above U_mf (the column's defaults otherwise).
        cls.p = run("simulate", "fluidisation", "--velocities", "0.3,0.6,1.3", "--out", cls.h5,
                    "--summary", cls.json)
        with open(cls.json) as f:
            cls.s = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_the_bed_floats_at_its_weight_above_u_mf(self):
        s = self.s
        pts = s["points"]
        self.assertEqual([p["u_m_per_s"] for p in pts], [0.3, 0.6, 1.3])
        self.assertEqual([p["fixed_bed"] for p in pts], [True, True, False])
        # The weight per area from first principles: N grains of mean volume (radii uniform in
        # d/2 (1 +- 0.1): E r^3 = r0^3 (1 + 0.01)), buoyant in the gas, over 15 x 10 mm.
        r0 = s["diameter_mm"] / 2e3
        v_mean = 4 / 3 * math.pi * r0 ** 3 * (1 + 0.1 ** 2)
        w = s["particles"] * v_mean * (s["density_kg_m3"] - 1.2) * 9.81 / (0.015 * 0.010)
        self.assertAlmostEqual(s["weight_per_area_pa"] / w, 1.0, delta=0.03)
        W = s["weight_per_area_pa"]
        self.assertLess(pts[0]["pressure_drop_pa"], 0.6 * W)
        self.assertGreater(pts[1]["pressure_drop_pa"], 1.5 * pts[0]["pressure_drop_pa"])
        self.assertAlmostEqual(pts[2]["pressure_drop_pa"] / W, 1.0, delta=0.05)
        # U_mf of the sweep between the fixed points' top and the fluidised point, and near
        # the drag law's; Wen-Yu for these grains is 0.93 m/s (paper's premise, docs/gas.md).
        self.assertGreater(s["u_mf_sweep_m_per_s"], 0.6)
        self.assertLess(s["u_mf_sweep_m_per_s"], 1.5)
        self.assertAlmostEqual(s["u_mf_sweep_m_per_s"] / s["u_mf_koch_hill_m_per_s"], 1, delta=0.25)
        self.assertAlmostEqual(s["u_mf_wen_yu_m_per_s"], 0.93, delta=0.01)

    def test_results_file_holds_the_curve(self):
        with h5py.File(self.h5, "r") as f:
            self.assertEqual(f.attrs["kind"], "fluidisation")
            # summary.json's provenance is results.h5's (docs/formats.md).
            for key in ("toolkit_version", "command_line", "created_utc", "source_commit"):
                v = f.attrs[key]
                self.assertEqual(self.s["provenance"][key],
                                 v.decode() if isinstance(v, bytes) else v, key)
            g = f["fluidisation"]
            np.testing.assert_allclose(g["u_m_per_s"][()], [0.3, 0.6, 1.3])
            self.assertEqual(g["pressure_drop_pa"].attrs["units"], "Pa")
            dp = [p["pressure_drop_pa"] for p in self.s["points"]]
            np.testing.assert_allclose(g["pressure_drop_pa"][()], dp, rtol=1e-12)
            self.assertAlmostEqual(g.attrs["u_mf_sweep_m_per_s"], self.s["u_mf_sweep_m_per_s"])
            toml = json.loads(f.attrs["parameters_json"])["config_toml"]
            self.assertIn("[light]\ntype = 1", toml)
            self.assertIn("diameter_m = 0.0017", toml)
            self.assertIn("[gas]\nenabled = true", toml)
        self.assertIn("U_mf", self.p.stdout)

    def test_report_draws_the_curve(self):
        out = os.path.join(self.tmp, "report")
        run("report", self.h5, "--out", out, "--quiet", timeout=300)
        figs = os.listdir(os.path.join(out, "figures"))
        self.assertTrue(any("fluidisation" in n and n.endswith(".png") for n in figs), figs)
        with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
            html = f.read()
        self.assertIn("U_mf Wen–Yu", html)
        self.assertNotIn("could not be drawn", html)
        # U_mf from a fit with a degree of freedom left (two fixed-bed points: one parameter,
        # Ergun's shape from the gas), so it has an error; it lies between the last fixed-bed
        # velocity and the fluidised one.
        m = re.search(r"U_mf = ([0-9.]+) ± ([0-9.]+) m/s \(fixed-bed fit, c \(U \+ r U²\)", html)
        self.assertIsNotNone(m, "no fitted U_mf with its error in the report")
        u_mf, err = float(m.group(1)), float(m.group(2))
        self.assertGreater(err, 0)
        self.assertTrue(0.6 < u_mf < 1.3, u_mf)

    def test_bad_input_is_one_line_and_writes_nothing(self):
        out = os.path.join(self.tmp, "bad.h5")
        cases = [
            (["--velocities", "0.6,0.3"], "--velocities: velocities must increase"),
            (["--velocities", "0.3,x"], "--velocities"),
            (["--species", "medium"], "--species"),
            (["--set", "gas.enabled=false"], "gas.enabled: a fluidisation curve needs the gas on"),
            (["--set", "light.diameter_m=-1"], "light.diameter_m"),
        ]
        for args, text in cases:
            p = run("simulate", "fluidisation", *args, "--out", out, check=False)
            self.assertEqual(p.returncode, 2, (args, p.stderr))
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertIn(text, p.stderr)
            self.assertFalse(os.path.exists(out))
        # An existing output without --force.
        p = run("simulate", "fluidisation", "--out", self.h5, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--force", p.stderr)


class FluidisationPrintConfig(unittest.TestCase):
    """--print-config prints the column's config (after --species) as TOML that --config loads
    back unchanged; it runs nothing and needs no --out."""

    def test_round_trip_for_each_species(self):
        tmp = tempfile.mkdtemp(prefix="fingering_fluidcfg_")
        try:
            for species in ("light", "heavy"):
                with self.subTest(species=species):
                    args = ["simulate", "fluidisation", "--species", species]
                    # 3 mm cells do not divide the 10 mm column: --print-config runs the curve's
                    # checks (issue 23 #12) and refuses them, one line.
                    bad = run(*args, "--set", "gas.cell_size_m=0.003", "--print-config",
                              check=False)
                    self.assertEqual(bad.returncode, 2, bad.stderr)
                    self.assertIn("does not divide container.depth_m", bad.stderr)
                    self.assertEqual(bad.stdout, "")
                    first = run(*args, "--set", "gas.cell_size_m=0.005", "--print-config").stdout
                    table = tomllib.loads(first)
                    self.assertEqual(table["heavy"]["layer_height_m"], 0.0)
                    self.assertEqual(table["gas"]["cell_size_m"], 0.005)
                    self.assertTrue(table["container"]["periodic_x"])
                    # The heavy column's bed is the heavy grains, in the light slot.
                    self.assertEqual(table["light"]["diameter_m"],
                                     0.00116 if species == "heavy" else 0.0017)
                    path = os.path.join(tmp, f"{species}.toml")
                    with open(path, "w") as f:
                        f.write(first)
                    again = run(*args, "--config", path, "--print-config").stdout
                    self.assertEqual(first, again)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_without_print_config_out_is_required(self):
        p = run("simulate", "fluidisation", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--out", p.stderr)


if __name__ == "__main__":
    unittest.main()
