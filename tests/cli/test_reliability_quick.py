"""scripts/reliability_generator.py (issue 23's table): its quick mode (four cases of each of
the twelve classes) must find nothing, and each column's detector must catch what it is defined
to catch (stand-in commands that crash, hang, print two lines, leave a file, exit 1, or accept
what the case calls invalid). The full measurement (docs/reliability.md) is not a ctest: it runs
for minutes. The binary comes from FINGERING_BIN."""
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SCRIPTS = os.path.join(ROOT, "scripts")
BIN = os.environ.get("FINGERING_BIN", "fingering")
sys.path.insert(0, SCRIPTS)

import reliability_generator as rg  # noqa: E402


class Detectors(unittest.TestCase):
    def judge(self, cmd, expect="either", timeout=rg.TIMEOUT):
        with tempfile.TemporaryDirectory() as tmp:
            flags, rc, first, finding, n = rg.judge(rg.Case("set", "stand-in", cmd, expect,
                                                            timeout=timeout),
                                                    os.path.join(tmp, "case"), None)
        return flags

    def test_each_column_catches_its_own_failure(self):
        self.assertEqual(self.judge("echo 'fingering: error: x' >&2; exit 2"), set())
        self.assertEqual(self.judge("kill -SEGV $$"), {"crashes"})
        self.assertEqual(self.judge("sleep 30", timeout=1), {"hangs"})
        self.assertEqual(self.judge("echo 'fingering: error: a' >&2; echo b >&2; exit 2"),
                         {"multi-line"})
        self.assertEqual(self.judge("exit 2"), {"multi-line"})  # no line at all
        self.assertEqual(self.judge("echo 'Traceback (most recent call last):' >&2"),
                         {"multi-line"})  # exit 0, a line that is not ours
        self.assertEqual(self.judge("touch out.h5; echo 'fingering: error: x' >&2; exit 2"),
                         {"half-written"})
        self.assertEqual(self.judge("touch .out.h5.tmp-1"), {"half-written"})  # exit 0, a temp
        self.assertEqual(self.judge("true", expect="refuse"), {"wrong-but-silent"})
        self.assertEqual(self.judge("echo 'fingering: error: internal error: x' >&2; exit 1"),
                         {"exit 1"})


class QuickMode(unittest.TestCase):
    def test_four_cases_of_each_class_find_nothing(self):
        p = subprocess.run([sys.executable, os.path.join(SCRIPTS, "reliability_generator.py"),
                            BIN, "--quick", "--jobs", "2"], capture_output=True, text=True,
                           timeout=850)
        self.assertEqual(p.returncode, 0, p.stdout[-4000:] + p.stderr[-2000:])
        rows = [l for l in p.stdout.splitlines() if l.startswith("| ") and "---" not in l]
        self.assertEqual(len(rows), 1 + 12 + 1, p.stdout)  # header, the classes, all
        for row in rows[1:-1]:
            cells = [c.strip() for c in row.strip("|").split("|")]
            self.assertGreaterEqual(int(cells[1]), 1, row)
            self.assertEqual(cells[2:], ["0"] * 6, row)


if __name__ == "__main__":
    unittest.main()
