"""k_c is an independent mode of the linear regime (docs/theory.md, "Which modes grew, k_c and the
linear regime"): the generated sample read as docs/generator.md's first example says, with no
k cut, gives k_c = 0.03 1/mm, and its harmonic at 0.06 1/mm (n about 3 n of the largest mode,
0.02 1/mm) is labelled so in summary.json, the HDF5 status and the printed report.
"""
import json
import os
import subprocess
import tempfile
import unittest

import h5py

BIN = os.environ["FINGERING_BIN"]
SOURCE = os.environ["FINGERING_SOURCE_DIR"]


class GeneratedSampleKc(unittest.TestCase):
    def test_no_k_cut_gives_the_fundamental_not_its_harmonic(self):
        with tempfile.TemporaryDirectory() as tmp:
            out, summary = os.path.join(tmp, "r.h5"), os.path.join(tmp, "s.json")
            run = subprocess.run(
                [BIN, "dumps", os.path.join(SOURCE, "data_samples/generated/particles.h5"),
                 "--heavy-type", "2", "--light-type", "1", "--out", out, "--summary", summary],
                capture_output=True, text=True, check=True)
            s = json.load(open(summary))
            self.assertAlmostEqual(s["k_c_per_mm"], 0.03, places=9)
            harmonics = [m for m in s["excluded_modes"] if m["status"].startswith("harmonic of")]
            self.assertEqual([round(m["k_per_mm"], 9) for m in harmonics], [0.06])
            self.assertNotIn(0.06, [round(m["k_per_mm"], 9) for m in s["modes"]])
            self.assertIn("harmonic of k = 0.02 1/mm", run.stdout)
            self.assertNotIn("dominant mode constant", run.stdout)
            with h5py.File(out) as f:
                g = f["growth"]
                k = list(g["k_per_mm"][()])
                status = [x.decode() if isinstance(x, bytes) else x for x in g["status"][()]]
                self.assertTrue(status[k.index(min(k, key=lambda v: abs(v - 0.06)))]
                                .startswith("harmonic of k = 0.02"))


if __name__ == "__main__":
    unittest.main()
