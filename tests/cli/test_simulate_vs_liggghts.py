"""Against LIGGGHTS (issue 11): the same small binary bed, poured and settled by `fingering
simulate` and by Debian's liggghts on the deck `--export-liggghts` writes for the same config,
gives the same bed height and solid fraction of each layer within a few per cent.

The two codes pour differently (fingering: a jittered lattice at the configured packing
fraction; LIGGGHTS: insert/pack in a region three layers high), so the settled packings are
different random packings of the same particles under the same contact law; what must agree is
the packing they settle to. Skipped, like the export test in test_simulate.py, where liggghts is
not installed (scripts/setup.sh installs it)."""
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import h5py
import numpy as np

BIN = os.environ["FINGERING_BIN"]

W, D = 0.016, 0.006  # m; ~550 particles: seconds in each code
BED = f"""
duration_s = 1e-4
dt_s = 1e-5
snapshot_interval_s = 1e-4
checkpoint_interval_s = 1.0
log_interval_s = 1e-4
seed = 5
threads = 1
[container]
width_m = {W}
depth_m = {D}
height_m = 0.05
[vibration]
amplitude_m = 0.0
frequency_hz = 10.0
[light]
layer_height_m = 0.006
[heavy]
layer_height_m = 0.006
[insertion]
settle_time_s = 0.15
[gas]
enabled = false
"""


def sphere_volume_between(zc, r, a, b):
    """Volume of the spheres (centres zc, radii r) between the planes z = a and z = b."""
    lo = np.clip(a - zc, -r, r)
    hi = np.clip(b - zc, -r, r)
    return math.pi * (r * r * (hi - lo) - (hi ** 3 - lo ** 3) / 3.0)


def bed_metrics(pos, radius, types):
    """Bed height (mean of the column tops on a 2 mm grid) and the solid fraction in the middle
    half of each layer (light at the bottom, heavy on top, equal heights)."""
    z, x, y = pos[:, 2], pos[:, 0], pos[:, 1]
    cell = 0.002
    ix = np.clip((x / cell).astype(int), 0, int(W / cell) - 1)
    iy = np.clip((y / cell).astype(int), 0, int(D / cell) - 1)
    tops = {}
    for k, t in zip(ix * 1000 + iy, z + radius):
        tops[k] = max(tops.get(k, 0.0), t)
    h = float(np.mean(list(tops.values())))
    interface = float(np.median(np.concatenate([z[types == 1] + radius[types == 1],
                                                 z[types == 2] - radius[types == 2]])))
    out = {"height": h, "n": len(z)}
    for name, a, b in (("phi_light", 0.25 * interface, 0.75 * interface),
                       ("phi_heavy", interface + 0.25 * (h - interface), interface + 0.75 * (h - interface))):
        out[name] = float(sphere_volume_between(z, radius, a, b).sum() / (W * D * (b - a)))
    return out


def read_dump(path):
    with open(path) as f:
        lines = f.read().splitlines()
    n = int(lines[3])
    cols = lines[8].split()[2:]
    rows = np.array([list(map(float, line.split())) for line in lines[9:9 + n]])
    c = {name: rows[:, k] for k, name in enumerate(cols)}
    return np.stack([c["x"], c["y"], c["z"]], axis=1), c["radius"], c["type"].astype(int)


@unittest.skipIf(shutil.which("liggghts") is None, "liggghts is not installed")
class SettledBedAgainstLiggghts(unittest.TestCase):
    def test_same_height_and_solid_fraction(self):
        tmp = tempfile.mkdtemp(prefix="fingering_vs_liggghts_")
        try:
            cfg = os.path.join(tmp, "bed.toml")
            with open(cfg, "w") as f:
                f.write(BED)
            out = os.path.join(tmp, "ours")
            p = subprocess.run([BIN, "simulate", "--config", cfg, "--out", out, "--quiet"],
                               capture_output=True, text=True, timeout=600)
            self.assertEqual(p.returncode, 0, p.stderr)
            with h5py.File(os.path.join(out, "particles.h5"), "r") as f:
                s = f["snapshots/000000"]  # the settled bed, before the run proper
                ours = bed_metrics(s["position"][()], s["radius"][()], s["type"][()])
            deck = os.path.join(tmp, "deck")
            p = subprocess.run([BIN, "simulate", "--config", cfg, "--export-liggghts", deck, "--quiet"],
                               capture_output=True, text=True, timeout=600)
            self.assertEqual(p.returncode, 0, p.stderr)
            p = subprocess.run(["liggghts", "-in", "in.fingering", "-screen", "/dev/null", "-log", "log.liggghts"],
                               cwd=deck, capture_output=True, text=True, timeout=600)
            self.assertEqual(p.returncode, 0, p.stderr[-2000:])
            dumps = sorted((x for x in os.listdir(deck) if x.startswith("dump.") and x.endswith(".txt")),
                           key=lambda x: int(x.split(".")[1]))
            theirs = bed_metrics(*read_dump(os.path.join(deck, dumps[-1])))
            print(f"\nfingering: {ours}\nLIGGGHTS:  {theirs}")
            # The same particles (insert/pack may place a few fewer than asked in a crowded
            # region; the exported region is sized to keep that under 1 %).
            self.assertLessEqual(abs(ours["n"] - theirs["n"]), 0.01 * ours["n"])
            # Measured 2026-12-17: height 0.4 %, light layer 3.1 %, heavy layer 1.2 % apart
            # (random packings of ~130 and ~420 particles differ by a few per cent).
            for key in ("height", "phi_light", "phi_heavy"):
                self.assertLess(abs(ours[key] - theirs[key]) / theirs[key], 0.05, key)
            # The beds are settled packings, not poured clouds (a sanity bound on each).
            for m in (ours, theirs):
                self.assertGreater(m["phi_light"], 0.5)
                self.assertGreater(m["phi_heavy"], 0.5)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
