"""End-to-end tests of the inputs people have (issue 22): compressed LIGGGHTS dumps recognised by
content, LAMMPS dumps in other unit styles (--units), `dumps` on a `simulate` run folder, a
multi-page TIFF stack from a high-speed camera, and a timestamps CSV with a header row.

Each new input is checked against the same data in the form that was already read: the
summaries must agree key by key (the file names aside)."""
import gzip
import json
import math
import os
import shutil
import subprocess
import tempfile
import unittest

BIN = os.environ["FINGERING_BIN"]
SOURCE = os.environ["FINGERING_SOURCE_DIR"]
SAMPLES = os.path.join(SOURCE, "data_samples", "liggghts")
GENERATED = os.path.join(SOURCE, "data_samples", "generated", "particles.h5")


def run(*args, check=True):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def summary_of(tmp, name, *args):
    out, summary = os.path.join(tmp, name + ".h5"), os.path.join(tmp, name + ".json")
    run(*args, "--out", out, "--summary", summary, "--quiet", "--force")
    with open(summary) as f:
        return json.load(f)


def assert_same_summary(test, a, b, rel=0.0, ignored=("input", "provenance")):
    """Every key of a in b with the same value (numbers within rel), except the input names and
    the provenance (another time and command line)."""
    test.assertEqual(sorted(k for k in a if k not in ignored), sorted(k for k in b if k not in ignored))

    def same(x, y, where):
        if isinstance(x, dict):
            test.assertEqual(sorted(x), sorted(y), where)
            for k in x:
                same(x[k], y[k], f"{where}.{k}")
        elif isinstance(x, list):
            test.assertEqual(len(x), len(y), where)
            for i, (u, v) in enumerate(zip(x, y)):
                same(u, v, f"{where}[{i}]")
        elif isinstance(x, float) and isinstance(y, (int, float)):
            if math.isnan(x):
                test.assertTrue(math.isnan(y), where)
            else:
                test.assertLessEqual(abs(x - y), rel * abs(x) + 1e-300, f"{where}: {x} vs {y}")
        else:
            test.assertEqual(x, y, where)

    for k in a:
        if k not in ignored:
            same(a[k], b[k], k)


def one_line_error(test, p, *parts):
    test.assertEqual(p.returncode, 2, p.stderr)
    lines = p.stderr.strip().splitlines()
    test.assertEqual(len(lines), 1, p.stderr)
    for part in parts:
        test.assertIn(part, lines[0])
    return lines[0]


SAMPLE_FLAGS = ("--dt", "1e-5", "--heavy-type", 2, "--light-type", 1, "--lambda-c-mm", 20)


