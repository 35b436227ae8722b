"""Reading results.h5 files (docs/formats.md is the interface; nothing else of the toolkit is used).

`open_results` checks that a path is a fingering results file and raises InputError (one line)
when it is not. A `Results` hands out datasets and attributes and raises `Missing` when a figure
needs something the file lacks (an older or partial file, or a run where no mode grew), so the
report can say what is missing instead of failing.
"""
import json
import math
import os

import h5py
import numpy as np

FORMAT = "fingering-results"
FORMAT_VERSION = 1
KINDS = ("images", "dumps", "fluidisation")  # root attribute `kind` (docs/formats.md)


class InputError(Exception):
    """Bad input from the user; the message is one line and names the file."""


class Missing(Exception):
    """A figure or number cannot be made because the file lacks something (the message says what)."""


def split_file_value(arg):
    """'FILE' or 'FILE:VALUE' (a per-file sweep value). A path that exists wins over the split."""
    if os.path.exists(arg) or ":" not in arg:
        return arg, None
    head, _, value = arg.rpartition(":")
    if head and os.path.exists(head):
        return head, value
    return arg, None


def _text(v):
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, np.ndarray) and v.shape == ():
        return _text(v[()])
    return str(v)


def _scalar(v):
    """HDF5 attribute -> Python scalar (str, float, int, bool) or list."""
    if isinstance(v, (bytes, str)):
        return _text(v)
    if isinstance(v, np.ndarray):
        if v.shape == ():
            return _scalar(v[()])
        return [_scalar(x) for x in v.tolist()]
    if isinstance(v, np.bool_):
        return bool(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        return float(v)
    return v


def finite(x):
    """True for a real finite number (not None, not NaN, not a bool)."""
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool) \
        and math.isfinite(float(x))


def open_results(path):
    """Opens and validates one results file; raises InputError with one line when it is not one."""
    if not os.path.exists(path):
        raise InputError(f"{path}: no such file")
    if os.path.isdir(path):
        raise InputError(f"{path}: is a folder (expected a results.h5 file)")
    if not os.path.isfile(path):  # a FIFO blocked h5py's read for ever (issue 23 #9)
        raise InputError(f"{path}: is not a regular file (a FIFO or a device; expected a "
                         "results.h5 file)")
    if not os.access(path, os.R_OK):
        raise InputError(f"{path}: cannot read the file (permission denied)")
    try:
        is_hdf5 = h5py.is_hdf5(path)
    except OSError as e:
        raise InputError(f"{path}: cannot read the file ({e})") from None
    if not is_hdf5:
        raise InputError(f"{path}: not an HDF5 file (expected a results.h5 written by "
                         "`fingering images` or `fingering dumps`)")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise InputError(f"{path}: cannot open as HDF5 ({str(e).splitlines()[0]})") from None
    fmt = _text(f.attrs["format"]) if "format" in f.attrs else None
    if fmt != FORMAT:
        f.close()
        found = "no root attribute 'format'" if fmt is None else f"root attribute format = '{fmt}'"
        raise InputError(f"{path}: not a fingering results file ({found}; expected format = "
                         f"'{FORMAT}')")
    try:
        check_version_and_kind(path, f.attrs)
    except InputError:
        f.close()
        raise
    return Results(path, f)


def check_version_and_kind(path, attrs):
    """format_version must be an integer this report knows (1..FORMAT_VERSION) and kind one of
    KINDS; a file that lacks them, or holds something else, would be drawn wrongly without a word."""
    if "format_version" not in attrs:
        raise InputError(f"{path}: no root attribute 'format_version' (expected an integer "
                         f"1..{FORMAT_VERSION})")
    raw = attrs["format_version"]
    v = raw[()] if isinstance(raw, np.ndarray) and raw.shape == () else raw
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
        raise InputError(f"{path}: root attribute format_version = {_text(v)!r} is not an integer "
                         f"(expected 1..{FORMAT_VERSION})")
    if not 1 <= int(v) <= FORMAT_VERSION:
        newer = " (written by a newer fingering; update the toolkit)" if int(v) > FORMAT_VERSION else ""
        raise InputError(f"{path}: format_version {int(v)} is unknown (this report reads "
                         f"1..{FORMAT_VERSION}){newer}")
    kind = _text(attrs["kind"]) if "kind" in attrs else None
    if kind not in KINDS:
        found = "no root attribute 'kind'" if kind is None else f"kind = {kind!r}"
        raise InputError(f"{path}: {found} is unknown (expected {' or '.join(KINDS)})")


