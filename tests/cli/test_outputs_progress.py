"""Every command that writes files names each of them (issue 22: "every output path printed"),
and `synth` and `simulate` take --progress auto|bar|lines|none as images, dumps and render do:
bar draws the bar even on a pipe (with \\r), none draws nothing, auto on a pipe is lines (a run
shorter than the 10 s interval prints none). Only the form is checked, never a duration."""
import os
import re
import shutil
import subprocess
import tempfile
import unittest

BIN = os.environ["FINGERING_BIN"]
SRC = os.environ.get("FINGERING_SOURCE_DIR",
                     os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))

# The tiny bed of test_render.py (3 snapshots, a few seconds of CPU).
BED = """
duration_s = 0.004
dt_s = 1e-5
snapshot_interval_s = 0.002
checkpoint_interval_s = 0.002
seed = 4
threads = 1
[container]
width_m = 0.012
depth_m = 0.005
height_m = 0.06
[light]
layer_height_m = 0.012
[heavy]
layer_height_m = 0.012
[insertion]
settle_time_s = 0.02
[gas]
enabled = false
"""


def run(*args, text=True):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=text, timeout=600)
    if p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def listed(line, prefix):
    """The comma-separated paths of a 'wrote ...' line."""
    if not line.startswith(prefix):
        raise AssertionError(f"expected a line starting {prefix!r}, got {line!r}")
    return [p.strip() for p in line[len(prefix):].split(",")]


class OutputsAndProgress(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_outputs_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def j(self, *names):
        return os.path.join(self.tmp, *names)

    def test_images_names_results_summary_and_csv(self):
        p = run("images", os.path.join(SRC, "data_samples", "frames"), "--px-per-mm", 2, "--fps",
                10, "--roi", "4,0,400,240", "--max-k-per-mm", 0.05, "--out", self.j("i.h5"),
                "--summary", self.j("i.json"), "--csv-dir", self.j("csv"), "--progress", "none")
        paths = listed(p.stdout.strip().splitlines()[-1], "wrote ")
        self.assertEqual(paths, [self.j("i.h5"), self.j("i.json"), self.j("csv") + "/"])
        for path in paths:
            self.assertTrue(os.path.exists(path), path)
        # The report names its PDF and figure folder before the page (the last line).
        out = self.j("rep")
        r = run("report", self.j("i.h5"), "--out", out, "--style", "screen")
        lines = r.stdout.strip().splitlines()
        self.assertEqual(lines[-1], "report: " + os.path.join(out, "index.html"))
        figures = os.path.join(out, "figures")
        self.assertEqual(lines[-2], f"report: wrote {os.path.join(out, 'report.pdf')}, "
                                    f"{figures}/ ({len(os.listdir(figures))} files)")

    def test_synth_progress_modes(self):
        args = ["synth", "frames", "--frames", 6, "--fps", 10, "--width-px", 108, "--height-px",
                80, "--px-per-mm", 1, "--force"]
        bar = run(*args, "--out", self.j("s_bar"), "--progress", "bar", text=False)
        self.assertIn(b"\rframes ", bar.stderr)
        for mode in ("auto", "lines", "none"):
            p = run(*args, "--out", self.j("s_" + mode), "--progress", mode)
            self.assertNotIn("\r", p.stderr, mode)
            self.assertNotIn("frames [", p.stderr, mode)
            self.assertIn(f"and truth.json to {self.j('s_' + mode)}", p.stdout)

    def test_simulate_progress_and_files(self):
        with open(self.j("bed.toml"), "w") as f:
            f.write(BED)
        bar = run("simulate", "--config", self.j("bed.toml"), "--out", self.j("run"), "--progress",
                  "bar", text=False)
        self.assertIn(b"\rsimulate steps ", bar.stderr)
        line = [ln for ln in bar.stderr.decode().splitlines() if ln.startswith("simulate: wrote ")]
        self.assertEqual(len(line), 1, bar.stderr)
        paths = listed(line[0], "simulate: wrote ")
        for name in ("config.toml", "particles.h5", "log.csv", "checkpoint.bin"):
            self.assertIn(self.j("run", name), paths)
        for path in paths:
            self.assertTrue(os.path.exists(path), path)
        quiet = run("simulate", "--config", self.j("bed.toml"), "--out", self.j("run"), "--force",
                    "--progress", "none")
        self.assertNotRegex(quiet.stderr, re.compile(r"simulate steps|settling"))
        self.assertIn("simulate: wrote ", quiet.stderr)


if __name__ == "__main__":
    unittest.main()
