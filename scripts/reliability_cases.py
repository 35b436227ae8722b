#!/usr/bin/python3
"""Runs the cases of issue 10 with a built `fingering` and prints the table of docs/reliability.md
(command, exit code, the stderr it prints), then issue 23's generator cases (the second table,
with the path each must not leave and the counts of crashes, hangs, multi-line errors,
half-written outputs and exit-1s). Needs Debian's python3-h5py (to make results files
with a bad format_version or kind).

  /usr/bin/python3 scripts/reliability_cases.py build/ci/apps/fingering/fingering > table.md

A case without a command carries the note that says where it is tested. Issue 23's table of
generated cases (twelve classes, thousands of cases) is scripts/reliability_generator.py.
"""
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SAMPLES = os.path.join(ROOT, "data_samples")


def main():
    binary = os.path.abspath(sys.argv[1])
    os.environ["FINGERING_BIN"] = binary
    sys.path.insert(0, os.path.join(ROOT, "tests", "cli"))
    from test_mutation_sweep import write_avi  # the sweep's AVI writer
    import h5py

    tmp = tempfile.mkdtemp(prefix="fingering_reliability_")
    os.chdir(tmp)
    frames = os.path.join(SAMPLES, "frames")
    dump = os.path.join(SAMPLES, "liggghts", "dump.vibrated.txt")  # a time series
    img = ["--px-per-mm", "2", "--fps", "10", "--roi", "4,0,400,240", "--max-k-per-mm", "0.05"]

    def sh(cmd):
        return subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, errors="replace")

    # Inputs the cases need.
    sh(f"{binary} images {frames} {' '.join(img)} --out good.h5 --quiet")
    os.mkdir("badpng")
    sh(f"{binary} synth frames --out pngs --frames 8 --fps 10 --width-px 208 --height-px 120 "
       "--px-per-mm 1 --quiet")
    for f in sorted(os.listdir("pngs")):
        if f.endswith(".png"):
            shutil.copy(os.path.join("pngs", f), "badpng")
    victim = os.path.join("badpng", "frame_0003.png")
    with open(victim, "rb") as f:
        data = f.read()
    with open(victim, "wb") as f:
        f.write(data[: len(data) // 2])
    jpegs = [open(os.path.join(frames, f), "rb").read()
             for f in sorted(os.listdir(frames)) if f.endswith(".jpg")]
    write_avi("whole.avi", jpegs, 408, 240, 10)
    with open("whole.avi", "rb") as f:
        avi = f.read()
    with open("short.avi", "wb") as f:
        f.write(avi[: len(avi) // 2])
    write_avi("claims100.avi", jpegs, 408, 240, 10, header_frames=100)
    with open("notes.avi", "w") as f:
        f.write("not a video\n" * 100)
    for name, attrs in (("v0.h5", {"format_version": 0}), ("vstr.h5", {"format_version": "1"}),
                        ("vnone.h5", {"format_version": None}), ("kind.h5", {"kind": "movies"}),
                        ("v9.h5", {"format_version": 9})):
        shutil.copy("good.h5", name)
        with h5py.File(name, "r+") as h:
            for k, v in attrs.items():
                if v is None:
                    del h.attrs[k]
                else:
                    h.attrs[k] = v

    F = binary
    cases = [
        # (issue item, command, owner or None)
        ("1 failed write: images, `ulimit -f 100`",
         f"ulimit -f 100; {F} images {frames} {' '.join(img)} --out w.h5", None),
        ("1 failed write: dumps, `ulimit -f 40` (its results file is 77 KB)",
         f"ulimit -f 40; {F} dumps {dump} --dt 1e-5 --heavy-type 2 --light-type 1 --out w.h5 --quiet",
         None),
        ("1 failed write: report, `ulimit -f 100` (EFBIG)",
         f"ulimit -f 100; {F} report good.h5 --out rep --quiet", None),
        ("2 `--bin-mm 1e-9`",
         f"{F} dumps {dump} --dt 1e-5 --heavy-type 2 --light-type 1 --interface particles --bin-mm 1e-9 --out x.h5",
         None),
        ("2 `--column-mm 1e-9`",
         f"{F} dumps {dump} --dt 1e-5 --heavy-type 2 --light-type 1 --interface particles --column-mm 1e-9 --out x.h5",
         None),
        ("2 `--bin-mm 1e-6`",
         f"{F} dumps {dump} --dt 1e-5 --heavy-type 2 --light-type 1 --interface particles --bin-mm 1e-6 --out x.h5",
         None),
        ("2 `--render-px-per-mm 1e6`",
         f"{F} dumps {dump} --dt 1e-5 --heavy-type 2 --light-type 1 --render-px-per-mm 1e6 --out x.h5",
         None),
        ("2 `--px-per-mm 1e-300`",
         f"{F} images {frames} --px-per-mm 1e-300 --fps 10 --out x.h5", None),
        ("2 `--fps 1e308`", f"{F} images {frames} --px-per-mm 2 --fps 1e308 --out x.h5", None),
        ("2 synth: 20000 x 20000 px frames on many threads",
         f"{F} synth frames --out big --frames 64 --width-px 20000 --height-px 20000 --threads 64 --quiet",
         None),
        ("3 `--out X --summary X`",
         f"{F} images {frames} {' '.join(img)} --out same --summary same", None),
        ("3 `--csv-dir` that cannot be created",
         f"{F} images {frames} {' '.join(img)} --out c.h5 --csv-dir /proc/nope/csv", None),
        ("3 SIGINT/SIGTERM during the HDF5 write", "(interactive)",
         "done: lib/core/tests/atomic_file_test.cpp signals a real child mid-write"),
        ("3 report `--out` onto an input", f"{F} report good.h5 --out good.h5", None),
        ("4 truncated PNG", f"{F} images badpng --px-per-mm 1 --fps 10 --out p.h5", None),
        ("4 truncated PNG, `--skip-bad`",
         f"{F} images badpng --px-per-mm 1 --fps 10 --skip-bad --out p.h5 --quiet", None),
        ("4 bad `--out`", f"{F} images {frames} {' '.join(img)} --out /proc/x.h5", None),
        ("4 short AVI (half the bytes of 64 frames)",
         f"{F} images short.avi {' '.join(img)} --out a.h5", None),
        ("4 not a video, named .avi", f"{F} images notes.avi {' '.join(img)} --out a.h5", None),
        ("5 header says 100 frames, 64 in the file",
         f"{F} images claims100.avi {' '.join(img)} --out a.h5", None),
        ("5 short AVI with `--skip-bad`",
         f"{F} images short.avi {' '.join(img)} --skip-bad --out a.h5 --quiet",
         None),
        ("5 report: format_version 0", f"{F} report v0.h5 --out r0", None),
        ("5 report: format_version a string", f"{F} report vstr.h5 --out r1", None),
        ("5 report: format_version missing", f"{F} report vnone.h5 --out r2", None),
        ("5 report: format_version 9", f"{F} report v9.h5 --out r3", None),
        ("5 report: kind unknown", f"{F} report kind.h5 --out r4", None),
        ("5 swapped heavy/light types",
         f"{F} dumps {dump} --dt 1e-5 --heavy-type 1 --light-type 2 --out s.h5 --quiet",
         None),
        ("6 `bash bench/images/run.sh`, no frames folder, no build",
         f"FRAMES_DIR={tmp}/nofolder bash {ROOT}/bench/images/run.sh {tmp}/nobuild", None),
        ("6 `bash bench/dumps/run.sh`, no dump, no build",
         f"DUMP={tmp}/no/dump.txt bash {ROOT}/bench/dumps/run.sh {tmp}/nobuild", None),
        ("7 `dumps --format dump_custom`",
         f"{F} dumps {dump} --format dump_custom --dt 1e-5 --heavy-type 2 --light-type 1 --out fmt.h5 --quiet",
         None),
        ("7 `--px-per-mm 0`", f"{F} images {frames} --px-per-mm 0 --fps 10 --out x.h5",
         None),
        ("7 `--dt 0`", f"{F} dumps {dump} --dt 0 --heavy-type 2 --light-type 1 --out x.h5",
         None),
        ("7 `--fps inf`", f"{F} images {frames} --px-per-mm 2 --fps inf --out x.h5", None),
        ("7 `--px-per-mm inf`", f"{F} images {frames} --px-per-mm inf --fps 10 --out x.h5",
         None),
        ("7 `theory viscosity --lambda-mm 1e308`", f"{F} theory viscosity --lambda-mm 1e308", None),
        ("7 `theory viscosity --lambda-mm 66.7 --g inf`",
         f"{F} theory viscosity --lambda-mm 66.7 --g inf", None),
        ("7 `theory yield --pressure-pa 1e300 --lambda-mm 66.7`",
         f"{F} theory yield --pressure-pa 1e300 --lambda-mm 66.7", None),
    ]
    print("| issue item | command | exit | stderr (lines: text) | status |")
    print("| --- | --- | ---: | --- | --- |")
    for n, (item, cmd, owner) in enumerate(cases):
        cmd = cmd.replace("x.h5", f"out{n}.h5")  # each case its own output
        if cmd.startswith("("):
            print(f"| {item} | {cmd} | | | {owner} |")
            continue
        p = sh(cmd)
        lines = [l for l in p.stderr.splitlines() if l.strip()]
        text = lines[0] if len(lines) == 1 else f"{len(lines)} lines: " + " / ".join(lines[:3])
        text = text.replace(tmp + "/", "").replace(tmp, "$TMP").replace(ROOT + "/", "").replace("|", "\\|")
        if len(text) > 400:
            text = text[:400] + " ..."
        shown = cmd.replace(F, "fingering").replace(tmp + "/", "").replace(tmp, "$TMP") \
            .replace(ROOT + "/", "")
        status = f"pending: {owner}" if owner else "done"
        print(f"| {item} | `{shown}` | {p.returncode} | {text} | {status} |")
    generator_cases(F, tmp, sh)
    shutil.rmtree(tmp, ignore_errors=True)


TINY = """
duration_s = 0.004
dt_s = 1e-5
snapshot_interval_s = 0.002
checkpoint_interval_s = 1.0
log_interval_s = 0.002
seed = 3
threads = 1
[container]
width_m = 0.01
depth_m = 0.005
height_m = 0.04
[vibration]
amplitude_m = 0.0005
frequency_hz = 25.0
[light]
layer_height_m = 0.002
[heavy]
layer_height_m = 0.002
[insertion]
settle_time_s = 0.02
[gas]
enabled = true
"""


def write_dump(path, parts, box=((-0.001, 0.041), (0, 0.006), (-0.001, 0.045)), bounds="ff pp ff"):
    """A LIGGGHTS dump custom of (id, x, y, z, vx, radius, mass) rows, all of type 1."""
    with open(path, "w") as f:
        f.write(f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{len(parts)}\nITEM: BOX BOUNDS {bounds}\n")
        for lo, hi in box:
            f.write(f"{lo} {hi}\n")
        f.write("ITEM: ATOMS id type x y z vx vy vz radius mass\n")
        for i, x, y, z, vx, r, m in parts:
            f.write(f"{i} 1 {x} {y} {z} {vx} 0 0 {r} {m}\n")


def generator_cases(F, tmp, sh):
    """Issue 23's generator cases (#3, #9, #12): the second table of docs/reliability.md, and the
    counts the issue asks for (crashes, hangs, multi-line, half-written, exit 1 for user input).
    Each case names the path it must not leave behind."""
    import h5py
    import numpy as np
    r, m = 0.00085, 6.4311e-06
    write_dump("overlap.txt", [(1, 0.01, 0.003, 0.002, 0, r, m), (2, 0.011, 0.003, 0.002, 0, r, m)])
    write_dump("wall.txt", [(1, 0.01, 0.003, -0.0008, 0, r, m), (2, 0.02, 0.003, 0.002, 0, r, m)])
    write_dump("narrow.txt", [(1, 0.001, 0.003, 0.002, 0, r, m)],
               box=((0, 0.004), (0, 0.006), (0, 0.045)), bounds="pp ff ff")
    write_dump("far.txt", [(1, 0.001, 0.003, 0.002, 0, r, m), (2, 1e4, 1e4, 1e4, 0, r, m)],
               box=((0, 1e4 + 0.01),) * 3)
    write_dump("negid.txt", [(-3, 0.01, 0.003, 0.002, 0, r, m), (2, 0.02, 0.003, 0.002, 0, r, m)])
    write_dump("mass.txt", [(1, 0.01, 0.003, 0.002, 0, r, 1e300)])
    write_dump("speed.txt", [(1, 0.01, 0.003, 0.002, 1e300, r, m)])
    for fifo in ("fifo.toml", "fifo.txt", "fifo.h5"):
        os.mkfifo(fifo)
    with open("tiny.toml", "w") as f:
        f.write(TINY)
    sh(f"{F} simulate --config tiny.toml --out tinyrun --quiet")
    h5 = os.path.join("tinyrun", "particles.h5")
    for name, mutate in (("mm.h5", lambda f: f["snapshots/000000/position"].attrs.__setitem__("units", "mm")),
                         ("nan_eps.h5", lambda f: nan_into(f, np.nan)),
                         ("neg_eps.h5", lambda f: nan_into(f, -0.5))):
        shutil.copy(h5, name)
        with h5py.File(name, "r+") as f:
            mutate(f)
    sh(f"{F} images {os.path.join(SAMPLES, 'frames')} --px-per-mm 2 --fps 10 --roi 4,0,400,240 "
       "--max-k-per-mm 0.05 --out good.h5 --quiet")
    for name, mutate in (("growth_ds.h5", lambda f: (f.__delitem__("growth"),
                                                     f.create_dataset("growth", data=np.zeros(3)))),
                         ("z_strings.h5", lambda f: (f["interface"].__delitem__("z_mm"),
                                                     f["interface"].create_dataset(
                                                         "z_mm", data=np.array([b"x"] * 5))))):
        shutil.copy("good.h5", name)
        with h5py.File(name, "r+") as f:
            mutate(f)
    run = f"{F} simulate --config tiny.toml --set gas.enabled=false"
    ini = f"{F} simulate --set gas.enabled=false --initial"
    dumps = "--heavy-type 2 --light-type 1 --quiet"
    cases = [
        ("3 `--initial`: two particles overlap", f"{ini} overlap.txt --out o1", "o1"),
        ("3 `--initial`: a particle through the floor", f"{ini} wall.txt --out o2", "o2"),
        ("3 `--initial`: a periodic box too narrow for the cell list",
         f"{ini} narrow.txt --out o3", "o3"),
        ("3 `--initial`: two particles 10 km apart (std::bad_alloc before)",
         f"{ini} far.txt --out o4", "o4"),
        ("3 `--initial`: a negative id", f"{ini} negid.txt --out o5", "o5"),
        ("3 `--initial`: a mass of 1e300", f"{ini} mass.txt --out o6", "o6"),
        ("3 `--initial`: a speed of 1e300", f"{ini} speed.txt --out o7", "o7"),
        ("3 `gravity_m_per_s2=1e10`", f"{run} --set gravity_m_per_s2=1e10 --out o8", "o8"),
        ("3 `vibration.amplitude_m=1e300`", f"{run} --set vibration.amplitude_m=1e300 --out o9", "o9"),
        ("3 `gas.density_kg_per_m3=1e300`",
         f"{F} simulate --config tiny.toml --set gas.density_kg_per_m3=1e300 --out o10", "o10"),
        ("3 `heavy.density_kg_per_m3=1e300`", f"{run} --set heavy.density_kg_per_m3=1e300 --out o11", "o11"),
        ("3 blow-up mid-run (`--unstable-dt`, 10x the limit)",
         f"{run} --set contact.youngs_modulus_pa=1e9 --set dt_s=1e-4 --unstable-dt --out o12 --quiet",
         None),
        ("3 export: overlapping `--initial`",
         f"{ini} overlap.txt --export-liggghts deck1", "deck1"),
        ("9 `--config` a FIFO", f"{F} simulate --config fifo.toml --out o13", "o13"),
        ("9 `--initial` a FIFO", f"{ini} fifo.txt --out o14", "o14"),
        ("9 report: a FIFO as results file", f"{F} report fifo.h5 --out rep1", "rep1"),
        ("9 report: /growth a dataset", f"{F} report growth_ds.h5 --out rep2 --quiet", None),
        ("9 report: /interface/z_mm strings", f"{F} report z_strings.h5 --out rep3 --quiet", None),
        ("12 dumps: `units = \"mm\"` on positions", f"{F} dumps mm.h5 {dumps} --out d1.h5", "d1.h5"),
        ("12 dumps: a NaN gas void fraction", f"{F} dumps nan_eps.h5 {dumps} --out d2.h5", "d2.h5"),
        ("12 dumps: a negative gas void fraction", f"{F} dumps neg_eps.h5 {dumps} --out d3.h5", "d3.h5"),
        ("12 `fluidisation --set heavy.layer_height_m=0.01`",
         f"{F} simulate fluidisation --set heavy.layer_height_m=0.01 --out f1.h5", "f1.h5"),
        ("12 `container.x0_m=1e300`", f"{run} --set container.x0_m=1e300 --out o15", "o15"),
        ("12 fluidisation with g = 0", f"{F} simulate fluidisation --set gravity_m_per_s2=0 --out f2.h5",
         "f2.h5"),
        ("12 fluidisation, gas viscosity 1e300",
         f"{F} simulate fluidisation --set gas.viscosity_pa_s=1e300 --out f3.h5", "f3.h5"),
        ("12 `--print-config` checks dt", f"{F} simulate --print-config --set dt_s=1e-3", None),
        ("12 `--print-config` checks the gas",
         f"{F} simulate --print-config --set gas.cell_size_m=0.003", None),
        ("12 `--print-config` checks memory",
         f"{F} simulate --print-config --set container.width_m=1000", None),
    ]
    counts = dict(cases=0, crashes=0, hangs=0, multi_line=0, half_written=0, exit_1=0)
    rows = []
    for item, cmd, out in cases:
        try:
            p = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, errors="replace",
                               timeout=120)
            rc, err = p.returncode, p.stderr
        except subprocess.TimeoutExpired:
            rc, err = "hang", ""
        lines = [l for l in err.splitlines() if l.strip()]
        written = out is not None and os.path.exists(out)
        counts["cases"] += 1
        counts["hangs"] += rc == "hang"
        counts["crashes"] += rc != "hang" and (rc < 0 or rc > 128)
        counts["exit_1"] += rc == 1
        counts["multi_line"] += rc == 2 and len(lines) != 1
        counts["half_written"] += rc == 2 and written
        text = lines[0] if len(lines) == 1 else f"{len(lines)} lines: " + " / ".join(lines[:2])
        text = text.replace(tmp + "/", "").replace(tmp, "$TMP").replace("|", "\\|")
        if len(text) > 300:
            text = text[:300] + " ..."
        shown = cmd.replace(F, "fingering")
        rows.append(f"| {item} | `{shown}` | {rc} | {text} | "
                    f"{'-' if out is None else ('left' if written else 'nothing')} |")
    print()
    print("| issue 23 item | command | exit | stderr (lines: text) | output path after |")
    print("| --- | --- | ---: | --- | --- |")
    print("\n".join(rows))
    print()
    print(", ".join(f"{k.replace('_', ' ')}: {v}" for k, v in counts.items()))


def nan_into(f, value):
    """A gas group (2 x 1 x 8 cells) on the first snapshot with one void fraction `value`."""
    g = f["snapshots/000000"]
    if "gas" in g:
        del g["gas"]
    gas = g.create_group("gas")
    gas.attrs["cells"] = np.array([2, 1, 8], dtype=np.int32)
    gas.attrs["origin_m"] = np.zeros(3)
    gas.attrs["spacing_m"] = np.full(3, 0.005)
    eps = np.full((8, 1, 2), 0.5)
    eps[3, 0, 1] = value
    gas.create_dataset("void_fraction", data=eps)
    gas.create_dataset("pressure", data=np.full((8, 1, 2), 1.2e5))
    gas.create_dataset("velocity", data=np.zeros((8, 1, 2, 3)))


if __name__ == "__main__":
    main()
