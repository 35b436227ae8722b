#!/usr/bin/python3
"""Issue 23's table re-measured: generated bad input for the generator's surfaces (`simulate`
with `--set`, configs, `--initial`, checkpoints, signals, `--force`, the export, sweeps;
`simulate fluidisation`; `render`; HDF5 files for `dumps`, `render`, `ensemble`; `report`),
run with a built `fingering` on tiny configs, counted per case class with the issue's columns.

  /usr/bin/python3 scripts/reliability_generator.py build/ci/apps/fingering/fingering
  /usr/bin/python3 scripts/reliability_generator.py BIN --quick      # a few cases per class
  options: --jobs N (cases side by side, default 2), --seed S, --only CLASS, --keep (the work
  folder stays), --list (every finding's command and stderr line after the table)

Each case runs in a folder of its own (inputs it may read lie outside it, made once), with a
case-specific expectation: "refuse" (the input is invalid by construction: exit 2 is the only
right answer), "ok" (valid: exit 0), or "either" (a random mutation whose validity is unknown:
exit 0 or 2 are both right; what it must never do is crash, hang, print a multi-line error or
leave something behind). The columns, exactly:

  tried          cases run.
  crashes        the process died of a signal the script did not send (rc < 0 or, through a
                 shell, rc > 128), or stderr shows a sanitizer report, "terminate called",
                 "Assertion", "Segmentation fault" or "core dumped".
  hangs          it ran past its timeout (60 s; the tiny runs take about one second).
  multi-line     exit 2 with other than exactly one non-empty stderr line; or an interrupted run
                 (SIGINT/SIGTERM) with more than one line; or any exit with a stderr line that is
                 not a message of ours (every line must start with "fingering: ", "warning: ",
                 "report: " or "simulate: "; a traceback, an HDF5 or Python diagnostic, an indented continuation
                 fail this).
  half-written   after a refused run (any exit but 0, the script's own signal cases excluded),
                 anything in the case's folder that was not there before or has changed (size or
                 mtime): an output, a run folder, a config.toml; and after any run (refused,
                 interrupted and resumed, or successful) a temporary file or folder left in it
                 (a name with ".tmp-", ".render-" or ".staging", or a ".parts" folder beside a
                 "complete" marker).
  wrong-but-silent  exit 0 where the case is "refuse"; or a case's own check failed after exit
                 0: a resumed run not bit-identical to the uninterrupted one (every dataset of
                 particles.h5, and log.csv), a second run into a locked folder that took it, a
                 LIGGGHTS deck that LIGGGHTS itself rejects.
  exit 1         exit status 1 ("internal error"): bad user input must give 2.

A case that is "ok" but refused (exit 2) is not a column of the issue's table; the script lists
it after the table ("refused valid input") so that a check too strict shows up too.
"""
import argparse
import concurrent.futures
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

TIMEOUT = 60
COLUMNS = ("tried", "crashes", "hangs", "multi-line", "half-written", "wrong-but-silent", "exit 1")
CLASSES = [  # (key, the table's row) in the order
    ("set", "`--set` values"),
    ("toml", "TOML configs"),
    ("initial", "`--initial` files"),
    ("checkpoint", "crafted checkpoints (checksum recomputed)"),
    ("signal", "kill -9 / SIGTERM / SIGINT, then `--resume`"),
    ("force", "two runs into one `--out --force`"),
    ("export", "`--export-liggghts` (+ LIGGGHTS runs)"),
    ("fluid", "fluidisation + gas keys"),
    ("sweep", "`--sweep` and its resume"),
    ("render", "`render`"),
    ("h5", "h5 mutations (hand-made, structured, byte-level, bit flips)"),
    ("report", "`report`"),
]
TEMP_NAME = re.compile(r"\.tmp-|\.render-|\.staging")
CRASH_TEXT = re.compile(r"Sanitizer|terminate called|Assertion|Segmentation fault|core dumped")
OUR_PREFIX = ("fingering: ", "warning: ", "report: ", "simulate: ")


class Case:
    """One command. `cmd`: a shell command run in the case's folder (FINGERING is the binary),
    or `run`: a callable(folder) -> (rc, stderr, finding or None) for cases that signal or
    race. `setup(folder)` prepares the folder first; `check(folder)` after exit 0 returns a
    finding (text) or None. `signalled`: the case sends signals itself (its own rc is not a
    crash, its leftovers are judged after the resume inside `run`)."""

    def __init__(self, cls, label, cmd=None, expect="either", setup=None, check=None, run=None,
                 signalled=False, timeout=TIMEOUT):
        self.cls, self.label, self.cmd, self.expect = cls, label, cmd, expect
        self.setup, self.check, self.run, self.signalled = setup, check, run, signalled
        self.timeout = timeout


def tree(folder):
    """relative path -> (is a folder, size, mtime_ns) of everything below `folder`."""
    out = {}
    for base, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = os.path.join(base, name)
            try:
                st = os.lstat(p)
            except OSError:
                continue
            out[os.path.relpath(p, folder)] = (name in dirs, st.st_size, st.st_mtime_ns)
    return out


def temp_leftovers(folder):
    """Temporary files or folders left below `folder` (see half-written)."""
    left = []
    for base, dirs, files in os.walk(folder):
        for name in dirs + files:
            if TEMP_NAME.search(name):
                left.append(os.path.relpath(os.path.join(base, name), folder))
        if ".parts" in dirs and os.path.exists(os.path.join(base, "complete")):
            left.append(os.path.relpath(os.path.join(base, ".parts"), folder))
    return left


