"""End-to-end tests of `fingering images` on synthetic frames with a known growing interface.

Ground truth comes from `fingering synth frames` (truth.json: modes, rates, onsets). The tests
fail if k_c, the growth rates or the onset are wrong, and check every bad-input path for a
one-line error and exit code 2 with nothing written.
"""
import json
import math
import os
import shutil
import subprocess
import tempfile
import unittest

BIN = os.environ["FINGERING_BIN"]
PY = os.environ.get("FINGERING_PYTHON", "/usr/bin/python3")


def run(*args, check=True):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def synth_and_analyse(tmp, name, modes, *synth_extra, images_extra=()):
    """200 frames of 408 x 240 px at 2 px/mm and 25 fps (issue 9's set-up), then `images`."""
    frames = os.path.join(tmp, name)
    run("synth", "frames", "--out", frames, "--frames", 200, "--fps", 25, "--width-px", 408,
        "--height-px", 240, "--px-per-mm", 2, "--modes", modes, *synth_extra, "--quiet")
    summary = os.path.join(tmp, name + ".json")
    run("images", frames, "--px-per-mm", 2, "--fps", 25, "--roi", "4,0,400,240", *images_extra,
        "--out", os.path.join(tmp, name + ".h5"), "--summary", summary, "--quiet")
    with open(summary) as f:
        s = json.load(f)
    with open(os.path.join(frames, "truth.json")) as f:
        truth = json.load(f)
    return s, truth


