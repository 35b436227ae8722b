"""Case generators of scripts/reliability_generator.py for the file readers: `render`, HDF5
mutations (particles.h5 given to `render`, `dumps` and `--initial`; results.h5 given to
`ensemble` and `report`), and `report`. Mutations are made with h5py (structured: a dataset
deleted, of another type, shape or length, NaN/inf/huge values, attributes changed) and on the
bytes (truncated, a block zeroed or overwritten, bits flipped)."""
import os
import shutil
import signal
import subprocess
import time
import warnings

import numpy as np

warnings.simplefilter("ignore", RuntimeWarning)  # NaN cast to int8 in a mutation: on purpose

from reliability_generator import Case, sh

SAMPLES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data_samples")
DEEP = """duration_s = 0.002
dt_s = 1e-5
snapshot_interval_s = 0.001
checkpoint_interval_s = 1.0
log_interval_s = 0.001
seed = 3
threads = 1
[container]
width_m = 0.01
depth_m = 0.005
height_m = 0.04
[light]
layer_height_m = 0.013
[heavy]
layer_height_m = 0.013
[insertion]
settle_time_s = 0.01
[gas]
enabled = false
"""


def results_file(ctx):
    """results.h5 of `images` on the sample frames (made once)."""
    def make():
        out = ctx.path("good.h5")
        rc, err = sh(f"{ctx.F} images {os.path.join(SAMPLES, 'frames')} --px-per-mm 2 --fps 10 "
                     f"--roi 4,0,400,240 --max-k-per-mm 0.05 --out {out} --quiet", ctx.inputs, 600)
        assert rc == 0, err
        return out
    return ctx.once("good.h5", make)


def deep_run(ctx):
    """A bed deep enough for `dumps` (26 mm: its bulk margins are 10 mm each side)."""
    return ctx.run_folder("deeprun", ctx.write("deep.toml", DEEP))


