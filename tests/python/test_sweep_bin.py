"""scripts/sweep.py finds the executable (--bin, FINGERING_BIN, PATH, the build tree) and says in
one line, exit 2, when it cannot (run by ctest: install.test_sweep_bin)."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SRC = os.environ["FINGERING_SOURCE_DIR"]
PYTHON = os.environ.get("FINGERING_PYTHON", "/usr/bin/python3")


def sweep(script, *args, env=None):
    e = {k: v for k, v in os.environ.items() if k != "FINGERING_BIN"}
    e["PATH"] = "/usr/bin:/bin"
    e.update(env or {})
    return subprocess.run([PYTHON, script, *args], capture_output=True, text=True, env=e)


class SweepBin(unittest.TestCase):
    def setUp(self):
        # A copy outside any checkout: no build tree beside it.
        self.tmp = tempfile.mkdtemp()
        os.makedirs(os.path.join(self.tmp, "scripts"))
        self.script = os.path.join(self.tmp, "scripts", "sweep.py")
        shutil.copy(os.path.join(SRC, "scripts", "sweep.py"), self.script)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_not_found_is_one_line(self):
        p = sweep(self.script, "--sweep", "contact.friction=0,0.1", "--out",
                  os.path.join(self.tmp, "runs"))
        self.assertEqual(p.returncode, 2)
        self.assertEqual(p.stderr.count("\n"), 1, p.stderr)
        self.assertTrue(p.stderr.startswith("sweep.py: error: the fingering executable was not "
                                            "found (give --bin PATH, set FINGERING_BIN"))
        self.assertNotIn("Traceback", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "runs")))

    def test_bad_bin_and_env_are_named(self):
        p = sweep(self.script, "--resume", self.tmp, "--bin", "/no/such/fingering")
        self.assertEqual((p.returncode, p.stderr.strip()),
                         (2, "sweep.py: error: --bin: '/no/such/fingering' is not an "
                             "executable file"))
        p = sweep(self.script, "--resume", self.tmp, env={"FINGERING_BIN": "/no/fingering"})
        self.assertEqual(p.stderr.strip(),
                         "sweep.py: error: env FINGERING_BIN: '/no/fingering' is not an "
                         "executable file")

    def test_the_build_tree_is_found(self):
        # A fake build tree beside the copy: its "fingering" is what the driver runs.
        bindir = os.path.join(self.tmp, "build", "release", "apps", "fingering")
        os.makedirs(bindir)
        fake = os.path.join(bindir, "fingering")
        with open(fake, "w") as f:
            f.write("#!/bin/sh\necho \"fake $*\" >&2\nexit 7\n")
        os.chmod(fake, 0o755)
        p = sweep(self.script, "--resume", self.tmp, "--quiet")
        self.assertEqual(p.returncode, 7)  # the driver stops with the failed step's code
        self.assertIn("fake simulate --resume", p.stderr)


if __name__ == "__main__":
    unittest.main()
