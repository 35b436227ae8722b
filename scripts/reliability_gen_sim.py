"""Case generators of scripts/reliability_generator.py for `simulate`: `--set` values, TOML
configs, `--initial` files, crafted checkpoints, signals then `--resume`, two runs into one
folder, `--export-liggghts`, fluidisation and the gas keys, sweeps. Each generator takes the
Context (the binary, the work folder, a seeded random source, quick) and yields Cases."""
import os
import shutil
import signal
import struct
import subprocess
import time

from reliability_generator import Case, sh, temp_leftovers

TINY = """duration_s = 0.004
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
enabled = GAS
"""
# Long enough to be interrupted at a chosen moment: 10 snapshot parts, a checkpoint with each.
LONG = TINY.replace("duration_s = 0.004", "duration_s = 0.03") \
    .replace("snapshot_interval_s = 0.002", "snapshot_interval_s = 0.003") \
    .replace("checkpoint_interval_s = 1.0", "checkpoint_interval_s = 0.003") \
    .replace("log_interval_s = 0.002", "log_interval_s = 0.003")
# For --initial: the container is the file's box (none of container.* set).
TINY_NOBOX = "\n".join(l for l in TINY.splitlines()
                        if not l.startswith(("[container]", "width_m", "depth_m", "height_m")))
BAD_NUMBERS = ["nan", "inf", "-inf", "1e400", "abc", "", "0x1p3", "1,2"]
ODD_NUMBERS = ["1e300", "-1e300", "1e-300", "-1", "0", "-0.0", "1e20"]
R, M = 0.00085, 6.4311e-06  # a light grain of the small preset (radius, mass)


class Context:
    def __init__(self, binary, work, rng, quick):
        self.F, self.work, self.rng, self.quick = binary, work, rng, quick
        self.inputs = os.path.join(work, "inputs")
        os.makedirs(self.inputs, exist_ok=True)
        for gas in ("true", "false"):
            self.write(f"tiny_{gas}.toml", TINY.replace("GAS", gas))
            self.write(f"long_{gas}.toml", LONG.replace("GAS", gas))
        self.write("tiny_nobox.toml", TINY_NOBOX.replace("GAS", "false"))
        self.tiny = self.path("tiny_false.toml")
        self.tiny_gas = self.path("tiny_true.toml")
        self._made = {}

    def path(self, name):
        return os.path.join(self.inputs, name)

    def write(self, name, text, mode="w"):
        with open(self.path(name), mode) as f:
            f.write(text)
        return self.path(name)

    def once(self, name, make):
        """An input made once (before the cases run side by side)."""
        if name not in self._made:
            self._made[name] = make()
        return self._made[name]

    def run_folder(self, name, config):
        """A complete run of `config` (an input folder, made once)."""
        def make():
            out = self.path(name)
            rc, err = sh(f"{self.F} simulate --config {config} --out {out} --quiet", self.inputs,
                         600)
            assert rc == 0, err
            return out
        return self.once(name, make)


def kill_when(F, args, cwd, ready, sig, timeout=120):
    """Starts `fingering simulate ARGS`, sends `sig` once ready() holds (or the run ends);
    returns (rc, stderr)."""
    p = subprocess.Popen([F, "simulate", *args], cwd=cwd, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, stdin=subprocess.DEVNULL)
    deadline = time.time() + timeout
    while p.poll() is None and time.time() < deadline and not ready():
        time.sleep(0.002)
    if p.poll() is None:
        p.send_signal(sig)
    try:
        _, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        return "hang", ""
    return p.returncode, err.decode("utf-8", "replace")


