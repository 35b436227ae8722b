"""End-to-end tests of `fingering report` (scripts/report) on results made from the samples.

Results come from the real front ends: `fingering images` on data_samples/frames, `fingering dumps`
on data_samples/liggghts, and `fingering images` on a narrower synthetic bed. The two image results
form a sweep over the box width (found in the generator's truth.json; a dumps file's in
/interface@box_width_mm); all three together, of two kinds, or files without a swept parameter,
get no sweep figures.
The tests check every figure file (PNG signature and size, SVG parses as XML), that index.html is
self-contained, embeds every figure and shows the summary's numbers in the report's format
(4 significant digits; a value with its standard error rounded to the error's 2 significant
digits), that the PNGs carry 300 dpi, that no title names a file, that the synthetic run shows its
truth and the dispersion fit its band, that a file missing groups gives visible notes
instead of a traceback, and that bad input exits 2 with one line and leaves nothing behind.
Standard library plus h5py (a Debian dependency of the report) for making partial files.
"""
import base64
import glob
import json
import os
import re
import shutil
import struct
import subprocess
import tempfile
import unittest
import xml.etree.ElementTree as ET

BIN = os.environ["FINGERING_BIN"]
SRC = os.environ.get("FINGERING_SOURCE_DIR",
                     os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
SAMPLES = os.path.join(SRC, "data_samples")
PY = os.environ.get("FINGERING_PYTHON", "/usr/bin/python3")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

PER_FILE = ["snapshot", "interface_spectra", "growth_kc", "growth_modes", "dispersion"]
DUMPS_EXTRA = ["yield", "pressure_profile", "void_fraction"]
SWEEP = ["sweep_kc", "sweep_growth", "sweep_dispersion"]


def run(*args, check=True, env=None, cmd=None):
    p = subprocess.run([*(cmd or [BIN]), *map(str, args)], capture_output=True, text=True,
                       timeout=600, env=env)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def g4(x):
    return format(x, ".4g")


def pm_text(value, error):
    """value ± error as the report prints it, computed independently with Decimal: the error to
    2 significant digits, the value to the same decimal place (half-even on the exact binary
    value, as Python's own formatting rounds)."""
    from decimal import ROUND_HALF_EVEN, Decimal
    e = Decimal(format(error, ".1e"))
    q = Decimal(1).scaleb(e.adjusted() - 1)
    return (f"{Decimal(value).quantize(q, rounding=ROUND_HALF_EVEN)} ± "
            f"{e.quantize(q, rounding=ROUND_HALF_EVEN)}")


def png_dpi(path):
    """The resolution in the PNG's pHYs chunk (dots per inch, rounded), or None without one."""
    with open(path, "rb") as f:
        data = f.read()
    pos = 8
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        if kind == b"pHYs":
            x, y, unit = struct.unpack(">IIB", data[pos + 8:pos + 17])
            return round(x * 0.0254) if unit == 1 and x == y else None
        pos += 12 + length
    return None


class ReportEndToEnd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_report_")
        t = cls.tmp
        cls.images = os.path.join(t, "images.h5")
        run("images", os.path.join(SAMPLES, "frames"), "--px-per-mm", 2, "--fps", 10, "--roi",
            "4,0,400,240", "--max-k-per-mm", 0.05, "--out", cls.images, "--summary",
            os.path.join(t, "images.json"), "--quiet")
        lig = os.path.join(SAMPLES, "liggghts")
        cls.dumps = os.path.join(t, "dumps.h5")
        run("dumps", os.path.join(lig, "dump.vibrated.txt"), "--dt", "1e-5", "--contacts",
            os.path.join(lig, "pair.vibrated.local"), "--contact-layout", "pos id force",
            "--wall-contacts", os.path.join(lig, "wall.vibrated.local"), "--heavy-type", 2,
            "--light-type", 1, "--lambda-c-mm", 20, "--out", cls.dumps, "--summary",
            os.path.join(t, "dumps.json"), "--quiet")
        # A 100 mm wide synthetic bed (synth's default wall modes, so k_c doubles).
        frames = os.path.join(t, "narrow")
        run("synth", "frames", "--out", frames, "--frames", 50, "--fps", 10, "--width-px", 208,
            "--height-px", 160, "--px-per-mm", 2, "--quiet")
        cls.narrow = os.path.join(t, "narrow.h5")
        run("images", frames, "--px-per-mm", 2, "--fps", 10, "--roi", "4,0,200,160",
            "--max-k-per-mm", 0.08, "--out", cls.narrow, "--summary",
            os.path.join(t, "narrow.json"), "--quiet")
        cls.summaries = {}
        for name in ("images", "dumps", "narrow"):
            with open(os.path.join(t, name + ".json")) as f:
                cls.summaries[name] = json.load(f)
        # One report of all three: files of two kinds are no sweep, even with a swept key.
        cls.out = os.path.join(t, "report")
        cls.result = run("report", cls.images, cls.narrow, cls.dumps, "--out", cls.out,
                         "--sweep-key", "box_width_mm", "--sweep-label", "box width (mm)",
                         "--quiet")
        with open(os.path.join(cls.out, "index.html"), encoding="utf-8") as f:
            cls.html = f.read()
        # The box-width sweep proper: the two image results.
        cls.sweep_out = os.path.join(t, "sweep")
        run("report", cls.images, cls.narrow, "--out", cls.sweep_out, "--sweep-key",
            "box_width_mm", "--sweep-label", "box width (mm)", "--quiet")
        with open(os.path.join(cls.sweep_out, "index.html"), encoding="utf-8") as f:
            cls.sweep_html = f.read()
        cls.ids = {"images": "01_images", "narrow": "02_narrow", "dumps": "03_dumps"}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def expected_figures(self):
        names = []
        for key in ("images", "narrow"):
            names += [f"{self.ids[key]}_{n}" for n in PER_FILE]
        # No mode grows in the short LIGGGHTS sample: no further growth fits, no n(k).
        names += [f"{self.ids['dumps']}_{n}" for n in ["snapshot", "interface_spectra",
                                                       "growth_kc"] + DUMPS_EXTRA]
        return names

    # ---- files ----------------------------------------------------------------------------

    def test_prints_where_the_report_is(self):
        last = self.result.stdout.strip().splitlines()[-1]
        self.assertEqual(last, "report: " + os.path.join(self.out, "index.html"))

    def test_every_figure_is_a_valid_png_and_svg(self):
        for name in self.expected_figures():
            png = os.path.join(self.out, "figures", name + ".png")
            svg = os.path.join(self.out, "figures", name + ".svg")
            with open(png, "rb") as f:
                data = f.read()
            self.assertEqual(data[:8], PNG_SIGNATURE, png)
            self.assertEqual(data[12:16], b"IHDR", png)
            width, height = struct.unpack(">II", data[16:24])
            self.assertGreater(width, 400, png)
            self.assertGreater(height, 250, png)
            self.assertGreater(len(data), 8000, png)
            root = ET.parse(svg).getroot()
            self.assertTrue(root.tag.endswith("svg"), svg)
            self.assertGreater(os.path.getsize(svg), 8000, svg)

    def test_no_figure_beyond_the_expected_ones_and_none_failed(self):
        made = sorted(os.path.basename(p)[:-4] for p in glob.glob(
            os.path.join(self.out, "figures", "*.png")))
        self.assertEqual(made, sorted(self.expected_figures()))
        self.assertNotIn('class="error"', self.html)
        self.assertNotIn("Traceback", self.html + self.result.stderr)

    def test_pdf_holds_a_page_per_figure(self):
        with open(os.path.join(self.out, "report.pdf"), "rb") as f:
            pdf = f.read()
        self.assertTrue(pdf.startswith(b"%PDF-"))
        pages = len(re.findall(rb"/Type\s*/Page[^s]", pdf))
        self.assertGreaterEqual(pages, len(self.expected_figures()) + 1)

    def test_no_temporary_folders_left(self):
        leftovers = [p for p in os.listdir(self.tmp) if p.startswith(".report.")]
        self.assertEqual(leftovers, [])

    # ---- HTML -----------------------------------------------------------------------------

    def test_html_embeds_and_links_every_figure(self):
        for name in self.expected_figures():
            for ext in ("png", "svg"):
                self.assertIn(f'href="figures/{name}.{ext}"', self.html)
            # index.html embeds a 110-dpi copy of each figure; the file keeps the paper's 300.
            m = re.search(rf'<figure id="{name}"[^>]*><img[^>]*src="data:image/png;base64,'
                          r'([A-Za-z0-9+/=]+)"', self.html)
            self.assertIsNotNone(m, name)
            embedded = os.path.join(self.tmp, "embedded.png")
            with open(embedded, "wb") as f:
                f.write(base64.b64decode(m.group(1)))
            self.assertEqual(png_dpi(embedded), 110, name)

    def test_png_files_are_300_dpi_by_default(self):
        for name in self.expected_figures():
            self.assertEqual(png_dpi(os.path.join(self.out, "figures", name + ".png")), 300, name)

    def test_titles_name_no_file(self):
        # The SVGs store text as paths, each with its text in a comment: every title and label.
        names = ["images.h5", "narrow.h5", "dumps.h5", "frame_0000.jpg", "frame_0063.jpg"]
        for svg in glob.glob(os.path.join(self.out, "figures", "*.svg")):
            with open(svg, encoding="utf-8") as f:
                texts = re.findall(r"<!-- (.*?) -->", f.read())
            self.assertTrue(texts, svg)
            for text in texts:
                for name in names:
                    self.assertNotIn(name, text, f"{os.path.basename(svg)}: {text}")
        # The file goes in the caption instead.
        caption = re.search(r'<figure id="01_images_growth_kc".*?<figcaption>(.*?)</figcaption>',
                            self.html, re.S).group(1)
        self.assertIn("File images.h5 (images).", caption)

    def test_synthetic_runs_show_the_truth(self):
        # The sample frames were made by `fingering synth frames` (truth.json beside them).
        for name in ("growth_kc", "dispersion"):
            caption = re.search(rf'<figure id="01_images_{name}".*?<figcaption>(.*?)'
                                r"</figcaption>", self.html, re.S).group(1)
            self.assertIn("truth.json beside the frames", caption, name)
        with open(os.path.join(self.out, "figures", "01_images_dispersion.svg"),
                  encoding="utf-8") as f:
            self.assertIn("<!-- truth n(k) (generator) -->", f.read())

    def test_dispersion_fit_has_a_band(self):
        caption = re.search(r'<figure id="01_images_dispersion".*?<figcaption>(.*?)</figcaption>',
                            self.html, re.S).group(1)
        self.assertIn("Shaded: Eq. (8) with the fitted η ± its standard error", caption)

    def test_html_is_self_contained(self):
        # Every image is embedded; no script, stylesheet or image is loaded from elsewhere.
        self.assertEqual(re.findall(r'src="(?!data:)', self.html), [])
        self.assertNotIn("<link", self.html)
        self.assertNotIn("<script", self.html)

    def test_html_shows_the_summary_numbers(self):
        for key in ("images", "narrow"):
            s = self.summaries[key]
            self.assertIsNotNone(s["k_c_per_mm"])
            for text in (f"{g4(s['k_c_per_mm'])} mm⁻¹", f"{g4(s['lambda_c_mm'])} mm",
                         f"{pm_text(s['growth_rate_per_s'], s['growth_rate_stderr_per_s'])} s⁻¹",
                         f"{g4(s['fit_window_s'][0])}–{g4(s['fit_window_s'][1])} s",
                         f"{g4(s['onset_s'])} s",
                         f"{g4(s['eta_from_lambda_pa_s'])} Pa·s",
                         f"{g4(s['eta_from_dispersion_fit_pa_s'])} Pa·s"):
                self.assertIn(text, self.html, f"{key}: {text}")
        d = self.summaries["dumps"]
        self.assertIn(f"<td class=\"num\">{g4(d['solid_fraction_bulk'])}</td>", self.html)
        self.assertIn(pm_text(d["Y_c"], d["Y_c_error"]), self.html)

    def test_captions_carry_the_key_numbers(self):
        s = self.summaries["images"]
        caption = re.search(r'<figure id="01_images_growth_kc".*?<figcaption>(.*?)</figcaption>',
                            self.html, re.S).group(1)
        for text in (f"k_c = {g4(s['k_c_per_mm'])} mm⁻¹", f"onset {g4(s['onset_s'])} s",
                     f"{g4(s['eta_from_lambda_pa_s'])} Pa·s (Eq. 12)"):
            self.assertIn(text, caption)

    def test_frames_are_found_and_drawn(self):
        caption = re.search(r'<figure id="01_images_snapshot".*?<figcaption>(.*?)</figcaption>',
                            self.html, re.S).group(1)
        self.assertIn(os.path.join(SAMPLES, "frames", "frame_0000.jpg"), caption)
        self.assertNotIn("not found", caption)

    def test_what_the_dumps_sample_lacks_is_said(self):
        for name in ("growth_modes", "dispersion"):
            self.assertRegex(self.html, rf'data-figure="03_dumps_{name}"><b>[^<]*not drawn\.</b>'
                                        r"[^<]*no mode grew")

    @staticmethod
    def sweep_table(html):
        table = html[html.index("<h2>Sweep over box width (mm)</h2>"):]
        table = table[:table.index("</table>")]
        rows = re.findall(r"<tr><td[^>]*>([^<]*)</td><td[^>]*>([^<]*)</td><td[^>]*>([^<]*)</td>",
                          table)
        return {r[0]: (r[1], r[2]) for r in rows}

    def test_files_of_two_kinds_are_no_sweep(self):
        self.assertNotIn("<h2>Sweep over", self.html)
        self.assertIn("no sweep figures: the files are of different kinds (dumps, images)",
                      self.html)
        self.assertEqual(glob.glob(os.path.join(self.out, "figures", "sweep_*")), [])

    def test_a_sweep_of_one_kind_gets_the_sweep_figures(self):
        for name in SWEEP:
            with open(os.path.join(self.sweep_out, "figures", name + ".png"), "rb") as f:
                self.assertEqual(f.read(8), PNG_SIGNATURE, name)
        self.assertNotIn('class="error"', self.sweep_html)

    def test_files_without_a_swept_parameter_are_no_sweep(self):
        out = os.path.join(self.tmp, "nokey")
        run("report", self.images, self.narrow, "--out", out, "--quiet")
        with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
            html = f.read()
        self.assertIn("no sweep figures: 2 files but no swept parameter", html)
        self.assertEqual(glob.glob(os.path.join(out, "figures", "sweep_*")), [])

    def test_sweep_values_come_from_the_metadata(self):
        got = self.sweep_table(self.sweep_html)
        # The generator's truth for the frames; the dumps file's own attribute for the dumps.
        with open(os.path.join(SAMPLES, "frames", "truth.json")) as f:
            self.assertEqual(json.load(f)["geometry"]["box_width_mm"], 200)
        with open(os.path.join(self.tmp, "narrow", "truth.json")) as f:
            self.assertEqual(json.load(f)["geometry"]["box_width_mm"], 100)
        self.assertEqual(got["images.h5"][0], "200")
        self.assertIn("truth.json", got["images.h5"][1])
        self.assertEqual(got["narrow.h5"][0], "100")
        self.assertIn("truth.json", got["narrow.h5"][1])
        # A dumps file's own attribute (a sweep of the dumps result and a copy of it).
        import h5py
        with h5py.File(self.dumps, "r") as f:
            width = float(f["interface"].attrs["box_width_mm"])
        copy = os.path.join(self.tmp, "dumps_copy.h5")
        shutil.copy(self.dumps, copy)
        out = os.path.join(self.tmp, "dumps_sweep")
        run("report", self.dumps, copy, "--out", out, "--sweep-key", "box_width_mm",
            "--sweep-label", "box width (mm)", "--quiet")
        with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
            got = self.sweep_table(f.read())
        self.assertEqual(got["dumps.h5"][0], g4(width))
        self.assertIn("/interface@box_width_mm", got["dumps.h5"][1])

    # ---- partial files and bad input ------------------------------------------------------

    def partial_copy(self, name, groups):
        import h5py  # a report dependency (python3-h5py)
        path = os.path.join(self.tmp, name)
        shutil.copy(self.images, path)
        with h5py.File(path, "a") as f:
            for g in groups:
                del f[g]
        return path

    def test_missing_groups_give_notes_not_a_traceback(self):
        a = self.partial_copy("nogrowth.h5", ["growth", "theory"])
        b = self.partial_copy("nospectra.h5", ["spectra"])
        out = os.path.join(self.tmp, "partial")
        p = run("report", f"{a}:1.5", f"{b}:3", "--out", out, "--sweep-key", "mu_p", "--quiet")
        self.assertNotIn("Traceback", p.stderr)
        with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
            html = f.read()
        self.assertIn("nogrowth.h5: group /growth is missing from the file", html)
        self.assertIn("nogrowth.h5: group /theory is missing from the file", html)
        self.assertIn("nospectra.h5: group /spectra is missing from the file", html)
        self.assertRegex(html, r'data-figure="01_nogrowth_growth_kc"><b>[^<]*not drawn\.</b> '
                               r"/growth is missing")
        self.assertRegex(html, r'data-figure="01_nogrowth_dispersion"><b>[^<]*not drawn\.</b>')
        self.assertRegex(html, r'data-figure="02_nospectra_interface_spectra"><b>[^<]*not drawn'
                               r"\.</b> /spectra/k_per_mm is missing")
        self.assertNotIn('class="error"', html)
        # What the file still has is drawn.
        for name in ("01_nogrowth_snapshot", "01_nogrowth_interface_spectra",
                     "02_nospectra_snapshot", "02_nospectra_dispersion", "sweep_kc"):
            with open(os.path.join(out, "figures", name + ".png"), "rb") as f:
                self.assertEqual(f.read(8), PNG_SIGNATURE, name)
        # Values given as FILE:VALUE.
        self.assertRegex(html, r"<td[^>]*>nogrowth.h5</td><td[^>]*>1.5</td><td[^>]*>command line")

    def assert_one_line_error(self, p, *needles):
        self.assertEqual(p.returncode, 2, p.stderr)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertTrue(lines[0].startswith("fingering: error: "), lines[0])
        for n in needles:
            self.assertIn(n, lines[0])

    def test_bad_inputs_exit_2_and_write_nothing(self):
        out = os.path.join(self.tmp, "bad")
        missing = os.path.join(self.tmp, "nope.h5")
        self.assert_one_line_error(run("report", missing, "--out", out, check=False),
                                   missing, "no such file")
        not_hdf5 = os.path.join(self.tmp, "images.json")
        self.assert_one_line_error(run("report", not_hdf5, "--out", out, check=False),
                                   not_hdf5, "not an HDF5 file")
        import h5py
        other = os.path.join(self.tmp, "other.h5")
        with h5py.File(other, "w") as f:
            f.attrs["format"] = "something-else"
        self.assert_one_line_error(run("report", other, "--out", out, check=False),
                                   other, "not a fingering results file", "fingering-results")
        self.assert_one_line_error(run("report", self.images, "--out",
                                       os.path.join(self.tmp, "no", "such", "dir"), check=False),
                                   "does not exist")
        self.assertFalse(os.path.exists(out))
        # The script run directly checks the same.
        script = os.path.join(SRC, "scripts", "report", "make_report.py")
        self.assert_one_line_error(run(other, "--out", out, check=False, cmd=[PY, script]),
                                   "not a fingering results file")
        self.assertFalse(os.path.exists(out))
        self.assertEqual([p for p in os.listdir(self.tmp) if p.startswith(".bad.")], [])

    def test_existing_report_needs_force(self):
        out = os.path.join(self.tmp, "again")
        os.mkdir(out)
        with open(os.path.join(out, "keep.txt"), "w") as f:
            f.write("not a report")
        # A folder that is not a report is never replaced, even with --force.
        self.assert_one_line_error(run("report", self.images, "--out", out, "--force",
                                       check=False), "not a fingering report")
        os.remove(os.path.join(out, "keep.txt"))
        partial = self.partial_copy("small.h5", ["growth", "theory", "spectra"])
        run("report", partial, "--out", out, "--quiet")
        self.assert_one_line_error(run("report", partial, "--out", out, check=False), "--force")
        with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
            before = f.read()
        other = self.partial_copy("other_small.h5", ["growth", "theory", "spectra"])
        run("report", other, "--out", out, "--force", "--quiet")
        with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
            after = f.read()
        self.assertIn("small.h5", before)
        self.assertIn("other_small.h5", after)
        self.assertNotIn(">small.h5 <small>", after)
        self.assertEqual([p for p in os.listdir(self.tmp) if p.startswith(".again.")], [])

    def test_missing_python_or_package_is_named(self):
        self.assert_one_line_error(
            run("report", self.images, "--out", os.path.join(self.tmp, "x"), "--python",
                os.path.join(self.tmp, "no-python"), check=False), "--python", "python3")
        # An interpreter that does not see Debian's packages (-S: no site-packages).
        fake = os.path.join(self.tmp, "python-without-site")
        with open(fake, "w") as f:
            f.write(f"#!/bin/sh\nexec {PY} -S \"$@\"\n")
        os.chmod(fake, 0o755)
        env = dict(os.environ, FINGERING_PYTHON=fake)
        p = run("report", self.images, "--out", os.path.join(self.tmp, "x"), check=False, env=env)
        self.assert_one_line_error(p, "python3-numpy", "apt-get install")
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x")))

    def test_script_has_help(self):
        script = os.path.join(SRC, "scripts", "report", "make_report.py")
        p = run("--help", cmd=[PY, script])
        self.assertIn("--sweep-key", p.stdout)
        self.assertIn("--out", p.stdout)


if __name__ == "__main__":
    unittest.main()
