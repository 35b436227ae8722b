"""Regression tests of what scripts/reliability_generator.py found (issue 23's table,
re-measured): each bad input gives one line on stderr, exit 2, and leaves nothing behind; the
races are made deterministic (the first run held with SIGSTOP while the second tries).
The binary comes from FINGERING_BIN."""
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from reliability_gen_sim import (LONG, OFF_SNAPS, TINY, TINY_NOBOX, fnv1a64, good_rows,  # noqa: E402
                                 write_dump)

BIN = os.environ.get("FINGERING_BIN", "fingering")


def run(*args, cwd=None, timeout=120):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, cwd=cwd,
                          timeout=timeout, stdin=subprocess.DEVNULL)


class Regressions(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_rel_regress_")
        cls.tiny = os.path.join(cls.tmp, "tiny.toml")
        with open(cls.tiny, "w") as f:
            f.write(TINY.replace("GAS", "false"))
        cls.nobox = os.path.join(cls.tmp, "nobox.toml")  # the container: the file's box
        with open(cls.nobox, "w") as f:
            f.write(TINY_NOBOX.replace("GAS", "false"))
        cls.long = os.path.join(cls.tmp, "long.toml")
        with open(cls.long, "w") as f:
            f.write(LONG.replace("GAS", "false"))
        cls.run_dir = os.path.join(cls.tmp, "tinyrun")
        p = run("simulate", "--config", cls.tiny, "--out", cls.run_dir, "--quiet")
        assert p.returncode == 0, p.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def refused(self, p, *needles, absent=()):
        self.assertEqual(p.returncode, 2, p.stderr)
        lines = [l for l in p.stderr.splitlines() if l.strip()]
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertTrue(lines[0].startswith("fingering: error: "), lines[0])
        for n in needles:
            self.assertIn(n, lines[0])
        for a in absent:
            self.assertFalse(os.path.lexists(a), a)

    def test_a_fifo_given_to_render_or_dumps_is_refused_by_its_type(self):
        # Both blocked for ever in the format detection.
        fifo = os.path.join(self.tmp, "snap.h5")
        os.mkfifo(fifo)
        out = os.path.join(self.tmp, "fr_fifo")
        self.refused(run("render", fifo, "--heavy-type", 2, "--light-type", 1, "--dt", "1e-5",
                         "--out", out, timeout=30), fifo, "is a FIFO", absent=[out])
        self.refused(run("dumps", fifo, "--heavy-type", 2, "--light-type", 1, "--out",
                         out + ".h5", timeout=30), fifo, "is a FIFO", absent=[out + ".h5"])

    def test_initial_particles_far_off_and_boxes_too_large_or_badly_flagged(self):
        good = good_rows()
        high = [good[0][:4] + (1e300,) + good[0][5:]] + good[1:]
        cases = {
            "high.txt": (dict(rows=high), "lies outside the container"),
            "wide.txt": (dict(rows=good, box=((0, 1e300), (0, 0.005), (0, 0.04))),
                         "more than 2e+03 m on a side"),
            "flags.txt": (dict(rows=good, bounds="xx yy zz"), "boundary flag 'xx'"),
        }
        for name, (kw, needle) in cases.items():
            path = write_dump(os.path.join(self.tmp, name), **kw)
            out = os.path.join(self.tmp, "o_" + name)
            self.refused(run("simulate", "--config", self.nobox, "--set", "duration_s=0.002",
                             "--initial", path, "--out", out), path, needle, absent=[out])
        # Still accepted: a grain a little above a lidless box (it falls in), "pp ff fs" flags.
        ok = write_dump(os.path.join(self.tmp, "ok.txt"),
                        [good[0][:4] + (0.05,) + good[0][5:]] + good[1:], bounds="pp ff fs")
        p = run("simulate", "--config", self.nobox, "--set", "duration_s=0.002",
                "--set", "container.periodic_x=false", "--initial", ok, "--print-config")
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_a_crafted_snapshot_count_is_refused(self):
        killed = os.path.join(self.tmp, "killed")
        part = os.path.join(killed, ".parts", "part_000003.h5")
        a = subprocess.Popen([BIN, "simulate", "--config", self.long, "--out", killed, "--quiet"],
                             stderr=subprocess.DEVNULL)
        while a.poll() is None and not os.path.exists(part):
            time.sleep(0.002)
        self.assertIsNone(a.poll(), "the run ended before it could be killed")
        a.kill()
        a.wait()
        ck = os.path.join(killed, "checkpoint.bin")
        with open(ck, "rb") as f:
            body = bytearray(f.read()[:-8])
        struct.pack_into("<q", body, OFF_SNAPS, 2 ** 62)  # 2^62 snapshots written: exit 0 before
        with open(ck, "wb") as f:
            f.write(bytes(body) + struct.pack("<Q", fnv1a64(bytes(body))))
        # A SIGKILL that lands inside a checkpoint write leaves its temporary file (resume removes
        # such files, refused or not): take it away first, so the listing below does not depend
        # on where the kill landed (CI once caught '.checkpoint.bin.tmp-*' there).
        for name in os.listdir(killed):
            if ".tmp-" in name:
                os.remove(os.path.join(killed, name))
        before = sorted(os.listdir(killed))
        self.refused(run("simulate", "--resume", killed), "snapshot counts are inconsistent")
        self.assertEqual(sorted(os.listdir(killed)), before)

    def test_a_sweep_into_a_folder_a_run_writes_is_refused(self):
        out = os.path.join(self.tmp, "raced")
        ready = os.path.join(out, ".parts", "part_000002.h5")
        a = subprocess.Popen([BIN, "simulate", "--config", self.long, "--out", out, "--quiet"],
                             stderr=subprocess.PIPE)
        while a.poll() is None and not os.path.exists(ready):
            time.sleep(0.002)
        self.assertIsNone(a.poll(), "the first run ended before the second could start")
        a.send_signal(signal.SIGSTOP)  # held, so the second surely meets it
        try:
            p = run("simulate", "--config", self.tiny, "--sweep", "seed=1,2", "--out", out,
                    "--force", "--quiet")
        finally:
            a.send_signal(signal.SIGCONT)
        _, err = a.communicate(timeout=300)
        self.refused(p, "another run is writing into this folder")
        self.assertEqual(a.returncode, 0, err)
        self.assertFalse(os.path.exists(os.path.join(out, "sweep.txt")))
        self.assertFalse(os.path.exists(os.path.join(out, "seed=1")))

    def test_a_sweeps_resume_tidies_its_complete_runs(self):
        sw = os.path.join(self.tmp, "sw")
        p = run("simulate", "--config", self.tiny, "--sweep", "seed=1,2", "--out", sw, "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        # What a stop after seed=2's marker leaves: its .parts and a hidden temporary file.
        parts = os.path.join(sw, "seed=2", ".parts")
        os.makedirs(parts)
        open(os.path.join(parts, "part_000001.h5"), "w").close()
        stale = os.path.join(sw, "seed=2", ".particles.h5.tmp-abc123")
        open(stale, "w").close()
        p = run("simulate", "--resume", sw, "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertFalse(os.path.exists(parts))
        self.assertFalse(os.path.exists(stale))

    def test_a_resume_without_a_checkpoint_says_what_to_run(self):
        d = os.path.join(self.tmp, "nockpt")
        os.makedirs(d)
        shutil.copy(os.path.join(self.run_dir, "config.toml"), d)
        self.refused(run("simulate", "--resume", d), "no checkpoint.bin", "--force")

    def test_a_sweep_stopped_before_its_list_says_to_start_again(self):
        # Interrupted while its folders were made (sweep.txt is written last): the resume said
        # "no config.toml (not a simulate run folder)".
        sw = os.path.join(self.tmp, "sw_unlisted")
        os.makedirs(os.path.join(sw, "seed=1"))
        shutil.copy(os.path.join(self.run_dir, "config.toml"), os.path.join(sw, "seed=1"))
        self.refused(run("simulate", "--resume", sw), "before its list (sweep.txt)", "--force")

    def test_the_export_checks_what_a_run_checks_and_warns_in_one_line(self):
        deck = os.path.join(self.tmp, "deck_km")
        self.refused(run("simulate", "--config", self.tiny, "--set", "container.width_m=1000",
                         "--export-liggghts", deck, "--quiet"), "memory limit", absent=[deck])
        deck = os.path.join(self.tmp, "deck_gas")
        p = run("simulate", "--config", self.tiny, "--set", "gas.enabled=true",
                "--export-liggghts", deck, "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = [l for l in p.stderr.splitlines() if l.strip()]
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertTrue(lines[0].startswith("fingering: warning: the gas"), lines[0])


if __name__ == "__main__":
    unittest.main()