def render_cases(ctx):
    F = ctx.F
    run = ctx.run_folder("tinyrun", ctx.tiny)
    h5 = os.path.join(run, "particles.h5")
    r = f"{F} render {run} --out fr --quiet"
    yield Case("render", "a run folder", r, "ok")
    yield Case("render", "its particles.h5", f"{F} render {h5} --heavy-type 2 --light-type 1 "
               "--dt 1e-5 --out fr --quiet", "ok")
    for flag, values in (("--px-per-mm", ["0", "-1", "nan", "inf", "1e9", "abc", "1e-9"]),
                         ("--slab-depth-mm", ["-1", "nan", "inf", "1e300", "abc"]),
                         ("--dt", ["0", "-1e-5", "nan", "inf", "1e300", "abc"]),
                         ("--heavy-type", ["0", "-1", "abc", "1e20"]),
                         ("--light-type", ["0", "-2", "x"]),
                         ("--radius-threshold-mm", ["0", "-1", "nan", "1e300"]),
                         ("--density-threshold", ["0", "nan", "-5", "1e300"]),
                         ("--units", ["lj", "bogus"]),
                         ("--format", ["bogus", ""]),
                         ("--progress", ["sometimes"])):
        for v in values:
            yield Case("render", f"{flag} {v!r}", f"{r} {flag} '{v}'", "refuse")
    yield Case("render", "both type and radius rules", f"{F} render {h5} --heavy-type 2 "
               "--light-type 1 --radius-threshold-mm 0.7 --dt 1e-5 --out fr", "refuse")
    yield Case("render", "the same type heavy and light", f"{F} render {h5} --heavy-type 2 "
               "--light-type 2 --dt 1e-5 --out fr", "refuse")
    yield Case("render", "--out exists, no --force", r, "refuse",
               setup=lambda d: (os.mkdir(os.path.join(d, "fr")),
                                open(os.path.join(d, "fr", "notes.txt"), "w").close()))
    yield Case("render", "--out a file", r, "refuse",
               setup=lambda d: open(os.path.join(d, "fr"), "w").close())
    yield Case("render", "--out in /proc", f"{F} render {run} --out /proc/fr --quiet", "refuse")
    yield Case("render", "--out the input folder", f"{F} render {run} --out {run} --quiet",
               "refuse")
    yield Case("render", "a full disk (ulimit -f 1)", f"ulimit -f 1; {r} --px-per-mm 40", "refuse")
    fifo = ctx.path("render_fifo.h5")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    empty = ctx.path("empty_run")
    os.makedirs(empty, exist_ok=True)
    half = ctx.path("half_run")
    if not os.path.exists(half):
        shutil.copytree(run, half)
        os.remove(os.path.join(half, "particles.h5"))
    text = ctx.write("render_text.h5", "not hdf5\n")
    for label, p in (("a FIFO", fifo), ("an empty folder", empty), ("a run without particles.h5",
                                                                   half),
                     ("a missing path", "nope"), ("a text file named .h5", text),
                     ("/dev/zero", "/dev/zero")):
        yield Case("render", label, f"{F} render {p} --heavy-type 2 --light-type 1 --dt 1e-5 "
                   "--out fr --quiet", "refuse")
    bad_cfg = ctx.path("bad_cfg_run")
    if not os.path.exists(bad_cfg):
        shutil.copytree(run, bad_cfg)
        with open(os.path.join(bad_cfg, "config.toml"), "a") as f:
            f.write("\nnonsense = 1\n")
    yield Case("render", "a run whose config.toml has an unknown key (render reads its types, dt)",
               f"{F} render {bad_cfg} --out fr --quiet")
    # Interrupted: no staged folder may be left.
    deep = deep_run(ctx)
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        for when in ("start", "first frame"):
            def run_(folder, sig=sig, when=when):
                out = os.path.join(folder, "fr")

                def ready():
                    if when == "start":
                        return True
                    for base, _, files in os.walk(folder):
                        if any(f.endswith(".png") for f in files):
                            return True
                    return False
                p = subprocess.Popen([F, "render", deep, "--out", out, "--px-per-mm", "40",
                                      "--quiet"], cwd=folder, stderr=subprocess.PIPE,
                                     stdout=subprocess.DEVNULL)
                time.sleep(0.05 if when == "start" else 0)
                while p.poll() is None and not ready():
                    time.sleep(0.002)
                if p.poll() is None:
                    p.send_signal(sig)
                _, err = p.communicate(timeout=120)
                left = [n for n in os.listdir(folder) if n.startswith(".")]
                if p.returncode != 0 and sig != signal.SIGKILL and left:
                    return p.returncode, err.decode(), "staged folder left: " + ", ".join(left)
                if sig == signal.SIGKILL:  # no handler runs: its staged folder stays (a limit
                    for n in left:         # listed in docs/reliability.md), not counted here
                        shutil.rmtree(os.path.join(folder, n), ignore_errors=True)
                return p.returncode, err.decode(), None
            yield Case("render", f"{signal.Signals(sig).name} at {when}", run=run_,
                       signalled=True)