class Issue9Reproducers(unittest.TestCase):
    """The three reproducers of issue 9, with the right answers."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_issue9_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def truth_of(self, truth, k):
        for m in truth["modes"]:
            if abs(m["k_per_mm"] - k) < 1e-9:
                return m["n_per_s"]
        return None

    def test_spurious_kc_is_gone(self):
        # Was: k_c = 0.045 1/mm, n = 10.4 +- 2.2 from a 5-point window, eta = 0.38 Pa s, and
        # dominant_mode_constant true. Box modes with phases: the periodic basis.
        s, truth = synth_and_analyse(
            self.tmp, "spurious", "2:1.62:0.00385:0.5,3:1.7:0.00305:0.5,4:1.65:0.00354:0.5,"
            "5:1.54:0.00494:0.5", "--seed", 11, "--noise", 15, images_extra=("--basis", "box"))
        self.assertAlmostEqual(s["k_c_per_mm"], 0.015, places=9)
        self.assertLess(abs(s["growth_rate_per_s"] - 1.7), 3 * s["growth_rate_stderr_per_s"])
        self.assertGreaterEqual(s["fit_points"], 8)
        self.assertFalse(s["dominant_disagrees"])
        self.assertEqual(s["spectrum_basis_name"], "box")
        # The interface reaches the region's edge before 0.4 lambda: the regime ends there.
        self.assertEqual(s["linear_regime_end_reason"],
                         "the interface nears the top or bottom of the region")
        self.assertEqual([n["k_per_mm"] for n in s["k_c_neighbours"]], [0.01, 0.02])
        for m in s["modes"]:
            self.assertLess(m["growth_rate_per_s"], 2.0)
            self.assertIsNotNone(self.truth_of(truth, m["k_per_mm"]), m)

    def test_odd_wall_mode_does_not_leak(self):
        # Was: with an odd wall mode present all 14 box modes "grew" at ~2.0 1/s and k_c came out
        # 0.065 1/mm. Wall mode 5 (k = 0.0125 1/mm) at 2.0 1/s, box mode 3 = wall mode 6 at 1.7.
        s, truth = synth_and_analyse(self.tmp, "wall5", "3:1.7:0.003:0.3:0,w5:2.0:0.002:0.3",
                                     "--seed", 3)
        self.assertEqual(s["spectrum_basis_name"], "wall")
        self.assertAlmostEqual(s["k_c_per_mm"], 0.0125, places=9)
        self.assertLess(abs(s["growth_rate_per_s"] - 2.0), 3 * s["growth_rate_stderr_per_s"])
        self.assertEqual(sorted(round(m["k_per_mm"], 6) for m in s["modes"]), [0.0125, 0.015])
        for m in s["modes"]:
            n = self.truth_of(truth, m["k_per_mm"])
            self.assertLess(abs(m["growth_rate_per_s"] - n), 3 * m["growth_rate_stderr_per_s"])

    def test_error_bars_cover_with_correlated_fluctuations(self):
        # Was: truth within +-2 s.e. in 36 % of fits under AR(1) interface fluctuations. One run
        # here (the coverage statistics are the calibration ctest's job): wall modes 4, 6, 7 and
        # 0.3 mm rms AR(1) fluctuations with tau = 0.4 s; every fitted rate within 3 s.e.
        s, truth = synth_and_analyse(
            self.tmp, "ar1", "w4:1.5:0.004:0.3,w6:1.7:0.003:0.3,w7:1.6:0.003:0.3", "--seed", 5,
            "--fluct-mm", 0.3, "--fluct-tau-s", 0.4)
        self.assertAlmostEqual(s["k_c_per_mm"], 6 / 400, places=9)
        self.assertIn("AR(1)", s["error_method"])
        self.assertGreater(s["onset_stderr_s"], 0)
        fitted = 0
        for m in s["modes"]:
            n = self.truth_of(truth, m["k_per_mm"])
            self.assertIsNotNone(n, m)
            self.assertLess(abs(m["growth_rate_per_s"] - n), 3 * m["growth_rate_stderr_per_s"], m)
            fitted += 1
        self.assertGreaterEqual(fitted, 2)


class ImagesEndToEnd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_images_")
        cls.frames = os.path.join(cls.tmp, "frames")
        # 200 mm box at 2 px/mm plus 4 px walls, 120 mm high, 6.2 s at 16 fps. Modes 2..5 with
        # distinct rates; plateaus of 1 mm, above the extraction noise of the grain texture, so
        # the onset of the truth is what the paper's construction measures.
        cls.modes = [(2, 1.35, 1.0, 3.0), (3, 1.7, 1.0, 3.0), (4, 1.55, 1.0, 3.2), (5, 1.2, 1.0, 3.4)]
        spec = ",".join(f"{m}:{n}:{p * math.exp(-n * ton):.6g}:{p}" for m, n, p, ton in cls.modes)
        run("synth", "frames", "--out", cls.frames, "--frames", 100, "--fps", 16, "--width-px", 408,
            "--height-px", 240, "--px-per-mm", 2, "--modes", spec, "--quiet")
        with open(os.path.join(cls.frames, "truth.json")) as f:
            cls.truth = json.load(f)
        cls.out = os.path.join(cls.tmp, "r.h5")
        cls.summary = os.path.join(cls.tmp, "s.json")
        # The modes are box modes with random phases (sin and cos parts): --basis box.
        cls.result = run("images", cls.frames, "--px-per-mm", 2, "--fps", 16, "--roi", "4,0,400,240",
                         "--max-k-per-mm", 0.05, "--basis", "box", "--out", cls.out,
                         "--summary", cls.summary)
        with open(cls.summary) as f:
            cls.s = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_summary_has_every_key(self):
        for key in ["frames", "k_c_per_mm", "lambda_c_mm", "growth_rate_per_s",
                    "growth_rate_stderr_per_s", "fit_window_s", "onset_s", "modes",
                    "eta_from_lambda_pa_s", "eta_from_dispersion_fit_pa_s"]:
            self.assertIn(key, self.s)
        self.assertEqual(self.s["frames"], 100)

    def test_kc_rates_and_onset_match_the_truth(self):
        self.assertAlmostEqual(self.s["k_c_per_mm"], 3 / 200, places=12)
        self.assertAlmostEqual(self.s["lambda_c_mm"], 200 / 3, places=9)
        self.assertAlmostEqual(self.s["growth_rate_per_s"], 1.7, delta=0.03 * 1.7)
        self.assertLess(self.s["growth_rate_stderr_per_s"], 0.05)
        self.assertAlmostEqual(self.s["onset_s"], 3.0, delta=0.25)
        t0, t1 = self.s["fit_window_s"]
        self.assertLess(t0, t1)
        self.assertGreater(t0, 3.0)
        grown = {round(m["k_per_mm"] * 200): m for m in self.s["modes"]}
        for m, n, _, ton in self.modes:
            self.assertIn(m, grown)
            self.assertAlmostEqual(grown[m]["growth_rate_per_s"], n, delta=0.05 * n, msg=f"mode {m}")
            self.assertAlmostEqual(grown[m]["onset_s"], ton, delta=0.35, msg=f"mode {m}")
        self.assertEqual(set(grown), {m for m, *_ in self.modes})

    def test_viscosities_both_ways(self):
        # Eq. (12) inverted at lambda_c = 66.7 mm with the paper's bed: 1.98 Pa s.
        self.assertAlmostEqual(self.s["eta_from_lambda_pa_s"], 1.982, delta=0.005)
        self.assertGreater(self.s["eta_from_dispersion_fit_pa_s"], 0)

    def test_results_file_layout(self):
        code = f"""
