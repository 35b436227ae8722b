"""``fingering simulate`` from Python: its configuration read, changed and written, and runs.

A :class:`Config` is every key of ``fingering simulate --print-config`` (dotted names such as
``"contact.friction"``, SI units, each with its unit and meaning), read from the executable
itself, so Python never carries its own copy of the defaults::

    from fingering import simulate
    c = simulate.config("small")          # the preset, as the executable has it
    c["duration_s"] = 0.004               # a key it does not have raises KeyError
    c.write("run.toml")                   # flat TOML that `fingering simulate --config` loads
    run = simulate.run(c, "runs/x")       # runs the executable: the CLI's run, bit for bit
    res = run.dumps(render_px_per_mm=8)   # `fingering dumps runs/x/particles.h5`

A key set to a value of the wrong type raises TypeError at once; a value the toolkit refuses
(a negative friction, a bed wider than its box) raises :class:`fingering.InputError` with the
executable's one-line message, from :meth:`Config.check` or from :func:`run` before anything is
written. Runs go through the executable (as :func:`fingering.images` does), found as
:func:`fingering.find_executable` finds it.
"""
from __future__ import annotations

import difflib
import json
import math
import numbers
import os
import re
import tempfile
import tomllib
from typing import Dict, Iterator, Optional, Tuple

from numpy import bool_ as np_bool

from . import cli
from .results import Results

__all__ = ["Config", "Run", "config", "load", "run", "resume"]

_COMMENT = re.compile(r"^(?P<key>[A-Za-z0-9_.]+) = .*?  # \[(?P<unit>[^\]]*)\] (?P<meaning>.*)$")


def _flatten(table: dict, prefix: str = "") -> Iterator[Tuple[str, object]]:
    for k, v in table.items():
        if isinstance(v, dict):
            yield from _flatten(v, f"{prefix}{k}.")
        else:
            yield prefix + k, v


def _toml_value(v) -> str:
    """A TOML value that reads back as `v` (floats to the last bit: repr is the shortest text
    that reads back as the same double)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        text = repr(v)
        return text if any(c in text for c in ".en") else text + ".0"
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)  # TOML basic strings share JSON's escapes
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"no TOML form for {type(v).__name__}")


def _coerce(key: str, old, value):
    """`value` as the type of the key's current value `old` (bool, int, float, str, list), or
    TypeError: an int is a float, a whole float an int, numpy's numbers are numbers."""
    def wrong():
        return TypeError(f"{key}: expected {type(old).__name__} like {old!r}, got "
                         f"{type(value).__name__} {value!r}")
    if isinstance(old, bool):
        if not isinstance(value, (bool, np_bool)):
            raise wrong()
        return bool(value)
    if isinstance(old, int):
        if isinstance(value, (bool, np_bool)) or not isinstance(value, numbers.Real) or \
                not math.isfinite(float(value)) or float(value) != int(value):
            raise wrong()
        return int(value)
    if isinstance(old, float):
        if isinstance(value, (bool, np_bool)) or not isinstance(value, numbers.Real):
            raise wrong()
        return float(value)
    if isinstance(old, str) and not isinstance(value, str):
        raise wrong()
    if isinstance(old, list) and not isinstance(value, (list, tuple)):
        raise wrong()
    return list(value) if isinstance(old, list) else value


