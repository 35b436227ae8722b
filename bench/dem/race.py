#!/usr/bin/python3
"""DEM race: `fingering simulate` against Debian's LIGGGHTS 3.8 on the same vibrated, settled
binary bed (~20,000 particles, 100 x 10 mm, two 20 mm layers), same contact model
(hertz tangential history), dt 1e-5 s, skin 0.2 mm, A = 1 mm, f = 10 Hz.

  /usr/bin/python3 bench/dem/race.py --bin build/release/apps/fingering/fingering [--steps 2000]

1. settles the bed once with fingering (cached in --work), 2. runs the vibrated bed from that
state with fingering on 1 and 2 threads and LIGGGHTS (exported deck, same initial particles) on
1 and 2 MPI ranks, interleaved, best of --repeats, 3. prints particle-steps/s and the ratios,
and the paper preset's particle count with its projected wall time for 5 s simulated.
The 1-thread and 1-rank runs are pinned to each CPU in turn (taskset), because a VM's host may
give its two virtual CPUs different shares: per-core ratios are taken CPU by CPU, and the
2-thread speed-up is printed against the fastest CPU and against the mean of both.

Beside the wall-clock rates it prints, for 1 thread and 1 rank, the rate per CPU-second of the
stepping: the CPU time (user + system, getrusage of the children) of the full run less that of
a 1-step run of the same set-up (same start-up, reading and output: fingering writes its two
snapshots, LIGGGHTS its dumps at both steps). On a shared machine whose load leaves a process a
fraction of a core, wall time measures the load; CPU time much less so."""
import argparse
import os
import re
import resource
import shutil
import subprocess
import sys
import time

BED = """
duration_s = {duration}
dt_s = 1e-5
snapshot_interval_s = {duration}
checkpoint_interval_s = 100.0
log_interval_s = {duration}
seed = 1
threads = {threads}
skin_m = 2e-4
[container]
width_m = {width}
depth_m = 0.01
height_m = 0.1
[vibration]
amplitude_m = 0.001
frequency_hz = 10.0
[light]
layer_height_m = {layer}
[heavy]
layer_height_m = {layer}
[insertion]
settle_time_s = {settle}
[output]
compression_level = 0
[gas]
enabled = false
"""


