"""Reading a results.h5 file (docs/formats.md) into NumPy arrays and dicts, with h5py."""
from __future__ import annotations

import json
import os
from typing import Dict, Optional

import numpy as np

from . import _core

__all__ = ["Results", "read_results"]

# The groups read into memory up front (small: one row per mode or per frame). The dumps'
# /fields and /render, and the images' per-frame diagnostics, stay in the file: read them
# with Results.dataset("fields/...").
_GROUPS = ("interface", "spectra", "growth", "theory", "yield", "fluidisation")


def _decode(v):
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray) and v.dtype.kind in "OS":
        return [x.decode("utf-8") if isinstance(x, bytes) else x for x in v.tolist()]
    if isinstance(v, np.generic):
        return v.item()
    return v


def _read_group(g) -> Dict[str, object]:
    import h5py
    out: Dict[str, object] = {}
    for name, obj in g.items():
        if isinstance(obj, h5py.Dataset):
            out[name] = _decode(obj[()])
    for name, v in g.attrs.items():
        out.setdefault(name, _decode(v))
    return out


class Results:
    """One results.h5: ``kind`` (images | dumps | fluidisation), ``attrs`` (root attributes:
    ``toolkit_version``, ``command_line``, ``created_utc``, ...), ``summary`` (the summary.json
    contents), ``parameters`` (every effective option), ``inputs``, and one dict of arrays and
    attributes per group: ``interface`` (``x_mm``, ``time_s``, ``z_mm`` [time, x], ``valid``,
    ``box_width_mm``, ...), ``spectra``, ``growth``, ``theory`` (and ``yield`` for dumps)."""

    def __init__(self, path: str, load: bool = False):
        import h5py
        self.path: Optional[str] = os.fspath(path)
        try:
            f = h5py.File(self.path, "r")
        except OSError as e:
            if not os.path.exists(self.path):
                raise _core.InputError(f"{self.path}: no such file") from None
            raise _core.InputError(f"{self.path}: not an HDF5 results file ({e})") from None
        with f:
            self.attrs = {k: _decode(v) for k, v in f.attrs.items()}
            if self.attrs.get("format") != "fingering-results":
                raise _core.InputError(f"{self.path}: not a fingering results file (no format "
                                       "attribute 'fingering-results')")
            self.kind: str = self.attrs.get("kind", "")
            self.summary: dict = json.loads(self.attrs.get("summary_json", "{}"))
            self.parameters: dict = json.loads(self.attrs.get("parameters_json", "{}"))
            self.inputs = _decode(f["inputs"][()]) if "inputs" in f else []
            self.groups = {name: _read_group(f[name]) for name in _GROUPS if name in f}
        if load:
            self.path = None  # read into memory; the file may go

    def __getattr__(self, name):
        groups = self.__dict__.get("groups", {})
        if name in groups:
            return groups[name]
        raise AttributeError(name)

    def dataset(self, name: str) -> np.ndarray:
        """Any dataset of the file by its path, e.g. ``"fields/phi_profile"``."""
        import h5py
        if self.path is None:
            raise _core.InputError("these results were read into memory; give images()/dumps() "
                                   "an out= path to read other datasets")
        with h5py.File(self.path, "r") as f:
            if name not in f or not isinstance(f[name], h5py.Dataset):
                raise _core.InputError(f"{self.path}: no dataset /{name.lstrip('/')}")
            return _decode(f[name][()])

    def interface_arrays(self):
        """(z_mm with NaN where a column had no interface, x_mm, time_s, box_width_mm)."""
        i = self.groups["interface"]
        z = np.array(i["z_mm"], dtype=float)
        z[np.asarray(i["valid"]) == 0] = np.nan
        return z, np.asarray(i["x_mm"]), np.asarray(i["time_s"]), float(i["box_width_mm"])

    def __repr__(self):
        s = self.summary
        kc = s.get("k_c_per_mm")
        what = "no mode grew" if kc is None else (
            f"k_c {kc:.4g} 1/mm, n(k_c) {s['growth_rate_per_s']:.4g} 1/s")
        return f"Results({self.kind}, {self.path or 'in memory'}: {what})"


def read_results(path, load: bool = False) -> Results:
    """Reads a results.h5 written by ``fingering images``, ``dumps`` or ``simulate
    fluidisation``; InputError when it is missing or not one."""
    return Results(path, load=load)
