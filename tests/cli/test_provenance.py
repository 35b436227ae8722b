"""summary.json records where it came from, as results.h5 does (docs/formats.md, "provenance"):
the toolkit version, the command line, the time and the source commit, with the very values of
results.h5's root attributes. The commit must be a commit of this source tree that HEAD contains
(the executable was built from it), or "unknown" when the tree is no git checkout."""
import datetime
import json
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import h5py

BIN = os.environ["FINGERING_BIN"]
SRC = os.environ.get("FINGERING_SOURCE_DIR",
                     os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))


def git(*args):
    try:
        return subprocess.run(["git", "-C", SRC, *args], capture_output=True, text=True,
                              timeout=60)
    except OSError:
        return None


class Provenance(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_prov_")
        cls.h5 = os.path.join(cls.tmp, "r.h5")
        cls.json = os.path.join(cls.tmp, "s.json")
        cls.before = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
        cls.args = ["images", os.path.join(SRC, "data_samples", "frames"), "--px-per-mm", "2",
                    "--fps", "10", "--roi", "4,0,400,240", "--max-k-per-mm", "0.05", "--out",
                    cls.h5, "--summary", cls.json, "--quiet"]
        subprocess.run([BIN, *cls.args], check=True, capture_output=True, timeout=600)
        cls.after = datetime.datetime.now(datetime.timezone.utc)
        with open(cls.json) as f:
            cls.s = json.load(f)
        with h5py.File(cls.h5, "r") as f:
            cls.attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_summary_carries_the_results_files_provenance(self):
        p = self.s["provenance"]
        self.assertEqual(sorted(p), ["command_line", "created_utc", "source_commit",
                                     "toolkit_version"])
        for key in p:
            self.assertEqual(p[key], self.attrs[key], key)
        # Also inside results.h5's own copy of the summary.
        self.assertEqual(json.loads(self.attrs["summary_json"])["provenance"], p)

    def test_version_command_line_and_time(self):
        p = self.s["provenance"]
        version = subprocess.run([BIN, "--version"], capture_output=True, text=True).stdout
        self.assertIn(p["toolkit_version"], version)
        self.assertTrue(p["command_line"].endswith(" ".join(self.args)), p["command_line"])
        t = datetime.datetime.strptime(p["created_utc"], "%Y-%m-%dT%H:%M:%SZ").replace(
            tzinfo=datetime.timezone.utc)
        self.assertTrue(self.before <= t <= self.after, (self.before, t, self.after))

    def test_source_commit_is_one_of_this_tree(self):
        commit = self.s["provenance"]["source_commit"]
        self.assertRegex(commit, r"^([0-9a-f]{40}(-dirty)?|unknown)$")
        inside = git("rev-parse", "--is-inside-work-tree")
        if inside is None or inside.returncode != 0:
            self.assertEqual(commit, "unknown")
            return
        self.assertNotEqual(commit, "unknown", "built from a git checkout, yet no commit")
        sha = re.sub(r"-dirty$", "", commit)
        self.assertEqual(git("cat-file", "-e", sha + "^{commit}").returncode, 0, sha)
        self.assertEqual(git("merge-base", "--is-ancestor", sha, "HEAD").returncode, 0,
                         f"{sha} is not in HEAD's history (a stale build?)")


if __name__ == "__main__":
    unittest.main()