class Results:
    """One results.h5, opened read-only. `notes` collects what the report should say is missing."""

    def __init__(self, path, f):
        self.path = path
        self.abspath = os.path.abspath(path)
        self.file = f
        self.name = os.path.basename(path)
        self.notes = []  # visible notes about this file (missing groups, unreadable metadata)
        self.sweep_value = None  # set by the sweep lookup
        self.sweep_source = None
        self.id = None  # short unique id used in figure file names
        self.frames_roots = []  # extra folders for relative frame paths (--frames-root)
        self.kind = self.root_attr("kind", "unknown")  # checked by open_results
        self.parameters = self._json_attr("parameters_json")
        self.summary = self._json_attr("summary_json")
        for group in self.expected_groups():
            if group not in f:
                self.notes.append(f"group /{group} is missing from the file")

    def expected_groups(self):
        if self.kind == "fluidisation":
            return ["fluidisation"]
        groups = ["interface", "spectra", "growth", "theory"]
        if self.kind == "dumps":
            groups += ["fields", "yield", "render"]
        return groups

    def close(self):
        self.file.close()

    def _json_attr(self, name):
        if name not in self.file.attrs:
            self.notes.append(f"root attribute {name} is missing")
            return {}
        try:
            v = json.loads(_text(self.file.attrs[name]))
        except ValueError as e:
            self.notes.append(f"root attribute {name} is not valid JSON ({e})")
            return {}
        if not isinstance(v, dict):
            self.notes.append(f"root attribute {name} is not a JSON object")
            return {}
        return v

    # ---- access ---------------------------------------------------------------------------

    def root_attr(self, name, default=None):
        return _scalar(self.file.attrs[name]) if name in self.file.attrs else default

    def has(self, path):
        return path in self.file

    def ds(self, path, need=None):
        """A dataset as a numpy array; raises Missing naming the path (and what needed it)."""
        if path not in self.file or not isinstance(self.file[path], h5py.Dataset):
            why = f" (needed for {need})" if need else ""
            raise Missing(f"/{path} is missing from {self.name}{why}")
        d = self.file[path]
        if d.dtype.kind in ("O", "S", "U"):
            return [_text(x) for x in np.asarray(d[()]).ravel()]
        return np.asarray(d[()])

    def ds_opt(self, path):
        """A dataset or None."""
        try:
            return self.ds(path)
        except Missing:
            return None

    def attr(self, path, name, default=None):
        if path not in self.file or name not in self.file[path].attrs:
            return default
        return _scalar(self.file[path].attrs[name])

    def units(self, path, default=""):
        return self.attr(path, "units", default)

    # ---- derived --------------------------------------------------------------------------

    def s(self, key):
        """A summary value, None when absent or null."""
        return self.summary.get(key)

    def kc_index(self):
        """Index of k_c into /growth (and /spectra), or None when nothing grew."""
        i = self.attr("growth", "kc_index", None)
        if finite(i) and int(i) >= 0:
            return int(i)
        return None

    def grew_mask(self):
        status = self.ds("growth/status", "the growth fits")
        return np.array([s == "grew" for s in status], dtype=bool)

    def label(self):
        return f"{self.name} ({self.kind})"

    def input_dirs(self):
        """Folders of the analysed inputs as recorded (for files that sat beside them)."""
        recorded = []
        if self.s("input"):
            recorded += [self.s("input"), os.path.dirname(self.s("input"))]
        inputs = self.ds_opt("inputs") or []
        recorded += [os.path.dirname(p) for p in inputs[:1]]
        dirs = []
        for d in recorded:
            if d and d not in dirs:
                dirs.append(d)
        return dirs

    def truth(self):
        """The generator's truth.json beside the analysed frames (`fingering synth frames`), as
        (dict, path), or (None, None) for real data. Read once."""
        if not hasattr(self, "_truth"):
            self._truth = (None, None)
            for d in self.input_dirs():
                p = self.resolve(os.path.join(d, "truth.json"), beside=False)
                if not p:
                    continue
                try:
                    with open(p, encoding="utf-8") as f:
                        t = json.load(f)
                except (OSError, ValueError):
                    continue
                if isinstance(t, dict) and t.get("format") == "fingering-synth-truth":
                    self._truth = (t, p)
                    break
        return self._truth

    def true_mode(self, k_per_mm):
        """The generator's mode at wavenumber k (mm⁻¹) of a synthetic run, or None."""
        t, _ = self.truth()
        for m in (t or {}).get("modes", []):
            km = m.get("k_per_mm")
            if finite(km) and finite(k_per_mm) and abs(km - k_per_mm) <= 1e-6 * max(km, 1e-12):
                return m
        return None

    def resolve_frame(self, recorded):
        """A frame path recorded in the file -> an existing path, or None.

        Relative paths were relative to wherever the analysis ran; besides resolve(), try the
        folders above the results file (results in out/, frames named data_samples/...), and
        --frames-root.
        """
        found = self.resolve(recorded)
        if found or os.path.isabs(recorded):
            return found
        roots = list(self.frames_roots)
        d = os.path.dirname(self.abspath)
        for _ in range(4):
            d = os.path.dirname(d)
            roots.append(d)
        for root in roots:
            c = os.path.join(root, recorded)
            if os.path.isfile(c):
                return c
        return None

    def resolve(self, recorded, beside=True):
        """A path recorded in the file -> an existing path, or None.

        Tries it as recorded (absolute, or relative to the current folder), then relative to the
        results file's folder, then (beside=True) its base name beside the results file.
        """
        if not recorded:
            return None
        candidates = [recorded]
        here = os.path.dirname(self.abspath)
        if not os.path.isabs(recorded):
            candidates.append(os.path.join(here, recorded))
        if beside:
            candidates.append(os.path.join(here, os.path.basename(recorded)))
        for c in candidates:
            # Regular files only: a frame_files entry naming a FIFO hung the report's image read
            # (issue 23 #9); a folder or a device is no frame either.
            if os.path.isfile(c):
                return c
        return None
