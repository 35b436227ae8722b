"""The paper workflow in one command (issue 21): scripts/reproduce-paper.sh --scale tiny end to end
(every rule: simulate, dumps, render + images, ensemble, one report per series, compare), a
second invocation that does nothing, the resume step, and the front door's bad input (one line,
exit 2, nothing started). Needs Debian's snakemake (scripts/setup.sh installs it)."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

BIN = os.environ["FINGERING_BIN"]
SOURCE = os.environ["FINGERING_SOURCE_DIR"]
FRONT = os.path.join(SOURCE, "scripts", "reproduce-paper.sh")
STEP = os.path.join(SOURCE, "workflows", "paper", "scripts", "step.py")
FIGURES = ("4", "5", "7", "8a", "10", "12", "B", "C1")
ROW_KEYS = {"x_name", "x", "quantity", "paper", "paper_uncertainty", "paper_source", "fingering",
            "fingering_se", "fingering_se_kind", "replicates", "replicates_with_growth", "verdict"}


def front(*args, env=None):
    e = dict(os.environ, FINGERING_BIN=BIN, **(env or {}))
    return subprocess.run(["bash", FRONT, *args], capture_output=True, text=True, env=e,
                          timeout=3000)


class ReproducePaperTiny(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_reproduce_")
        cls.out = os.path.join(cls.tmp, "tiny")
        cls.first = front("--scale", "tiny", "--out", cls.out, "--cores", "2", "--", "--quiet")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_every_rule_ran_and_the_json_has_every_figure(self):
        self.assertEqual(self.first.returncode, 0, self.first.stderr[-3000:])
        with open(os.path.join(self.out, "paper_comparison.json")) as f:
            c = json.load(f)
        self.assertEqual(c["format"], "fingering-paper-comparison")
        self.assertEqual(c["scale"], "tiny")
        self.assertEqual(set(c["figures"]), set(FIGURES))
        for fig in FIGURES:
            for row in c["figures"][fig]["points"]:
                self.assertEqual(set(row), ROW_KEYS, fig)
                self.assertTrue(row["verdict"], fig)
        # Fig. 8a's points are the paper's three frictions, each run with both seeds.
        rows = c["figures"]["8a"]["points"]
        self.assertEqual([r["x"] for r in rows], [0.0, 0.1, 0.3])
        self.assertTrue(all(r["replicates"] == 2 for r in rows))
        self.assertEqual(c["figures"]["12"]["points"][0]["paper"], 15.7)
        for series in ("base", "friction", "restitution", "width"):
            self.assertTrue(os.path.exists(os.path.join(self.out, "report", series, "index.html")))
        with open(os.path.join(self.out, "report", "index.html"), encoding="utf-8") as f:
            page = f.read()
        self.assertIn("Fig. 8a", page)
        self.assertIn("friction/index.html", page)
        # The two front ends on the base run.
        self.assertIn("images", c["cross_check"])

    def test_a_second_invocation_does_nothing(self):
        self.assertEqual(self.first.returncode, 0, self.first.stderr[-3000:])
        path = os.path.join(self.out, "paper_comparison.json")
        before = os.stat(path).st_mtime_ns
        p = front("--scale", "tiny", "--out", self.out, "--cores", "2")
        self.assertEqual(p.returncode, 0, p.stderr[-3000:])
        self.assertIn("Nothing to be done", p.stdout + p.stderr)
        self.assertEqual(os.stat(path).st_mtime_ns, before)
        # --dry-run lists what is left: nothing.
        p = front("--scale", "tiny", "--out", self.out, "--", "--dry-run")
        self.assertEqual(p.returncode, 0, p.stderr[-3000:])
        self.assertIn("Nothing to be done", p.stdout + p.stderr)

    def test_another_scale_in_the_same_folder_is_refused(self):
        self.assertEqual(self.first.returncode, 0, self.first.stderr[-3000:])
        p = front("--scale", "small", "--out", self.out)
        self.assertEqual(p.returncode, 2)
        self.assertEqual(p.stderr.count("\n"), 1, p.stderr)
        self.assertIn("was made with --scale tiny", p.stderr)


class ReproducePaperBadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="fingering_reproduce_bad_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assert_refused(self, p, words, out=None):
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr.count("\n"), 1, p.stderr)
        self.assertIn(words, p.stderr)
        if out is not None:
            self.assertFalse(os.path.exists(out), "something was started")

    def test_one_line_and_nothing_started(self):
        out = os.path.join(self.tmp, "x")
        self.assert_refused(front("--scale", "huge", "--out", out), "'huge' is unknown", out)
        self.assert_refused(front("--out", out), "--scale is required", out)
        self.assert_refused(front("--scale", "tiny"), "--out DIR is required")
        self.assert_refused(front("--scale", "tiny", "--out", out, "--bogus"), "unknown argument",
                            out)
        self.assert_refused(front("--scale", "tiny", "--out", out,
                                  env={"SNAKEMAKE": "/nonexistent/snakemake"}),
                            "snakemake is not installed", out)
        self.assert_refused(front("--scale", "tiny", "--out", out, "--slurm",
                                  env={"SBATCH": "/nonexistent/sbatch"}),
                            "sbatch is not on PATH", out)

    def test_a_folder_of_other_parameters_or_not_ours_is_refused(self):
        other = os.path.join(self.tmp, "other")
        os.makedirs(other)
        with open(os.path.join(other, ".reproduce-paper"), "w") as f:
            f.write("tiny 0123456789abcdef\n")
        self.assert_refused(front("--scale", "tiny", "--out", other), "other parameters")
        self.assertEqual(os.listdir(other), [".reproduce-paper"])
        foreign = os.path.join(self.tmp, "foreign")
        os.makedirs(foreign)
        open(os.path.join(foreign, "thesis.tex"), "w").close()
        self.assert_refused(front("--scale", "tiny", "--out", foreign), "not made by")
        self.assertEqual(os.listdir(foreign), ["thesis.tex"])


class StepResumes(unittest.TestCase):
    """The simulate step: a complete run is left alone, one with a checkpoint is resumed, one
    killed before its first checkpoint starts again (with --force). A stand-in executable
    records what it was asked."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="fingering_step_")
        self.fake = os.path.join(self.tmp, "fake-fingering")
        self.calls = os.path.join(self.tmp, "calls")
        with open(self.fake, "w") as f:
            f.write(f"#!/bin/sh\necho \"$@\" >> {self.calls}\n")
        os.chmod(self.fake, 0o755)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def step(self, run):
        subprocess.run(["/usr/bin/python3", STEP, "simulate", "--bin", self.fake, "--out", run,
                        "--preset", "small", "--set", "seed=2"], check=True, capture_output=True)
        with open(self.calls) as f:
            return f.read().splitlines()[-1]

    def test_resume_restart_or_leave(self):
        run = os.path.join(self.tmp, "run")
        self.assertEqual(self.step(run), f"simulate --out {run} --quiet --preset small --set seed=2")
        os.makedirs(run)
        self.assertIn("--force", self.step(run))
        open(os.path.join(run, "checkpoint.bin"), "w").close()
        self.assertEqual(self.step(run), f"simulate --resume {run} --quiet")
        for name in ("particles.h5", "particles.xdmf"):
            open(os.path.join(run, name), "w").close()
        n = len(open(self.calls).read().splitlines())
        subprocess.run(["/usr/bin/python3", STEP, "simulate", "--bin", self.fake, "--out", run],
                       check=True)
        self.assertEqual(len(open(self.calls).read().splitlines()), n, "a complete run was rerun")


if __name__ == "__main__":
    unittest.main()
