"""`cmake --install` into a temporary prefix, then everything used from outside the source tree:
the installed `fingering` analyses a sample and runs `fingering report` with the report scripts
installed beside it; the man page and the bash completion are there and work; `import
fingering` in a venv made with --system-site-packages and a .pth naming the installed package
(run by ctest: install.test_install; PYTHONPATH and FINGERING_BIN are unset)."""
import glob
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import unittest

SRC = os.environ["FINGERING_SOURCE_DIR"]
BUILD = os.environ["FINGERING_BUILD_DIR"]
PYTHON = os.environ.get("FINGERING_PYTHON", "/usr/bin/python3")
WITH_MODULE = os.environ.get("FINGERING_PYTHON_MODULE", "1") == "1"
FRAMES = os.path.join(SRC, "data_samples", "frames")


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


class Installed(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering-install-")
        cls.prefix = os.path.join(cls.tmp, "prefix")
        p = run(["cmake", "--install", BUILD, "--prefix", cls.prefix])
        assert p.returncode == 0, p.stdout + p.stderr
        cls.bin = os.path.join(cls.prefix, "bin", "fingering")
        # The environment of someone who never saw the build: no hints to the source tree.
        cls.env = {k: v for k, v in os.environ.items()
                   if not k.startswith("FINGERING_") and k != "PYTHONPATH"}
        cls.env["PATH"] = os.path.join(cls.prefix, "bin") + ":/usr/bin:/bin"
        cls.env["MPLBACKEND"] = "Agg"
        cls.work = os.path.join(cls.tmp, "work")
        os.makedirs(cls.work)
        # A results file made by the installed executable.
        cls.results = os.path.join(cls.work, "images.h5")
        p = run([cls.bin, "images", FRAMES, "--px-per-mm", "2", "--fps", "10", "--roi",
                 "4,0,400,240", "--max-k-per-mm", "0.05", "--basis", "box", "--out",
                 cls.results, "--summary", os.path.join(cls.work, "images.json"), "--quiet"],
                cwd=cls.work, env=cls.env)
        assert p.returncode == 0, p.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_layout(self):
        for rel in ("bin/fingering", "share/fingering/report/make_report.py",
                    "share/fingering/report/check_deps.py",
                    "share/bash-completion/completions/fingering"):
            self.assertTrue(os.path.isfile(os.path.join(self.prefix, rel)), rel)
        self.assertTrue(glob.glob(os.path.join(self.prefix,
                                               "share/fingering/report/fingering_report/*.py")))

    def test_report_uses_the_installed_scripts(self):
        scripts = os.path.join(self.prefix, "share", "fingering", "report")
        probe = os.path.join(scripts, "check_deps.py")
        with open(probe) as f:
            saved = f.read()
        try:
            # A probe that names itself: the installed scripts are the ones run.
            with open(probe, "w") as f:
                f.write("print('installed probe ran'); raise SystemExit(3)\n")
            p = run([self.bin, "report", self.results, "--out", "rep0"], cwd=self.work,
                    env=self.env)
            self.assertEqual((p.returncode, p.stderr.strip()),
                             (2, "fingering: error: installed probe ran"))
        finally:
            with open(probe, "w") as f:
                f.write(saved)
        p = run([self.bin, "report", self.results, "--out", "rep", "--quiet"], cwd=self.work,
                env=self.env)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.isfile(os.path.join(self.work, "rep", "index.html")))

    def test_man_page(self):
        man = os.path.join(self.prefix, "share", "man", "man1", "fingering.1")
        if not shutil.which("help2man"):
            self.skipTest("help2man is not installed (Debian package help2man)")
        text = open(man).read()
        self.assertIn(".TH FINGERING", text)
        for sub in ("theory", "images", "dumps", "report", "simulate"):
            self.assertIn(sub, text)

    def test_bash_completion(self):
        comp = os.path.join(self.prefix, "share", "bash-completion", "completions", "fingering")

        def complete(*words):
            """COMPREPLY for the words typed, the last one being completed ("" for none)."""
            script = (f"source {shlex.quote(comp)}; COMP_WORDS=({' '.join(map(shlex.quote, words))}); "
                      f"COMP_CWORD={len(words) - 1}; _fingering; printf '%s\\n' \"${{COMPREPLY[@]}}\"")
            p = run(["bash", "-c", script], cwd=self.work, env=self.env)
            self.assertEqual(p.returncode, 0, p.stderr)
            return p.stdout.split()

        self.assertEqual(complete("fingering", "ima"), ["images"])
        self.assertIn("theory", complete("fingering", ""))
        self.assertIn("--px-per-mm", complete("fingering", "images", "--px"))
        self.assertIn("viscosity", complete("fingering", "theory", "vis"))

    def test_python_package_in_a_venv(self):
        if not WITH_MODULE:
            self.skipTest("built without the Python package (FINGERING_PYTHON_MODULE OFF)")
        packages = glob.glob(os.path.join(self.prefix, "lib", "python3*", "dist-packages"))
        self.assertEqual(len(packages), 1, packages)
        venv = os.path.join(self.tmp, "venv")
        p = run([PYTHON, "-m", "venv", "--system-site-packages", "--without-pip", venv])
        self.assertEqual(p.returncode, 0, p.stderr)
        vpy = os.path.join(venv, "bin", "python")
        site = run([vpy, "-c", "import site; print(site.getsitepackages()[0])"],
                   env=self.env).stdout.strip()
        with open(os.path.join(site, "fingering-prefix.pth"), "w") as f:
            f.write(packages[0] + "\n")
        code = ("import fingering, json\n"
                "print(fingering.__file__)\n"
                "print(fingering.find_executable())\n"
                "r = fingering.images(%r, px_per_mm=2, fps=10, roi=(4, 0, 400, 240),\n"
                "                     max_k_per_mm=0.05, basis='box')\n"
                "print(json.dumps(r.summary['k_c_per_mm']))\n"
                "print(fingering.theory.eq8(0.015, eta=1.98))\n" % FRAMES)
        p = run([vpy, "-c", code], cwd=self.work, env=self.env)
        self.assertEqual(p.returncode, 0, p.stderr)
        where, exe, kc, n = p.stdout.split()
        self.assertTrue(where.startswith(packages[0]), where)
        self.assertEqual(exe, self.bin)
        import json
        self.assertEqual(float(kc), json.load(open(os.path.join(self.work, "images.json")))
                         ["k_c_per_mm"])
        self.assertGreater(float(n), 0)


if __name__ == "__main__":
    unittest.main()
