#!/usr/bin/python3
"""One step of the paper workflow (workflows/paper/Snakefile), so that its rules stay one line.

    step.py simulate --bin B --out RUN [--preset P] [--config C] [--set k=v ...]
    step.py dumps    --bin B --run RUN --out RESULTS.h5 --summary S.json [-- dumps flags]
    step.py render   --bin B --run RUN --out FRAMES [-- render flags]

simulate: a run folder that is complete is left as it is; one with a checkpoint is continued with
`fingering simulate --resume` (a killed job loses only what came after its last checkpoint); any
other (killed before its first checkpoint) is started again with --force. The heavy/light types
given to dumps and render are the run's own (its config.toml). Exit codes are fingering's.
"""
import argparse
import os
import subprocess
import sys
import tomllib


def run(cmd):
    print("step: " + " ".join(cmd), file=sys.stderr, flush=True)
    return subprocess.run(cmd).returncode


def complete(folder):
    # particles.xdmf is written after particles.h5, once the run has ended.
    return all(os.path.exists(os.path.join(folder, f)) for f in ("particles.h5", "particles.xdmf"))


def phase_flags(folder):
    with open(os.path.join(folder, "config.toml"), "rb") as f:
        config = tomllib.load(f)
    return ["--heavy-type", str(config["heavy"]["type"]), "--light-type", str(config["light"]["type"])]


def simulate(a):
    if complete(a.out):
        return 0
    if os.path.exists(os.path.join(a.out, "checkpoint.bin")):
        return run([a.bin, "simulate", "--resume", a.out, "--quiet"])
    cmd = [a.bin, "simulate", "--out", a.out, "--quiet"]
    if os.path.exists(a.out):
        cmd.append("--force")  # killed before its first checkpoint: nothing to keep
    for flag, value in (("--preset", a.preset), ("--config", a.config)):
        if value:
            cmd += [flag, value]
    for s in a.set:
        cmd += ["--set", s]
    return run(cmd)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("step", choices=("simulate", "dumps", "render"))
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--run")
    ap.add_argument("--summary")
    ap.add_argument("--preset")
    ap.add_argument("--config")
    ap.add_argument("--set", action="append", default=[])
    # What follows `--` goes to fingering as it is.
    rest = argv[argv.index("--") + 1:] if "--" in argv else []
    a = ap.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    if a.step == "simulate":
        return simulate(a)
    particles = os.path.join(a.run, "particles.h5")
    if a.step == "dumps":
        return run([a.bin, "dumps", particles, *phase_flags(a.run), "--out", a.out,
                    "--summary", a.summary, "--force", "--quiet", *rest])
    return run([a.bin, "render", particles, *phase_flags(a.run), "--out", a.out, "--force",
                "--quiet", *rest])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