def sh(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{p.stderr[-3000:]}")
    return p


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def sh_cpu(cmd, **kw):
    """sh(), and the CPU seconds (user + system) the command and its children used."""
    c0 = child_cpu()
    p = sh(cmd, **kw)
    return p, child_cpu() - c0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--work", default="/tmp/fingering_dem_race")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--settle", type=float, default=0.25)
    ap.add_argument("--width-mm", type=float, default=100.0, help="container width (100: ~20,000 particles)")
    ap.add_argument("--layer-mm", type=float, default=20.0, help="height of each settled layer")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    a.work = os.path.join(a.work, f"w{a.width_mm:g}_l{a.layer_mm:g}")
    os.makedirs(a.work, exist_ok=True)
    settled = os.path.join(a.work, "settled", "particles.h5")
    if not os.path.exists(settled):
        cfg = os.path.join(a.work, "settle.toml")
        with open(cfg, "w") as f:
            f.write(BED.format(duration=1e-5, threads=2, settle=a.settle, width=a.width_mm / 1e3, layer=a.layer_mm / 1e3))
        t0 = time.time()
        sh([a.bin, "simulate", "--config", cfg, "--out", os.path.join(a.work, "settled"), "--force", "--quiet"])
        print(f"settled the bed in {time.time() - t0:.0f} s", flush=True)
    duration = a.steps * 1e-5
    # One-core runs are pinned to each CPU in turn (taskset): on a VM the host may give one
    # virtual CPU much less than the other (here up to 25 % less), and an unpinned run lands on
    # either. Per-core ratios are then taken CPU by CPU, and the 2-thread speed-up is given
    # against the fastest CPU and against the mean of the two (the cores it actually runs on).
    cpus = list(range(os.cpu_count() or 1)) if shutil.which("taskset") else [None]
    pin = lambda c: [] if c is None else ["taskset", "-c", str(c)]
    results = {}
    cpu_rates = {}
    loop = "?"

    def fingering(threads, c):
        nonlocal loop
        cfg = os.path.join(a.work, f"run{threads}.toml")
        with open(cfg, "w") as f:
            f.write(BED.format(duration=duration, threads=threads, settle=a.settle, width=a.width_mm / 1e3, layer=a.layer_mm / 1e3))
        out = os.path.join(a.work, f"fingering{threads}")
        p, cpu = sh_cpu(pin(c) + [a.bin, "simulate", "--config", cfg, "--initial", settled, "--out", out, "--force"])
        m = re.search(r"(\d+) particles, (\d+) steps.* ([0-9.e+]+) particle-steps/s", p.stderr)
        lm = re.search(r"contact loop (\S+)", p.stderr)
        loop = lm.group(1) if lm else "?"
        n, rate = int(m.group(1)), float(m.group(3))
        if threads == 1:
            short = os.path.join(a.work, "run1_short.toml")
            with open(short, "w") as f:
                f.write(BED.format(duration=1e-5, threads=1, settle=a.settle, width=a.width_mm / 1e3, layer=a.layer_mm / 1e3))
            _, cpu0 = sh_cpu(pin(c) + [a.bin, "simulate", "--config", short, "--initial", settled, "--out", out + "_short", "--force", "--quiet"])
            cpu_rates.setdefault(("fingering", c), []).append(n * (a.steps - 1) / (cpu - cpu0))
        return n, rate

    def liggghts(ranks, c, deck):
        cmd = ["liggghts", "-in", "in.fingering", "-screen", "/dev/null", "-log", f"log.{ranks}"]
        if ranks > 1:
            cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
        _, cpu = sh_cpu(pin(c) + cmd, cwd=deck)
        log = open(os.path.join(deck, f"log.{ranks}")).read()
        loops = re.findall(r"Loop time of ([0-9.e+]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
        t, _, s, natoms = loops[-1]
        if ranks == 1:
            # The same deck for 1 step, dumping at both steps as the full run does.
            text = open(os.path.join(deck, "in.fingering")).read()
            text = re.sub(r"^(dump\s+\S+\s+all\s+(?:custom|local))\s+\d+", r"\1 1", text, flags=re.M)
            text = re.sub(r"^run\s+\d+", "run 1", text, flags=re.M)
            with open(os.path.join(deck, "in.short"), "w") as f:
                f.write(text)
            _, cpu0 = sh_cpu(pin(c) + ["liggghts", "-in", "in.short", "-screen", "/dev/null", "-log", "log.short"], cwd=deck)
            cpu_rates.setdefault(("LIGGGHTS", c), []).append(int(natoms) * (int(s) - 1) / (cpu - cpu0))
        return int(natoms) * int(s) / float(t)

    deck = os.path.join(a.work, "deck")
    for rep in range(a.repeats):
        for c in cpus:
            n, rate = fingering(1, c)
            results.setdefault(("fingering", 1, c), []).append(rate)
        n, rate = fingering(2, None)
        results.setdefault(("fingering", 2, None), []).append(rate)
        sh([a.bin, "simulate", "--config", os.path.join(a.work, "run1.toml"), "--initial", settled, "--export-liggghts", deck, "--force", "--quiet"])
        for c in cpus:
            results.setdefault(("LIGGGHTS", 1, c), []).append(liggghts(1, c, deck))
        results.setdefault(("LIGGGHTS", 2, None), []).append(liggghts(2, None, deck))
    best = {k: max(v) for k, v in results.items()}
    where = lambda c: "" if c is None else f", CPU {c}"
    print(f"\nparticles: {n}, steps per run: {a.steps}, best of {a.repeats}, fingering's contact loop: {loop}")
    print("| code | particle-steps/s |\n| --- | --- |")
    for (code, par, c), v in best.items():
        unit = "thread(s)" if code == "fingering" else "rank(s)"
        print(f"| {code} {par} {unit}{where(c)} | {v:.3g} |")
    f1 = {c: best[("fingering", 1, c)] for c in cpus}
    l1 = {c: best[("LIGGGHTS", 1, c)] for c in cpus}
    f2, l2 = best[("fingering", 2, None)], best[("LIGGGHTS", 2, None)]
    per_core = {c: f1[c] / l1[c] for c in cpus}
    print("\nper core (1 thread vs 1 rank on the same CPU): " +
          ", ".join(f"{per_core[c]:.2f}{where(c)}" for c in cpus) + f"; 2 cores: {f2 / l2:.2f}")
    mean1 = sum(f1.values()) / len(f1)
    print(f"2-thread speed-up: fingering {f2 / max(f1.values()):.2f} against the fastest CPU, "
          f"{f2 / mean1:.2f} against the mean of the CPUs' 1-thread rates; LIGGGHTS {l2 / max(l1.values()):.2f}")
    for c in cpus:
        fc, lc = max(cpu_rates[("fingering", c)]), max(cpu_rates[("LIGGGHTS", c)])
        print(f"per CPU-second of stepping{where(c)} (1 thread / 1 rank, best of {a.repeats}): "
              f"fingering {fc:.3g}, LIGGGHTS {lc:.3g}, ratio {fc / lc:.2f}")
    p = sh([a.bin, "simulate", "--print-config", "--preset", "paper"])
    # Particle count of the paper preset: the same formula as lib/dem insertion.cpp layer_count.
    import math
    vals = dict(re.findall(r"^(\S+) = (\S+)", p.stdout, re.M))
    g = lambda k: float(vals[k])
    total = 0
    for sp in ("light", "heavy"):
        r = g(f"{sp}.diameter_m") / 2
        s = g(f"{sp}.size_spread")
        v = 4 / 3 * math.pi * r ** 3 * (1 + s * s)
        total += round(g(f"{sp}.layer_height_m") * g("container.width_m") * g("container.depth_m")
                       * g("insertion.packing_fraction") / v)
    steps5 = 5.0 / g("dt_s")
    print(f"\npaper preset: {total} particles; 5 s = {steps5:.0f} steps; projected wall time at the "
          f"2-thread rate: {total * steps5 / f2 / 3600:.1f} h")


if __name__ == "__main__":
    main()
