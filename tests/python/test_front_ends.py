"""fingering.images / fingering.dumps write what the CLI writes, bit for bit, on the committed
samples (the commands of scripts/run-samples.sh); read_results reads it; errors are InputError
with the CLI's line (run by ctest: python.test_front_ends)."""
import json
import os
import subprocess
import tempfile
import unittest

import h5py
import numpy as np

import fingering

BIN = os.environ["FINGERING_BIN"]
SRC = os.environ["FINGERING_SOURCE_DIR"]
FRAMES = os.path.join(SRC, "data_samples/frames")
LIGGGHTS = os.path.join(SRC, "data_samples/liggghts")

# Provenance that differs between any two runs (when, and the exact command line).
RUN_KEYS = {"created_utc", "command_line", "time_utc", "created", "command"}


def datasets(path):
    """Every dataset of an HDF5 file as {name: array}, and the root attributes but RUN_KEYS."""
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                     if isinstance(obj, h5py.Dataset) else None)
        attrs = {k: v for k, v in f.attrs.items() if k not in RUN_KEYS}
    return out, attrs


class SameFiles(unittest.TestCase):
    def compare(self, cli_h5, cli_json, py_h5, py_json):
        a, a_attrs = datasets(cli_h5)
        b, b_attrs = datasets(py_h5)
        self.assertEqual(sorted(a), sorted(b))
        for name in a:
            if a[name].dtype.kind == "f":
                # Bit for bit, NaN where NaN.
                self.assertEqual(a[name].tobytes(), b[name].tobytes(), name)
            else:
                np.testing.assert_array_equal(a[name], b[name], name)
        self.assertEqual(sorted(a_attrs), sorted(b_attrs))
        for k in a_attrs:
            if k == "summary_json":
                continue  # compared below, without the run's time and command line
            self.assertEqual(a_attrs[k], b_attrs[k], k)
        with open(cli_json) as a_f, open(py_json) as b_f:
            cli, py = json.load(a_f), json.load(b_f)
        for s in (cli, py):
            for k in RUN_KEYS:
                s.pop(k, None)
        # summary.json's provenance: the same toolkit and source, another time and command line.
        a_prov, b_prov = cli.pop("provenance"), py.pop("provenance")
        for k in ("toolkit_version", "source_commit"):
            self.assertEqual(a_prov[k], b_prov[k], k)
        self.assertEqual(cli, py)
        return py

    def test_images_sample(self):
        flags = ["--px-per-mm", "2", "--fps", "10", "--roi", "4,0,400,240",
                 "--max-k-per-mm", "0.05", "--basis", "box"]
        with tempfile.TemporaryDirectory() as tmp:
            c_h5, c_js = os.path.join(tmp, "cli.h5"), os.path.join(tmp, "cli.json")
            subprocess.run([BIN, "images", FRAMES, *flags, "--out", c_h5, "--summary", c_js,
                            "--quiet"], check=True)
            p_h5, p_js = os.path.join(tmp, "py.h5"), os.path.join(tmp, "py.json")
            r = fingering.images(FRAMES, p_h5, p_js, px_per_mm=2, fps=10, roi=(4, 0, 400, 240),
                                 max_k_per_mm=0.05, basis="box")
            summary = self.compare(c_h5, c_js, p_h5, p_js)
            # read_results gives the file's summary and arrays.
            self.assertEqual(r.kind, "images")
            self.assertEqual(r.summary["k_c_per_mm"], summary["k_c_per_mm"])
            self.assertEqual(r.interface["z_mm"].shape,
                             (summary["frames"], len(r.interface["x_mm"])))
            self.assertEqual(r.parameters["basis"], "box")
            # The sample's truth (data_samples/frames/truth.json): its dominant mode is k_c.
            with open(os.path.join(FRAMES, "truth.json")) as f:
                truth = json.load(f)["dominant_mode"]
            self.assertAlmostEqual(summary["k_c_per_mm"], truth["k_per_mm"], places=9)
            self.assertLess(abs(summary["growth_rate_per_s"] - truth["n_per_s"]),
                            4 * summary["growth_rate_stderr_per_s"])

    def test_images_without_out_returns_the_results_in_memory(self):
        r = fingering.images(FRAMES, px_per_mm=2, fps=10, roi=(4, 0, 400, 240),
                             max_k_per_mm=0.05, basis="box")
        self.assertIsNone(r.path)
        self.assertIsNotNone(r.summary["k_c_per_mm"])
        with self.assertRaisesRegex(fingering.InputError, "read into memory"):
            r.dataset("interface/z_mm")

    def test_dumps_liggghts_sample(self):
        with tempfile.TemporaryDirectory() as tmp:
            common = ["--dt", "1e-5",
                      "--contacts", os.path.join(LIGGGHTS, "pair.vibrated.local"),
                      "--contact-layout", "pos id force",
                      "--wall-contacts", os.path.join(LIGGGHTS, "wall.vibrated.local"),
                      "--heavy-type", "2", "--light-type", "1", "--lambda-c-mm", "20"]
            dump = os.path.join(LIGGGHTS, "dump.vibrated.txt")
            c_h5, c_js = os.path.join(tmp, "cli.h5"), os.path.join(tmp, "cli.json")
            subprocess.run([BIN, "dumps", dump, *common, "--out", c_h5, "--summary", c_js,
                            "--quiet"], check=True)
            p_h5, p_js = os.path.join(tmp, "py.h5"), os.path.join(tmp, "py.json")
            r = fingering.dumps(dump, p_h5, p_js, dt=1e-5,
                                contacts=os.path.join(LIGGGHTS, "pair.vibrated.local"),
                                contact_layout="pos id force",
                                wall_contacts=os.path.join(LIGGGHTS, "wall.vibrated.local"),
                                heavy_type=2, light_type=1, lambda_c_mm=20.0)
            self.compare(c_h5, c_js, p_h5, p_js)
            self.assertEqual(r.kind, "dumps")
            self.assertIn("yield", r.groups)


