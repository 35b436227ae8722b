"""A failed write ends in one line, exit 2, nothing left: `fingering images` on
data_samples/frames and `fingering dumps` on data_samples/liggghts, with the results file hitting
a file-size limit (RLIMIT_FSIZE, as `ulimit -f`), a full disk (a tiny tmpfs; root only), an
unwritable folder (EACCES) and an impossible --out. Before, these printed 14-382 lines of
HDF5-DIAG and died with SIGSEGV in HDF5's exit-time cleanup."""
import os
import resource
import shutil
import stat
import subprocess
import tempfile
import unittest

BIN = os.environ["FINGERING_BIN"]
SRC = os.environ["FINGERING_SOURCE_DIR"]
FRAMES = os.path.join(SRC, "data_samples", "frames")
LIGGGHTS = os.path.join(SRC, "data_samples", "liggghts")


def images_args(out, summary):
    return ["images", FRAMES, "--px-per-mm", 2, "--fps", 10, "--roi", "4,0,400,240",
            "--max-k-per-mm", 0.05, "--basis", "box", "--out", out, "--summary", summary, "--quiet"]


def dumps_args(out, summary):
    return ["dumps", os.path.join(LIGGGHTS, "dump.vibrated.txt"), "--dt", "1e-5",
            "--contacts", os.path.join(LIGGGHTS, "pair.vibrated.local"),
            "--contact-layout", "pos id force",
            "--wall-contacts", os.path.join(LIGGGHTS, "wall.vibrated.local"),
            "--heavy-type", 2, "--light-type", 1, "--lambda-c-mm", 20,
            "--out", out, "--summary", summary, "--quiet"]


def run(args, preexec_fn=None):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=600,
                          preexec_fn=preexec_fn)


def others_can_use(path):
    """True if a user other than the owner can reach `path` (every folder above searchable)
    and read it, so that the binary and the sample frames work for 'nobody'."""
    path = os.path.abspath(path)
    while True:
        mode = os.stat(path).st_mode
        if not mode & stat.S_IXOTH or (not stat.S_ISDIR(mode) and not mode & stat.S_IROTH):
            return False
        parent = os.path.dirname(path)
        if parent == path:
            return True
        path = parent


def limit_file_size(nbytes):
    def apply():
        resource.setrlimit(resource.RLIMIT_FSIZE, (nbytes, nbytes))
    return apply


class FailedWrite(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="fingering_failed_write_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def expect_one_line(self, p, out, reason):
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr, f"fingering: error: {out}: cannot write ({reason})\n")
        self.assertNotIn("HDF5", p.stderr)

    def sizes(self):
        """Results file sizes of both commands without limits (to pick a limit below them)."""
        sizes = {}
        for name, make in [("images", images_args), ("dumps", dumps_args)]:
            out = os.path.join(self.tmp, f"{name}.h5")
            p = run(make(out, os.path.join(self.tmp, f"{name}.json")))
            self.assertEqual(p.returncode, 0, p.stderr)
            sizes[name] = os.path.getsize(out)
            os.remove(out)
            os.remove(os.path.join(self.tmp, f"{name}.json"))
        return sizes

    def test_file_size_limit(self):
        sizes = self.sizes()
        for name, make in [("images", images_args), ("dumps", dumps_args)]:
            with self.subTest(name):
                out = os.path.join(self.tmp, f"{name}.h5")
                limit = sizes[name] // 2
                p = run(make(out, os.path.join(self.tmp, f"{name}.json")),
                        preexec_fn=limit_file_size(limit))
                self.expect_one_line(p, out, "File too large")
                self.assertEqual(os.listdir(self.tmp), [], "no output and no temporary file")

    def test_full_disk(self):
        if os.geteuid() != 0:
            self.skipTest("mounting a tmpfs needs root")
        mnt = os.path.join(self.tmp, "tiny")
        os.mkdir(mnt)
        if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=16k", "tmpfs", mnt],
                          capture_output=True).returncode != 0:
            self.skipTest("cannot mount a tmpfs here")
        try:
            for name, make in [("images", images_args), ("dumps", dumps_args)]:
                with self.subTest(name):
                    out = os.path.join(mnt, f"{name}.h5")
                    p = run(make(out, os.path.join(mnt, f"{name}.json")))
                    self.expect_one_line(p, out, "No space left on device")
                    self.assertEqual(os.listdir(mnt), [], "no output and no temporary file")
        finally:
            subprocess.run(["umount", mnt])

    def test_unwritable_folder(self):
        folder = os.path.join(self.tmp, "ro")
        os.mkdir(folder)
        os.chmod(folder, 0o555)
        drop = None
        if os.geteuid() == 0:  # root may write anywhere: run as nobody
            if not (others_can_use(BIN) and others_can_use(FRAMES)):
                self.skipTest("the binary or the sample frames are not readable by nobody")
            os.chmod(self.tmp, 0o755)
            def drop():
                os.setgid(65534)
                os.setuid(65534)
        out = os.path.join(folder, "images.h5")
        p = run(images_args(out, os.path.join(folder, "images.json")), preexec_fn=drop)
        self.assertEqual(p.returncode, 2, p.stderr)
        # Refused before any work by the output checks (check_distinct_outputs), with one line.
        self.assertEqual(p.stderr,
                         f"fingering: error: --out '{out}': folder '{folder}' is not writable\n")
        self.assertEqual(os.listdir(folder), [])

    def test_impossible_out(self):
        out = "/proc/fingering-test/images.h5"
        p = run(dumps_args(out, os.path.join(self.tmp, "d.json")))
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn(out.rsplit("/", 1)[0], p.stderr)
        out = "/proc/images.h5"  # the folder exists, the file cannot be made
        p = run(dumps_args(out, os.path.join(self.tmp, "d.json")))
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr,
                         f"fingering: error: {out}: cannot create (No such file or directory)\n")
        self.assertEqual(os.listdir(self.tmp), [])


if __name__ == "__main__":
    unittest.main()
