"""The front ends (``fingering images``, ``fingering dumps``) with their flags as keywords.

They run the ``fingering`` executable of this installation (or build tree), so what they write
is what the command line writes, bit for bit, and every flag the executable has is available:
a keyword ``name=value`` becomes ``--name value`` (underscores become dashes): ``True`` gives a
bare flag, ``False``/``None`` leaves it out, a list repeats the flag for each item, a tuple is
joined with commas (``roi=(4, 0, 400, 240)``) except ``fit_window=(t0, t1)`` (``T0:T1``), and
numbers are written so that they read back as the same double. Exit code 2 (bad input) raises
InputError with the executable's one-line message.

The executable: env FINGERING_BIN, else the one this package was built or installed with, else
``fingering`` on the PATH.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from typing import List, Optional

from . import _core
from .results import Results, read_results

__all__ = ["ExecutableNotFound", "find_executable", "run", "images", "dumps"]


class ExecutableNotFound(FileNotFoundError):
    """The ``fingering`` executable is nowhere this package looks for it."""


def find_executable() -> str:
    """The path of the ``fingering`` executable (see the module's docstring for the order)."""
    env = os.environ.get("FINGERING_BIN")
    if env:
        if not (os.path.isfile(env) and os.access(env, os.X_OK)):
            raise ExecutableNotFound(f"env FINGERING_BIN: '{env}' is not an executable file")
        return env
    tried = []
    try:
        from . import _paths
        path = _paths.FINGERING_BIN
        if _paths.RELATIVE:
            path = os.path.normpath(os.path.join(os.path.dirname(__file__), path))
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path
        tried.append(path)
    except ImportError:
        pass
    on_path = shutil.which("fingering")
    if on_path:
        return on_path
    raise ExecutableNotFound(
        "the fingering executable was not found (tried " + ", ".join(tried + ["PATH"]) +
        "); set env FINGERING_BIN to it")


def _value(v) -> str:
    if isinstance(v, float):
        return repr(v)  # the shortest text that reads back as the same double
    if isinstance(v, tuple):
        return ",".join(_value(x) for x in v)
    return os.fspath(v) if isinstance(v, os.PathLike) else str(v)


def _flags(options: dict) -> List[str]:
    args: List[str] = []
    for name, v in options.items():
        flag = "--" + name.replace("_", "-")
        if v is None or v is False:
            continue
        if v is True:
            args.append(flag)
        elif name == "fit_window" and isinstance(v, (tuple, list)):
            args += [flag, f"{_value(float(v[0]))}:{_value(float(v[1]))}"]
        elif isinstance(v, list):
            for item in v:
                args += [flag, _value(item)]
        else:
            args += [flag, _value(v)]
    return args


def run(*args, check: bool = True, echo: bool = True) -> subprocess.CompletedProcess:
    """Runs ``fingering ARGS...``; its stdout is returned (and echoed to sys.stdout unless
    ``echo`` is false: notebooks show it), its stderr passed on to sys.stderr. With ``check``,
    exit code 2 raises InputError (the one line), another failure RuntimeError."""
    cmd = [find_executable()] + [_value(a) for a in args]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if echo and p.stdout:
        sys.stdout.write(p.stdout)
    if check and p.returncode == 2:
        lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
        line = lines[-1] if lines else "bad input (exit 2)"
        raise _core.InputError(line.removeprefix("fingering: error: "))
    if p.stderr:
        sys.stderr.write(p.stderr)
    if check and p.returncode != 0:
        raise RuntimeError(f"fingering {' '.join(map(str, args[:1]))} failed with exit code "
                           f"{p.returncode}")
    return p


def _front_end(command, inputs, out, summary, force, quiet, options) -> Results:
    inputs = [inputs] if isinstance(inputs, (str, os.PathLike)) else list(inputs)
    with tempfile.TemporaryDirectory(prefix="fingering-") as tmp:
        target = out if out is not None else os.path.join(tmp, "results.h5")
        run(command, *inputs, "--out", target, *_flags(
            {"summary": summary, "force": force, "quiet": quiet, **options}), echo=not quiet)
        # Without `out` the file is read into memory before its temporary folder goes.
        return read_results(target, load=out is None)


def images(input, out: Optional[str] = None, summary: Optional[str] = None, *,
           force: bool = False, quiet: bool = True, **options) -> Results:
    """``fingering images INPUT --out OUT [--summary SUMMARY] [--force] [--quiet] --flags...``.

    ``input`` a folder of frames or a video; ``options`` the command's flags as keywords, e.g.
    ``px_per_mm=2, fps=10, roi=(4, 0, 400, 240), basis="box"``. Returns the results file read
    back (:class:`Results`); without ``out`` it is written to a temporary folder, read into
    memory and removed. ``quiet=False`` prints the command's account.
    """
    return _front_end("images", input, out, summary, force, quiet, options)


def dumps(inputs, out: Optional[str] = None, summary: Optional[str] = None, *,
          force: bool = False, quiet: bool = True, **options) -> Results:
    """``fingering dumps INPUTS... --out OUT ...``: particle dumps (one path or a list), e.g.
    ``dt=1e-5, heavy_type=2, light_type=1, contacts="pair.local"``. As :func:`images`."""
    return _front_end("dumps", inputs, out, summary, force, quiet, options)
