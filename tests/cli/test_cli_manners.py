"""The CLI's manners (issue 22): --help shows numbers as NUMBER and choices as their words (no
CLI11 internals such as TEXT for a number or ENUM:value in {bright->0,dark->1}), a mistyped flag
or subcommand gets the nearest one, `fingering help [subcommand]` works, and progress in a batch
job (stderr not a terminal) comes as whole lines, never as a bar."""
import os
import re
import subprocess
import tempfile
import shutil
import unittest

BIN = os.environ["FINGERING_BIN"]
SOURCE = os.environ["FINGERING_SOURCE_DIR"]


def run(*args):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=600)


def subcommands():
    """Every subcommand path, from `fingering --help` down."""
    paths = []

    def walk(path):
        text = run(*path, "--help").stdout
        block = text.split("Subcommands:", 1)
        if len(block) < 2:
            return
        for line in block[1].splitlines():
            m = re.match(r"^  (\S+)\s", line)
            if m and m.group(1) != "help":
                paths.append(path + [m.group(1)])
                walk(path + [m.group(1)])

    walk([])
    return paths


class Help(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.paths = subcommands()

    def test_every_subcommand_is_found(self):
        names = [" ".join(p) for p in self.paths]
        for expected in ["images", "dumps", "theory dispersion", "simulate fluidisation", "render"]:
            self.assertIn(expected, names)

    def test_no_cli11_internals_in_any_help(self):
        for path in self.paths:
            text = run(*path, "--help").stdout
            for leak in ["ENUM", "value in {", "->0", "->1", "FLOAT", "UINT"]:
                self.assertNotIn(leak, text, f"{' '.join(path)} --help shows {leak!r}")
            # A flag with a numeric default is a NUMBER or INT, never TEXT.
            for line in text.splitlines():
                m = re.match(r"^\s+(--[\w-]+) TEXT \(default ([-+0-9.eE]+)\)", line)
                self.assertIsNone(m, f"{' '.join(path)}: {line.strip()}")

    def test_numbers_and_choices_read_as_such(self):
        dumps = run("dumps", "--help").stdout
        self.assertRegex(dumps, r"--dt NUMBER ")
        self.assertRegex(dumps, r"--interface \{particles,render\} \(default render\)")
        self.assertRegex(dumps, r"--cg-kernel \{gaussian,heaviside,lucy\} \(default heaviside\)")
        self.assertRegex(dumps, r"--progress \{auto,bar,lines,none\} \(default auto\)")
        self.assertRegex(dumps, r"--units STYLE ")
        self.assertRegex(run("images", "--help").stdout, r"--heavy \{bright,dark\} \(default bright\)")
        theory = run("theory", "dispersion", "--help").stdout
        self.assertRegex(theory, r"--eta NUMBER ")
        self.assertRegex(theory, r"--rho-heavy NUMBER \(default 6000\)")
        self.assertRegex(run("theory", "viscosity", "--help").stdout, r"--lambda-mm NUMBER REQUIRED")

    def test_help_subcommand_equals_dash_dash_help(self):
        for path in (["dumps"], ["theory", "dispersion"], ["simulate", "fluidisation"]):
            p = run("help", *path)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertEqual(p.stdout, run(*path, "--help").stdout)
            self.assertIn("Usage: fingering " + " ".join(path), p.stdout)
        top = run("help")
        self.assertEqual(top.returncode, 0, top.stderr)
        self.assertEqual(top.stdout, run("--help").stdout)

    def test_help_for_an_unknown_subcommand(self):
        p = run("help", "dumsp")
        self.assertEqual(p.returncode, 2)
        self.assertEqual(p.stderr.count("\n"), 1, p.stderr)
        self.assertIn("help dumsp: no such subcommand (did you mean 'dumps'?)", p.stderr)
        p = run("help", "theory", "viscocity")
        self.assertEqual(p.returncode, 2)
        self.assertIn("no such subcommand of theory (did you mean 'viscosity'?)", p.stderr)


class DidYouMean(unittest.TestCase):
    def one_line(self, p):
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr.count("\n"), 1, p.stderr)
        return p.stderr

    def test_mistyped_flag(self):
        frames = os.path.join(SOURCE, "data_samples", "frames")
        err = self.one_line(run("images", frames, "--fsp", 50, "--out", "x.h5"))
        self.assertIn("images: unknown flag '--fsp' (did you mean '--fps'?)", err)
        # Even where a required flag is missing too: the typo is why.
        err = self.one_line(run("images", frames, "--px-per-mm", 2, "--fps", 50, "--ot", "x.h5"))
        self.assertIn("unknown flag '--ot' (did you mean '--out'?)", err)
        err = self.one_line(run("dumps", "x", "--heavy-typ", 2, "--out", "x.h5"))
        self.assertIn("did you mean '--heavy-type'?", err)
        err = self.one_line(run("theory", "dispersion", "--eta-hevy", 1))
        self.assertIn("dispersion: unknown flag '--eta-hevy' (did you mean '--eta-heavy'?)", err)

    def test_mistyped_subcommand(self):
        err = self.one_line(run("imgaes"))
        self.assertIn("unknown subcommand 'imgaes' (did you mean 'images'?)", err)
        err = self.one_line(run("dumsp", "file"))
        self.assertIn("(did you mean 'dumps'?)", err)

    def test_nothing_close_gets_no_guess(self):
        err = self.one_line(run("images", "x", "--zzzzzzzz", 1))
        self.assertIn("unknown flag '--zzzzzzzz'", err)
        self.assertNotIn("did you mean", err)


