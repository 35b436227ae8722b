"""End-to-end tests of `fingering synth frames` (Python 3 standard library only).

The binary comes from the environment variable FINGERING_BIN (set by ctest).
"""
import json
import os
import shutil
import struct
import subprocess
import tempfile
import unittest
import zlib

BIN = os.environ.get("FINGERING_BIN", "fingering")


def run(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=300)


def png_header(path):
    """(width, height, bit depth, colour type) from a PNG's IHDR chunk."""
    with open(path, "rb") as f:
        data = f.read(33)
    if data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR":
        raise AssertionError(f"{path}: not a PNG")
    width, height, depth, colour = struct.unpack(">IIBB", data[16:26])
    return width, height, depth, colour


def png_rows(path):
    """Decoded rows of an 8-bit grey PNG (filter types 0-4), as lists of ints."""
    with open(path, "rb") as f:
        data = f.read()
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length = struct.unpack(">I", data[pos:pos + 4])[0]
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height = struct.unpack(">II", body[:8])
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    rows, prev, stride = [], [0] * width, width + 1
    for r in range(height):
        line = raw[r * stride:(r + 1) * stride]
        ftype, cur = line[0], list(line[1:])
        for i in range(width):
            a = cur[i - 1] if i > 0 else 0
            b = prev[i]
            c = prev[i - 1] if i > 0 else 0
            if ftype == 1:
                cur[i] = (cur[i] + a) & 255
            elif ftype == 2:
                cur[i] = (cur[i] + b) & 255
            elif ftype == 3:
                cur[i] = (cur[i] + (a + b) // 2) & 255
            elif ftype == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[i] = (cur[i] + pred) & 255
        rows.append(cur)
        prev = cur
    return rows


class SynthFramesTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="fingering_cli_synth_")
        self.out = os.path.join(self.tmp, "frames")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def synth(self, *extra, out=None):
        return run("synth", "frames", "--out", out or self.out, "--frames", "6", "--fps", "25",
                   "--width-px", "208", "--height-px", "120", "--px-per-mm", "2", "--quiet",
                   *extra)

    def assert_bad(self, result, flag):
        self.assertEqual(result.returncode, 2, result.stderr)
        lines = result.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, result.stderr)
        self.assertIn(flag, lines[0])
        self.assertTrue(lines[0].startswith("fingering: error: "), lines[0])

    def test_wall_modes_and_correlated_fluctuations(self):
        r = self.synth("--seed", "2", "--modes", "w5:1.5:0.004:0.3,3:1.7:0.003:0.3",
                       "--fluct-mm", "0.3", "--fluct-tau-s", "0.4", "--fluct-modes", "10")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.out, "truth.json")) as f:
            truth = json.load(f)
        wall, box = truth["modes"]
        # A wall mode cos(5 pi x / L) has k = 5 / (2 L); a box mode k = m / L (L = 100 mm).
        self.assertTrue(wall["wall"])
        self.assertAlmostEqual(wall["k_per_mm"], 5 / 200.0)
        self.assertAlmostEqual(wall["wavelength_mm"], 40.0)
        self.assertFalse(box["wall"])
        self.assertAlmostEqual(box["k_per_mm"], 3 / 100.0)
        self.assertEqual(truth["fluctuations"], {"rms_mm": 0.3, "tau_s": 0.4, "wall_modes": 10})
        self.assert_bad(self.synth("--fluct-mm", "-1", "--force"), "--fluct-mm")
        self.assert_bad(self.synth("--fluct-tau-s", "-0.5", "--force"), "--fluct-tau-s")
        self.assert_bad(self.synth("--fluct-modes", "0", "--force"), "--fluct-modes")

    def test_writes_frames_and_truth(self):
        r = self.synth("--seed", "7")
        self.assertEqual(r.returncode, 0, r.stderr)
        files = sorted(os.listdir(self.out))
        self.assertEqual(files, [f"frame_{i:04d}.png" for i in range(6)] + ["truth.json"])
        self.assertEqual(png_header(os.path.join(self.out, "frame_0003.png")), (208, 120, 8, 0))
        with open(os.path.join(self.out, "truth.json")) as f:
            truth = json.load(f)
        self.assertEqual(truth["format"], "fingering-synth-truth")
        self.assertEqual(truth["frame_count"], 6)
        self.assertEqual([fr["file"] for fr in truth["frames"]], files[:6])
        self.assertAlmostEqual(truth["frames"][5]["t_s"], 5 / 25)
        geo = truth["geometry"]
        self.assertEqual(geo["box_roi_px"], [4, 0, 200, 120])
        self.assertAlmostEqual(geo["box_width_mm"], 100.0)
        self.assertAlmostEqual(geo["px_per_mm"], 2.0)
        # The grains move with the interface (docs/imaging.md, "Grain texture").
        self.assertTrue(truth["particles"]["texture"].startswith("advected"))
        # Default modes: wall modes w3, w4, w6..w12 (a bed between side walls), w6 (k = 3 / L)
        # fastest at 1.7/s with its onset at 3 s; k = m / 2L.
        self.assertEqual(truth["basis"], "wall")
        self.assertIn("--basis wall", truth["command"])
        modes = truth["modes"]
        self.assertEqual([m["m"] for m in modes], [3, 4, 6, 8, 10, 12])
        self.assertTrue(all(m["wall"] for m in modes))
        fastest = max(modes, key=lambda m: m["n_per_s"])
        self.assertEqual(fastest["m"], 6)
        self.assertAlmostEqual(fastest["n_per_s"], 1.7)
        self.assertAlmostEqual(fastest["onset_s"], 3.0)
        for m in modes:
            self.assertAlmostEqual(m["k_per_mm"], m["m"] / 200.0)
            # The onset is where the plateau meets the exponential.
            self.assertAlmostEqual(m["A0_mm"] * 2.718281828459045 ** (m["n_per_s"] * m["onset_s"]),
                                   m["plateau_mm"], places=9)

    def test_frames_show_heavy_bright_on_top_and_dark_walls(self):
        r = self.synth()
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = png_rows(os.path.join(self.out, "frame_0000.png"))
        top = [v for row in rows[:20] for v in row[20:188]]
        bottom = [v for row in rows[-20:] for v in row[20:188]]
        wall = [v for row in rows for v in row[:4]]
        self.assertGreater(sum(top) / len(top), 150)
        self.assertLess(sum(bottom) / len(bottom), 80)
        self.assertLess(sum(wall) / len(wall), 30)

    def test_same_seed_same_frames(self):
        other = os.path.join(self.tmp, "again")
        self.assertEqual(self.synth("--seed", "3").returncode, 0)
        self.assertEqual(self.synth("--seed", "3", "--threads", "1", out=other).returncode, 0)
        for name in ("frame_0002.png", "truth.json"):
            with open(os.path.join(self.out, name), "rb") as a, \
                    open(os.path.join(other, name), "rb") as b:
                if name == "truth.json":
                    ja, jb = json.load(a), json.load(b)
                    ja.pop("command"), jb.pop("command")
                    self.assertEqual(ja, jb)
                else:
                    self.assertEqual(a.read(), b.read())

    def test_custom_modes_sixteen_bit_tiff_and_overhang(self):
        r = self.synth("--modes", "3:1.7:0.001:0.2,4.5:1.2:0.002:0.1:0.5", "--bit-depth", "16",
                       "--format", "tiff", "--overhang")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.exists(os.path.join(self.out, "frame_0005.tiff")))
        with open(os.path.join(self.out, "truth.json")) as f:
            truth = json.load(f)
        self.assertEqual(truth["bit_depth"], 16)
        self.assertTrue(truth["overhang"])
        self.assertEqual([m["m"] for m in truth["modes"]], [3, 4.5])
        self.assertAlmostEqual(truth["modes"][1]["phase_rad"], 0.5)
        self.assertAlmostEqual(truth["modes"][1]["A0_mm"], 0.002)
        self.assertAlmostEqual(truth["modes"][0]["onset_s"], __import__("math").log(200) / 1.7)

    def test_refuses_non_empty_folder_without_force(self):
        self.assertEqual(self.synth().returncode, 0)
        r = self.synth()
        self.assert_bad(r, "--out")
        self.assertIn("--force", r.stderr)
        r = self.synth("--force", "--format", "bmp")
        self.assertEqual(r.returncode, 0, r.stderr)
        files = sorted(os.listdir(self.out))
        self.assertEqual(files, [f"frame_{i:04d}.bmp" for i in range(6)] + ["truth.json"])

    def test_bad_flags_exit_2_with_one_line(self):
        self.assert_bad(self.synth("--bit-depth", "12"), "--bit-depth")
        self.assert_bad(self.synth("--format", "gif"), "--format")
        self.assert_bad(self.synth("--format", "jpg", "--bit-depth", "16"), "--bit-depth")
        self.assert_bad(self.synth("--modes", "3:1.7:0.001"), "--modes entry 1")
        self.assert_bad(self.synth("--modes", "3:1.7:0.001:0.2,x:1:1:1"), "--modes entry 2")
        self.assert_bad(self.synth("--modes", "3:1.7:0:0.2"), "--modes entry 1")
        self.assert_bad(self.synth("--fps", "0"), "--fps")
        self.assert_bad(self.synth("--px-per-mm", "-1"), "--px-per-mm")
        self.assert_bad(self.synth("--heavy", "grey"), "--heavy")
        self.assert_bad(self.synth("--frames", "many"), "--frames")
        self.assert_bad(run("synth", "frames", "--frames", "3"), "--out")
        missing_parent = os.path.join(self.tmp, "no", "such", "dir")
        self.assert_bad(self.synth(out=missing_parent), "--out")
        self.assertFalse(os.path.exists(self.out))  # nothing written for bad flags


