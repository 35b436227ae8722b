"""`fingering render` and the cross-check of the two front ends (issue 12): particle snapshots
with a known growing interface, analysed by `fingering dumps` on the particles and by `fingering
images` on the frames `fingering render` makes of them, must both recover the known k_c and
n(k_c) within their ±2 s.e. and agree with each other. Plus the bad-input paths of render."""
import json
import math
import os
import shutil
import subprocess
import tempfile
import unittest

BIN = os.environ["FINGERING_BIN"]

# The constructed bed: walls at x = 0 and L, two layers of 2 mm spheres in y (a pseudo-2D bed),
# heavy (type 2) above z(x, t) = z0 + a(t) cos(m pi x / L), light (type 1) below, with
# a(t) = sqrt(p^2 + (A0 e^{n t})^2): a plateau p until the onset t_on, then growth at n.
L, H, D, DEPTH = 0.1, 0.08, 0.002, 0.004
M, N, P, T_ON = 3, 1.5, 0.0015, 1.0
Z0 = 0.04
SNAPSHOTS, INTERVAL, DT = 30, 0.1, 1e-5
K_TRUE = M / (2 * L) / 1000  # cycles per mm: 0.015, lambda 66.7 mm (the paper's lambda_c)
ANALYSIS = ["--max-k-per-mm", 0.05]


def run(*args, check=True):
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def write_bed(path, snapshots=SNAPSHOTS):
    a0 = P * math.exp(-N * T_ON)
    r = 0.5 * D  # touching the walls: the analysis region is then the box itself
    with open(path, "w") as f:
        for s in range(snapshots):
            t = INTERVAL * s
            amp = math.sqrt(P * P + (a0 * math.exp(N * t)) ** 2)
            rows = []
            idx = 1
            for i in range(int(L / D)):
                x = (i + 0.5) * D
                zi = Z0 + amp * math.cos(M * math.pi * x / L)
                for k in range(int(DEPTH / D)):
                    y = (k + 0.5) * D
                    for j in range(int(H / D)):
                        z = (j + 0.5) * D
                        heavy = z > zi
                        m = (6000 if heavy else 2500) * 4 / 3 * math.pi * r ** 3
                        rows.append(f"{idx} {2 if heavy else 1} {x:.6g} {y:.6g} {z:.6g} "
                                    f"{r:g} {m:.6g}\n")
                        idx += 1
            f.write(f"ITEM: TIMESTEP\n{round(t / DT)}\nITEM: NUMBER OF ATOMS\n{len(rows)}\n")
            f.write(f"ITEM: BOX BOUNDS ff ff ff\n0 {L:g}\n0 {DEPTH:g}\n0 {H:g}\n")
            f.write("ITEM: ATOMS id type x y z radius mass\n")
            f.writelines(rows)


def summary(path):
    with open(path) as f:
        return json.load(f)