class CompressedDumps(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_inputs_")
        cls.plain = summary_of(cls.tmp, "plain", "dumps", os.path.join(SAMPLES, "dump.vibrated.txt"),
                               "--contacts", os.path.join(SAMPLES, "pair.vibrated.local"),
                               "--contact-layout", "pos id force", *SAMPLE_FLAGS)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def compressed(self, name, source, method):
        path = os.path.join(self.tmp, name)
        with open(source, "rb") as f:
            data = f.read()
        if method == "gzip":
            with open(path, "wb") as f:
                f.write(gzip.compress(data))
        else:
            subprocess.run([shutil.which("zstd"), "-q", "-f", "-o", path, source], check=True)
        return path

    def test_gzip_dump_and_contacts_give_the_plain_summary(self):
        # Names without .gz: the content says what it is.
        dump = self.compressed("dump.vibrated.txt", os.path.join(SAMPLES, "dump.vibrated.txt"), "gzip")
        pair = self.compressed("pair.vibrated", os.path.join(SAMPLES, "pair.vibrated.local"), "gzip")
        s = summary_of(self.tmp, "gz", "dumps", dump, "--contacts", pair,
                       "--contact-layout", "pos id force", *SAMPLE_FLAGS)
        assert_same_summary(self, self.plain, s)
        self.assertGreater(s["solid_fraction_bulk"], 0.55)

    @unittest.skipUnless(shutil.which("zstd"), "zstd(1) not installed")
    def test_zstd_dump_gives_the_plain_summary(self):
        dump = self.compressed("dump.zst", os.path.join(SAMPLES, "dump.vibrated.txt"), "zstd")
        pair = self.compressed("pair.zst", os.path.join(SAMPLES, "pair.vibrated.local"), "zstd")
        s = summary_of(self.tmp, "zst", "dumps", dump, "--contacts", pair,
                       "--contact-layout", "pos id force", *SAMPLE_FLAGS)
        assert_same_summary(self, self.plain, s)

    def test_truncated_or_corrupt_gzip_is_a_one_line_error(self):
        with open(os.path.join(SAMPLES, "dump.vibrated.txt"), "rb") as f:
            packed = gzip.compress(f.read())
        cut = os.path.join(self.tmp, "cut.gz")
        with open(cut, "wb") as f:
            f.write(packed[: len(packed) // 2])
        out = os.path.join(self.tmp, "never.h5")
        p = run("dumps", cut, *SAMPLE_FLAGS, "--out", out, check=False)
        one_line_error(self, p, cut, "truncated gzip data")
        self.assertFalse(os.path.exists(out))
        bad = bytearray(packed)
        bad[len(bad) // 2] ^= 0xFF
        corrupt = os.path.join(self.tmp, "corrupt.gz")
        with open(corrupt, "wb") as f:
            f.write(bytes(bad))
        p = run("dumps", corrupt, *SAMPLE_FLAGS, "--out", out, check=False)
        one_line_error(self, p, corrupt, "corrupt gzip data")
        self.assertFalse(os.path.exists(out))


def to_cgs(src, dst):
    """dump.vibrated.txt (SI) rewritten in LAMMPS `units cgs`: cm, g, s, dyne; no ITEM: UNITS."""
    scale = {"x": 100, "y": 100, "z": 100, "vx": 100, "vy": 100, "vz": 100, "fx": 1e5, "fy": 1e5,
             "fz": 1e5, "radius": 100, "mass": 1000}
    with open(src) as f, open(dst, "w") as g:
        lines = iter(f.read().splitlines())
        columns = None
        for line in lines:
            if line.startswith("ITEM: BOX BOUNDS"):
                g.write(line + "\n")
                for _ in range(3):
                    lo, hi = map(float, next(lines).split())
                    g.write(f"{lo * 100!r} {hi * 100!r}\n")
                continue
            if line.startswith("ITEM: ATOMS"):
                columns = line.split()[2:]
                g.write(line + "\n")
                continue
            if line.startswith("ITEM:"):
                columns = None if "ATOMS" not in line else columns
                g.write(line + "\n")
                continue
            if columns and len(line.split()) == len(columns):
                values = line.split()
                g.write(" ".join(
                    repr(float(v) * scale[c]) if c in scale else v for c, v in zip(columns, values)) + "\n")
            else:
                g.write(line + "\n")


class UnitStyles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_units_")
        cls.si = summary_of(cls.tmp, "si", "dumps", os.path.join(SAMPLES, "dump.vibrated.txt"),
                            *SAMPLE_FLAGS)
        cls.cgs = os.path.join(cls.tmp, "dump.cgs.txt")
        to_cgs(os.path.join(SAMPLES, "dump.vibrated.txt"), cls.cgs)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_cgs_dump_with_units_cgs_gives_the_si_numbers(self):
        s = summary_of(self.tmp, "cgs", "dumps", self.cgs, "--units", "cgs", *SAMPLE_FLAGS)
        # The numbers: phi 0.626 for the bed; read as SI the same file gave 0.168.
        self.assertAlmostEqual(self.si["solid_fraction_bulk"], s["solid_fraction_bulk"], places=9)
        self.assertGreater(s["solid_fraction_bulk"], 0.55)
        # Scaling by 100 and back rounds in the last digit: numbers agree to 1e-9.
        assert_same_summary(self, self.si, s, rel=1e-9)

    def test_item_units_disagreeing_with_units_is_a_one_line_error(self):
        said = os.path.join(self.tmp, "said_cgs.txt")
        with open(self.cgs) as f, open(said, "w") as g:
            g.write("ITEM: UNITS\ncgs\n" + f.read())
        p = run("dumps", said, "--units", "si", *SAMPLE_FLAGS, "--out",
                os.path.join(self.tmp, "x.h5"), check=False)
        one_line_error(self, p, said + ":2:", "'units cgs' but read as 'units si'")
        p = run("dumps", said, *SAMPLE_FLAGS, "--out", os.path.join(self.tmp, "x.h5"), check=False)
        one_line_error(self, p, said + ":2:", "units cgs")
        s = summary_of(self.tmp, "said", "dumps", said, "--units", "cgs", *SAMPLE_FLAGS)
        self.assertAlmostEqual(self.si["solid_fraction_bulk"], s["solid_fraction_bulk"], places=9)

    def test_lj_and_unknown_styles_are_refused_with_a_reason(self):
        dump = os.path.join(SAMPLES, "dump.vibrated.txt")
        never = ("--out", os.path.join(self.tmp, "never.h5"))
        p = run("dumps", dump, "--units", "lj", *SAMPLE_FLAGS, *never, check=False)
        one_line_error(self, p, "--units", "'lj' units are reduced", "no fixed size in SI")
        p = run("dumps", dump, "--units", "furlong", *SAMPLE_FLAGS, *never, check=False)
        one_line_error(self, p, "--units", "unknown LAMMPS unit style 'furlong'", "cgs")

    def test_units_with_an_hdf5_file_is_refused(self):
        p = run("dumps", GENERATED, "--units", "cgs", "--heavy-type", 2, "--light-type", 1,
                "--out", os.path.join(self.tmp, "never.h5"), check=False)
        one_line_error(self, p, GENERATED, "--units applies to text dumps only")


CONFIG = """# fingering simulate: effective configuration (SI units; every key, with its unit)
preset = "small"
dt_s = 2e-05  # [s] time step

[light]
type = {light}  # [1] atom type written to the snapshots

[heavy]
type = {heavy}  # [1] atom type written to the snapshots
"""


class SimulateRunFolder(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_runfolder_")
        cls.run_dir = os.path.join(cls.tmp, "small")
        os.makedirs(cls.run_dir)
        os.symlink(GENERATED, os.path.join(cls.run_dir, "particles.h5"))
        with open(os.path.join(cls.run_dir, "config.toml"), "w") as f:
            f.write(CONFIG.format(light=1, heavy=2))
        cls.flags = summary_of(cls.tmp, "flags", "dumps", GENERATED, "--heavy-type", 2,
                               "--light-type", 1)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_run_folder_and_its_particles_h5_take_the_types_from_config(self):
        s = summary_of(self.tmp, "folder", "dumps", self.run_dir)
        assert_same_summary(self, self.flags, s)
        s = summary_of(self.tmp, "file", "dumps", os.path.join(self.run_dir, "particles.h5"))
        assert_same_summary(self, self.flags, s)

    def test_the_config_decides_which_type_is_heavy(self):
        # Swapped in the config: the light layer on top is now "heavy", and flags still win.
        swapped = os.path.join(self.tmp, "swapped")
        os.makedirs(swapped)
        os.symlink(GENERATED, os.path.join(swapped, "particles.h5"))
        with open(os.path.join(swapped, "config.toml"), "w") as f:
            f.write(CONFIG.format(light=2, heavy=1))
        p = run("dumps", swapped, "--out", os.path.join(self.tmp, "sw.h5"), "--quiet", "--force",
                check=False)
        flagged = run("dumps", GENERATED, "--heavy-type", 1, "--light-type", 2, "--out",
                      os.path.join(self.tmp, "sw2.h5"), "--quiet", "--force", check=False)
        self.assertEqual(p.returncode, flagged.returncode)
        self.assertEqual(p.stderr.replace(swapped + "/particles.h5", GENERATED),
                         flagged.stderr)
        s = summary_of(self.tmp, "override", "dumps", swapped, "--heavy-type", 2, "--light-type", 1)
        assert_same_summary(self, self.flags, s)

    def test_bad_run_folders(self):
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty, exist_ok=True)
        never = ("--out", os.path.join(self.tmp, "never.h5"))
        p = run("dumps", empty, *never, check=False)
        one_line_error(self, p, empty, "a folder without config.toml")
        broken = os.path.join(self.tmp, "broken")
        os.makedirs(broken, exist_ok=True)
        os.symlink(GENERATED, os.path.join(broken, "particles.h5"))
        with open(os.path.join(broken, "config.toml"), "w") as f:
            f.write("dt_s = 1e-5\n[light]\ntype = 1\n")
        p = run("dumps", broken, *never, check=False)
        one_line_error(self, p, os.path.join(broken, "config.toml"), "'heavy.type'")
        unfinished = os.path.join(self.tmp, "unfinished")
        os.makedirs(unfinished, exist_ok=True)
        with open(os.path.join(unfinished, "config.toml"), "w") as f:
            f.write(CONFIG.format(light=1, heavy=2))
        p = run("dumps", unfinished, *never, check=False)
        one_line_error(self, p, unfinished, "without particles.h5", "--resume")


class FrameInputs(unittest.TestCase):
    """A synthetic run (PNG frames, lossless) as a folder, as a TIFF stack of the same pages,
    and with its times from CSV files of the shapes cameras write."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_frames_in_")
        cls.frames = os.path.join(cls.tmp, "frames")
        run("synth", "frames", "--out", cls.frames, "--frames", 48, "--fps", 16, "--width-px", 208,
            "--height-px", 120, "--px-per-mm", 1, "--modes", "2:1.5:0.05:3,3:1.2:0.05:3",
            "--quiet")
        cls.pngs = sorted(f for f in os.listdir(cls.frames) if f.endswith(".png"))
        cls.args = ("--px-per-mm", 1, "--roi", "4,0,200,120", "--max-k-per-mm", 0.1)
        cls.folder = summary_of(cls.tmp, "folder", "images", cls.frames, "--fps", 16, *cls.args)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def write_csv(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_tiff_stack_gives_the_summary_of_its_frames(self):
        from PIL import Image  # python3-pil, a dependency of python3-matplotlib
        pages = [Image.open(os.path.join(self.frames, f)) for f in self.pngs]
        # A camera's name for it; the content (II*) says it is TIFF.
        stack = os.path.join(self.tmp, "camera_0001.tif")
        pages[0].save(stack, save_all=True, append_images=pages[1:])
        s = summary_of(self.tmp, "stack", "images", stack, "--fps", 16, *self.args)
        assert_same_summary(self, self.folder, s)
        self.assertEqual(s["frames"], len(self.pngs))
        # A selection counts pages like files.
        a = summary_of(self.tmp, "fsel", "images", self.frames, "--fps", 16, "--start", 4,
                       "--step", 2, *self.args)
        b = summary_of(self.tmp, "ssel", "images", stack, "--fps", 16, "--start", 4,
                       "--step", 2, *self.args)
        assert_same_summary(self, a, b)
        # One page is one image, not a stack.
        single = os.path.join(self.tmp, "single.tif")
        pages[0].save(single)
        p = run("images", single, "--fps", 16, *self.args, "--out",
                os.path.join(self.tmp, "never.h5"), check=False)
        one_line_error(self, p, single, "is a single image")

    def test_timestamps_csv_with_a_header_row(self):
        n = len(self.pngs)
        table = self.write_csv("t.csv", "frame,time_s\n" + "".join(f"{i},{i / 16!r}\n" for i in range(n)))
        s = summary_of(self.tmp, "csv", "images", self.frames, "--timestamps", table, *self.args)
        assert_same_summary(self, self.folder, s, rel=1e-12)
        # Milliseconds by the column's name, semicolons, an extra column, chosen by name.
        ms = self.write_csv("ms.csv", "frame;exposure_us;t_ms\n" +
                            "".join(f"{i};200;{i * 62.5!r}\n" for i in range(n)))
        s = summary_of(self.tmp, "ms", "images", self.frames, "--timestamps", ms, *self.args)
        assert_same_summary(self, self.folder, s, rel=1e-12)
        named = self.write_csv("named.csv", "frame,elapsed\n" +
                               "".join(f"{i},{i / 16!r}\n" for i in range(n)))
        s = summary_of(self.tmp, "named", "images", self.frames, "--timestamps", named,
                       "--time-column", "elapsed", *self.args)
        assert_same_summary(self, self.folder, s, rel=1e-12)
        out = os.path.join(self.tmp, "never.h5")
        p = run("images", self.frames, "--timestamps", named, *self.args, "--out", out, check=False)
        one_line_error(self, p, named + ":1:", "no time column", "frame, elapsed")
        bare = self.write_csv("bare.csv", "".join(f"{i},{i / 16!r}\n" for i in range(n)))
        p = run("images", self.frames, "--timestamps", bare, *self.args, "--out", out, check=False)
        one_line_error(self, p, bare + ":1:", "no header row")
        ragged = self.write_csv("ragged.csv", "frame,time_s\n0,0\n1\n")
        p = run("images", self.frames, "--timestamps", ragged, *self.args, "--out", out, check=False)
        one_line_error(self, p, ragged + ":3:", "expected 2 fields")
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
