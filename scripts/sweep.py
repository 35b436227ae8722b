#!/usr/bin/python3
"""One command for a sweep of the generator, its analyses and the report (issue 12).

    scripts/sweep.py --sweep contact.friction=0,0.1,0.3 --out runs/mu [--preset small]
                     [--config run.toml] [--set key=value ...] [--force]
    scripts/sweep.py --resume runs/mu          # finish what a killed sweep left undone

1. `fingering simulate --sweep KEY=V1,V2,... --out DIR` (or `--resume DIR`): one run folder per
   value, DIR/<key>=<value>/, each with its effective config.toml and particles.h5;
2. `fingering dumps` on each run's particles.h5 (heavy and light types from its config.toml)
   -> DIR/<key>=<value>/<key>=<value>.h5 and .json (skipped when newer than particles.h5);
3. `fingering report` over the results files with --sweep-key KEY -> DIR/report/, whose sweep
   figure draws n(k_c) against the swept value (and the paper's values for contact.friction and
   contact.restitution, Figs. 8a and 10).

Bad input is found by `fingering simulate` before anything is written (one line, exit 2); a
failed run or report stops the driver with its exit code. A run whose `fingering dumps` fails is
left out of the report (named at the end, and the driver exits with that code). Extra `fingering dumps` flags go
after `--dumps-args` (e.g. --dumps-args --render-px-per-mm 8). The executable is --bin, else
$FINGERING_BIN, else `fingering` on the PATH, else this checkout's build tree
(build/release, then build/ci, build/dev: apps/fingering/fingering); none of them is one line
and exit 2.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tomllib


def read_sweep(folder):
    """(key, [values]) from DIR/sweep.txt, written by `fingering simulate --sweep`."""
    with open(os.path.join(folder, "sweep.txt"), encoding="utf-8") as f:
        lines = f.read().splitlines()
    key = lines[0].split("=", 1)[1].strip()
    values = lines[1].split("=", 1)[1].split()
    return key, values


BUILD_PRESETS = ("release", "ci", "dev")


def die(message):
    """Bad input: one line, exit 2 (as the toolkit's own commands)."""
    print("sweep.py: error: " + message, file=sys.stderr)
    sys.exit(2)


def find_bin(given):
    """The fingering executable: --bin, $FINGERING_BIN, the PATH, this checkout's build tree."""
    def runnable(path):
        return os.path.isfile(path) and os.access(path, os.X_OK)
    for what, value in (("--bin", given), ("env FINGERING_BIN", os.environ.get("FINGERING_BIN"))):
        if value:
            path = value if os.sep in value else (shutil.which(value) or value)
            if not runnable(path):
                die(f"{what}: '{value}' is not an executable file")
            return path
    on_path = shutil.which("fingering")
    if on_path:
        return on_path
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    for preset in BUILD_PRESETS:
        path = os.path.join(root, "build", preset, "apps", "fingering", "fingering")
        if runnable(path):
            return path
    die("the fingering executable was not found (give --bin PATH, set FINGERING_BIN, put it "
        "on the PATH, or build it: cmake --preset release && cmake --build --preset release)")


def step(cmd, quiet, stop=True):
    """Runs one command; its exit code (the driver stops on a failure when `stop`)."""
    if not quiet:
        print("sweep: " + " ".join(cmd), file=sys.stderr)
    p = subprocess.run(cmd)
    if p.returncode != 0 and stop:
        sys.exit(p.returncode)
    return p.returncode


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sweep", help="KEY=V1,V2,... (fingering simulate --sweep)")
    ap.add_argument("--out", help="sweep folder to write")
    ap.add_argument("--resume", help="sweep folder to finish")
    ap.add_argument("--preset")
    ap.add_argument("--config")
    ap.add_argument("--set", action="append", default=[], dest="sets")
    ap.add_argument("--force", action="store_true")
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("--bin", help="the fingering executable (default: env FINGERING_BIN, the "
                    "PATH, then this checkout's build/release, build/ci, build/dev)")
    ap.add_argument("--dumps-args", nargs=argparse.REMAINDER, default=[])
    a = ap.parse_args(argv)
    if bool(a.sweep) == bool(a.resume) or (a.sweep and not a.out) or (a.resume and a.out):
        print("sweep.py: error: give --sweep KEY=V1,V2,... --out DIR, or --resume DIR",
              file=sys.stderr)
        return 2
    a.bin = find_bin(a.bin)
    q = ["--quiet"] if a.quiet else []
    # 1. The runs.
    if a.sweep:
        cmd = [a.bin, "simulate", "--sweep", a.sweep, "--out", a.out]
        for flag, v in (("--preset", a.preset), ("--config", a.config)):
            if v:
                cmd += [flag, v]
        for s in a.sets:
            cmd += ["--set", s]
        step(cmd + (["--force"] if a.force else []) + q, a.quiet)
        folder = a.out
    else:
        folder = a.resume
        step([a.bin, "simulate", "--resume", folder] + q, a.quiet)
    key, values = read_sweep(folder)
    # 2. The analyses.
    results, failed = [], []
    for v in values:
        run = os.path.join(folder, f"{key}={v}")
        particles = os.path.join(run, "particles.h5")
        # Named by the value, so the report's tables tell the runs apart.
        out = os.path.join(run, f"{key}={v}.h5")
        if not (os.path.exists(out) and os.path.getmtime(out) >= os.path.getmtime(particles)):
            with open(os.path.join(run, "config.toml"), "rb") as f:
                config = tomllib.load(f)
            # A run whose analysis fails (its own one line above) leaves the sweep; the report
            # covers the others, and the driver ends with that failure's exit code.
            rc = step([a.bin, "dumps", particles, "--heavy-type", str(config["heavy"]["type"]),
                       "--light-type", str(config["light"]["type"]), "--out", out,
                       "--summary", os.path.join(run, f"{key}={v}.json"), "--force"]
                      + q + a.dumps_args, a.quiet, stop=False)
            if rc != 0:
                failed.append((f"{key}={v}", rc))
                continue
        results.append(out)
    # 3. The report.
    if results:
        step([a.bin, "report", *results, "--sweep-key", key, "--out",
              os.path.join(folder, "report"), "--force"] + q, a.quiet)
        if not a.quiet:
            print(f"sweep: report of {len(results)} of {len(values)} runs of {key} in "
                  f"{os.path.join(folder, 'report')}", file=sys.stderr)
    if failed:
        print("sweep.py: error: fingering dumps failed for " +
              ", ".join(name for name, _ in failed) + " (left out of the report)",
              file=sys.stderr)
        return failed[0][1]
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