class ImagesVersusDumps(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_render_")
        cls.dump = os.path.join(cls.tmp, "dump.bed.txt")
        write_bed(cls.dump)
        j = lambda name: os.path.join(cls.tmp, name)  # noqa: E731
        run("dumps", cls.dump, "--dt", DT, "--heavy-type", 2, "--light-type", 1,
            "--render-px-per-mm", 4, *ANALYSIS, "--out", j("d.h5"), "--summary", j("d.json"),
            "--quiet")
        cls.d = summary(j("d.json"))
        cls.frames = {}
        cls.render_stdout = {}
        cls.i = {}
        for name, slab in [("whole", 0), ("front", 2)]:
            folder = j(f"frames_{name}")
            p = run("render", cls.dump, "--dt", DT, "--heavy-type", 2, "--light-type", 1,
                    "--px-per-mm", 4, "--slab-depth-mm", slab, "--out", folder)
            cls.render_stdout[name] = p.stdout
            cls.frames[name] = folder
            run("images", folder, "--px-per-mm", 4, "--timestamps",
                os.path.join(folder, "times.csv"), *ANALYSIS, "--out", j(f"i_{name}.h5"),
                "--summary", j(f"i_{name}.json"), "--quiet")
            cls.i[name] = summary(j(f"i_{name}.json"))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def assert_recovers(self, s, what):
        self.assertAlmostEqual(s["k_c_per_mm"], K_TRUE, places=9, msg=what)
        n, se = s["growth_rate_per_s"], s["growth_rate_stderr_per_s"]
        self.assertTrue(se > 0, what)
        self.assertLessEqual(abs(n - N), 2 * se, f"{what}: n = {n} ± {se}, true {N}")

    def test_dumps_recovers_the_known_mode(self):
        self.assert_recovers(self.d, "dumps")

    def test_images_on_the_rendered_frames_recover_it(self):
        for name, s in self.i.items():
            self.assert_recovers(s, f"images ({name} slab)")

    def test_the_front_ends_agree(self):
        nd, sd = self.d["growth_rate_per_s"], self.d["growth_rate_stderr_per_s"]
        for name, s in self.i.items():
            ni, si = s["growth_rate_per_s"], s["growth_rate_stderr_per_s"]
            self.assertEqual(s["k_c_per_mm"], self.d["k_c_per_mm"])
            self.assertLessEqual(abs(ni - nd), 2 * math.hypot(sd, si),
                                 f"{name}: images {ni} ± {si}, dumps {nd} ± {sd}")
            self.assertEqual(s["frames"], SNAPSHOTS)

    def test_folder_layout(self):
        folder = self.frames["whole"]
        names = sorted(os.listdir(folder))
        self.assertEqual(names[:2], ["frame_0000.png", "frame_0001.png"])
        self.assertEqual(len([n for n in names if n.startswith("frame_")]), SNAPSHOTS)
        self.assertIn("times.csv", names)
        with open(os.path.join(folder, "times.csv")) as f:
            lines = f.read().split()
        self.assertEqual(lines[0], "time_s")
        times = [float(v) for v in lines[1:]]
        self.assertEqual(len(times), SNAPSHOTS)
        for s, t in enumerate(times):
            self.assertAlmostEqual(t, INTERVAL * s, places=12)
        meta = summary(os.path.join(folder, "render.json"))
        self.assertEqual(meta["format"], "fingering-render")
        self.assertEqual((meta["width_px"], meta["height_px"]), (400, 320))
        self.assertAlmostEqual(meta["fps"], 10.0, places=6)
        self.assertEqual(summary(os.path.join(self.frames["front"], "render.json"))
                         ["slab_depth_mm"], 2)
        self.assertIn("analyse with: fingering images", self.render_stdout["whole"])
        self.assertFalse([n for n in os.listdir(self.tmp) if n.startswith(".")])


# A generated bed (the tall tiny bed of test_sweep.py: dumps needs 10 mm clear of the bottom and of
# the free surface), 3 snapshots.
GENERATED = """
duration_s = 0.004
dt_s = 1e-5
snapshot_interval_s = 0.002
checkpoint_interval_s = 0.002
seed = 4
threads = 1
[container]
width_m = 0.012
depth_m = 0.005
height_m = 0.06
[light]
layer_height_m = 0.012
[heavy]
layer_height_m = 0.012
[insertion]
settle_time_s = 0.02
[gas]
enabled = false  # the small preset has it on; 12 mm is no whole number of 5 mm cells
"""


class RenderOfAGeneratedRun(unittest.TestCase):
    def test_whole_depth_frames_give_dumps_interface(self):
        import h5py
        tmp = tempfile.mkdtemp(prefix="fingering_render_sim_")
        try:
            j = lambda name: os.path.join(tmp, name)  # noqa: E731
            with open(j("bed.toml"), "w") as f:
                f.write(GENERATED)
            run("simulate", "--config", j("bed.toml"), "--out", j("run"), "--quiet")
            particles = j("run/particles.h5")
            run("dumps", particles, "--heavy-type", 2, "--light-type", 1, "--render-px-per-mm", 8,
                "--wall-px", 4, "--out", j("d.h5"), "--quiet")
            run("render", particles, "--heavy-type", 2, "--light-type", 1, "--px-per-mm", 8,
                "--out", j("frames"), "--quiet")
            run("images", j("frames"), "--px-per-mm", 8, "--wall-px", 4, "--timestamps",
                j("frames/times.csv"), "--out", j("i.h5"), "--quiet")
            with h5py.File(j("d.h5")) as d, h5py.File(j("i.h5")) as i:
                self.assertEqual(d["interface/z_mm"].shape, i["interface/z_mm"].shape)
                self.assertEqual(d["interface/z_mm"].shape[0], 3)
                self.assertEqual(list(d["interface/time_s"][()]), list(i["interface/time_s"][()]))
                self.assertEqual(list(d["interface/z_mm"][()].ravel()),
                                 list(i["interface/z_mm"][()].ravel()))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class GeneratedSampleWithFingers(unittest.TestCase):
    """The toolkit's own coupled run with fingers (data_samples/generated): dumps on the
    particles and images on the camera's view of the front grains give the same k_c and rates
    within their errors (docs/generator.md, "images vs dumps")."""

    def test_front_view_agrees_with_dumps(self):
        src = os.path.join(os.environ["FINGERING_SOURCE_DIR"], "data_samples", "generated",
                           "particles.h5")
        tmp = tempfile.mkdtemp(prefix="fingering_render_gen_")
        try:
            j = lambda name: os.path.join(tmp, name)  # noqa: E731
            run("dumps", src, "--heavy-type", 2, "--light-type", 1, *ANALYSIS, "--out", j("d.h5"),
                "--summary", j("d.json"), "--quiet")
            run("render", src, "--heavy-type", 2, "--light-type", 1, "--px-per-mm", 4,
                "--slab-depth-mm", 1.7, "--out", j("frames"), "--quiet")
            run("images", j("frames"), "--px-per-mm", 4, "--timestamps", j("frames/times.csv"),
                *ANALYSIS, "--out", j("i.h5"), "--summary", j("i.json"), "--quiet")
            d, i = summary(j("d.json")), summary(j("i.json"))
            self.assertIsNotNone(d["k_c_per_mm"], "fingers grow in the sample")
            self.assertEqual(d["k_c_per_mm"], i["k_c_per_mm"])
            by_k = lambda s: {m["k_per_mm"]: m for m in s["modes"]}  # noqa: E731
            dm, im = by_k(d), by_k(i)
            for k in (d["k_c_per_mm"], d["dominant_k_per_mm"]):
                self.assertIn(k, im, f"mode k = {k} grew in dumps but not in images")
                a, b = dm[k], im[k]
                se = math.hypot(a["growth_rate_stderr_per_s"], b["growth_rate_stderr_per_s"])
                self.assertLessEqual(abs(a["growth_rate_per_s"] - b["growth_rate_per_s"]), 2 * se,
                                     (k, a, b))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class RenderBadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="fingering_render_bad_")
        self.dump = os.path.join(self.tmp, "dump.txt")
        write_bed(self.dump, snapshots=3)
        self.out = os.path.join(self.tmp, "frames")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assert_fails(self, args, *needles):
        before = sorted(os.listdir(self.tmp))
        p = run("render", *args, check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr.count("\n"), 1, p.stderr)
        for needle in needles:
            self.assertIn(needle, p.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)), before, "something was written")

    def test_missing_phase_rule(self):
        self.assert_fails([self.dump, "--dt", DT, "--out", self.out], "--heavy-type")

    def test_bad_resolution(self):
        self.assert_fails([self.dump, "--dt", DT, "--heavy-type", 2, "--light-type", 1,
                           "--px-per-mm", -1, "--out", self.out], "--px-per-mm")

    def test_slab_deeper_than_the_bed(self):
        self.assert_fails([self.dump, "--dt", DT, "--heavy-type", 2, "--light-type", 1,
                           "--slab-depth-mm", 9, "--out", self.out], "--slab-depth-mm")

    def test_no_time(self):
        self.assert_fails([self.dump, "--heavy-type", 2, "--light-type", 1, "--out", self.out],
                          "no time")

    def test_one_snapshot(self):
        one = os.path.join(self.tmp, "one.txt")
        write_bed(one, snapshots=1)
        self.assert_fails([one, "--dt", DT, "--heavy-type", 2, "--light-type", 1,
                           "--out", self.out], "time series")

    def test_unknown_type_half_way_leaves_nothing(self):
        self.assert_fails([self.dump, "--dt", DT, "--heavy-type", 2, "--light-type", 3,
                           "--out", self.out], "type 1")

    def test_existing_folder_needs_force(self):
        os.mkdir(self.out)
        with open(os.path.join(self.out, "frame_0099.png"), "w") as f:
            f.write("stale")
        with open(os.path.join(self.out, "notes.txt"), "w") as f:
            f.write("mine")
        self.assert_fails([self.dump, "--dt", DT, "--heavy-type", 2, "--light-type", 1,
                           "--out", self.out], "--force")
        run("render", self.dump, "--dt", DT, "--heavy-type", 2, "--light-type", 1,
            "--out", self.out, "--force", "--quiet")
        names = sorted(os.listdir(self.out))
        self.assertEqual(names, ["frame_0000.png", "frame_0001.png", "frame_0002.png",
                                 "notes.txt", "render.json", "times.csv"])


if __name__ == "__main__":
    unittest.main()
