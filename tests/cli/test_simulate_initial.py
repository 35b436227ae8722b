"""`fingering simulate --initial FILE --initial-snapshot K`: the run starts from snapshot K of
the file (0 the first, -1 the last), from the toolkit's HDF5 and from a LIGGGHTS dump custom;
an index out of range, or the flag without --initial, is refused with one line and exit 2."""
import os
import shutil
import subprocess
import tempfile
import unittest

import h5py
import numpy as np

BIN = os.environ["FINGERING_BIN"]

# A bed of about a hundred particles, three snapshots: seconds.
SMALL = """
duration_s = 0.004
dt_s = 1e-5
snapshot_interval_s = 0.002
checkpoint_interval_s = 1.0
log_interval_s = 0.002
seed = 3
threads = 1
[container]
width_m = 0.01
depth_m = 0.004
height_m = 0.04
[vibration]
amplitude_m = 0.0005
frequency_hz = 25.0
[light]
layer_height_m = 0.002
[heavy]
layer_height_m = 0.002
[insertion]
settle_time_s = 0.02
[gas]
enabled = false
"""


def run(*args, check=True):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def by_id(group):
    order = np.argsort(group["id"][()])
    return group["id"][()][order], group["position"][()][order], group["velocity"][()][order]


class InitialSnapshot(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_initial_")
        cls.cfg = os.path.join(cls.tmp, "small.toml")
        with open(cls.cfg, "w") as f:
            f.write(SMALL)
        cls.src = os.path.join(cls.tmp, "src")
        run("simulate", "--config", cls.cfg, "--out", cls.src, "--quiet")
        cls.h5 = os.path.join(cls.src, "particles.h5")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def start_of(self, out):
        with h5py.File(os.path.join(out, "particles.h5"), "r") as f:
            return by_id(f["snapshots/000000"])

    def test_last_and_chosen_snapshot_of_hdf5(self):
        with h5py.File(self.h5, "r") as f:
            names = sorted(f["snapshots"])
            self.assertEqual(len(names), 3)
            want = {k: by_id(f["snapshots"][names[k]]) for k in (1, 2)}
        for flag, k in (("-1", 2), ("1", 1)):
            out = os.path.join(self.tmp, f"from_{k}")
            run("simulate", "--initial", self.h5, "--initial-snapshot", flag, "--set", "duration_s=0.001",
                "--set", "snapshot_interval_s=0.001", "--set", "gas.enabled=false", "--out", out,
                "--quiet")
            ids, pos, vel = self.start_of(out)
            np.testing.assert_array_equal(ids, want[k][0])
            np.testing.assert_array_equal(pos, want[k][1])
            np.testing.assert_array_equal(vel, want[k][2])
        # The snapshots differ (the bed moves), so the test tells them apart.
        self.assertGreater(np.abs(want[1][1] - want[2][1]).max(), 0.0)

    def test_chosen_frame_of_a_dump_custom(self):
        # Two frames written by hand: the second one must be the start.
        dump = os.path.join(self.tmp, "two.txt")
        with h5py.File(self.h5, "r") as f:
            ids, pos, _ = by_id(f["snapshots/000000"])
            types = f["snapshots/000000/type"][()][np.argsort(f["snapshots/000000/id"][()])]
            radius = f["snapshots/000000/radius"][()][np.argsort(f["snapshots/000000/id"][()])]
        with open(dump, "w") as out:
            for step, lift in ((0, 0.0), (100, 0.001)):
                out.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(ids)}\n"
                          "ITEM: BOX BOUNDS ff ff ff\n0 0.01\n0 0.004\n0 0.04\n"
                          "ITEM: ATOMS id type x y z radius density\n")
                for i, t, p, r in zip(ids, types, pos, radius):
                    out.write(f"{i} {t} {p[0]:.9g} {p[1]:.9g} {p[2] + lift:.9g} {r:.9g} 2500\n")
        out = os.path.join(self.tmp, "from_dump")
        run("simulate", "--initial", dump, "--initial-snapshot", "-1", "--set", "duration_s=0.001",
            "--set", "snapshot_interval_s=0.001", "--set", "gas.enabled=false", "--set", "dt_s=1e-5",
            "--out", out, "--quiet")
        got_ids, got_pos, _ = self.start_of(out)
        np.testing.assert_array_equal(got_ids, ids)
        np.testing.assert_allclose(got_pos[:, 2], pos[:, 2] + 0.001, atol=1e-8)

    def test_bad_index(self):
        for args in (("--initial", self.h5, "--initial-snapshot", "3"),
                     ("--initial", self.h5, "--initial-snapshot", "-4"),
                     ("--initial-snapshot", "1")):
            out = os.path.join(self.tmp, "bad")
            p = run("simulate", *args, "--out", out, "--quiet", check=False)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertIn("snapshot", p.stderr)
            self.assertFalse(os.path.exists(out))

    def test_empty_snapshot(self):
        # A dump with no atoms is named as such (issue 23 #13: it said "no type column").
        empty = os.path.join(self.tmp, "empty.dump")
        with open(empty, "w") as f:
            f.write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS ff ff ff\n"
                    "0 0.01\n0 0.004\n0 0.04\nITEM: ATOMS id type x y z radius mass\n")
        out = os.path.join(self.tmp, "empty_run")
        p = run("simulate", "--config", self.cfg, "--initial", empty, "--out", out, "--quiet",
                check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        self.assertIn("no particles", p.stderr)
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
