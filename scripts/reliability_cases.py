#!/usr/bin/python3
"""Runs the cases of issue 10 with a built `fingering` and prints the table of docs/reliability.md
(command, exit code, the stderr it prints). Needs Debian's python3-h5py (to make results files
with a bad format_version or kind).

  /usr/bin/python3 scripts/reliability_cases.py build/ci/apps/fingering/fingering > table.md

A case without a command carries the note that says where it is tested.
"""
import os
import shutil
import subprocess
import sys
import tempfile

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
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