import h5py, json, sys
f = h5py.File({self.out!r}, 'r')
out = dict(kind=f.attrs['kind'], cmd=f.attrs['command_line'], n=len(f['inputs']),
           z=list(f['interface/z_mm'].shape), zu=f['interface/z_mm'].attrs['units'],
           a=list(f['spectra/amplitude_mm'].shape), au=f['spectra/amplitude_mm'].attrs['units'],
           thr=len(f['interface/threshold']), grow=list(f['growth'].keys()),
           theory=list(f['theory'].keys()), ver=f.attrs['toolkit_version'])
print(json.dumps(out))
"""
        p = subprocess.run([PY, "-c", code], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        info = json.loads(p.stdout)
        self.assertEqual(info["kind"], "images")
        self.assertIn("images", info["cmd"])
        self.assertEqual(info["n"], 100)
        self.assertEqual(info["z"], [100, 380])  # 400 px minus 10 px at each wall
        self.assertEqual(info["zu"], "mm")
        self.assertEqual(info["a"][1], 100)
        self.assertEqual(info["thr"], 100)
        self.assertIn("growth_rate_per_s", info["grow"])
        self.assertIn("curve_eq8_fit_n_per_s", info["theory"])

    def test_existing_output_is_not_overwritten(self):
        p = run("images", self.frames, "--px-per-mm", 2, "--fps", 16, "--out", self.out, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--force", p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1)


class ImagesBadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="fingering_images_bad_")
        self.frames = os.path.join(self.tmp, "frames")
        run("synth", "frames", "--out", self.frames, "--frames", 12, "--fps", 4, "--width-px", 208,
            "--height-px", 120, "--px-per-mm", 1, "--quiet")
        self.out = os.path.join(self.tmp, "r.h5")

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
        self.assertEqual([f for f in os.listdir(self.tmp) if f.startswith(".")], [])

    def base(self, frames=None):
        return ["images", frames or self.frames, "--px-per-mm", 1, "--fps", 4, "--out", self.out]

    def test_empty_folder(self):
        empty = os.path.join(self.tmp, "empty")
        os.mkdir(empty)
        self.assert_fails(self.base(empty), "empty")

    def test_corrupt_frame_is_named_and_skip_bad_warns(self):
        bad = os.path.join(self.frames, "frame_0005.png")
        with open(bad, "wb") as f:
            f.write(b"not a png at all")
        self.assert_fails(self.base(), "frame_0005.png", "--skip-bad")
        p = run(*self.base(), "--skip-bad", "--quiet", check=False)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("frame_0005.png", p.stderr)
        self.assertIn("warning", p.stderr)
        self.assertTrue(os.path.exists(self.out))

    def test_frames_of_different_sizes(self):
        run("synth", "frames", "--out", os.path.join(self.tmp, "small"), "--frames", 1,
            "--width-px", 108, "--height-px", 100, "--px-per-mm", 1, "--quiet")
        shutil.copy(os.path.join(self.tmp, "small", "frame_0000.png"),
                    os.path.join(self.frames, "frame_0007.png"))
        self.assert_fails(self.base(), "frame_0007.png", "108x100")

    def test_frame_with_no_interface(self):
        code = f"import numpy, cv2; cv2.imwrite({os.path.join(self.frames, 'frame_0003.png')!r}, numpy.full((120, 208), 220, numpy.uint8))"
        p = subprocess.run([PY, "-c", code], capture_output=True, text=True)
        if p.returncode != 0:  # python3-opencv is a bench dependency; write a PGM-free PNG via the toolkit instead
            self.skipTest("python3-opencv not installed")
        self.assert_fails(self.base(), "frame_0003.png", "no interface")

    def test_wrong_heavy_phase_is_caught_on_the_first_frame(self):
        self.assert_fails(self.base() + ["--heavy", "dark"], "frame_0000.png", "--heavy")

    def test_missing_calibration_and_time_base(self):
        self.assert_fails(["images", self.frames, "--fps", 4, "--out", self.out], "--px-per-mm")
        self.assert_fails(["images", self.frames, "--px-per-mm", 1, "--out", self.out], "--fps")
        self.assert_fails(self.base() + ["--roi", "1,2,3"], "--roi")
        self.assert_fails(self.base() + ["--phi", "1.5"], "phi")
        self.assert_fails(self.base() + ["--fps", "abc"], "--fps")

    def test_timestamps_csv_errors_name_the_line(self):
        csv = os.path.join(self.tmp, "t.csv")
        with open(csv, "w") as f:
            f.write("time_s\n0\n0.25\nabc\n")
        self.assert_fails(["images", self.frames, "--px-per-mm", 1, "--timestamps", csv,
                           "--out", self.out], "t.csv:4")


if __name__ == "__main__":
    unittest.main(verbosity=2)
