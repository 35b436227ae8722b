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

    def test_a_fifo_is_refused_by_its_type_and_never_read(self):
        """Issue 23 #9: a FIFO given as the results file, or named by a frame_files entry, hung
        the report (the open blocks until a writer comes). Now one line, exit 2, for the input;
        the frame is not found (its figure drawn without it), exit 0; both in seconds."""
        import h5py
        fifo = os.path.join(self.tmp, "pipe.h5")
        os.mkfifo(fifo)
        out = os.path.join(self.tmp, "rep_fifo")
        p = subprocess.run([BIN, "report", fifo, "--out", out, "--quiet"],
                           capture_output=True, text=True, timeout=60)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertIn(fifo + ": is a FIFO (named pipe), not a regular file", lines[0])
        self.assert_nothing_written(out)
        frame = os.path.join(self.tmp, "frame_pipe.jpg")
        os.mkfifo(frame)
        path = os.path.join(self.tmp, "frames_fifo.h5")
        shutil.copy(self.good, path)
        with h5py.File(path, "r+") as h:
            n = h["interface/frame_files"].shape[0]
            del h["interface/frame_files"]
            h["interface"].create_dataset("frame_files", data=[frame.encode()] * n)
        out = os.path.join(self.tmp, "rep_frame_fifo")
        p = subprocess.run([BIN, "report", path, "--out", out, "--quiet"],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "index.html")))

    def test_a_corrupt_structure_is_never_an_internal_error(self):
        """Issue 23 #9: groups and datasets of the wrong type or shape (a group made a dataset,
        strings for numbers, a 0-d or compound dataset, a dangling external link) are notes in
        the report or one line with exit 2, never exit 1."""
        import h5py
        import numpy as np

        def replace(group, name, **kw):
            del group[name]
            group.create_dataset(name, **kw)

        def external(group, name):
            del group[name]
            group[name] = h5py.ExternalLink("nowhere.h5", "/x")

        cases = {
            "growth_a_dataset": lambda f: (f.__delitem__("growth"),
                                           f.create_dataset("growth", data=np.zeros(3))),
            "z_strings": lambda f: replace(f["interface"], "z_mm", data=np.array([b"x"] * 5)),
            "time_2d": lambda f: replace(f["interface"], "time_s", data=np.zeros((3, 3))),
            "k_a_group": lambda f: (f["spectra"].__delitem__("k_per_mm"),
                                    f["spectra"].create_group("k_per_mm")),
            "status_empty": lambda f: replace(f["growth"], "status", data=h5py.Empty("f8")),
            "rates_compound": lambda f: replace(
                f["growth"], "growth_rate_per_s",
                data=np.zeros(20, dtype=[("a", "f8"), ("b", "i4")])),
            "z_external": lambda f: external(f["interface"], "z_mm"),
            "summary_a_list": lambda f: f.attrs.__setitem__("summary_json", "[1, 2]"),
        }
        for name, mutate in cases.items():
            path = os.path.join(self.tmp, f"corrupt_{name}.h5")
            shutil.copy(self.good, path)
            with h5py.File(path, "r+") as h:
                mutate(h)
            out = os.path.join(self.tmp, f"rep_corrupt_{name}")
            p = subprocess.run([BIN, "report", path, "--out", out, "--quiet"],
                               capture_output=True, text=True, timeout=300)
            self.assertIn(p.returncode, (0, 2), f"{name}: {p.stderr}")
            self.assertNotIn("internal error", p.stderr, name)
            if p.returncode == 2:
                self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            else:  # failed figures: one warning line for all of them (--quiet), with a reason
                warnings = [l for l in p.stderr.splitlines()
                            if l.strip() and not l.startswith("report: ")]
                self.assertLessEqual(len(warnings), 1, f"{name}: {p.stderr}")
                if warnings:
                    self.assertRegex(warnings[0], r"^warning: \d+ figure\(s\) failed: .*\(first: ",
                                     name)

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

    def start_paused(self, out, phase):
        """`fingering report` stopped at PHASE by the scripts' test hook (check_deps.test_pause):
        returns once the scripts say they are there, so no sleep guesses how fast the machine is.
        Phases: "probe" (the import probe run by fingering), "imports" (make_report.py before
        its imports), "report" (inside the report, its temporary folder made)."""
        ready = os.path.join(self.tmp, f"ready_{os.path.basename(out)}")
        env = dict(os.environ, FINGERING_REPORT_TEST_PAUSE=phase, FINGERING_REPORT_TEST_READY=ready)
        proc = subprocess.Popen([BIN, "report", self.good, "--out", out, "--quiet"], env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 300  # a bound on a hang, not a guess of the speed
        while not os.path.exists(ready):
            if proc.poll() is not None:
                self.fail(f"{phase}: exited {proc.returncode} before the pause: "
                          f"{proc.stderr.read()}")
            if time.monotonic() > deadline:
                proc.kill()
                self.fail(f"{phase}: never reached")
            time.sleep(0.02)
        return proc

    def test_signals_stop_the_child_and_leave_nothing(self):
        for sig, code in ((signal.SIGTERM, 143), (signal.SIGINT, 130)):
            for phase in ("probe", "imports", "report"):
                with self.subTest(signal=sig, phase=phase):
                    out = os.path.join(self.tmp, f"rep_sig{int(sig)}_{phase}")
                    proc = self.start_paused(out, phase)
                    proc.send_signal(sig)
                    _, err = proc.communicate(timeout=300)
                    lines = err.strip().splitlines()
                    self.assertEqual(proc.returncode, code, err)
                    self.assertEqual(len(lines), 1, err)
                    self.assertIn("nothing written", lines[0])
                    self.assert_nothing_written(out)

    def test_sigkill_of_the_parent_stops_the_child(self):
        # SIGKILL cannot be forwarded: the child learns it from PR_SET_PDEATHSIG (SIGTERM), removes
        # its temporary folder and writes no report.
        out = os.path.join(self.tmp, "rep_sigkill")
        proc = self.start_paused(out, "report")
        self.assertTrue(glob.glob(os.path.join(self.tmp, ".rep_sigkill.tmp-*")))
        proc.kill()
        proc.communicate(timeout=60)
        deadline = time.monotonic() + 120
        while subprocess.run(["pgrep", "-f", "make_report.py " + self.good],
                             capture_output=True).returncode == 0:
            self.assertLess(time.monotonic(), deadline, "the Python child outlived its parent")
            time.sleep(0.05)
        self.assert_nothing_written(out)

    def test_a_signal_inside_an_extension_import_is_not_a_missing_package(self):
        # The bug of issue 18: SIGTERM landed while numpy's C extension initialised; the handler's
        # exception came out of numpy as an ImportError, and the probe reported numpy missing
        # (exit 2). A stand-in numpy does just that: it signals itself and turns whatever comes
        # out into an ImportError, as an extension's init does.
        fake = os.path.join(self.tmp, "fake_numpy")
        os.makedirs(os.path.join(fake, "numpy"), exist_ok=True)
        with open(os.path.join(fake, "numpy", "__init__.py"), "w") as fh:
            fh.write("import os, signal, time\n"
                     "try:\n"
                     "    os.kill(os.getpid(), signal.SIGTERM)\n"
                     "    time.sleep(0.2)\n"
                     "except BaseException:\n"
                     "    raise ImportError('\\n\\nIMPORTANT: PLEASE READ THIS')\n")
        out = os.path.join(self.tmp, "rep_ext")
        env = dict(os.environ, PYTHONPATH=fake)
        p = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts", "report",
                                                             "make_report.py"),
                            self.good, "--out", out, "--quiet"],
                           env=env, capture_output=True, text=True, timeout=300)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(p.returncode, 143, p.stderr)
        self.assertEqual(lines, ["fingering: error: terminated; nothing written"])
        self.assert_nothing_written(out)

    def test_not_a_python_is_one_line(self):
        out = os.path.join(self.tmp, "rep_sh")
        p = subprocess.run([BIN, "report", self.good, "--out", out, "--python", "/bin/sh"],
                           capture_output=True, text=True)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertIn("/bin/sh", lines[0])
        self.assertIn("import probe", lines[0])
        self.assert_nothing_written(out)


if __name__ == "__main__":
    unittest.main()
