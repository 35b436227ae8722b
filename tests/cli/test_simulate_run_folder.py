"""`fingering simulate` and its run folder's lock (issue 23 #7): while another process holds
the flock on DIR/.lock (this test, deterministically, instead of a racing second run), a
`--force` run and a `--resume` into DIR are refused in one line with exit 2 and touch nothing;
once released, `--resume` says the run is complete and `--force` runs again."""
import fcntl
import os
import shutil
import subprocess
import tempfile
import unittest

BIN = os.environ["FINGERING_BIN"]

TINY = """
duration_s = 0.003
dt_s = 1e-5
snapshot_interval_s = 0.001
checkpoint_interval_s = 0.001
log_interval_s = 0.001
seed = 4
threads = 1
[container]
width_m = 0.010
depth_m = 0.005
height_m = 0.04
[light]
layer_height_m = 0.003
[heavy]
layer_height_m = 0.002
[insertion]
settle_time_s = 0.002
"""


def run(*args):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=600)


def listing(folder):
    out = {}
    for root, _, files in os.walk(folder):
        for name in files:
            path = os.path.join(root, name)
            with open(path, "rb") as f:
                out[os.path.relpath(path, folder)] = f.read()
    return out


class RunFolderLock(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="fingering_run_folder_")
        self.cfg = os.path.join(self.tmp, "tiny.toml")
        with open(self.cfg, "w") as f:
            f.write(TINY)
        self.out = os.path.join(self.tmp, "run")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_a_second_run_into_a_locked_folder_is_refused(self):
        p = run("simulate", "--config", self.cfg, "--out", self.out, "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.exists(os.path.join(self.out, "complete")))
        with open(os.path.join(self.out, ".lock"), "a") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)  # "the other run"
            before = listing(self.out)
            for args in (["--config", self.cfg, "--out", self.out, "--force"],
                         ["--resume", self.out]):
                p = run("simulate", *args, "--quiet")
                self.assertEqual(p.returncode, 2, p.stderr)
                lines = p.stderr.strip().splitlines()
                self.assertEqual(len(lines), 1, p.stderr)
                self.assertIn(self.out + ": another run is writing into this folder", lines[0])
                self.assertEqual(listing(self.out), before)
        # Released: the folder is complete, and a --force run may replace it.
        p = run("simulate", "--resume", self.out)
        self.assertEqual(p.returncode, 2)
        self.assertIn("the run is already complete", p.stderr)
        p = run("simulate", "--config", self.cfg, "--out", self.out, "--force", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.exists(os.path.join(self.out, "complete")))
        self.assertFalse(os.path.exists(os.path.join(self.out, ".parts")))

if __name__ == "__main__":
    unittest.main()