class BatchProgress(unittest.TestCase):
    """Progress on a pipe: lines mode. A run short enough to finish within the 10 s interval
    prints no progress; --progress bar draws the bar even on a pipe (with \\r); none is silent.
    What is checked is the form, never a duration."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_progress_")
        cls.dump = os.path.join(SOURCE, "data_samples", "liggghts", "dump.vibrated.txt")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def dumps(self, *extra):
        return run("dumps", self.dump, "--dt", "1e-5", "--heavy-type", 2, "--light-type", 1,
                   "--lambda-c-mm", 20, "--out", os.path.join(self.tmp, "d.h5"), "--force", *extra)

    def test_bar_on_request_counts_snapshots_without_a_fake_total(self):
        # Bytes: text mode would turn the bar's \r into \n.
        raw = subprocess.run([BIN, "dumps", self.dump, "--dt", "1e-5", "--heavy-type", "2",
                              "--light-type", "1", "--lambda-c-mm", "20", "--out",
                              os.path.join(self.tmp, "d.h5"), "--force", "--progress", "bar"],
                             capture_output=True, timeout=600)
        self.assertEqual(raw.returncode, 0, raw.stderr)
        self.assertIn(b"\rsnapshots 5, ", raw.stderr)
        p = self.dumps("--progress", "bar")
        # Issue 22: the unknown total read "22/0 ... ETA 0.0 s".
        self.assertNotIn("/0", p.stderr)
        self.assertNotIn("ETA", p.stderr)

    def test_lines_and_none_never_draw_a_bar(self):
        for mode in ("auto", "lines", "none"):
            p = self.dumps("--progress", mode)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertNotIn("\r", p.stderr, mode)
            for line in p.stderr.splitlines():
                self.assertTrue(line.startswith("fingering: "), line)
        p = self.dumps("--progress", "none")
        self.assertNotIn("snapshots", p.stderr)

    def test_bad_progress_word(self):
        p = self.dumps("--progress", "fancy")
        self.assertEqual(p.returncode, 2)
        self.assertEqual(p.stderr.count("\n"), 1, p.stderr)
        self.assertIn("--progress", p.stderr)


if __name__ == "__main__":
    unittest.main()