class Config:
    """Every key of a ``fingering simulate`` configuration, by dotted name.

    ``c[key]`` reads and sets a value (KeyError for a key the toolkit does not have, with the
    nearest names; TypeError for a value of another type than the key's: an int is accepted
    for a float key); ``c.units[key]`` and ``c.meanings[key]`` say what it is; ``dict(c)`` or
    ``c.to_dict()`` gives the values; ``c.to_toml()`` / ``c.write(path)`` the TOML."""

    def __init__(self, values: Dict[str, object], units: Dict[str, str],
                 meanings: Dict[str, str]):
        self._values = dict(values)
        self.units = dict(units)
        self.meanings = dict(meanings)

    @classmethod
    def from_print_config(cls, text: str) -> "Config":
        """Parses the output of ``fingering simulate --print-config`` (flat TOML, one dotted
        key a line, each with ``# [unit] meaning``)."""
        values = dict(_flatten(tomllib.loads(text)))
        units, meanings = {}, {}
        for line in text.splitlines():
            m = _COMMENT.match(line)
            if m:
                units[m["key"]] = m["unit"]
                meanings[m["key"]] = m["meaning"]
        return cls(values, units, meanings)

    # ---- a mapping of the keys the toolkit has ----------------------------------------------

    def __getitem__(self, key: str):
        return self._values[self._known(key)]

    def __setitem__(self, key: str, value) -> None:
        key = self._known(key)  # first: an unknown key is a KeyError naming the nearest ones
        self._values[key] = _coerce(key, self._values[key], value)

    def _known(self, key: str) -> str:
        if key not in self._values:
            near = difflib.get_close_matches(key, list(self._values), n=3)
            hint = f" (did you mean {', '.join(near)}?)" if near else ""
            raise KeyError(f"{key}: no such key in fingering simulate's configuration{hint}")
        return key

    def __contains__(self, key) -> bool:
        return key in self._values

    def __iter__(self):
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def keys(self):
        return self._values.keys()

    def items(self):
        return self._values.items()

    def update(self, values: Dict[str, object]) -> "Config":
        """Sets several keys (checked as ``c[key] = value``); returns the config."""
        for k, v in values.items():
            self[k] = v
        return self

    def copy(self) -> "Config":
        return Config(self._values, self.units, self.meanings)

    def to_dict(self) -> Dict[str, object]:
        return dict(self._values)

    def __eq__(self, other) -> bool:
        return isinstance(other, Config) and self._values == other._values

    def __repr__(self) -> str:
        return f"<fingering.simulate.Config of {len(self)} keys, preset {self._values.get('preset')!r}>"

    # ---- TOML ---------------------------------------------------------------------------------

    def to_toml(self) -> str:
        """Flat TOML, every key on its own line with its unit and meaning as a comment: the
        form ``--print-config`` prints and ``--config`` loads."""
        lines = ["# fingering simulate: configuration written by fingering.simulate "
                 "(SI units; loads with --config)"]
        for k, v in self._values.items():
            note = f"  # [{self.units[k]}] {self.meanings.get(k, '')}" if k in self.units else ""
            lines.append(f"{k} = {_toml_value(v)}{note}")
        return "\n".join(lines) + "\n"

    def write(self, path) -> str:
        """Writes :meth:`to_toml` to `path` (through a temporary file renamed into place);
        returns the path."""
        path = os.fspath(path)
        folder = os.path.dirname(os.path.abspath(path))
        fd, tmp = tempfile.mkstemp(prefix=".config-", suffix=".toml", dir=folder)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(self.to_toml())
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.remove(tmp)
            raise
        return path

    def check(self) -> "Config":
        """The toolkit's own check (``--print-config --config``): raises InputError with its
        one-line message when a value is refused; returns the config as the toolkit reads it."""
        with tempfile.TemporaryDirectory(prefix="fingering-config-") as tmp:
            path = self.write(os.path.join(tmp, "config.toml"))
            return load(path)


def config(preset: str = "small", *, sets: Optional[Dict[str, object]] = None) -> Config:
    """The configuration of a preset (``small`` or ``paper``), as ``fingering simulate
    --print-config --preset PRESET`` prints it, with `sets` applied (``{"contact.friction":
    0.1}``)."""
    p = cli.run("simulate", "--print-config", "--preset", preset, echo=False)
    c = Config.from_print_config(p.stdout)
    return c.update(sets) if sets else c


def load(path) -> Config:
    """A TOML configuration file (a run folder's config.toml, or one written by
    :meth:`Config.write`) as the toolkit reads it: ``--print-config --config PATH``, so every key
    is there (defaults from the small preset for keys the file leaves out) and the values are
    checked."""
    p = cli.run("simulate", "--print-config", "--config", os.fspath(path), echo=False)
    return Config.from_print_config(p.stdout)


class Run:
    """A run folder of ``fingering simulate`` (docs/generator.md, "Output folder")."""

    def __init__(self, folder):
        self.folder = os.fspath(folder)

    @property
    def particles(self) -> str:
        """particles.h5: every snapshot."""
        return os.path.join(self.folder, "particles.h5")

    @property
    def log(self) -> str:
        """log.csv: energies, contacts and wall forces over time."""
        return os.path.join(self.folder, "log.csv")

    @property
    def config(self) -> Config:
        """The run's effective configuration (its config.toml)."""
        return load(os.path.join(self.folder, "config.toml"))

    def dumps(self, out: Optional[str] = None, summary: Optional[str] = None, **options) -> Results:
        """``fingering dumps FOLDER/particles.h5`` (the types and dt come from the run's
        config); keywords as :func:`fingering.dumps`."""
        return cli.dumps(self.particles, out, summary, **options)

    def __repr__(self) -> str:
        return f"<fingering.simulate.Run {self.folder!r}>"


def run(cfg: Config, out, *, force: bool = False, quiet: bool = True,
        progress: str = "none", initial: Optional[str] = None,
        initial_snapshot: Optional[int] = None) -> Run:
    """``fingering simulate --config CFG --out OUT``: runs the configuration (written to a
    temporary file) and returns the :class:`Run`. `initial`: initial particles (a LIGGGHTS dump
    or a toolkit HDF5 file; `initial_snapshot` which of its snapshots). ``quiet=False`` passes
    the command's account (and with ``progress="lines"`` its progress) to stderr. A refused
    value raises InputError before anything is written."""
    with tempfile.TemporaryDirectory(prefix="fingering-simulate-") as tmp:
        path = cfg.write(os.path.join(tmp, "config.toml"))
        cli.run("simulate", "--config", path, "--out", os.fspath(out), *cli._flags(
            {"force": force, "quiet": quiet, "progress": progress, "initial": initial,
             "initial_snapshot": initial_snapshot}), echo=not quiet)
    return Run(out)


def resume(folder, *, quiet: bool = True, progress: str = "none") -> Run:
    """``fingering simulate --resume FOLDER``: continues a run (or a sweep's unfinished runs)
    from its checkpoint."""
    cli.run("simulate", "--resume", os.fspath(folder),
            *cli._flags({"quiet": quiet, "progress": progress}), echo=not quiet)
    return Run(folder)