def snapshot_bytes(run):
    """Every dataset of particles.h5 (name -> bytes) and log.csv but its particle_steps_per_s
    (a wall-clock rate): what bit-identical compares."""
    import h5py
    out = {}
    with h5py.File(os.path.join(run, "particles.h5"), "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()].tobytes() if obj.shape != () else bytes(str(obj[()]), "utf8")
        f.visititems(visit)
    with open(os.path.join(run, "log.csv")) as f:  # less its wall-clock rate column
        rows = [l.split(",") for l in f.read().splitlines()]
    rate = rows[0].index("particle_steps_per_s") if "particle_steps_per_s" in rows[0] else None
    out["log.csv"] = [[x for j, x in enumerate(r) if j != rate] for r in rows]
    return out


def same_run(ref, run):
    """None when `run` holds the datasets and log of `ref` bit for bit, else what differs."""
    if not os.path.exists(os.path.join(run, "complete")):
        return "no complete marker"
    try:
        a, b = snapshot_bytes(ref), snapshot_bytes(run)
    except OSError as e:
        return f"unreadable: {e}"
    if sorted(a) != sorted(b):
        return f"datasets differ: {sorted(set(a) ^ set(b))[:3]}"
    diff = [k for k in a if a[k] != b[k]]
    return f"not bit-identical: {diff[:3]}" if diff else None


def set_cases(ctx):
    F = ctx.F
    pc = subprocess.run([F, "simulate", "--config", ctx.tiny_gas, "--print-config"],
                        capture_output=True, text=True).stdout
    keys = []
    for line in pc.splitlines():
        if "=" not in line or line.startswith("#"):
            continue
        key, value = (x.strip() for x in line.split("#")[0].split("=", 1))
        kind = ("bool" if value in ("true", "false") else "str" if value.startswith('"')
                else "float" if any(c in value for c in ".e") else "int")
        keys.append((key, kind))
    base = f"{F} simulate --config {ctx.tiny_gas}"
    for key, kind in keys:
        if kind == "float":
            bad, odd = BAD_NUMBERS, ODD_NUMBERS
        elif kind == "int":
            bad, odd = ["1.5", "abc", "", "99999999999999999999", "nan", "1e3x"], ["-1", "0",
                                                                                  "1000000"]
        elif kind == "bool":
            bad, odd = ["2", "yes", "", "True", "1.0"], []
        else:
            bad, odd = ["nope", "", "\"small\""], []
        for v in bad:
            yield Case("set", f"{key}={v!r}", f"{base} --set '{key}={v}' --print-config",
                       "refuse")
        for v in odd:
            yield Case("set", f"{key}={v!r}", f"{base} --set '{key}={v}' --print-config")
    # Refused values into a run folder: nothing may be left.
    for key, v in (("duration_s", "1e300"), ("dt_s", "1e-300"), ("snapshot_interval_s", "1e300"),
                   ("container.width_m", "-1"), ("gas.cell_size_m", "0.003"),
                   ("insertion.packing_fraction", "1e-300"), ("vibration.frequency_hz", "1e9"),
                   ("light.diameter_m", "1"), ("seed", "-5"), ("threads", "100000")):
        yield Case("set", f"{key}={v} --out", f"{base} --set {key}={v} --out run --quiet",
                   "refuse")
    weird = ["duration_s", "=1", "duration_s==1", "container..width_m=1", "nokey=1", ".=1",
             "duration_s=1=2", "Duration_s=0.004", "gas=1",
             "container=1", "duration_s.x=1", "contact.friction.=1"]
    for w in weird:
        yield Case("set", f"{w!r}", f"{base} --set '{w}' --print-config", "refuse")
    for w in ("duration_s =0.004", " duration_s=0.004", "duration_s= 0.004"):  # spaces: trimmed
        yield Case("set", f"{w!r}", f"{base} --set '{w}' --print-config")
    for w in ("duration_s\nx=1", "duration_s=0.1\nfoo", "light.type=1\r", "duration_s=\t"):
        yield Case("set", f"{w!r}", f"{base} --set $'{w.encode('unicode_escape').decode()}' "
                   "--print-config", "refuse")


TOML_LINES = TINY.replace("GAS", "false").splitlines()


def toml_cases(ctx):
    F = ctx.F
    n = 0

    def case(label, text, expect, out=False, binary=False):
        nonlocal n
        n += 1
        p = ctx.write(f"cfg_{n:03d}.toml", text, "wb" if binary else "w")
        tail = "--out run --quiet" if out else "--print-config"
        return Case("toml", label, f"{F} simulate --config {p} {tail}", expect)

    for i, line in enumerate(TOML_LINES):  # each line left out: a default takes its place
        yield case(f"line {i} left out", "\n".join(TOML_LINES[:i] + TOML_LINES[i + 1:]),
                   "either")
        if "=" in line:
            key = line.split("=")[0].strip()
            for v in ("nan", "inf", "-inf", '"text"', "[1, 2]", "{a = 1}", "1979-05-27", "0x10",
                      "1e999"):
                if v == "0x10":  # a TOML integer (16): right for an integer or a number key
                    yield case(f"{key} = {v}", "\n".join(TOML_LINES[:i] + [f"{key} = {v}"]
                                                         + TOML_LINES[i + 1:]), "either")
                    continue
                yield case(f"{key} = {v}", "\n".join(TOML_LINES[:i] + [f"{key} = {v}"]
                                                    + TOML_LINES[i + 1:]), "refuse",
                           out=(v == "nan"))
            yield case(f"{key} twice", "\n".join(TOML_LINES[:i + 1] + [line] + TOML_LINES[i + 1:]),
                       "refuse")
    body = "\n".join(TOML_LINES)
    # An empty config is the small preset (a run of minutes): --print-config only.
    for label, text in (("an empty file", ""), ("comments only", "# nothing\n")):
        yield case(label, text, "ok")
    for label, text, expect in (
            ("unknown key", body + "\nnonsense = 1\n", "refuse"),
            ("unknown section", body + "\n[nonsense]\nx = 1\n", "refuse"),
            ("a key without value", body + "\nduration_s =\n", "refuse"),
            ("a value without key", body + "\n= 1\n", "refuse"),
            ("an unclosed table", body + "\n[container\n", "refuse"),
            ("an array of tables", body + "\n[[container]]\n", "refuse"),
            ("an unclosed string", body + '\npreset = "small\n', "refuse"),
            ("a quoted key with a newline", body + '\n"dura\\ntion_s" = 1\n', "refuse"),
            ("a table name with a newline", body + '\n["gas\\nx"]\nenabled = true\n', "refuse"),
            ("a huge integer", body.replace("seed = 3", "seed = 99999999999999999999"), "refuse"),
            ("a negative seed", body.replace("seed = 3", "seed = -3"), "refuse"),
            ("threads 1e6", body.replace("threads = 1", "threads = 1000000"), "refuse"),
            ("preset unknown", 'preset = "huge"\n' + body, "refuse"),
            ("preset a number", "preset = 1\n" + body, "refuse"),
            ("CRLF line ends", body.replace("\n", "\r\n"), "ok"),
            ("a UTF-8 BOM", "\ufeff" + body, "either"),
            ("a NUL byte", body + "\n\0\n", "refuse"),
            ("a dotted key and its table", body + "\ncontainer.width_m = 0.02\n", "refuse"),
            ("an inline table", body.replace("[gas]\nenabled = false", "gas = {enabled = false}"),
             "either"),
            ("gas on, a cell that does not divide", body.replace("enabled = false",
                                                                 "enabled = true\ncell_size_m = 0.003"),
             "refuse"),
            ("dt above the limit", body.replace("dt_s = 1e-5", "dt_s = 1e-3"), "refuse"),
            ("a box of 1 km", body.replace("width_m = 0.01", "width_m = 1000"), "refuse"),
            ("a deep line", "a" * 100000 + " = 1\n", "refuse"),
            ("10,000 nested arrays", "x = " + "[" * 10000 + "]" * 10000 + "\n", "refuse")):
        yield case(label, text, expect)
        yield case(label + " (--out)", text, expect, out=True)
    yield case("random bytes", bytes(ctx.rng.getrandbits(8) for _ in range(512)), "refuse",
               binary=True)
    for i in range(10 if not ctx.quick else 1):  # bytes of the config flipped at random
        b = bytearray(body.encode())
        for _ in range(ctx.rng.randint(1, 4)):
            b[ctx.rng.randrange(len(b))] ^= 1 << ctx.rng.randrange(8)
        yield case(f"bit flips {i}", bytes(b), "either", binary=True)
    fifo = ctx.path("cfg_fifo.toml")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    os.makedirs(ctx.path("cfg_dir.toml"), exist_ok=True)
    loop = ctx.path("cfg_loop.toml")
    if not os.path.lexists(loop):
        os.symlink(loop, loop)
    for label, p in (("a FIFO", fifo), ("a folder", ctx.path("cfg_dir.toml")),
                     ("/dev/zero", "/dev/zero"), ("a missing file", ctx.path("nope.toml")),
                     ("a symlink loop", loop), ("/dev/stdin", "/dev/stdin")):
        yield Case("toml", label, f"{F} simulate --config {p} --out run --quiet", "refuse")


def write_dump(path, rows, box=((0, 0.01), (0, 0.005), (0, 0.04)), bounds="ff ff ff", count=None,
               columns="id type x y z vx vy vz radius mass", timestep="0"):
    with open(path, "w") as f:
        f.write(f"ITEM: TIMESTEP\n{timestep}\nITEM: NUMBER OF ATOMS\n"
                f"{len(rows) if count is None else count}\nITEM: BOX BOUNDS {bounds}\n")
        for lo, hi in box:
            f.write(f"{lo} {hi}\n")
        f.write(f"ITEM: ATOMS {columns}\n")
        for r in rows:
            f.write(" ".join(str(x) for x in r) + "\n")
    return path


def good_rows():
    return [(i + 1, 1, x, 0.0025, 0.001, 0, 0, 0, R, M)
            for i, x in enumerate((0.0015, 0.0035, 0.0055, 0.0075))]


def initial_cases(ctx):
    F = ctx.F
    run = (f"{F} simulate --config {ctx.path('tiny_nobox.toml')} --set duration_s=0.002 "
           "--set insertion.settle_time_s=0")
    n = 0

    def case(label, expect, extra="", **kw):
        nonlocal n
        n += 1
        p = write_dump(ctx.path(f"ini_{n:03d}.txt"), **kw)
        return Case("initial", label, f"{run} --initial {p} {extra} --out run --quiet", expect)

    good = good_rows()
    yield case("a valid file", "ok", rows=good)
    col = {"x": 2, "y": 3, "z": 4, "vx": 5, "radius": 8, "mass": 9}
    for name, j in col.items():
        for v in ("nan", "inf", "-inf", "1e300", "-1e300", "abc", ""):
            rows = [list(r) for r in good]
            rows[1][j] = v
            yield case(f"{name} = {v!r}", "refuse", rows=rows)
    for name, rows in (
            ("a repeated id", [good[0], good[0][:0] + (1,) + good[1][1:]] + good[2:]),
            ("a negative id", [(-4,) + good[0][1:]] + good[1:]),
            ("type 0", [good[0][:1] + (0,) + good[0][2:]] + good[1:]),
            ("type -1", [good[0][:1] + (-1,) + good[0][2:]] + good[1:]),
            ("radius 0", [good[0][:8] + (0, M)] + good[1:]),
            ("radius -1e-3", [good[0][:8] + (-1e-3, M)] + good[1:]),
            ("radius 1 m", [good[0][:8] + (1.0, M)] + good[1:]),
            ("mass 0", [good[0][:9] + (0,)] + good[1:]),
            ("two particles overlap", [good[0], good[0][:1] + (1, 0.0016) + good[0][3:]]),
            ("a particle through the floor", [good[0][:4] + (-0.0005,) + good[0][5:]]),
            ("a particle outside the box", [good[0][:2] + (0.5,) + good[0][3:]]),
            ("a short row", [good[0][:6]] + good[1:]),
            ("a long row", [good[0] + (7,)] + good[1:]),
            ("a speed of 1e4 m/s", [good[0][:5] + (1e4,) + good[0][6:]] + good[1:])):
        yield case(name, "refuse", rows=rows)
    yield case("no particles", "refuse", rows=[])
    yield case("count says more", "refuse", rows=good, count=9)
    yield case("count says fewer", "refuse", rows=good, count=2)
    yield case("count 1e12", "refuse", rows=good, count=10 ** 12)
    yield case("count -1", "refuse", rows=good, count=-1)
    yield case("count text", "refuse", rows=good, count="four")
    yield case("no radius column", "refuse", rows=[r[:8] + r[9:] for r in good],
               columns="id type x y z vx vy vz mass")
    yield case("no type column", "refuse", rows=[r[:1] + r[2:] for r in good],
               columns="id x y z vx vy vz radius mass")
    yield case("a box inverted", "refuse", rows=good, box=((0.01, 0), (0, 0.005), (0, 0.04)))
    yield case("a box of nan", "refuse", rows=good, box=(("nan", 0.01), (0, 0.005), (0, 0.04)))
    yield case("a box 1e300 wide", "refuse", rows=good, box=((0, 1e300), (0, 0.005), (0, 0.04)))
    yield case("bounds 'xx yy zz'", "refuse", rows=good, bounds="xx yy zz")
    yield case("timestep -1", "either", rows=good, timestep="-1")
    yield case("timestep text", "refuse", rows=good, timestep="t")
    yield case("--initial-snapshot 3 of 1", "refuse", "--initial-snapshot 3", rows=good)
    yield case("--initial-snapshot -5 of 1", "refuse", "--initial-snapshot -5", rows=good)
    # Truncations of the valid file at every tenth byte: refused, or (cut in the last row's
    # trailing digits) a valid file of other numbers.
    whole = open(write_dump(ctx.path("ini_whole.txt"), good), "rb").read()
    for cut in range(5, len(whole) - 1, 11 if not ctx.quick else 60):
        p = ctx.write(f"ini_cut{cut}.txt", whole[:cut], "wb")
        yield Case("initial", f"cut at byte {cut}", f"{run} --initial {p} --out run --quiet")
    tiny_run = ctx.run_folder("tinyrun", ctx.tiny)
    h5 = os.path.join(tiny_run, "particles.h5")
    yield Case("initial", "HDF5 snapshot of a run", f"{run} --initial {h5} --out run --quiet", "ok")
    yield Case("initial", "HDF5 snapshot -1", f"{run} --initial {h5} --initial-snapshot -1 "
               "--out run --quiet", "ok")
    yield Case("initial", "HDF5 snapshot 99", f"{run} --initial {h5} --initial-snapshot 99 "
               "--out run --quiet", "refuse")
    fifo = ctx.path("ini_fifo.txt")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    for label, p in (("a FIFO", fifo), ("a folder", ctx.inputs), ("a missing file", "nope.txt"),
                     ("/dev/zero", "/dev/zero"), ("the config as --initial", ctx.tiny)):
        yield Case("initial", label, f"{run} --initial {p} --out run --quiet", "refuse")


# The checkpoint's header (checkpoint.cpp): magic[8] version:u32 config_hash:u64
# part_count:i64 snapshots_written:i64 dt:f64 log_rows:str(u64 + bytes) phase:u8 rng:str ...
OFF_VERSION, OFF_HASH, OFF_PARTS, OFF_SNAPS, OFF_DT, OFF_LOG = 8, 12, 20, 28, 36, 44


def fnv1a64(data):
    h = 1469598103934665603
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def killed_run(ctx, gas):
    """A run of long_<gas>.toml SIGKILLed after its third snapshot part (made once) and the
    uninterrupted run of the same config (the reference of bit-identity)."""
    def make():
        cfg = ctx.path(f"long_{gas}.toml")
        out = ctx.path(f"killed_{gas}")
        part = os.path.join(out, ".parts", "part_000003.h5")
        rc, err = kill_when(ctx.F, ["--config", cfg, "--out", out, "--quiet"], ctx.inputs,
                            lambda: os.path.exists(part), signal.SIGKILL, 600)
        assert rc == -9 and not os.path.exists(os.path.join(out, "complete")), (rc, err)
        return out, ctx.run_folder(f"full_{gas}", cfg)
    return ctx.once(f"killed_{gas}", make)


def checkpoint_cases(ctx):
    F = ctx.F
    for gas in ("false", "true"):
        killed, full = killed_run(ctx, gas)
        data = open(os.path.join(killed, "checkpoint.bin"), "rb").read()[:-8]
        dt = struct.unpack_from("<d", data, OFF_DT)[0]
        log_len = struct.unpack_from("<Q", data, OFF_LOG)[0]
        off_phase = OFF_LOG + 8 + log_len
        rng = ctx.rng

        def crafted(label, body, expect, gas=gas, killed=killed, full=full):
            def setup(folder, body=body):
                shutil.copytree(killed, os.path.join(folder, "run"))
                with open(os.path.join(folder, "run", "checkpoint.bin"), "wb") as f:
                    f.write(body + struct.pack("<Q", fnv1a64(body)))
            check = (lambda folder: same_run(full, os.path.join(folder, "run"))) \
                if expect == "ok" else None
            return Case("checkpoint", f"gas {gas}: {label}", f"{F} simulate --resume run --quiet",
                        expect, setup=setup, check=check)

        def put(fmt, off, value):
            b = bytearray(data)
            struct.pack_into(fmt, b, off, value)
            return bytes(b)

        yield crafted("unchanged (checksum recomputed)", data, "ok")
        for label, fmt, off, v in (
                ("version 99", "<I", OFF_VERSION, 99), ("config hash + 1", "<Q", OFF_HASH,
                                                        (struct.unpack_from("<Q", data, OFF_HASH)[0] + 1) % 2 ** 64),
                ("part count -1", "<q", OFF_PARTS, -1), ("part count 2^62", "<q", OFF_PARTS, 2 ** 62),
                ("snapshots 2^62", "<q", OFF_SNAPS, 2 ** 62), ("snapshots -1", "<q", OFF_SNAPS, -1),
                ("dt 0", "<d", OFF_DT, 0.0), ("dt nan", "<d", OFF_DT, float("nan")),
                ("dt -dt", "<d", OFF_DT, -dt), ("dt 2 dt", "<d", OFF_DT, 2 * dt),
                ("dt one ulp off", "<d", OFF_DT, dt * (1 + 2.3e-16)), ("dt inf", "<d", OFF_DT,
                                                                       float("inf")),
                ("log length 2^62", "<Q", OFF_LOG, 2 ** 62), ("log length + 1", "<Q", OFF_LOG,
                                                               log_len + 1),
                ("phase 7", "<B", off_phase, 7)):
            yield crafted(label, put(fmt, off, v), "refuse")
        yield crafted("8 bytes appended", data + b"\0" * 8, "refuse")
        yield crafted("truncated to the header", data[:OFF_LOG + 8], "refuse")
        for i in range(25 if not ctx.quick else 2):
            cut = rng.randrange(OFF_LOG, len(data) - 1)
            yield crafted(f"cut at byte {cut}", data[:cut], "refuse")
        interesting = [b"\0" * 8, b"\xff" * 8, struct.pack("<d", float("nan")),
                       struct.pack("<d", 1e300), struct.pack("<q", -1), struct.pack("<q", 2 ** 40),
                       struct.pack("<d", -0.0), struct.pack("<d", 1e-300)]
        for i in range(60 if not ctx.quick else 2):
            b = bytearray(data)
            off = rng.randrange(off_phase, len(b) - 8)
            if rng.random() < 0.5:
                b[off:off + 8] = rng.choice(interesting)
            else:
                for _ in range(rng.randint(1, 3)):
                    b[rng.randrange(off_phase, len(b))] ^= 1 << rng.randrange(8)
            yield crafted(f"8 bytes at {off} (or bits) changed", bytes(b), "either")


def signal_cases(ctx):
    F = ctx.F
    moments = [("config.toml", lambda run: os.path.exists(os.path.join(run, "config.toml"))),
               ("first checkpoint", lambda run: os.path.exists(os.path.join(run, "checkpoint.bin")))]
    moments += [(f"part {k}", lambda run, k=k: os.path.exists(
        os.path.join(run, ".parts", f"part_{k:06d}.h5"))) for k in (1, 2, 4, 6, 9)]
    moments += [("the merge", lambda run: os.path.exists(os.path.join(run, ".parts", "part_000010.h5"))
                 or os.path.exists(os.path.join(run, "particles.h5")))]
    sigs = [signal.SIGKILL, signal.SIGTERM, signal.SIGINT]
    for gas in ("false", "true"):
        cfg = ctx.path(f"long_{gas}.toml")
        full = ctx.run_folder(f"full_{gas}", cfg)
        for mname, ready in moments:
            for sig in sigs:
                for twice in ((False, True) if mname in ("part 2", "part 6") else (False,)):
                    def run(folder, ready=ready, sig=sig, twice=twice, full=full, cfg=cfg):
                        out = os.path.join(folder, "run")
                        rc, err = kill_when(F, ["--config", cfg, "--out", out, "--quiet"], folder,
                                            lambda: ready(out), sig)
                        lines = [l for l in err.splitlines() if l.strip()]
                        if rc == "hang":
                            return rc, err, None
                        if rc not in (0, -sig):
                            return rc, err, "the interrupted run"
                        if sig != signal.SIGKILL and rc != 0 and (
                                len(lines) != 1 or "--resume" not in lines[0]):
                            return 2, err, "interrupted: not one line with the resume command"
                        if twice and rc != 0:  # the resume interrupted too, at its next part
                            parts = len(os.listdir(os.path.join(out, ".parts"))) \
                                if os.path.isdir(os.path.join(out, ".parts")) else 0
                            nxt = os.path.join(out, ".parts", f"part_{parts + 1:06d}.h5")
                            rc, err = kill_when(F, ["--resume", out, "--quiet"], folder,
                                                lambda: os.path.exists(nxt), sig)
                            if rc not in (0, -sig):
                                return rc, err, "the interrupted resume"
                        if rc != 0:  # as the interrupted run says: --resume (which also
                            # tidies a run stopped past its marker; "already complete" then)
                            had = os.path.exists(os.path.join(out, "checkpoint.bin"))
                            done = os.path.exists(os.path.join(out, "complete"))
                            rc, err = sh(f"{F} simulate --resume {out} --quiet", folder)
                            if rc == 2 and not had and "--force" in err:
                                return 0, "", None  # stopped before its first checkpoint: said so
                            if rc == 2 and done and "already complete" in err:
                                rc = 0
                            elif rc != 0:
                                return rc, err, "the resume"
                        left = temp_leftovers(out)
                        if left:
                            return 0, err, "stale temp files: " + ", ".join(left[:3])
                        return 0, err, same_run(full, out)
                    yield Case("signal", f"gas {gas}: {signal.Signals(sig).name} at {mname}"
                               f"{' (and the resume)' if twice else ''}", run=run, expect="ok",
                               signalled=True, timeout=300)
        # At a random moment (a few ms to the end of the run).
        for i in range(4 if not ctx.quick else 1):
            delay = ctx.rng.uniform(0.0, 2.5)
            sig = sigs[i % 3]

            def run(folder, delay=delay, sig=sig, full=full, cfg=cfg):
                t = time.time() + delay
                out = os.path.join(folder, "run")
                rc, err = kill_when(F, ["--config", cfg, "--out", out, "--quiet"], folder,
                                    lambda: time.time() > t, sig)
                if rc not in (0, -sig):
                    return rc, err, "the interrupted run"
                if rc != 0:  # as the interrupted run says: --resume (see above)
                    if not os.path.exists(os.path.join(out, "config.toml")):
                        return 0, "", None  # stopped before the folder: nothing to resume
                    had = os.path.exists(os.path.join(out, "checkpoint.bin"))
                    done = os.path.exists(os.path.join(out, "complete"))
                    rc, err = sh(f"{F} simulate --resume {out} --quiet", folder)
                    if rc == 2 and not had and "--force" in err:
                        return 0, "", None  # stopped before its first checkpoint: said so
                    if rc == 2 and done and "already complete" in err:
                        rc = 0
                    elif rc != 0:
                        return rc, err, "the resume"
                left = temp_leftovers(out)
                return 0, err, ("stale temp files: " + ", ".join(left[:3])) if left else \
                    same_run(full, out)
            yield Case("signal", f"gas {gas}: {signal.Signals(sig).name} after {delay:.2f} s",
                       run=run, expect="ok", signalled=True, timeout=300)


def force_cases(ctx):
    F = ctx.F
    cfg = ctx.path("long_false.toml")
    full = ctx.run_folder("full_false", cfg)
    seconds = [("--force", ["--config", cfg, "--out", "run", "--force", "--quiet"]),
               ("--resume", ["--resume", "run", "--quiet"]),
               ("no --force", ["--config", cfg, "--out", "run", "--quiet"]),
               ("--force, another config", ["--config", ctx.tiny, "--out", "run", "--force",
                                            "--quiet"]),
               ("a --sweep --force", ["--config", ctx.tiny, "--sweep", "seed=1,2", "--out", "run",
                                      "--force", "--quiet"])]
    for when in ("config.toml", "part 2", "part 8"):
        for label, argv in seconds:
            if when == "part 8" and label.startswith("--force, another"):
                continue

            def run(folder, argv=argv, when=when):
                out = os.path.join(folder, "run")
                ready = {"config.toml": os.path.join(out, "config.toml"),
                         "part 2": os.path.join(out, ".parts", "part_000002.h5"),
                         "part 8": os.path.join(out, ".parts", "part_000008.h5")}[when]
                a = subprocess.Popen([F, "simulate", "--config", cfg, "--out", out, "--quiet"],
                                     cwd=folder, stderr=subprocess.PIPE,
                                     stdout=subprocess.DEVNULL)
                deadline = time.time() + 120
                while a.poll() is None and not os.path.exists(ready) and time.time() < deadline:
                    time.sleep(0.002)
                if a.poll() is not None:
                    return 0, "", None  # the first run was over: not a race
                # The first run held still (SIGSTOP) while the second tries: a race every time,
                # on any machine; then it goes on and must finish bit-identical.
                a.send_signal(signal.SIGSTOP)
                rc, err = sh(" ".join([F, "simulate", *argv]), folder)
                a.send_signal(signal.SIGCONT)
                _, aerr = a.communicate(timeout=300)
                if a.returncode != 0:
                    return a.returncode, aerr.decode(), "the first run failed"
                if rc == 0:
                    return 0, err, "the second run took a folder another run writes"
                finding = same_run(full, out)
                return rc, err, finding
            yield Case("force", f"{label} while the first run is at {when}", run=run,
                       signalled=True, timeout=300)
    # After the first run is over: --force replaces it; without --force it is refused.
    done = ctx.run_folder("tinyrun", ctx.tiny)

    def copy(folder):
        shutil.copytree(done, os.path.join(folder, "run"))
    yield Case("force", "--force onto a complete run", f"{F} simulate --config {ctx.tiny} --out run "
               "--force --quiet", "ok", setup=copy)
    yield Case("force", "no --force onto a complete run", f"{F} simulate --config {ctx.tiny} "
               "--out run --quiet", "refuse", setup=copy)
    yield Case("force", "--resume of a complete run", f"{F} simulate --resume run --quiet",
               "refuse", setup=copy)
    yield Case("force", "--force onto a file", f"{F} simulate --config {ctx.tiny} --out run "
               "--force --quiet", "either", setup=lambda d: open(os.path.join(d, "run"), "w").close())
    yield Case("force", "--force onto a folder of other files", f"{F} simulate --config {ctx.tiny} "
               "--out run --force --quiet", "either",
               setup=lambda d: (os.mkdir(os.path.join(d, "run")),
                                open(os.path.join(d, "run", "thesis.tex"), "w").close()))


def export_cases(ctx):
    F = ctx.F
    base = f"{F} simulate --config {ctx.tiny}"

    def deck_runs(folder):
        """LIGGGHTS runs the deck (a short run: the tiny config's few hundred steps)."""
        deck = os.path.join(folder, "deck")
        p = subprocess.run(["liggghts", "-in", "in.fingering", "-screen", "/dev/null", "-log",
                            "log.liggghts"], cwd=deck, capture_output=True, text=True,
                           timeout=300)
        if p.returncode != 0:
            return f"LIGGGHTS rejected the deck ({p.returncode}): {p.stderr[-200:]!r}"
        dumps = [x for x in os.listdir(deck) if x.startswith("dump.")]
        return None if dumps else "LIGGGHTS wrote no dump"
    liggghts = shutil.which("liggghts") is not None
    for label, sets, expect, runs in (
            ("the tiny config", "", "ok", True),
            ("the gas on (left out, said so)", "--set gas.enabled=true", "ok", True),
            ("E = 1e10 Pa (hard_particles)", "--set contact.youngs_modulus_pa=1e10 --set dt_s=0",
             "ok", True),
            ("dt_s = 0", "--set dt_s=0", "ok", True),
            ("a lid", "--set container.lid=true", "ok", False),
            ("periodic x", "--set container.periodic_x=true --set container.width_m=0.02", "ok",
             False),
            ("rolling friction", "--set contact.rolling_friction=0.1", "ok", False),
            ("a ramp (no LIGGGHTS equivalent)", "--set vibration.ramp_s=0.002", "refuse", False),
            ("dt above the limit", "--set dt_s=1e-3", "refuse", False),
            ("dt above, --unstable-dt", "--set dt_s=1e-4 --unstable-dt", "ok", False),
            ("duration 1e300", "--set duration_s=1e300", "refuse", False),
            ("dt 1e-300", "--set dt_s=1e-300", "refuse", False),
            ("g = nan", "--set gravity_m_per_s2=nan", "refuse", False),
            ("a box of 1 km", "--set container.width_m=1000", "refuse", False),
            ("frequency 1e9", "--set vibration.frequency_hz=1e9", "refuse", False)):
        yield Case("export", label, f"{base} {sets} --export-liggghts deck --quiet", expect,
                   check=deck_runs if runs and liggghts else None, timeout=300)
    tiny_run = ctx.run_folder("tinyrun", ctx.tiny)
    h5 = os.path.join(tiny_run, "particles.h5")
    yield Case("export", "--initial of a run", f"{base} --initial {h5} --export-liggghts deck "
               "--quiet", "ok", check=deck_runs if liggghts else None, timeout=300)
    ov = write_dump(ctx.path("exp_overlap.txt"), [good_rows()[0], good_rows()[0][:1] + (1, 0.0016)
                                                 + good_rows()[0][3:]])
    yield Case("export", "--initial overlapping", f"{base} --initial {ov} --export-liggghts deck",
               "refuse")
    hi = write_dump(ctx.path("exp_high.txt"), [good_rows()[0][:4] + (0.5,) + good_rows()[0][5:]],
                    box=((0, 0.01), (0, 0.005), (0, 1.0)))
    yield Case("export", "--initial above the box's height", f"{base} --initial {hi} "
               "--export-liggghts deck --quiet", "either",
               check=deck_runs if liggghts else None, timeout=300)
    yield Case("export", "onto an existing deck", f"{base} --export-liggghts deck --quiet",
               "refuse", setup=lambda d: (os.mkdir(os.path.join(d, "deck")),
                                          open(os.path.join(d, "deck", "in.fingering"), "w").close()))
    yield Case("export", "onto a file", f"{base} --export-liggghts deck --quiet", "refuse",
               setup=lambda d: open(os.path.join(d, "deck"), "w").close())
    yield Case("export", "into /proc", f"{base} --export-liggghts /proc/deck --quiet", "refuse")
    yield Case("export", "with --out", f"{base} --export-liggghts deck --out run --quiet",
               "either")
    yield Case("export", "with --sweep", f"{base} --export-liggghts deck --sweep seed=1,2 --out "
               "run", "refuse")
    yield Case("export", "with --resume", f"{F} simulate --resume {tiny_run} --export-liggghts deck",
               "refuse")
    yield Case("export", "an empty deck name", f"{base} --export-liggghts ''", "refuse")
    yield Case("export", "a full disk (ulimit -f 1)", f"ulimit -f 1; {base} --export-liggghts deck "
               "--quiet", "refuse")


def fluid_cases(ctx):
    F = ctx.F
    fl = f"{F} simulate fluidisation"
    pc = subprocess.run([F, "simulate", "fluidisation", "--print-config"], capture_output=True,
                        text=True).stdout
    keys = [l.split("=")[0].strip() for l in pc.splitlines()
            if "=" in l and not l.startswith("#") and not l.split("=")[1].strip().startswith(
                ("true", "false", '"'))]
    for key in keys:
        for v in ("nan", "-1", "1e300", "abc"):  # 1e300: many keys the column does not use
            yield Case("fluid", f"fluidisation {key}={v}", f"{fl} --set {key}={v} --print-config",
                       "refuse" if v in ("nan", "abc") else "either")
        if key.startswith("gas."):
            yield Case("fluid", f"fluidisation {key}=0", f"{fl} --set {key}=0 --print-config")
    for v in ("", "a", "0.6,0.3", "-1", "nan", "1e300", "0.3,,0.6", "0.3;0.6", "0"):
        yield Case("fluid", f"--velocities {v!r}", f"{fl} --velocities '{v}' --out f.h5 --quiet",
                   "refuse")
    for sp in ("x", ""):
        yield Case("fluid", f"--species {sp!r}", f"{fl} --species '{sp}' --out f.h5", "refuse")
    yield Case("fluid", "--out onto --summary", f"{fl} --out f.h5 --summary f.h5", "refuse")
    yield Case("fluid", "--out in /proc", f"{fl} --velocities 0.3,0.6 --out /proc/f.h5", "refuse")
    yield Case("fluid", "the heavy layer", f"{fl} --set heavy.layer_height_m=0.01 --out f.h5",
               "refuse")
    yield Case("fluid", "g = 0", f"{fl} --set gravity_m_per_s2=0 --out f.h5", "refuse")
    yield Case("fluid", "a run of two velocities", f"{fl} --velocities 0.3,0.6 --out f.h5 "
               "--summary f.json --quiet", "ok", timeout=300)
    gas = f"{F} simulate --config {ctx.tiny_gas}"
    for key, v in (("gas.cell_size_m", "0.003"), ("gas.cell_size_m", "0.001"),
                   ("gas.cell_size_m", "1e-300"), ("gas.coupling_interval_s", "1.5e-5"),
                   ("gas.coupling_interval_s", "1e-300"), ("gas.coupling_interval_s", "1e300"),
                   ("gas.inlet_velocity_m_per_s", "1e300"), ("gas.inlet_velocity_m_per_s", "-1e9"),
                   ("gas.density_kg_per_m3", "0"), ("gas.density_kg_per_m3", "1e5"),
                   ("gas.viscosity_pa_s", "0"), ("gas.viscosity_pa_s", "10"),
                   ("gas.outlet_pressure_pa", "0"), ("gas.outlet_pressure_pa", "1e300"),
                   ("container.width_m", "0.0123")):
        yield Case("fluid", f"simulate {key}={v}", f"{gas} --set {key}={v} --out run --quiet",
                   "refuse")
    yield Case("fluid", "simulate, gas on", f"{gas} --out run --quiet", "ok")
    yield Case("fluid", "simulate, gas off", f"{gas} --set gas.enabled=false --out run --quiet",
               "ok")


def sweep_cases(ctx):
    F = ctx.F
    base = f"{F} simulate --config {ctx.tiny}"
    for label, sweep, expect in (
            ("two seeds", "seed=1,2", "ok"),
            ("one bad value among good", "contact.friction=0.1,nan,0.3", "refuse"),
            ("the last value bad", "contact.friction=0.1,0.3,-1", "refuse"),
            ("dt above the limit second", "dt_s=1e-5,5e-4", "refuse"),
            ("an overflowing duration", "duration_s=0.004,1e300", "refuse"),
            ("a bed too large", "container.width_m=0.01,1000", "refuse"),
            ("no values", "seed=", "refuse"),
            ("an empty value", "seed=1,,2", "refuse"),
            ("an unknown key", "nokey=1,2", "refuse"),
            ("no =", "seed", "refuse"),
            ("a repeated value", "seed=1,1", "refuse"),
            ("text for a number", "duration_s=a,b", "refuse"),
            ("a newline in a value", "seed=1,$'2\\n3'", "refuse"),
            ("a slash in a value", "preset=small,../x", "refuse"),
            ("a value with a space", "seed='1, 2'", "either"),
            ("1000 values", "seed=" + ",".join(str(i) for i in range(1000)), "either")):
        cmd = f"{base} --sweep {sweep} --out sw --quiet"
        if expect == "either":  # validity unknown: check it, do not run 1000 runs
            cmd = f"{base} --sweep {sweep} --out sw --print-config"
        yield Case("sweep", label, cmd, expect, timeout=300)
    for label, extra in (("with --initial", f"--initial {ctx.tiny}"),
                         ("with --export-liggghts", "--export-liggghts deck"),
                         ("with --print-config", "--print-config"),
                         ("with --resume", "--resume sw"),
                         ("twice", "--sweep seed=3,4")):
        yield Case("sweep", label, f"{base} --sweep seed=1,2 {extra} --out sw --quiet", "refuse")
    # Killed sweeps, resumed: each run bit-identical to the sweep run uninterrupted.
    def make_ref():
        out = ctx.path("sweep_full")
        rc, err = sh(f"{base} --sweep seed=1,2,3 --out {out} --quiet", ctx.inputs, 600)
        assert rc == 0, err
        return out
    ref = ctx.once("sweep_full", make_ref)
    for sig in (signal.SIGKILL, signal.SIGTERM, signal.SIGINT):
        for k, what in ((1, "the first run's folder"), (2, "the second run's folder"),
                        (3, "the third run's particles")):
            def run(folder, sig=sig, k=k):
                out = os.path.join(folder, "sw")
                target = os.path.join(out, f"seed={k}", "config.toml" if k < 3 else "particles.h5")
                p = subprocess.Popen([F, "simulate", "--config", ctx.tiny, "--sweep", "seed=1,2,3",
                                      "--out", out, "--quiet"], cwd=folder,
                                     stderr=subprocess.PIPE, stdout=subprocess.DEVNULL)
                while p.poll() is None and not os.path.exists(target):
                    time.sleep(0.002)
                if p.poll() is None:
                    p.send_signal(sig)
                _, err = p.communicate(timeout=300)
                if p.returncode not in (0, -sig):
                    return p.returncode, err.decode(), "the interrupted sweep"
                listed = os.path.exists(os.path.join(out, "sweep.txt"))
                rc, err = sh(f"{F} simulate --resume {out} --quiet", folder, 300)
                if rc == 2 and not listed and "sweep again" in err:
                    return 0, "", None  # stopped while its folders were made: said so
                if rc != 0:
                    return rc, err, "the sweep's resume"
                for s in (1, 2, 3):
                    d = same_run(os.path.join(ref, f"seed={s}"), os.path.join(out, f"seed={s}"))
                    if d:
                        return 0, err, f"seed={s}: {d}"
                left = temp_leftovers(out)
                return 0, err, ("stale temp files: " + ", ".join(left[:3])) if left else None
            yield Case("sweep", f"{signal.Signals(sig).name} at {what}, then --resume", run=run,
                       expect="ok", signalled=True, timeout=300)
    yield Case("sweep", "--resume of a complete sweep", f"{F} simulate --resume sw --quiet",
               "either", setup=lambda d: shutil.copytree(ref, os.path.join(d, "sw")))
    yield Case("sweep", "--resume, sweep.txt removed", f"{F} simulate --resume sw --quiet",
               "refuse", setup=lambda d: (shutil.copytree(ref, os.path.join(d, "sw")),
                                          os.remove(os.path.join(d, "sw", "sweep.txt"))))
    yield Case("sweep", "--resume, sweep.txt garbled", f"{F} simulate --resume sw --quiet",
               "refuse", setup=lambda d: (shutil.copytree(ref, os.path.join(d, "sw")),
                                          open(os.path.join(d, "sw", "sweep.txt"), "w").write(
                                              "key = \nvalues = \x00\n")))


GENERATORS = [("set", set_cases), ("toml", toml_cases), ("initial", initial_cases),
              ("checkpoint", checkpoint_cases), ("signal", signal_cases), ("force", force_cases),
              ("export", export_cases), ("fluid", fluid_cases), ("sweep", sweep_cases)]