def mutations(ctx, src, tag, n_struct, n_bytes, n_bits, skip=()):
    """(label, path, kind) for mutated copies of the HDF5 file `src`."""
    import h5py
    rng = ctx.rng
    names = []
    with h5py.File(src, "r") as f:
        f.visititems(lambda n, o: names.append((n, isinstance(o, h5py.Dataset))))
        attrs = [("", a) for a in f.attrs] + [(n, a) for n, is_ds in names for a in f[n].attrs]
    datasets = [n for n, is_ds in names if is_ds and not any(n.startswith(s) for s in skip)]
    groups = [n for n, is_ds in names if not is_ds]
    count = 0

    def copy():
        nonlocal count
        count += 1
        p = ctx.path(f"{tag}_{count:04d}.h5")
        shutil.copy(src, p)
        return p

    def structured(label, fn):
        p = copy()
        try:
            with h5py.File(p, "r+") as f:
                fn(f)
        except Exception:  # a mutation h5py cannot make: not a case
            return None
        return (label, p, "structured")

    def replace(name, data):
        def fn(f):
            del f[name]
            f.create_dataset(name, data=data)
        return fn

    def edits(name, shape, dtype):
        yield "deleted", lambda f: f.__delitem__(name)
        yield "strings", replace(name, np.array([b"x"] * max(1, shape[0] if shape else 1)))
        yield "a scalar", replace(name, 1.0)
        yield "empty", replace(name, np.zeros((0,) + tuple(shape[1:])))
        yield "one row less", lambda f: replace(name, f[name][()][:-1] if shape else 0)(f)
        yield "one row more", lambda f: replace(name, np.concatenate([f[name][()],
                                                                      f[name][()][:1]]))(f)
        yield "flattened", lambda f: replace(name, f[name][()].reshape(-1))(f)
        yield "int8", lambda f: replace(name, f[name][()].astype(np.int8)
                                        if dtype.kind in "fiu" else np.int8(1))(f)
        if dtype.kind == "f":
            for v in (np.nan, np.inf, -1e300, 1e300, -1.0):
                yield f"filled with {v}", lambda f, v=v: replace(name, np.full(shape, v))(f)
            yield "one NaN", lambda f: _one(f, name, np.nan)
        if dtype.kind in "iu":
            for v in (-1, 2 ** 31 - 1, 0):
                yield f"filled with {v}", lambda f, v=v: replace(name, np.full(shape, v,
                                                                              dtype=dtype))(f)
        yield "a group", lambda f: (f.__delitem__(name), f.create_group(name))
        yield "a dangling link", lambda f: (f.__delitem__(name), f.__setitem__(
            name, h5py.ExternalLink("nowhere.h5", "/x")))
        yield "a soft link to /", lambda f: (f.__delitem__(name), f.__setitem__(
            name, h5py.SoftLink("/")))

    made = []
    with h5py.File(src, "r") as f:
        plans = [(n, f[n].shape, f[n].dtype) for n in datasets]
    for name, shape, dtype in plans:
        for label, fn in edits(name, shape, dtype):
            made.append((f"{name} {label}", fn))
    for g in groups:
        made.append((f"group {g} deleted", lambda f, g=g: f.__delitem__(g)))
        made.append((f"group {g} a dataset", lambda f, g=g: (f.__delitem__(g),
                                                             f.create_dataset(g, data=[1.0]))))
    for owner, a in attrs:
        for label, v in (("deleted", None), ("text", "x"), ("an array", np.arange(3)),
                         ("nan", np.nan), ("-1", -1), ("2^62", np.int64(2 ** 62))):
            def fn(f, owner=owner, a=a, v=v):
                obj = f[owner] if owner else f
                if v is None:
                    del obj.attrs[a]
                else:
                    obj.attrs[a] = v
            made.append((f"attribute {owner or '/'}@{a} {label}", fn))
    rng.shuffle(made)
    out = []
    for label, fn in made[:n_struct]:
        c = structured(label, fn)
        if c:
            out.append(c)
    data = open(src, "rb").read()
    for i in range(n_bytes):
        b = bytearray(data)
        what = i % 3
        off = rng.randrange(len(b))
        if what == 0:
            b = b[:off]
            label = f"truncated at byte {off}"
        elif what == 1:
            n = rng.choice((8, 64, 512, 4096))
            b[off:off + n] = bytes(len(b[off:off + n]))
            label = f"{n} bytes zeroed at {off}"
        else:
            n = rng.choice((1, 8, 64))
            b[off:off + n] = bytes(rng.getrandbits(8) for _ in range(len(b[off:off + n])))
            label = f"{n} random bytes at {off}"
        p = copy()
        open(p, "wb").write(bytes(b))
        out.append((label, p, "bytes"))
    for i in range(n_bits):
        b = bytearray(data)
        flips = rng.choice((1, 1, 2, 4, 8))
        for _ in range(flips):
            b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
        p = copy()
        open(p, "wb").write(bytes(b))
        out.append((f"{flips} bit(s) flipped", p, "bits"))
    return out


def _one(f, name, v):
    a = f[name][()]
    a.reshape(-1)[min(3, a.size - 1)] = v
    del f[name]
    f.create_dataset(name, data=a)


