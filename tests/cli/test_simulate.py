"""End-to-end tests of `fingering simulate`: a tiny poured bed run to the end, the same run
killed (SIGKILL, a real process) after its first checkpoints and resumed, which must give
bit-identical snapshots; killed twice while its initial state settles (light layer, then heavy
layer) and resumed each time, bit-identical too; the same with the gas coupled (gas fields in particles.h5 and the XDMF
file, the gas's bad input); `fingering dumps` on the result; bad input; and an exported LIGGGHTS
deck run by Debian's liggghts (skipped when it is not installed)."""
import os
import shutil
import signal
import subprocess
import tempfile
import time
import tomllib
import unittest

import h5py
import numpy as np

BIN = os.environ["FINGERING_BIN"]

# A bed of a few hundred particles: seconds per run.
TINY = """
duration_s = 0.03
dt_s = 1e-5
snapshot_interval_s = 0.005
checkpoint_interval_s = 0.005
log_interval_s = 0.001
seed = 4
threads = 2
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
settle_time_s = 0.04
[gas]
enabled = false
"""


def run(*args, check=True, timeout=600):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=timeout)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def snapshots(path):
    """Every dataset of every snapshot, as numpy arrays keyed by their HDF5 path."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()]
        f["snapshots"].visititems(visit)
    return out


PHASES = {0: "settling light", 1: "settling heavy", 2: "vibrating"}


def checkpoint_phase(path):
    """The run phase of a checkpoint (lib/simulate checkpoint.cpp, version 4): "FINGDEM1", u32
    version, u64 config hash, i64 parts, i64 snapshots, f64 dt, u64 + the log rows, u8 phase."""
    with open(path, "rb") as f:
        b = f.read()
    assert b[:8] == b"FINGDEM1" and int.from_bytes(b[8:12], "little") == 4, path
    n = int.from_bytes(b[44:52], "little")
    return PHASES[b[52 + n]]


def kill_when(test, args, ready):
    """Starts `fingering simulate ARGS`, SIGKILLs it as soon as ready() holds (polled), and
    checks it was still running then."""
    p = subprocess.Popen([BIN, "simulate", *args, "--quiet"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    while time.time() < deadline and p.poll() is None and not ready():
        time.sleep(0.005)
    test.assertIsNone(p.poll(), "the run ended before it could be killed")
    p.send_signal(signal.SIGKILL)
    p.wait()


def phase_is(ckpt, phase):
    def ready():
        try:
            return checkpoint_phase(ckpt) == phase
        except (OSError, IndexError, KeyError):  # not written yet
            return False
    return ready


def assert_same_snapshots(test, full, part):
    a = snapshots(os.path.join(full, "particles.h5"))
    b = snapshots(os.path.join(part, "particles.h5"))
    test.assertEqual(sorted(a), sorted(b))
    for k in a:
        test.assertTrue(np.array_equal(a[k], b[k]), k)


def kill_resume_and_compare(test, cfg, full, part):
    """Runs cfg into `part`, SIGKILLs it after its second checkpoint of the vibrated run,
    resumes it, and checks every dataset against the uninterrupted run in `full`."""
    # The second snapshot part is committed with the second vibrated-run checkpoint (the
    # first holds t = 0, the settled state).
    kill_when(test, ["--config", cfg, "--out", part],
              lambda: os.path.exists(os.path.join(part, ".parts", "part_000002.h5")))
    test.assertFalse(os.path.exists(os.path.join(part, "particles.h5")))
    test.assertEqual(checkpoint_phase(os.path.join(part, "checkpoint.bin")), "vibrating")
    run("simulate", "--resume", part, "--quiet")
    assert_same_snapshots(test, full, part)
    # Resuming a finished run is refused.
    test.assertEqual(run("simulate", "--resume", part, check=False).returncode, 2)


class Simulate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_simulate_")
        cls.cfg = os.path.join(cls.tmp, "tiny.toml")
        with open(cls.cfg, "w") as f:
            f.write(TINY)
        cls.full = os.path.join(cls.tmp, "full")
        run("simulate", "--config", cls.cfg, "--out", cls.full, "--quiet")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_run_folder(self):
        for name in ["particles.h5", "config.toml", "log.csv", "particles.xdmf", "checkpoint.bin"]:
            self.assertTrue(os.path.exists(os.path.join(self.full, name)), name)
        self.assertFalse(os.path.exists(os.path.join(self.full, ".parts")))
        with h5py.File(os.path.join(self.full, "particles.h5"), "r") as f:
            snaps = f["snapshots"]
            self.assertEqual(len(snaps), 7)  # t = 0, 0.005, ..., 0.03
            s = snaps["000006"]
            self.assertAlmostEqual(s.attrs["time_s"], 0.03, places=9)
            n = len(s["id"])
            self.assertGreater(n, 120)
            types = set(s["type"][()].tolist())
            self.assertEqual(types, {1, 2})
            ids_j = s["contacts/id_j"][()]
            self.assertGreater((ids_j == -1).sum(), 10)  # wall contacts
            self.assertGreater((ids_j > 0).sum(), n)     # pair contacts
            # Newton's third law per particle: contact forces plus gravity give the total force.
            f_total = s["force"][()]
            mass = s["mass"][()]
            ids = s["id"][()]
            index = {int(i): k for k, i in enumerate(ids)}
            acc = np.zeros_like(f_total)
            acc[:, 2] -= mass * 9.81
            for i, j, fc in zip(s["contacts/id_i"][()], ids_j, s["contacts/force"][()]):
                acc[index[int(i)]] += fc
                if j != -1:
                    acc[index[int(j)]] -= fc
            np.testing.assert_allclose(acc, f_total, rtol=1e-9, atol=1e-12 * np.abs(f_total).max())
        with open(os.path.join(self.full, "log.csv")) as f:
            rows = f.read().splitlines()
        self.assertTrue(rows[0].startswith("time_s,kinetic_energy_j,contacts"))
        self.assertEqual(len(rows), 1 + 31)
        with open(os.path.join(self.full, "particles.xdmf")) as f:
            self.assertIn("particles.h5:/snapshots/000006/position", f.read())

    def test_kill_and_resume_is_bit_identical(self):
        kill_resume_and_compare(self, self.cfg, self.full, os.path.join(self.tmp, "killed"))

    def test_ctrl_c_says_what_is_kept_and_how_to_resume(self):
        # SIGINT/SIGTERM (Ctrl-C, a batch system's time limit): one line naming the run, what
        # is kept and the resume command; the exit status still says which signal it was.
        for sig in (signal.SIGINT, signal.SIGTERM):
            part = os.path.join(self.tmp, f"interrupted{int(sig)}")
            p = subprocess.Popen([BIN, "simulate", "--config", self.cfg, "--out", part, "--quiet"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            second = os.path.join(part, ".parts", "part_000002.h5")
            deadline = time.time() + 300
            while time.time() < deadline and p.poll() is None and not os.path.exists(second):
                time.sleep(0.005)
            self.assertIsNone(p.poll(), "the run ended before it could be interrupted")
            p.send_signal(sig)
            _, err = p.communicate(timeout=300)
            self.assertEqual(p.returncode, -sig, err)
            lines = err.strip().splitlines()
            self.assertEqual(len(lines), 1, err)
            self.assertTrue(lines[0].startswith(f"fingering: interrupted: the run in {part} "), err)
            self.assertTrue(lines[0].endswith(f"continue with: fingering simulate --resume {part}"),
                            err)
            run("simulate", "--resume", part, "--quiet")
            assert_same_snapshots(self, self.full, part)

    def test_killed_while_settling_resumes_bit_identical(self):
        # Killed while the light layer settles, resumed, killed again while the heavy layer
        # settles, resumed to the end: the snapshots are those of the uninterrupted run.
        part = os.path.join(self.tmp, "killed_settling")
        ckpt = os.path.join(part, "checkpoint.bin")
        kill_when(self, ["--config", self.cfg, "--out", part], phase_is(ckpt, "settling light"))
        self.assertEqual(checkpoint_phase(ckpt), "settling light")
        self.assertFalse(os.path.exists(os.path.join(part, "particles.h5")))
        self.assertFalse(os.path.exists(os.path.join(part, ".parts")))
        # A corrupt settling checkpoint, and one of another config: one line, exit 2.
        bad = os.path.join(self.tmp, "corrupt_settling")
        shutil.copytree(part, bad)
        with open(os.path.join(bad, "checkpoint.bin"), "r+b") as f:
            f.seek(200)
            c = f.read(1)
            f.seek(200)
            f.write(bytes([c[0] ^ 0xFF]))
        p = run("simulate", "--resume", bad, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("corrupt", p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        other = os.path.join(self.tmp, "other_settling")
        shutil.copytree(part, other)
        with open(os.path.join(other, "config.toml")) as f:
            text = f.read()
        with open(os.path.join(other, "config.toml"), "w") as f:
            f.write(text.replace("seed = 4", "seed = 5", 1))  # the checkpoint's hash differs
        p = run("simulate", "--resume", other, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("another config", p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        kill_when(self, ["--resume", part], phase_is(ckpt, "settling heavy"))
        self.assertEqual(checkpoint_phase(ckpt), "settling heavy")
        self.assertFalse(os.path.exists(os.path.join(part, ".parts")))
        run("simulate", "--resume", part, "--quiet")
        assert_same_snapshots(self, self.full, part)

    def test_bad_input(self):
        p = run("simulate", "--config", self.cfg, "--out", self.full, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("exists", p.stderr)
        p = run("simulate", "--set", "contact.fricton=0.1", "--out", os.path.join(self.tmp, "x"), check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("contact.friction", p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x")))
        p = run("simulate", "--set", "dt_s=1e-4", "--out", os.path.join(self.tmp, "y"), check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("stability", p.stderr)
        # A bed too large for memory is refused before anything is poured or written (a
        # container of 1e300 m hung; a 10 km layer would be 5e8 particles).
        for key, value in (("container.width_m", "1e300"), ("light.layer_height_m", "1e4")):
            out = os.path.join(self.tmp, "huge")
            p = run("simulate", "--set", f"{key}={value}", "--out", out, check=False)
            self.assertEqual(p.returncode, 2, (key, p.stderr))
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertIn("the poured bed of", p.stderr)
            self.assertFalse(os.path.exists(out))
        # A count of steps derived from a ratio of times must fit (issue 23 #2): llround of
        # 1e305 wrapped to 0 steps (exit 0) or to a snapshot every step. Refused up front, in one
        # line naming the key, before the folder exists.
        for key, value in (("duration_s", "1e300"), ("dt_s", "1e-300"),
                           ("snapshot_interval_s", "1e300"), ("checkpoint_interval_s", "1e300"),
                           ("log_interval_s", "1e300"), ("insertion.settle_time_s", "1e300")):
            out = os.path.join(self.tmp, "overflow")
            p = run("simulate", "--config", self.cfg, "--set", f"{key}={value}", "--force",
                    "--out", out, check=False)
            self.assertEqual(p.returncode, 2, (key, p.stderr))
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertIn("at most 2^53", p.stderr)
            self.assertFalse(os.path.exists(out), key)
        # The container's motion must be resolved by dt, not only the contacts (issue 23 #12).
        for value, needle in (("1e9", "steps of dt"), ("2000", "per step")):
            out = os.path.join(self.tmp, "shaken")
            p = run("simulate", "--config", self.cfg, "--set", f"vibration.frequency_hz={value}",
                    "--out", out, check=False)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertIn(needle, p.stderr)
            self.assertFalse(os.path.exists(out))
        # User text with a newline is quoted on one line (issue 23 #11): a --set value, a key.
        for setting in ("contact.friction=0.1\nx", "contact.fric\ntion=0.1"):
            out = os.path.join(self.tmp, "newline")
            p = run("simulate", "--config", self.cfg, "--set", setting, "--out", out, check=False)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertIn("\\n", p.stderr)
            self.assertFalse(os.path.exists(out))
        # A layer that holds no particle is refused, not run with 0 particles (issue 23 #12).
        out = os.path.join(self.tmp, "empty_bed")
        p = run("simulate", "--config", self.cfg, "--set", "insertion.packing_fraction=1e-300",
                "--out", out, check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        self.assertIn("light.layer_height_m", p.stderr)
        self.assertFalse(os.path.exists(out))
        # A corrupt checkpoint, and a resume with another config.
        bad = os.path.join(self.tmp, "corrupt")
        shutil.copytree(self.full, bad)
        os.remove(os.path.join(bad, "particles.h5"))
        os.remove(os.path.join(bad, "complete"))  # the completion marker (issue 23 #6)
        with open(os.path.join(bad, "checkpoint.bin"), "r+b") as f:
            f.seek(300)
            c = f.read(1)
            f.seek(300)
            f.write(bytes([c[0] ^ 0xFF]))
        p = run("simulate", "--resume", bad, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("corrupt", p.stderr)
        p = run("simulate", "--resume", bad, "--config", self.cfg, "--set", "contact.friction=0.1", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("differs", p.stderr)
        # --set alone is checked against the run's own config (issue 23 #13): its own seed is
        # not a difference (the corrupt checkpoint is what stops it), another seed is, by name.
        p = run("simulate", "--resume", bad, "--set", "seed=4", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("corrupt", p.stderr)
        self.assertNotIn("duration_s", p.stderr)
        p = run("simulate", "--resume", bad, "--set", "seed=5", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("differs", p.stderr)
        self.assertIn("seed = 5", p.stderr)

    def test_export_matches_the_run_and_says_what_it_leaves_out(self):
        # Issue 23 #10. dt_s = 0: the deck's step is the one the run takes (it was 1e-5).
        deck = os.path.join(self.tmp, "deck_auto")
        run("simulate", "--config", self.cfg, "--set", "dt_s=0", "--export-liggghts", deck, "--quiet")
        with open(os.path.join(deck, "in.fingering")) as f:
            text = f.read()
        step = float(text.split("timestep", 1)[1].split()[0])
        out = os.path.join(self.tmp, "auto_run")
        p = run("simulate", "--config", self.cfg, "--set", "dt_s=0", "--set", "duration_s=1e-4",
                "--out", out)
        ran = float(p.stderr.split(" steps of ", 1)[1].split()[0])
        self.assertAlmostEqual(step / ran, 1.0, places=2)
        self.assertNotIn("hard_particles", text)
        # A Young's modulus above LIGGGHTS' 1e9 Pa guard needs `hard_particles yes`.
        deck = os.path.join(self.tmp, "deck_hard")
        run("simulate", "--config", self.cfg, "--set", "contact.youngs_modulus_pa=2e9",
            "--set", "dt_s=0", "--export-liggghts", deck, "--quiet")
        with open(os.path.join(deck, "in.fingering")) as f:
            self.assertIn("hard_particles  yes", f.read())
        # A dt above the stability limit is refused as for the run (and accepted when asked);
        # an existing deck is untouched by the refused export.
        p = run("simulate", "--config", self.cfg, "--set", "dt_s=5e-4", "--export-liggghts", deck,
                "--force", check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        self.assertIn("--unstable-dt", p.stderr)
        with open(os.path.join(deck, "in.fingering")) as f:
            self.assertIn("hard_particles  yes", f.read())
        self.assertEqual([n for n in os.listdir(self.tmp) if ".tmp-" in n], [])
        run("simulate", "--config", self.cfg, "--set", "dt_s=5e-4", "--unstable-dt",
            "--export-liggghts", os.path.join(self.tmp, "deck_unstable"), "--quiet")
        # A config with the gas: the deck and stderr say the gas is not in it.
        deck = os.path.join(self.tmp, "deck_gas")
        p = run("simulate", "--preset", "small", "--export-liggghts", deck, "--quiet")
        self.assertIn("gas", p.stderr)
        self.assertIn("DEM only", p.stderr)
        with open(os.path.join(deck, "in.fingering")) as f:
            self.assertIn("is NOT exported", f.read())

    def test_print_config(self):
        p = run("simulate", "--print-config", "--preset", "paper")
        self.assertIn('preset = "paper"\n', p.stdout)
        self.assertIn("container.width_m = 0.2  # [m]", p.stdout)
        self.assertIn("heavy.diameter_m = 0.00116  # [m]", p.stdout)
        for line in ["gas.enabled = true", "gas.inlet_velocity_m_per_s = 1.13  # [m/s]",
                     "gas.cell_size_m = 0.005  # [m]", "gas.density_kg_per_m3 = 1.2  # [kg/m^3]",
                     "gas.viscosity_pa_s = 1.8e-05  # [Pa s]",
                     "gas.outlet_pressure_pa = 120000.0  # [Pa]",
                     "gas.coupling_interval_s = 5e-04  # [s]"]:
            self.assertIn(line, p.stdout)
        # Issue 20: the paper's window (fit 3-6 s, Fig. 2 at 6.4 s) is covered, and the gas domain
        # (the container) leaves room above the settled bed: a 20 mm copy of it settles to a top
        # at 208.8 mm and stays below 210.0 mm (docs/paper-reproduction.md), so the top cell
        # must start above that.
        vals = {}
        for line in p.stdout.splitlines():
            if "=" in line and not line.startswith("#"):
                k, v = line.split("#")[0].split("=", 1)
                vals[k.strip()] = v.strip()
        self.assertGreaterEqual(float(vals["duration_s"]), 7.0)
        top_cell = float(vals["container.height_m"]) - float(vals["gas.cell_size_m"])
        self.assertGreater(top_cell, 0.2100 + 0.02)
        self.assertEqual(float(vals["light.layer_height_m"]), 0.1)
        self.assertEqual(float(vals["heavy.layer_height_m"]), 0.1)
        # The pour reaches the paper's solid fraction ~0.6 with mu = 0.1, the run keeps the
        # paper's mu_p = mu_w = 0.3 (docs/paper-reproduction.md, "The levers").
        self.assertEqual(float(vals["insertion.friction"]), 0.1)
        self.assertEqual(float(vals["contact.friction"]), 0.3)
        self.assertEqual(float(vals["wall.friction"]), 0.3)
        # The small preset (the default) is coupled too: it grows fingers (docs/generator.md).
        self.assertIn("gas.enabled = true", run("simulate", "--print-config").stdout)

    def test_initial_from_own_snapshot(self):
        out = os.path.join(self.tmp, "from_initial")
        run("simulate", "--initial", os.path.join(self.full, "particles.h5"), "--set", "duration_s=0.002",
            "--set", "snapshot_interval_s=0.001", "--set", "gas.enabled=false", "--out", out, "--quiet")
        with h5py.File(os.path.join(out, "particles.h5"), "r") as f:
            self.assertEqual(len(f["snapshots"]), 3)


class PrintConfig(unittest.TestCase):
    """--print-config prints a config file: TOML that --config loads back to the same values."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="fingering_printcfg_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_it_runs_the_checks_of_a_run(self):
        """Issue 23 #9, #12: --print-config checked neither dt, the gas nor memory, and a FIFO
        as --config hung. Each is one line, exit 2, nothing on stdout."""
        fifo = os.path.join(self.tmp, "pipe.toml")
        os.mkfifo(fifo)
        for args, words in ((["--set", "dt_s=1e-3"], "above the stability limit"),
                            (["--set", "gas.cell_size_m=0.003"], "does not divide"),
                            (["--set", "container.width_m=1000"], "more than the memory limit"),
                            (["--config", fifo], "is a FIFO (named pipe)")):
            p = run("simulate", *args, "--print-config", check=False, timeout=60)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertIn(words, p.stderr)
            self.assertEqual(p.stdout, "")
        p = run("simulate", "--set", "dt_s=1e-4", "--set", "gas.coupling_interval_s=1e-3",
                "--unstable-dt", "--print-config")
        self.assertIn("\ndt_s = 1e-04 ", p.stdout)

    def round_trip(self, *args):
        """Prints with `args`, loads the printout with --config alone: the same printout."""
        first = run(*args, "--print-config").stdout
        # Valid TOML to an independent parser, every key of the printout in it.
        table = tomllib.loads(first)
        flat = {}
        for k, v in table.items():
            if isinstance(v, dict):
                flat.update({f"{k}.{k2}": v2 for k2, v2 in v.items()})
            else:
                flat[k] = v
        printed = dict(line.split(" = ", 1) for line in first.splitlines() if " = " in line)
        self.assertEqual(sorted(flat), sorted(printed))
        path = os.path.join(self.tmp, "run.toml")
        with open(path, "w") as f:
            f.write(first)
        # Over the default preset: every value must come from the file.
        again = run("simulate", "--config", path, "--print-config").stdout
        self.assertEqual(first, again)
        return table

    def test_every_preset_round_trips(self):
        for preset in ("small", "paper"):
            with self.subTest(preset=preset):
                other = "paper" if preset == "small" else "small"
                first = run("simulate", "--preset", preset, "--set", "contact.friction=0.123456789",
                            "--print-config").stdout
                path = os.path.join(self.tmp, f"{preset}.toml")
                with open(path, "w") as f:
                    f.write(first)
                again = run("simulate", "--preset", other, "--config", path, "--print-config").stdout
                # Loaded over the other preset, so that every value must come from the file (its
                # preset line too: informative, it names where the values came from).
                self.assertEqual(first, again)
                self.assertIn("contact.friction = 0.123456789  #", again)
                self.round_trip("simulate", "--preset", preset)

    def test_a_config_file_round_trips(self):
        cfg = os.path.join(self.tmp, "tiny.toml")
        with open(cfg, "w") as f:
            f.write(TINY)
        table = self.round_trip("simulate", "--config", cfg)
        self.assertEqual(table["container"]["width_m"], 0.012)
        self.assertEqual(table["seed"], 4)