def sh(cmd, cwd, timeout=TIMEOUT, env=None):
    """(rc, stderr) of `cmd` in bash; rc "hang" past the timeout (its process group killed)."""
    p = subprocess.Popen(["bash", "-c", cmd],
                         cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         stdin=subprocess.DEVNULL, start_new_session=True, env=env)
    try:
        _, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, 9)
        p.communicate()
        return "hang", ""
    return p.returncode, err.decode("utf-8", "replace")


def judge(case, folder, env):
    """Runs one case; returns (flags: set of column names, rc, first stderr line, note)."""
    os.makedirs(folder)
    if case.setup:
        case.setup(folder)
    before = tree(folder)
    finding = None
    if case.run:
        rc, err, finding = case.run(folder)
    else:
        rc, err = sh(case.cmd, folder, case.timeout, env)
    lines = [l for l in err.splitlines() if l.strip()]
    flags = set()
    if rc == "hang":
        flags.add("hangs")
    else:
        own_signal = case.signalled and rc in (-2, -9, -15, 130, 137, 143)
        if (not own_signal and (rc < 0 or rc > 128)) or CRASH_TEXT.search(err):
            flags.add("crashes")
        if rc == 1 or "internal error" in err:
            flags.add("exit 1")
        if rc == 2 and len(lines) != 1:
            flags.add("multi-line")
        if any(not l.startswith(OUR_PREFIX) for l in lines):
            flags.add("multi-line")
        if rc != 0 and not case.signalled:
            after = tree(folder)
            changed = [p for p, v in after.items() if before.get(p) != v and not v[0]]
            changed += [p for p, v in after.items() if v[0] and p not in before]
            if changed:
                flags.add("half-written")
                note = "left: " + ", ".join(sorted(changed)[:4])
                finding = finding or note
        left = temp_leftovers(folder)
        if left:
            flags.add("half-written")
            finding = finding or "temp left: " + ", ".join(left[:4])
        if rc == 0 and case.expect == "refuse":
            flags.add("wrong-but-silent")
        if rc == 0 and case.check and not finding:
            finding = case.check(folder)
        if finding and rc == 0 and "half-written" not in flags:
            flags.add("wrong-but-silent")
        if case.run and finding and rc != 0 and not flags:
            flags.add("wrong-but-silent")
    first = lines[0] if lines else ""
    return flags, rc, first, finding, len(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("binary")
    ap.add_argument("--quick", action="store_true", help="a few cases per class (the ctest)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=23)
    ap.add_argument("--only", action="append", help="a class key (set, toml, ..., report)")
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--list", action="store_true", help="list every finding after the table")
    ap.add_argument("--work", help="work folder (default: a new one under $TMPDIR)")
    args = ap.parse_args()
    binary = os.path.abspath(args.binary)
    work = os.path.abspath(args.work) if args.work else tempfile.mkdtemp(prefix="fingering_rel23_")
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, FINGERING=binary)
    t0 = time.time()
    import reliability_gen_sim as sim
    import reliability_gen_files as files
    ctx = sim.Context(binary, work, random.Random(args.seed), args.quick)
    gens = dict(sim.GENERATORS)
    gens.update(files.GENERATORS)
    cases = []
    for key, _ in CLASSES:
        if args.only and key not in args.only:
            continue
        made = list(gens[key](ctx))
        if args.quick:
            made = [c for i, c in enumerate(made) if i % max(1, len(made) // 4) == 0][:4]
        cases += made
    results = {key: dict.fromkeys(COLUMNS, 0) for key, _ in CLASSES}
    findings, refused_valid = [], []

    def one(i_case):
        i, case = i_case
        return case, judge(case, os.path.join(work, "cases", f"{case.cls}_{i:05d}"), env)

    with concurrent.futures.ThreadPoolExecutor(max(1, args.jobs)) as pool:
        for case, (flags, rc, first, finding, nlines) in pool.map(one, enumerate(cases)):
            row = results[case.cls]
            row["tried"] += 1
            for f in flags:
                row[f] += 1
            if flags:
                findings.append((case, sorted(flags), rc, first, finding, nlines))
            elif case.expect == "ok" and rc == 2:
                refused_valid.append((case, rc, first))
    wall = time.time() - t0
    print("| case class | tried | crashes | hangs | multi-line | half-written | wrong but silent "
          "| exit 1 |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    total = dict.fromkeys(COLUMNS, 0)
    for key, name in CLASSES:
        row = results[key]
        if not row["tried"]:
            continue
        for c in COLUMNS:
            total[c] += row[c]
        print(f"| {name} | " + " | ".join(f"{row[c]:,}" for c in COLUMNS) + " |")
    print("| **all** | " + " | ".join(f"**{total[c]:,}**" for c in COLUMNS) + " |")
    print(f"\nwall time {wall:.0f} s, {len(cases)} cases, --jobs {args.jobs}, seed {args.seed}"
          f"{', quick' if args.quick else ''}")
    if findings and (args.list or args.quick):
        print("\nfindings:")
        for case, flags, rc, first, finding, nlines in findings:
            shown = (case.cmd or case.label).replace(binary, "fingering")
            print(f"- [{case.cls}] {case.label}: {','.join(flags)}; rc {rc}; {nlines} lines: "
                  f"{first[:300]!r}; {finding or ''}\n    {shown[:400]}")
    if refused_valid and args.list:
        print("\nrefused valid input:")
        for case, rc, first in refused_valid:
            print(f"- [{case.cls}] {case.label}: {first[:300]!r}")
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    bad = sum(total[c] for c in COLUMNS if c != "tried")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