def h5_cases(ctx):
    import h5py
    F = ctx.F
    q = ctx.quick
    scale = (lambda n: max(1, n // 50)) if q else (lambda n: n)
    # Hand-made: each invalid by construction.
    run = ctx.run_folder("tinyrun", ctx.tiny)
    parts = os.path.join(run, "particles.h5")
    deep = os.path.join(deep_run(ctx), "particles.h5")
    good = results_file(ctx)
    dumps = "--heavy-type 2 --light-type 1 --quiet --out d.h5"
    render = "--heavy-type 2 --light-type 1 --dt 1e-5 --out fr --quiet"
    hand = []

    def hand_made(label, src, fn, cmd):
        p = ctx.path(f"hand_{len(hand):03d}.h5")
        shutil.copy(src, p)
        with h5py.File(p, "r+") as f:
            fn(f)
        hand.append(Case("h5", f"hand-made: {label}", cmd.format(p=p), "refuse"))

    s0 = "snapshots/000000"
    for ds in ("position", "radius", "type", "id"):
        hand_made(f"{ds} deleted (dumps)", deep, lambda f, ds=ds: f[s0].__delitem__(ds),
                  f"{F} dumps {{p}} {dumps}")
        hand_made(f"{ds} deleted (render)", parts, lambda f, ds=ds: f[s0].__delitem__(ds),
                  f"{F} render {{p}} {render}")
    hand_made("position NaN (dumps)", deep, lambda f: _one(f, s0 + "/position", np.nan),
              f"{F} dumps {{p}} {dumps}")
    hand_made("position NaN (render)", parts, lambda f: _one(f, s0 + "/position", np.nan),
              f"{F} render {{p}} {render}")
    hand_made("position units mm", deep, lambda f: f[s0 + "/position"].attrs.__setitem__("units",
                                                                                       "mm"),
              f"{F} dumps {{p}} {dumps}")
    hand_made("radius -1", parts, lambda f: _one(f, s0 + "/radius", -1.0),
              f"{F} render {{p}} {render}")
    hand_made("format_version 99", parts, lambda f: f.attrs.__setitem__("format_version", 99),
              f"{F} render {{p}} {render}")
    hand_made("no snapshots", parts, lambda f: f.__delitem__("snapshots"),
              f"{F} render {{p}} {render}")
    ens = f"{F} ensemble {good} {{p}} --out e.json --quiet"
    hand_made("growth/status integers", good, lambda f: (f["growth"].__delitem__("status"),
                                                         f["growth"].create_dataset(
                                                             "status", data=np.zeros(20, int))),
              ens)
    hand_made("growth/status one short", good, lambda f: (f["growth"].__delitem__("status"),
                                                          f["growth"].create_dataset(
                                                              "status", data=[b"grew"] * 19)),
              ens)
    hand_made("kc_index 99", good, lambda f: f["growth"].attrs.__setitem__("kc_index", 99), ens)
    hand_made("format deleted", good, lambda f: f.attrs.__delitem__("format"), ens)
    hand_made("k_per_mm 2-d", good, lambda f: (f["growth"].__delitem__("k_per_mm"),
                                               f["growth"].create_dataset("k_per_mm",
                                                                          data=np.zeros((4, 5)))),
              ens)
    for c in hand:
        yield c
    # Generated: particles.h5 to render and dumps, results.h5 to ensemble (report: its class).
    for label, p, kind in mutations(ctx, parts, "mp", scale(220), scale(60), scale(120)):
        yield Case("h5", f"particles.h5 {kind}: {label} (render)", f"{F} render {p} {render}")
    for label, p, kind in mutations(ctx, deep, "md", scale(160), scale(40), scale(80),
                                    skip=("snapshots/000001",)):
        yield Case("h5", f"particles.h5 {kind}: {label} (dumps)", f"{F} dumps {p} {dumps}")
    for label, p, kind in mutations(ctx, parts, "mi", scale(40), scale(20), scale(40)):
        yield Case("h5", f"particles.h5 {kind}: {label} (--initial)",
                   f"{F} simulate --config {ctx.tiny} --set duration_s=0.002 --initial {p} "
                   "--out run --quiet")
    for label, p, kind in mutations(ctx, good, "me", scale(260), scale(60), scale(120)):
        yield Case("h5", f"results.h5 {kind}: {label} (ensemble)", ens.format(p=p))


def report_cases(ctx):
    F = ctx.F
    good = results_file(ctx)
    fast = "--vector none --dpi 30 --quiet"
    rep = f"{F} report {good} --out rep {fast}"
    yield Case("report", "a results file", rep, "ok", timeout=300)
    for flag, values in (("--dpi", ["0", "-1", "1e9", "abc", "100000"]),
                         ("--vector", ["bogus", "svg,,pdf", "png"]),
                         ("--style", ["fancy", ""]),
                         ("--python", ["/bin/sh", "/nonexistent", "/bin/false", "/dev/null",
                                       "/usr/bin/true"]),
                         ("--frames-root", ["/nonexistent"]),
                         ("--sweep-key", ["nokey", ""])):
        for v in values:
            expect = "either" if flag in ("--frames-root", "--sweep-key") else "refuse"
            yield Case("report", f"{flag} {v!r}", f"{rep} {flag} '{v}'", expect, timeout=300)
    for arg, expect in ((f"{good}:", "either"), (f"{good}:abc", "either"),
                        (f"{good}:nan", "either"), (":1", "refuse"), (f"{good}:1:2", "refuse")):
        yield Case("report", f"argument {arg.replace(good, 'good.h5')!r}",
                   f"{F} report '{arg}' --out rep {fast}", expect, timeout=300)
    yield Case("report", "--out onto the input", f"{F} report {good} --out {good} {fast}",
               "refuse")
    yield Case("report", "--out exists, no --force", rep, "refuse",
               setup=lambda d: (os.mkdir(os.path.join(d, "rep")),
                                open(os.path.join(d, "rep", "index.html"), "w").close()))
    yield Case("report", "--out a file", rep, "refuse",
               setup=lambda d: open(os.path.join(d, "rep"), "w").close())
    yield Case("report", "--out in /proc", f"{F} report {good} --out /proc/rep {fast}", "refuse")
    yield Case("report", "a full disk (ulimit -f 50)", f"ulimit -f 50; {rep}", "refuse",
               timeout=300)
    fifo = ctx.path("report_fifo.h5")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    text = ctx.write("report_text.h5", "hello\n")
    for label, p in (("a FIFO", fifo), ("a folder", ctx.inputs), ("a missing file", "nope.h5"),
                     ("a text file", text), ("/dev/zero", "/dev/zero"),
                     ("particles.h5", os.path.join(ctx.run_folder("tinyrun", ctx.tiny),
                                                   "particles.h5"))):
        yield Case("report", label, f"{F} report {p} --out rep {fast}", "refuse")
    # frame_files naming a FIFO, a folder, /dev/zero: the report must not block on them.
    import h5py
    for label, target in (("a FIFO", fifo), ("a folder", ctx.inputs), ("/dev/zero", "/dev/zero")):
        p = ctx.path(f"report_frames_{label[-4:].strip('/ ')}.h5")
        shutil.copy(good, p)
        with h5py.File(p, "r+") as f:
            ff = f["interface/frame_files"][()]
            ff[:] = target.encode()
            del f["interface/frame_files"]
            f["interface"].create_dataset("frame_files", data=ff)
        yield Case("report", f"frame_files naming {label}", f"{F} report {p} --out rep {fast}",
                   "either", timeout=300)
    # Signals: no report, no staged folder, no child left writing.
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        for delay in (0.3, 3.0):
            def run(folder, sig=sig, delay=delay):
                p = subprocess.Popen([F, "report", good, "--out", "rep", *fast.split()],
                                     cwd=folder, stderr=subprocess.PIPE,
                                     stdout=subprocess.DEVNULL)
                time.sleep(delay)
                if p.poll() is None:
                    p.send_signal(sig)
                _, err = p.communicate(timeout=300)
                time.sleep(1.0 if sig == signal.SIGKILL else 0)
                # A child left running would still write: wait for it as long as a report takes.
                if sig == signal.SIGKILL and p.returncode != 0:
                    deadline = time.time() + 30
                    while time.time() < deadline and not os.path.exists(
                            os.path.join(folder, "rep")):
                        time.sleep(0.2)
                    if os.path.exists(os.path.join(folder, "rep")):
                        return p.returncode, err.decode(), "the report was written after SIGKILL"
                left = [n for n in os.listdir(folder)]
                if p.returncode != 0 and left:
                    return p.returncode, err.decode(), "left: " + ", ".join(left)
                return p.returncode, err.decode(), None
            yield Case("report", f"{signal.Signals(sig).name} after {delay} s", run=run,
                       signalled=True, timeout=300)
    # results.h5 mutations given to the report (each a whole report when it is accepted).
    n = (2, 1, 2) if ctx.quick else (16, 4, 6)
    for label, p, kind in mutations(ctx, good, "mr", *n):
        yield Case("report", f"results.h5 {kind}: {label}", f"{F} report {p} --out rep {fast}",
                   timeout=300)


GENERATORS = [("render", render_cases), ("h5", h5_cases), ("report", report_cases)]
