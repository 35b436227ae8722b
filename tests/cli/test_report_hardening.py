"""`fingering report` at the edges (issue 10): results files of unknown version or kind, a write
that fails (file-size limit: EFBIG), SIGTERM/SIGINT while the Python child runs. Each must give
one line, exit 2 (130/143 for the signals), no report and no temporary folder, no orphan child.
Needs Debian's python3-h5py to make the odd results files.
"""
import glob
import os
import resource
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

BIN = os.environ["FINGERING_BIN"]
SRC = os.environ.get("FINGERING_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


class ReportHardening(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_report_edges_")
        cls.good = os.path.join(cls.tmp, "good.h5")
        p = subprocess.run([BIN, "images", os.path.join(SRC, "data_samples", "frames"),
                            "--px-per-mm", "2", "--fps", "10", "--roi", "4,0,400,240",
                            "--max-k-per-mm", "0.05", "--out", cls.good, "--quiet"],
                           capture_output=True, text=True)
        assert p.returncode == 0, p.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def assert_nothing_written(self, out):
        self.assertFalse(os.path.exists(out))
        left = glob.glob(os.path.join(self.tmp, "." + os.path.basename(out) + ".*"))
        self.assertEqual(left, [])
        time.sleep(0.2)
        orphans = subprocess.run(["pgrep", "-f", "make_report.py " + self.good],
                                 capture_output=True, text=True).stdout.split()
        self.assertEqual(orphans, [], "the Python child outlived its parent")

    def odd_copy(self, name, attrs):
        import h5py
        path = os.path.join(self.tmp, name)
        shutil.copy(self.good, path)
        with h5py.File(path, "r+") as h:
            for k, v in attrs.items():
                if v is None:
                    del h.attrs[k]
                else:
                    h.attrs[k] = v
        return path

    def test_unknown_version_or_kind_is_one_line_exit_2(self):
        cases = [({"format_version": 0}, "format_version 0 is unknown"),
                 ({"format_version": "1"}, "is not an integer"),
                 ({"format_version": 1.0}, "is not an integer"),
                 ({"format_version": None}, "no root attribute 'format_version'"),
                 ({"format_version": 2}, "written by a newer fingering"),
                 ({"kind": "movies"}, "kind = 'movies' is unknown"),
                 ({"kind": None}, "no root attribute 'kind'")]
        for k, (attrs, words) in enumerate(cases):
            path = self.odd_copy(f"odd{k}.h5", attrs)
            out = os.path.join(self.tmp, f"rep_odd{k}")
            p = subprocess.run([BIN, "report", path, "--out", out, "--quiet"],
                               capture_output=True, text=True)
            lines = p.stderr.strip().splitlines()
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertEqual(len(lines), 1, p.stderr)
            self.assertIn(path, lines[0])
            self.assertIn(words, lines[0])
            self.assert_nothing_written(out)

    def test_failed_write_names_the_report_and_the_os_error(self):
        out = os.path.join(self.tmp, "rep_efbig")
        limit = lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (50_000, 50_000))  # noqa: E731
        p = subprocess.run([BIN, "report", self.good, "--out", out, "--quiet"],
                           capture_output=True, text=True, preexec_fn=limit)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertIn(out, lines[0])
        self.assertIn("File too large", lines[0])
        self.assert_nothing_written(out)

    def test_out_onto_an_input_is_refused(self):
        p = subprocess.run([BIN, "report", self.good, "--out", self.good],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("is also an input", p.stderr)

    def test_signals_stop_the_child_and_leave_nothing(self):
        for sig, code in ((signal.SIGTERM, 143), (signal.SIGINT, 130)):
            for delay in (0.5, 2.0, 4.0):  # the probe, Python start-up and imports, the report
                out = os.path.join(self.tmp, f"rep_sig{sig}_{delay}")
                proc = subprocess.Popen([BIN, "report", self.good, "--out", out, "--quiet"],
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                time.sleep(delay)
                proc.send_signal(sig)
                _, err = proc.communicate(timeout=120)
                if proc.returncode == 0:  # the report was done before the signal came
                    shutil.rmtree(out)
                    continue
                if proc.returncode == -sig:  # before any child started: nothing to stop
                    self.assert_nothing_written(out)
                    continue
                lines = err.strip().splitlines()
                self.assertEqual(proc.returncode, code, err)
                self.assertEqual(len(lines), 1, err)
                self.assertIn("nothing written", lines[0])
                self.assert_nothing_written(out)


if __name__ == "__main__":
    unittest.main()
