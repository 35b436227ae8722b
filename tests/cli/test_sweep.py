"""The generator's sweeps (issue 12): `fingering simulate --sweep key=v1,v2,... --out DIR` (one run
folder per value, --resume DIR finishes the unfinished ones, bad keys and values refused before
anything is written) and `scripts/sweep.py` (the runs, `fingering dumps` on each, `fingering
report` over them). Tiny beds, a few milliseconds of simulated time: seconds per run."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

BIN = os.environ["FINGERING_BIN"]
SOURCE = os.environ["FINGERING_SOURCE_DIR"]
PYTHON = os.environ.get("FINGERING_PYTHON", "/usr/bin/python3")

# The tiny bed of test_simulate.py, shorter.
TINY = """
duration_s = 0.004
dt_s = 1e-5
snapshot_interval_s = 0.002
checkpoint_interval_s = 0.002
log_interval_s = 0.001
seed = 4
threads = 1
[container]
width_m = 0.012
depth_m = 0.005
height_m = 0.04
[vibration]
amplitude_m = 0.0005
frequency_hz = 25.0
[light]
layer_height_m = 0.003
[heavy]
layer_height_m = 0.003
[insertion]
settle_time_s = 0.01
[gas]
enabled = false  # the small preset has it on; 12 mm is no whole number of 5 mm cells
"""


def run(*args, check=True):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def config_value(path, section, key):
    with open(path, "rb") as f:
        import tomllib
        return tomllib.load(f)[section][key]


class SimulateSweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_sweep_")
        cls.cfg = os.path.join(cls.tmp, "tiny.toml")
        with open(cls.cfg, "w") as f:
            f.write(TINY)
        cls.out = os.path.join(cls.tmp, "mu")
        cls.p = run("simulate", "--config", cls.cfg, "--sweep", "contact.friction=0,0.3",
                    "--out", cls.out, "--quiet")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def folder(self, v):
        return os.path.join(self.out, f"contact.friction={v}")

    def test_one_run_folder_per_value(self):
        # .lock: the sweep's folder lock (one writer per folder, as for a run folder).
        self.assertEqual(sorted(os.listdir(self.out)),
                         [".lock", "contact.friction=0", "contact.friction=0.3", "sweep.txt"])
        for v in ("0", "0.3"):
            for name in ("particles.h5", "config.toml", "log.csv", "checkpoint.bin"):
                self.assertTrue(os.path.exists(os.path.join(self.folder(v), name)), (v, name))
            cfg = os.path.join(self.folder(v), "config.toml")
            self.assertEqual(config_value(cfg, "contact", "friction"), float(v))
            self.assertEqual(config_value(cfg, "insertion", "settle_time_s"), 0.01)  # the base

    def test_resume_finishes_only_what_is_unfinished(self):
        done = os.path.join(self.folder("0"), "particles.h5")
        mtime = os.path.getmtime(done)
        # A run that never started: only its config.toml.
        todo = self.folder("0.3")
        for name in os.listdir(todo):
            if name != "config.toml":
                path = os.path.join(todo, name)
                shutil.rmtree(path) if os.path.isdir(path) else os.remove(path)
        run("simulate", "--resume", self.out, "--quiet")
        self.assertEqual(os.path.getmtime(done), mtime)
        self.assertTrue(os.path.exists(os.path.join(todo, "particles.h5")))
        self.assertEqual(config_value(os.path.join(todo, "config.toml"), "contact", "friction"),
                         0.3)
        # Resuming a complete sweep does nothing and succeeds.
        run("simulate", "--resume", self.out, "--quiet")

    def assert_refused(self, args, *needles):
        out = os.path.join(self.tmp, "refused")
        p = run("simulate", "--config", self.cfg, *args, "--out", out, check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr.count("\n"), 1, p.stderr)
        for n in needles:
            self.assertIn(n, p.stderr)
        self.assertFalse(os.path.exists(out))

    def test_bad_key_value_or_list_is_refused_before_anything_is_written(self):
        self.assert_refused(["--sweep", "contact.fricton=0,0.1"], "contact.friction")
        self.assert_refused(["--sweep", "contact.friction=0,-1"], "contact.friction")
        self.assert_refused(["--sweep", "contact.friction=0,abc"], "--sweep")
        self.assert_refused(["--sweep", "contact.friction=0.1"], "two values")
        self.assert_refused(["--sweep", "contact.friction=0,0"], "twice")
        self.assert_refused(["--sweep", "contact.friction"], "key=v1,v2")
        self.assert_refused(["--sweep", "contact.friction=0,,1"], "empty")
        self.assert_refused(["--sweep", "contact.friction =0,1"], "not a config key")
        # Every value is checked as its run would check it, before anything is written (issue 23
        # #4): the second dt is far above the stability limit, and --force (overwrite) does not
        # waive that; a duration whose step count overflows; a bed too large for memory.
        self.assert_refused(["--sweep", "dt_s=1e-5,5e-4"], "dt_s = 0.0005", "--unstable-dt")
        self.assert_refused(["--sweep", "dt_s=1e-5,5e-4", "--force"], "stability limit")
        self.assert_refused(["--sweep", "duration_s=0.001,1e300"], "duration_s", "2^53")
        self.assert_refused(["--sweep", "container.width_m=0.01,1e4"], "the poured bed of")

    def test_existing_folder_needs_force(self):
        p = run("simulate", "--config", self.cfg, "--sweep", "contact.friction=0,0.3",
                "--out", self.out, check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--force", p.stderr)


# Taller layers for the driver: `fingering dumps` keeps 10 mm from the bottom and from the free
# surface out of its bulk solid fraction, so a bed under ~25 mm has no bulk to measure.
TALL = (TINY.replace("height_m = 0.04", "height_m = 0.06")
        .replace("layer_height_m = 0.003", "layer_height_m = 0.012")
        .replace("settle_time_s = 0.01", "settle_time_s = 0.02"))


class SweepDriver(unittest.TestCase):
    def test_runs_dumps_and_report_in_one_command(self):
        tmp = tempfile.mkdtemp(prefix="fingering_sweep_driver_")
        try:
            cfg = os.path.join(tmp, "tall.toml")
            with open(cfg, "w") as f:
                f.write(TALL)
            out = os.path.join(tmp, "e")
            env = dict(os.environ, FINGERING_BIN=BIN)
            p = subprocess.run([PYTHON, os.path.join(SOURCE, "scripts", "sweep.py"),
                                "--sweep", "contact.restitution=0.06,0.98", "--config", cfg,
                                "--out", out, "--quiet", "--dumps-args", "--render-px-per-mm", "8",
                                "--wall-px", "4"],
                               capture_output=True, text=True, env=env, timeout=600)
            self.assertEqual(p.returncode, 0, p.stderr)
            for v in ("0.06", "0.98"):
                s = os.path.join(out, f"contact.restitution={v}", f"contact.restitution={v}.json")
                with open(s) as f:
                    self.assertEqual(json.load(f)["snapshots"], 3)
            html = os.path.join(out, "report", "index.html")
            with open(html, encoding="utf-8") as f:
                text = f.read()
            self.assertIn("contact.restitution", text)
            self.assertIn("config.toml of the simulated run", text)  # the swept values' source
            # A bad key: one line from simulate, the driver's exit code is its 2, nothing written.
            bad = os.path.join(tmp, "bad")
            p = subprocess.run([PYTHON, os.path.join(SOURCE, "scripts", "sweep.py"),
                                "--sweep", "contact.restitutio=0.1,0.2", "--out", bad, "--quiet"],
                               capture_output=True, text=True, env=env, timeout=600)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertEqual(p.stderr.count("\n"), 1, p.stderr)
            self.assertFalse(os.path.exists(bad))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class PaperValuesInTheSweepFigure(unittest.TestCase):
    def test_paper_values_for_the_contact_keys(self):
        sys.path.insert(0, os.path.join(SOURCE, "scripts", "report"))
        from fingering_report import sweep
        pts, src = sweep.paper_values("contact.friction")
        self.assertEqual(pts, [(0.0, 5.3), (0.1, 1.45), (0.3, 1.45)])
        self.assertIn("Fig. 8a", src)
        pts, src = sweep.paper_values("contact.restitution")
        self.assertEqual([n for _, n in pts], [1.48, 1.48, 1.48])
        self.assertIn("Fig. 10", src)
        self.assertEqual(sweep.paper_values("box_width_mm"), (None, None))


if __name__ == "__main__":
    unittest.main()
