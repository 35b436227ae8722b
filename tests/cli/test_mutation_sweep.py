"""Mutation sweeps (issue 10): mutated dumps, frames and videos through the built `fingering`.

Each case starts from a real input (data_samples/liggghts, data_samples/frames, and an MJPEG AVI
written here from those frames), applies one random mutation (truncate, flip bytes, delete or
repeat lines, replace a number, change the header's frame count, ...) and runs the command. Every
run must keep the toolkit's promise:
  - exit code 0 or 2 (never 1, never a signal),
  - on exit 2 exactly one line on stderr, starting "fingering: error:",
  - on any exit, nothing on stderr that is not ours (libpng/OpenCV/FFmpeg/GStreamer/HDF5 lines),
  - on exit 2 no file under an output name, and never a temporary `.NAME.tmp-*` left behind.
Counts are bounded so the sweep takes seconds to a minute or two; FINGERING_SWEEP_SCALE multiplies
them (e.g. 10 for a long hunt), FINGERING_SWEEP_SEED picks another set of mutations.
Python standard library only.
"""
import glob
import os
import random
import re
import shutil
import struct
import subprocess
import tempfile
import unittest

BIN = os.environ["FINGERING_BIN"]
SRC = os.environ.get("FINGERING_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SAMPLES = os.path.join(SRC, "data_samples")
SCALE = float(os.environ.get("FINGERING_SWEEP_SCALE", "1"))
SEED = int(os.environ.get("FINGERING_SWEEP_SEED", "10"))


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def count(n):
    return max(1, int(round(n * SCALE)))


# ---------------------------------------------------------------- mutations (bytes -> bytes)

def truncate(rng, b):
    return b[:rng.randrange(0, max(1, len(b)))]


def flip_bytes(rng, b, lo=0):
    b = bytearray(b)
    for _ in range(rng.choice([1, 1, 2, 8])):
        i = rng.randrange(min(lo, len(b) - 1), len(b))
        b[i] ^= 1 << rng.randrange(8)
    return bytes(b)


def zero_block(rng, b, lo=0):
    b = bytearray(b)
    i = rng.randrange(min(lo, len(b) - 1), len(b))
    n = rng.choice([4, 64, 1024])
    b[i:i + n] = bytes(min(n, len(b) - i))
    return bytes(b)


def text_lines(rng, b):
    lines = b.split(b"\n")
    op = rng.choice(["delete", "repeat", "swap", "number", "token", "blank"])
    i = rng.randrange(len(lines))
    if op == "delete":
        del lines[i]
    elif op == "repeat":
        lines.insert(i, lines[i])
    elif op == "swap" and len(lines) > 1:
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    elif op == "blank":
        lines[i] = b""
    else:
        tokens = lines[i].split(b" ")
        k = rng.randrange(len(tokens))
        junk = [b"nan", b"inf", b"-inf", b"1e400", b"-0", b"0", b"x", b"9" * 30, b"1e-400",
                b"-1", b"18446744073709551617", b"1.5"]
        tokens[k] = rng.choice(junk) if op == "number" else tokens[k][::-1]
        lines[i] = b" ".join(tokens)
    return b"\n".join(lines)


# ---------------------------------------------------------------- an MJPEG AVI, by hand

def write_avi(path, jpegs, width, height, fps, header_frames=None):
    """RIFF AVI with one MJPG video stream and an idx1 index; header_frames overrides the count
    the headers give (avih dwTotalFrames, strh dwLength)."""
    n = len(jpegs) if header_frames is None else header_frames
    chunk = lambda fcc, data: fcc + struct.pack("<I", len(data)) + data + (b"\0" if len(data) % 2 else b"")
    lst = lambda kind, data: b"LIST" + struct.pack("<I", len(data) + 4) + kind + data
    biggest = max(len(j) for j in jpegs)
    avih = struct.pack("<IIIIIIIIII4I", int(1e6 / fps), biggest * fps, 0, 0x10, n, 0, 1, biggest,
                       width, height, 0, 0, 0, 0)
    strh = b"vidsMJPG" + struct.pack("<IHHIIIIIIIIhhhh", 0, 0, 0, 0, 1, fps, 0, n, biggest,
                                     0xFFFFFFFF, 0, 0, 0, width, height)
    strf = struct.pack("<IiiHH4sIiiII", 40, width, height, 1, 24, b"MJPG", width * height * 3, 0, 0, 0, 0)
    hdrl = lst(b"hdrl", chunk(b"avih", avih) + lst(b"strl", chunk(b"strh", strh) + chunk(b"strf", strf)))
    movi_data, index, offset = b"", b"", 4
    for j in jpegs:
        c = chunk(b"00dc", j)
        index += b"00dc" + struct.pack("<III", 0x10, offset, len(j))
        movi_data += c
        offset += len(c)
    body = b"AVI " + hdrl + lst(b"movi", movi_data) + chunk(b"idx1", index)
    with open(path, "wb") as f:
        f.write(b"RIFF" + struct.pack("<I", len(body)) + body)


# ---------------------------------------------------------------- the promise

OURS = re.compile(r"^fingering: (error|warning|progress): ")


class Sweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fingering_sweep_")
        cls.rng = random.Random(SEED)
        cls.runs = 0
        cls.exits = {}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)
        print(f"\nmutation sweep: {cls.runs} runs, exit codes {dict(sorted(cls.exits.items()))}")

    def check(self, args, outputs, what):
        """Runs `fingering args`; asserts the promise; removes what a successful run wrote."""
        p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=300,
                           errors="replace")
        Sweep.runs += 1
        Sweep.exits[p.returncode] = Sweep.exits.get(p.returncode, 0) + 1
        lines = p.stderr.splitlines()
        ctx = f"{what}: fingering {' '.join(map(str, args))}\nexit {p.returncode}, stderr:\n{p.stderr}"
        self.assertIn(p.returncode, (0, 2), ctx)
        foreign = [l for l in lines if not OURS.match(l)]
        self.assertEqual(foreign, [], "lines on stderr that are not ours: " + ctx)
        if p.returncode == 2:
            self.assertEqual(len(lines), 1, "exit 2 needs exactly one stderr line: " + ctx)
            self.assertTrue(lines[0].startswith("fingering: error: "), ctx)
            for o in outputs:
                self.assertFalse(os.path.exists(o), f"{o} written by a failed run: " + ctx)
        for o in outputs:
            d, name = os.path.split(o)
            left = glob.glob(os.path.join(glob.escape(d), "." + glob.escape(name) + ".tmp-*"))
            self.assertEqual(left, [], "temporary files left behind: " + ctx)
            if os.path.isdir(o):
                shutil.rmtree(o)
            elif os.path.exists(o):
                os.remove(o)
        return p

    # -- dumps: the settled snapshot and its contacts, one file mutated per run
    def test_dumps(self):
        base = {n: read_bytes(os.path.join(SAMPLES, "liggghts", n))
                for n in ("dump.settled.txt", "pair.settled.local", "wall.settled.local")}
        out, summary = os.path.join(self.tmp, "d.h5"), os.path.join(self.tmp, "d.json")
        for k in range(count(30)):
            files = dict(base)
            victim = self.rng.choice(list(files))
            op = self.rng.choice([truncate, flip_bytes, zero_block, text_lines, text_lines])
            files[victim] = op(self.rng, files[victim])
            paths = {}
            for n, data in files.items():
                paths[n] = os.path.join(self.tmp, f"m_{n}")
                with open(paths[n], "wb") as f:
                    f.write(data)
            self.check(["dumps", paths["dump.settled.txt"], "--dt", "1e-5",
                        "--contacts", paths["pair.settled.local"], "--contact-layout", "pos id force",
                        "--wall-contacts", paths["wall.settled.local"],
                        "--heavy-type", 2, "--light-type", 1, "--lambda-c-mm", 20,
                        "--out", out, "--summary", summary, "--quiet"],
                       [out, summary], f"dumps case {k} ({op.__name__} of {victim})")

    # -- frames: 16 of the sample frames as a folder, one frame mutated per run
    def test_frames(self):
        frames = sorted(glob.glob(os.path.join(SAMPLES, "frames", "frame_*.jpg")))[::4]
        folder = os.path.join(self.tmp, "frames")
        out, summary = os.path.join(self.tmp, "f.h5"), os.path.join(self.tmp, "f.json")
        # PNG copies too: libpng is what printed its own lines (issue 10).
        p = subprocess.run([BIN, "synth", "frames", "--out", os.path.join(self.tmp, "png"),
                            "--frames", "16", "--fps", "10", "--width-px", "208", "--height-px",
                            "120", "--px-per-mm", "1", "--quiet"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        pngs = sorted(glob.glob(os.path.join(self.tmp, "png", "frame_*.png")))
        for k in range(count(40)):
            kind, source = (("jpg", frames) if k % 2 == 0 else ("png", pngs))
            shutil.rmtree(folder, ignore_errors=True)
            os.mkdir(folder)
            for s in source:
                shutil.copy(s, folder)
            victim = os.path.join(folder, os.path.basename(self.rng.choice(source)))
            data = read_bytes(victim)
            op = self.rng.choice([truncate, flip_bytes, zero_block])
            with open(victim, "wb") as f:
                f.write(op(self.rng, data))
            extra = ["--skip-bad"] if k % 4 == 1 else []
            roi = ["--roi", "4,0,400,240", "--px-per-mm", 2] if kind == "jpg" else ["--px-per-mm", 1]
            self.check(["images", folder, "--fps", 10, *roi, *extra, "--out", out,
                        "--summary", summary, "--quiet", "--threads", 2],
                       [out, summary], f"frames case {k} ({op.__name__} of {victim})")

    # -- videos: the 64 sample frames as an MJPEG AVI, mutated (the short AVI)
    def test_videos(self):
        jpegs = [read_bytes(f)
                 for f in sorted(glob.glob(os.path.join(SAMPLES, "frames", "frame_*.jpg")))]
        whole = os.path.join(self.tmp, "whole.avi")
        write_avi(whole, jpegs, 408, 240, 10)
        data = read_bytes(whole)
        movi = data.find(b"movi")
        video = os.path.join(self.tmp, "v.avi")
        out, summary = os.path.join(self.tmp, "v.h5"), os.path.join(self.tmp, "v.json")
        base = ["--px-per-mm", 2, "--roi", "4,0,400,240", "--max-k-per-mm", 0.05, "--quiet"]
        # The intact video analyses; the same with its second half cut off must say where the
        # decoding stopped (exit 2), and the header claiming more frames than there are too.
        p = self.check(["images", whole, *base, "--out", out, "--summary", summary], [out, summary],
                       "intact video")
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(video, "wb") as f:
            f.write(data[:len(data) // 2])
        p = self.check(["images", video, *base, "--out", out, "--summary", summary], [out, summary],
                       "half a video")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("decoding stopped at frame", p.stderr)
        write_avi(video, jpegs, 408, 240, 10, header_frames=100)
        p = self.check(["images", video, *base, "--out", out, "--summary", summary], [out, summary],
                       "header says 100 frames")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("of the 100 frames the container's header gives", p.stderr)
        # Not a video at all: one line, no GStreamer/FFmpeg chatter.
        with open(video, "wb") as f:
            f.write(b"RIFF" + os.urandom(3000))
        p = self.check(["images", video, *base, "--out", out, "--summary", summary], [out, summary],
                       "noise named .avi")
        self.assertEqual(p.returncode, 2, p.stderr)
        for k in range(count(16)):
            op = self.rng.choice([truncate, flip_bytes, zero_block])
            mutated = op(self.rng, data) if op is truncate else op(self.rng, data, movi)
            with open(video, "wb") as f:
                f.write(mutated)
            self.check(["images", video, *base, "--out", out, "--summary", summary],
                       [out, summary], f"video case {k} ({op.__name__})")


if __name__ == "__main__":
    unittest.main()