class DefaultsAgreeTest(unittest.TestCase):
    """`synth frames` defaults -> `images` defaults recover the truth (issue 19, item 1): the
    default interface is a bed between side walls, in the wall basis `images` analyses by
    default. The frames are drawn at 2 px/mm (408 x 320 px) instead of 4 px/mm to keep the test
    fast; the interface (modes, rates, onsets, plateaus, L = 200 mm, 160 mm high) is the
    default's."""

    SEEDS = (1, 2, 3)

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_cli_defaults_")
        cls.runs = {}
        for seed in cls.SEEDS:
            cls.runs[seed] = cls.analyse(cls.synthesise(f"wall{seed}", "--seed", seed))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def synthesise(cls, name, *extra):
        frames = os.path.join(cls.tmp, name)
        r = run("synth", "frames", "--out", frames, "--width-px", "408", "--height-px", "320",
                "--px-per-mm", "2", *map(str, extra), "--quiet")
        assert r.returncode == 0, r.stderr
        return frames

    @classmethod
    def analyse(cls, frames, *extra):
        summary = frames + ".json"
        r = run("images", frames, "--px-per-mm", "2", "--fps", "25", "--roi", "4,0,400,320",
                *extra, "--out", frames + ".h5", "--summary", summary, "--quiet", "--force")
        assert r.returncode == 0, r.stderr
        with open(summary) as f, open(os.path.join(frames, "truth.json")) as t:
            return json.load(f), json.load(t), r.stderr

    def test_truth_says_wall_and_images_recovers_it(self):
        resolved = 0
        for seed, (s, truth, stderr) in self.runs.items():
            with self.subTest(seed=seed):
                self.assertEqual(truth["basis"], "wall")
                self.assertTrue(all(m["wall"] for m in truth["modes"]))
                self.assertEqual(s["spectrum_basis_name"], "wall")
                true_k = {round(m["k_per_mm"], 9): m for m in truth["modes"]}
                grown = [round(m["k_per_mm"], 9) for m in s["modes"]]
                # No false grown modes: every mode that grew is one of the truth's ...
                self.assertEqual([k for k in grown if k not in true_k], [], grown)
                # ... and k_c is the truth's fastest mode, its rate within 3 s.e.
                self.assertAlmostEqual(s["k_c_per_mm"], truth["dominant_mode"]["k_per_mm"], 9)
                self.assertLess(abs(s["growth_rate_per_s"] - truth["dominant_mode"]["n_per_s"]),
                                3 * s["growth_rate_stderr_per_s"])
                # The onset (docs/theory.md, G7, G8) within 2 s.e. of the truth's 3.00 s,
                # resolved or not: the grains move with the interface, so the detection error is
                # frozen in the material and the measured plateau is the truth's (seeds 1-3:
                # 2.967 +- 0.030, 2.975 +- 0.031, 2.995 +- 0.031 s; before, with the texture fixed
                # in the frame, 3.23, 3.16, 3.03 s, up to 8 s.e. late). Flagged an upper bound
                # where the rates' pooled noise of the growth (rho 0.93-0.95, slow: b/g < 8) is
                # not rejected by the plateau's own frames, which leaves the coherent plateau
                # unresolved (seeds 1, 2); seed 3's plateau frames reject it (their noise is
                # white), so its onset is resolved, 2.965 +- 0.082 s (docs/calibration.md,
                # "Rendered frames").
                true_onset = truth["modes"][truth["dominant_mode"]["index"]]["onset_s"]
                what = (s["onset_s"], s["onset_stderr_s"], s["onset_note"])
                self.assertLess(abs(s["onset_s"] - true_onset), 2 * s["onset_stderr_s"], what)
                if s["onset_note"]:
                    self.assertIn("upper bound", s["onset_note"])
                else:
                    self.assertGreater(s["frozen_floor_mm"], 0, what)
                    resolved += 1
                self.assertNotIn("warning", stderr)
        # At least one of the three resolved (seed 3; before the plateau's own noise model none).
        self.assertGreaterEqual(resolved, 1)

    def test_the_other_basis_is_named_in_one_warning_line(self):
        # The wall frames analysed as periodic: w3 leaks into every box mode.
        frames = os.path.join(self.tmp, "wall1")
        _, _, stderr = self.analyse(frames, "--basis", "box")
        lines = [ln for ln in stderr.splitlines() if "basis" in ln]
        self.assertEqual(len(lines), 1, stderr)
        self.assertIn("side-wall modes", lines[0])
        self.assertTrue(lines[0].endswith("analyse with --basis wall"), lines[0])
        # Box frames (synth --basis box, the old default) in the default wall basis: the issue's
        # "modes that grew 13"; now one warning naming --basis box, and with it the truth.
        box = self.synthesise("box1", "--basis", "box")
        s, truth, stderr = self.analyse(box)
        self.assertEqual(truth["basis"], "box")
        lines = [ln for ln in stderr.splitlines() if "basis" in ln]
        self.assertEqual(len(lines), 1, stderr)
        self.assertIn("looks periodic", lines[0])
        self.assertTrue(lines[0].endswith("analyse with --basis box"), lines[0])
        s, _, stderr = self.analyse(box, "--basis", "box")
        self.assertNotIn("warning", stderr)
        true_k = {round(m["k_per_mm"], 9) for m in truth["modes"]}
        self.assertEqual([m["k_per_mm"] for m in s["modes"]
                          if round(m["k_per_mm"], 9) not in true_k], [])
        self.assertAlmostEqual(s["k_c_per_mm"], truth["dominant_mode"]["k_per_mm"], 9)

    def test_basis_with_modes_is_refused(self):
        r = run("synth", "frames", "--out", os.path.join(self.tmp, "x"), "--basis", "box",
                "--modes", "3:1.7:0.001:0.2", "--quiet")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--basis", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x")))


if __name__ == "__main__":
    unittest.main()
