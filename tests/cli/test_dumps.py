"""End-to-end tests of `fingering dumps`: the real LIGGGHTS sample, a constructed run with a known
growing interface written as LIGGGHTS `dump custom` text, and the bad-input paths."""
import json
import math
import os
import shutil
import subprocess
import tempfile
import unittest

BIN = os.environ["FINGERING_BIN"]
SAMPLES = os.path.join(os.environ["FINGERING_SOURCE_DIR"], "data_samples", "liggghts")


def run(*args, check=True):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def write_dump(path, snapshots, box, columns="id type x y z vx vy vz radius mass"):
    """snapshots: list of (step, [(id, type, x, y, z, r, m), ...]) in SI units."""
    with open(path, "w") as f:
        for step, atoms in snapshots:
            f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(atoms)}\n")
            f.write("ITEM: BOX BOUNDS ff pp ff\n")
            for lo, hi in box:
                f.write(f"{lo:g} {hi:g}\n")
            f.write(f"ITEM: ATOMS {columns}\n")
            for (i, t, x, y, z, r, m) in atoms:
                f.write(f"{i} {t} {x:.6g} {y:.6g} {z:.6g} 0 0 0 {r:g} {m:.6g}\n")


class DumpsOnTheLiggghtsSample(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_dumps_")
        cls.out = os.path.join(cls.tmp, "d.h5")
        cls.summary = os.path.join(cls.tmp, "d.json")
        run("dumps", os.path.join(SAMPLES, "dump.vibrated.txt"), "--dt", "1e-5",
            "--contacts", os.path.join(SAMPLES, "pair.vibrated.local"), "--contact-layout", "pos id force",
            "--wall-contacts", os.path.join(SAMPLES, "wall.vibrated.local"),
            "--heavy-type", 2, "--light-type", 1, "--lambda-c-mm", 20, "--cg-average",
            "--out", cls.out, "--summary", cls.summary, "--quiet")
        with open(cls.summary) as f:
            cls.s = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_summary_keys(self):
        for key in ["frames", "k_c_per_mm", "lambda_c_mm", "growth_rate_per_s",
                    "growth_rate_stderr_per_s", "fit_window_s", "onset_s", "modes",
                    "eta_from_lambda_pa_s", "eta_from_dispersion_fit_pa_s", "snapshots",
                    "solid_fraction_bulk", "pressure_interface_pa", "yield_parameter",
                    "yield_at_onset"]:
            self.assertIn(key, self.s)
        self.assertEqual(self.s["snapshots"], 5)
        # Gentle shaking for 0.2 s grows no fingers: that is the truth of this run.
        self.assertIsNone(self.s["k_c_per_mm"])
        self.assertIsNone(self.s["yield_at_onset"])

    def test_bulk_solid_fraction_of_a_random_packing(self):
        self.assertGreater(self.s["solid_fraction_bulk"], 0.55)
        self.assertLess(self.s["solid_fraction_bulk"], 0.66)

    def test_pressure_and_yield_where_contacts_exist(self):
        P = self.s["pressure_interface_pa"]
        Y = self.s["yield_parameter"]
        self.assertEqual(len(P), 5)
        # Contacts were dumped at steps 88000 and 96000 only (snapshots 2 and 4).
        self.assertEqual([p is not None for p in P], [False, True, False, True, False])
        # About 13 mm of heavy bed (rho 6000, phi 0.6) above the interface: P of order
        # phi rho g h = 460 Pa, reduced by the side walls and tr/3, raised by shaking.
        for p in P[1::2]:
            self.assertGreater(p, 50)
            self.assertLess(p, 3000)
        for p, y in zip(P, Y):
            if p is None:
                self.assertIsNone(y)
            else:
                expect = 3500 * 0.6 * 9.81 * 0.020 / (0.38 * p)
                self.assertAlmostEqual(y, expect, delta=1e-9 * expect)


    def test_fields_in_results_file(self):
        code = f"""
import h5py, json, numpy as np
f = h5py.File({self.out!r}, 'r')
phi = f['fields/profile/solid_fraction'][:]
avg = f['fields/average/profile_solid_fraction'][:]
m = f['fields/map/solid_fraction']
print(json.dumps(dict(shape=list(phi.shape), avg_err=float(np.max(np.abs(avg - phi.mean(axis=0)))),
                      map=list(m.shape), units=f['fields/profile/pressure_pa'].attrs['units'],
                      render=list(f['render/grey'].shape), kind=f.attrs['kind'])))
"""
        p = subprocess.run([os.environ.get("FINGERING_PYTHON", "/usr/bin/python3"), "-c", code],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        info = json.loads(p.stdout)
        self.assertEqual(info["kind"], "dumps")
        self.assertEqual(info["shape"][0], 5)
        self.assertLess(info["avg_err"], 1e-12)  # the time average of phi is the mean
        self.assertEqual(info["map"][0], 5)
        self.assertEqual(info["units"], "Pa")
        self.assertEqual(info["render"][0], 3)


    def parameters(self, path):
        code = f"import h5py; print(h5py.File({path!r}, 'r').attrs['parameters_json'])"
        p = subprocess.run([os.environ.get("FINGERING_PYTHON", "/usr/bin/python3"), "-c", code],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        return json.loads(p.stdout)

    def test_the_image_rule_is_the_images_flag(self):
        # The rendered slab takes the interface rule of `fingering images`, default and words.
        self.assertEqual(self.parameters(self.out)["rule"], "attached")
        out = os.path.join(self.tmp, "column.h5")
        run("dumps", os.path.join(SAMPLES, "dump.vibrated.txt"), "--dt", "1e-5",
            "--heavy-type", 2, "--light-type", 1, "--lambda-c-mm", 20, "--rule", "COLUMN",
            "--out", out, "--quiet")
        self.assertEqual(self.parameters(out)["rule"], "column")
        p = run("dumps", os.path.join(SAMPLES, "dump.vibrated.txt"), "--dt", "1e-5",
                "--heavy-type", 2, "--light-type", 1, "--rule", "speckless", "--out", out,
                "--force", check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--rule", p.stderr)


class DumpsOnAConstructedGrowingInterface(unittest.TestCase):
    def test_kc_and_rate(self):
        tmp = tempfile.mkdtemp(prefix="fingering_dumps_growth_")
        try:
            L, H, d = 0.2, 0.08, 0.002
            n, p, ton = 1.7, 0.0015, 1.0
            a0 = p * math.exp(-n * ton)
            snaps = []
            for s in range(40):
                t = 0.1 * s
                amp = math.sqrt(p * p + (a0 * math.exp(n * t)) ** 2)
                atoms = []
                idx = 1
                for i in range(int(L / d)):
                    x = (i + 0.5) * d
                    zi = 0.04 + amp * math.cos(2 * math.pi * 3 * x / L)
                    for j in range(int(H / d)):
                        z = (j + 0.5) * d
                        heavy = z > zi
                        r = 0.9 * d / 2
                        m = (6000 if heavy else 2500) * 4 / 3 * math.pi * r ** 3
                        atoms.append((idx, 2 if heavy else 1, x, d / 2, z, r, m))
                        idx += 1
                snaps.append((s * 10000, atoms))
            dump = os.path.join(tmp, "dump.growth.txt")
            write_dump(dump, snaps, [(0, L), (0, d), (0, H)])
            out = os.path.join(tmp, "g.h5")
            summary = os.path.join(tmp, "g.json")
            run("dumps", dump, "--dt", "1e-5", "--heavy-type", 2, "--light-type", 1,
                "--render-px-per-mm", 2, "--max-k-per-mm", 0.05, "--out", out,
                "--summary", summary, "--quiet")
            with open(summary) as f:
                s = json.load(f)
            self.assertAlmostEqual(s["k_c_per_mm"], 0.015, places=12)
            self.assertAlmostEqual(s["growth_rate_per_s"], n, delta=0.05 * n)
            self.assertIsNone(s["yield_at_onset"])  # no contacts given
            self.assertEqual(s["snapshots"], 40)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class DumpsBadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="fingering_dumps_bad_")
        self.out = os.path.join(self.tmp, "d.h5")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assert_fails(self, args, *needles):
        p = run(*args, check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        for n in needles:
            self.assertIn(n, lines[0])
        self.assertFalse(os.path.exists(self.out))

    def small(self, name, columns="id type x y z vx vy vz radius mass", types=(1, 2)):
        atoms = [(1, types[0], 0.005, 0.001, 0.01, 0.001, 1e-5), (2, types[1], 0.035, 0.001, 0.03, 0.001, 2e-5)]
        path = os.path.join(self.tmp, name)
        write_dump(path, [(0, atoms), (100, atoms)], [(0, 0.04), (0, 0.002), (0, 0.04)], columns)
        return path

    def test_truncated_snapshot_names_file_and_line(self):
        path = self.small("trunc.txt")
        with open(path) as f:
            text = f.read()
        with open(path, "w") as f:
            f.write(text[: text.rfind("\n", 0, len(text) - 2)])
        self.assert_fails(["dumps", path, "--heavy-type", 2, "--light-type", 1, "--out", self.out],
                          "trunc.txt:")

    def test_unknown_type(self):
        path = self.small("types.txt", types=(1, 3))
        self.assert_fails(["dumps", path, "--heavy-type", 2, "--light-type", 1, "--out", self.out],
                          "type 3")

    def test_missing_phase_rule(self):
        path = self.small("ok.txt")
        self.assert_fails(["dumps", path, "--out", self.out], "--heavy-type")

    def test_contacts_naming_unknown_ids(self):
        path = self.small("ok.txt")
        local = os.path.join(self.tmp, "pair.local")
        with open(local, "w") as f:
            f.write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS ff pp ff\n"
                    "0 0.04\n0 0.002\n0 0.04\nITEM: ENTRIES c_c[1] c_c[2] c_c[3] c_c[4] c_c[5] c_c[6]\n"
                    "1 77 0 0 0 -1\n")
        self.assert_fails(["dumps", path, "--heavy-type", 2, "--light-type", 1, "--contacts", local,
                           "--contact-layout", "id force", "--out", self.out], "77")

    def test_missing_column_names_it_and_the_analysis(self):
        path = self.small("noradius.txt", columns="id type x y z vx vy vz diamx mass")
        self.assert_fails(["dumps", path, "--heavy-type", 2, "--light-type", 1, "--out", self.out],
                          "radius")

    def test_rule_only_with_the_rendered_interface(self):
        path = self.small("ok.txt")
        self.assert_fails(["dumps", path, "--heavy-type", 2, "--light-type", 1, "--interface",
                           "particles", "--rule", "column", "--out", self.out],
                          "--rule: applies to --interface render")

    def test_nan_in_dump(self):
        path = self.small("nan.txt")
        with open(path) as f:
            text = f.read().replace("0.035 0.001 0.03", "0.035 0.001 nan", 1)
        with open(path, "w") as f:
            f.write(text)
        self.assert_fails(["dumps", path, "--heavy-type", 2, "--light-type", 1, "--out", self.out],
                          "nan.txt:")


if __name__ == "__main__":
    unittest.main(verbosity=2)
