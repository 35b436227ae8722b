"""fingering.simulate: the configuration read from the executable, changed, written and read
back by the executable; bad keys, types and values refused; a run through Python is the CLI's
run, bit for bit (run by ctest: python.test_simulate)."""
import os
import subprocess
import tempfile
import tomllib
import unittest

import h5py
import numpy as np

import fingering
from fingering import simulate

BIN = os.environ["FINGERING_BIN"]

# A tiny bed (the tall tiny bed of tests/cli/test_render.py): 3 snapshots, seconds of CPU.
TINY = {"duration_s": 0.004, "dt_s": 1e-5, "snapshot_interval_s": 0.002,
        "checkpoint_interval_s": 0.002, "seed": 4, "threads": 1, "container.width_m": 0.012,
        "container.depth_m": 0.005, "container.height_m": 0.06, "light.layer_height_m": 0.012,
        "heavy.layer_height_m": 0.012, "insertion.settle_time_s": 0.02, "gas.enabled": False}


def print_config(*args):
    p = subprocess.run([BIN, "simulate", "--print-config", *args], capture_output=True,
                       text=True, check=True)
    return p.stdout


def flat(text):
    out = {}

    def walk(t, prefix):
        for k, v in t.items():
            if isinstance(v, dict):
                walk(v, prefix + k + ".")
            else:
                out[prefix + k] = v
    walk(tomllib.loads(text), "")
    return out


class ConfigReadWrite(unittest.TestCase):
    def test_preset_is_the_executables(self):
        for preset in ("small", "paper"):
            c = simulate.config(preset)
            self.assertEqual(c.to_dict(), flat(print_config("--preset", preset)), preset)
        c = simulate.config("small")
        self.assertEqual(c["preset"], "small")
        self.assertIn("contact.friction", c)
        self.assertEqual(c.units["duration_s"], "s")
        self.assertTrue(c.meanings["contact.friction"])

    def test_changed_config_reads_back_through_the_executable(self):
        c = simulate.config("small")
        c["contact.friction"] = 0.1
        c["duration_s"] = 1  # an int for a float key: stored as 1.0
        c["seed"] = 7.0  # a whole float for an int key
        c["vibration.frequency_hz"] = 0.1 + 0.2  # 0.30000000000000004 must survive, bit for bit
        with tempfile.TemporaryDirectory() as tmp:
            path = c.write(os.path.join(tmp, "run.toml"))
            back = flat(print_config("--config", path))
            self.assertEqual(back, c.to_dict())
            self.assertEqual(back["vibration.frequency_hz"], 0.1 + 0.2)
            self.assertIsInstance(back["duration_s"], float)
            self.assertEqual(back["seed"], 7)
            self.assertEqual(simulate.load(path), c)
        self.assertEqual(c.check(), c)

    def test_bad_key_type_and_value(self):
        c = simulate.config("small")
        with self.assertRaises(KeyError) as e:
            c["contact.frictoin"] = 0.1
        self.assertIn("contact.friction", str(e.exception))  # the nearest name
        with self.assertRaises(TypeError):
            c["contact.friction"] = "0.1"
        with self.assertRaises(TypeError):
            c["seed"] = 1.5
        with self.assertRaises(TypeError):
            c["gas.enabled"] = 1
        c["container.width_m"] = 1e-4  # narrower than the particles: the toolkit refuses it
        with self.assertRaises(fingering.InputError) as e:
            c.check()
        self.assertIn("container.width_m", str(e.exception))
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(fingering.InputError):
                simulate.run(c, os.path.join(tmp, "run"))
            self.assertFalse(os.path.exists(os.path.join(tmp, "run")))


class RunThroughPython(unittest.TestCase):
    def test_same_run_as_the_cli(self):
        c = simulate.config("small", sets=TINY)
        with tempfile.TemporaryDirectory() as tmp:
            py = simulate.run(c, os.path.join(tmp, "py"))
            cfg = c.write(os.path.join(tmp, "cli.toml"))
            subprocess.run([BIN, "simulate", "--config", cfg, "--out", os.path.join(tmp, "cli"),
                            "--quiet"], check=True)
            self.assertEqual(py.config, c)
            with h5py.File(py.particles, "r") as a, \
                    h5py.File(os.path.join(tmp, "cli", "particles.h5"), "r") as b:
                names = []
                a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
                self.assertTrue(names)
                for n in names:
                    x, y = a[n][()], b[n][()]
                    if isinstance(x, np.ndarray) and x.dtype.kind == "f":
                        self.assertEqual(x.tobytes(), y.tobytes(), n)
                    else:
                        np.testing.assert_array_equal(x, y, n)
            self.assertTrue(os.path.exists(py.log))


if __name__ == "__main__":
    unittest.main()