class Errors(unittest.TestCase):
    def test_missing_input_is_the_cli_line(self):
        with tempfile.TemporaryDirectory() as tmp:
            missing = os.path.join(tmp, "nope")
            p = subprocess.run([BIN, "images", missing, "--fps", "10", "--px-per-mm", "2",
                                "--out", os.path.join(tmp, "a.h5")], capture_output=True,
                               text=True)
            self.assertEqual(p.returncode, 2)
            with self.assertRaises(fingering.InputError) as e:
                fingering.images(missing, os.path.join(tmp, "b.h5"), fps=10, px_per_mm=2)
            self.assertEqual("fingering: error: " + str(e.exception), p.stderr.strip())
            self.assertFalse(os.path.exists(os.path.join(tmp, "b.h5")))

    def test_unknown_keyword_is_refused_by_the_cli(self):
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaisesRegex(fingering.InputError, "no-such-flag"):
                fingering.images(FRAMES, os.path.join(tmp, "c.h5"), no_such_flag=1)

    def test_existing_output_needs_force(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "d.h5")
            open(out, "w").close()
            with self.assertRaisesRegex(fingering.InputError, "--force"):
                fingering.images(FRAMES, out, px_per_mm=2, fps=10)

    def test_read_results_refuses_other_files(self):
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaisesRegex(fingering.InputError, "no such file$"):
                fingering.read_results(os.path.join(tmp, "none.h5"))
            text = os.path.join(tmp, "t.h5")
            with open(text, "w") as f:
                f.write("not hdf5\n")
            with self.assertRaisesRegex(fingering.InputError, "^.*t.h5: not an HDF5 results"):
                fingering.read_results(text)

    def test_executable_not_found_is_one_line(self):
        env = dict(os.environ, FINGERING_BIN="/nonexistent/fingering")
        p = subprocess.run([os.environ.get("FINGERING_PYTHON", "/usr/bin/python3"), "-c",
                            "import fingering; fingering.run('--version')"], env=env,
                           capture_output=True, text=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("env FINGERING_BIN: '/nonexistent/fingering' is not an executable file",
                      p.stderr)


if __name__ == "__main__":
    unittest.main()