# The tiny bed in a 10 x 5 mm column of 5 mm gas cells (2 x 1 x 8), fluidised.
GAS = TINY.replace("width_m = 0.012", "width_m = 0.01").replace(
    "enabled = false", "enabled = true\ninlet_velocity_m_per_s = 1.1")


class SimulateGas(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_simulate_gas_")
        cls.cfg = os.path.join(cls.tmp, "gas.toml")
        with open(cls.cfg, "w") as f:
            f.write(GAS)
        cls.full = os.path.join(cls.tmp, "full")
        run("simulate", "--config", cls.cfg, "--out", cls.full, "--quiet")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_gas_fields_in_particles_h5_and_xdmf(self):
        with h5py.File(os.path.join(self.full, "particles.h5"), "r") as f:
            snaps = f["snapshots"]
            self.assertEqual(len(snaps), 7)
            for name in snaps:
                g = snaps[name]["gas"]
                self.assertEqual(list(g.attrs["cells"]), [2, 1, 8])
                np.testing.assert_allclose(g.attrs["spacing_m"], [0.005] * 3)
                self.assertEqual(g["void_fraction"].shape, (8, 1, 2))
                self.assertEqual(g["velocity"].shape, (8, 1, 2, 3))
                eps = g["void_fraction"][()]
                self.assertTrue(((eps > 0.29) & (eps <= 1.0)).all())
                # The bed at the bottom, empty gas above it.
                self.assertLess(eps[0].mean(), 0.7)
                self.assertGreater(eps[-1].min(), 0.99)
            g = snaps["000006/gas"]
            p = g["pressure"][()]
            # Pressure falls upward through the bed and is the outlet's at the top (this bed is
            # barely one 5 mm cell deep, so the drop is not its weight: GasRun.Fluidisation*
            # checks that on a resolved bed).
            layers = p.mean(axis=(1, 2))
            self.assertGreater(layers[0] - layers[2], 1.0)
            self.assertLess(abs(layers[-1] - 1.2e5), 1.0)
            # The superficial velocity in the empty top cells is the inlet's, upward.
            np.testing.assert_allclose(g["velocity"][-1, :, :, 2], 1.1, rtol=0.05)
        with open(os.path.join(self.full, "particles.xdmf")) as f:
            x = f.read()
        self.assertIn("particles.h5:/snapshots/000006/gas/void_fraction", x)
        self.assertIn('TopologyType="3DCoRectMesh" Dimensions="9 2 3"', x)

    def test_kill_and_resume_is_bit_identical_with_gas(self):
        kill_resume_and_compare(self, self.cfg, self.full, os.path.join(self.tmp, "killed"))

    def test_bad_gas_input(self):
        for key, value, words in [("gas.cell_size_m", "0.003", "does not divide"),
                                  ("gas.cell_size_m", "0.001", "smaller than the largest particle"),
                                  ("gas.inlet_velocity_m_per_s", "-0.1", "upward"),
                                  ("gas.inlet_velocity_m_per_s", "500", "incompressible"),
                                  ("gas.coupling_interval_s", "5.5e-5", "whole multiple")]:
            out = os.path.join(self.tmp, "bad")
            p = run("simulate", "--config", self.cfg, "--set", f"{key}={value}", "--out", out, check=False)
            self.assertEqual(p.returncode, 2, (key, value, p.stderr))
            self.assertIn(words, p.stderr)
            self.assertIn(key, p.stderr)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertFalse(os.path.exists(out))


# Deep enough (two 10 mm layers, 24 mm wide) for the analysis' wall and surface margins.
DEEP = """
duration_s = 0.004
dt_s = 1e-5
snapshot_interval_s = 0.002
checkpoint_interval_s = 0.1
seed = 2
threads = 2
[container]
width_m = 0.024
depth_m = 0.004
height_m = 0.05
[light]
layer_height_m = 0.01
[heavy]
layer_height_m = 0.01
[insertion]
settle_time_s = 0.1
[gas]
enabled = false
"""


class SimulateGasSorted(unittest.TestCase):
    """The gas run with spatial sorting on (sort_interval_steps: the engine reorders its
    particles by cell, the gas forces with them): killed and resumed it is bit-identical to its
    uninterrupted run, and its files list the particles as the unsorted run does."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_simulate_sorted_")
        cls.cfg = os.path.join(cls.tmp, "sorted.toml")
        with open(cls.cfg, "w") as f:
            f.write("sort_interval_steps = 25\n" + GAS)
        plain = os.path.join(cls.tmp, "plain.toml")
        with open(plain, "w") as f:
            f.write(GAS)
        cls.full = os.path.join(cls.tmp, "full")
        cls.plain = os.path.join(cls.tmp, "plain")
        run("simulate", "--config", cls.cfg, "--out", cls.full, "--quiet")
        run("simulate", "--config", plain, "--out", cls.plain, "--quiet")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_kill_and_resume_is_bit_identical_with_sorting(self):
        kill_resume_and_compare(self, self.cfg, self.full, os.path.join(self.tmp, "killed"))

    def test_snapshots_keep_the_particles_order(self):
        a = snapshots(os.path.join(self.plain, "particles.h5"))
        b = snapshots(os.path.join(self.full, "particles.h5"))
        self.assertEqual(sorted(a), sorted(b))
        moved = 0.0
        for k in a:
            if k.endswith(("/id", "/type", "/radius", "/mass")) and "contacts" not in k:
                self.assertTrue(np.array_equal(a[k], b[k]), k)
            if k.endswith("/position") and "contacts" not in k:
                moved = max(moved, np.abs(a[k] - b[k]).max())
        # The key reached the engine: the sums ran in another order, another trajectory.
        self.assertGreater(moved, 0.0)


class DeepBed(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_simulate_deep_")
        cls.cfg = os.path.join(cls.tmp, "deep.toml")
        with open(cls.cfg, "w") as f:
            f.write(DEEP)
        cls.run_dir = os.path.join(cls.tmp, "deep")
        run("simulate", "--config", cls.cfg, "--out", cls.run_dir, "--quiet")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_dumps_reads_the_run(self):
        out = os.path.join(self.tmp, "r.h5")
        p = run("dumps", os.path.join(self.run_dir, "particles.h5"), "--heavy-type", 2, "--light-type", 1,
                "--out", out, "--quiet", check=False)
        self.assertEqual(p.returncode, 0, p.stderr)
        with h5py.File(out, "r") as f:
            self.assertGreater(len(f.keys()), 0)

    @unittest.skipIf(shutil.which("liggghts") is None, "liggghts is not installed")
    def test_exported_deck_runs_and_its_dumps_read_back(self):
        # The settled bed, handed to LIGGGHTS, run for 300 steps (3 dumps), read back.
        deck = os.path.join(self.tmp, "deck")
        run("simulate", "--config", self.cfg, "--set", "duration_s=0.003", "--set", "snapshot_interval_s=0.001",
            "--initial", os.path.join(self.run_dir, "particles.h5"), "--export-liggghts", deck, "--quiet")
        p = subprocess.run(["liggghts", "-in", "in.fingering", "-screen", "/dev/null", "-log", "log.liggghts"],
                           cwd=deck, capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stderr[-2000:])
        dumps = sorted((x for x in os.listdir(deck) if x.startswith("dump.") and x.endswith(".txt")),
                       key=lambda x: int(x.split(".")[1]))
        self.assertGreaterEqual(len(dumps), 3)
        steps = [x.split(".")[1] for x in dumps]
        out = os.path.join(self.tmp, "d.h5")
        p = run("dumps", *[os.path.join(deck, d) for d in dumps], "--dt", "1e-5",
                "--contacts", *[os.path.join(deck, f"pair.{k}.local") for k in steps],
                "--contact-layout", "pos id force",
                "--wall-contacts", *[os.path.join(deck, f"wall.{k}.local") for k in steps],
                "--heavy-type", 2, "--light-type", 1, "--out", out, "--quiet", check=False)
        self.assertEqual(p.returncode, 0, p.stderr)
        # The same particles in both codes: ids and count survive the round trip.
        with h5py.File(os.path.join(self.run_dir, "particles.h5"), "r") as f:
            n = len(f["snapshots/000000/id"])
        with open(os.path.join(deck, dumps[-1])) as f:
            lines = f.read().splitlines()
        self.assertEqual(int(lines[3]), n)


if __name__ == "__main__":
    unittest.main()
