"""fingering: Rayleigh-Taylor-like fingering in binary granular beds, from Python.

The toolkit's analyses with NumPy in and out (docs/python.md):

- :mod:`fingering.theory` -- every relation ``fingering theory`` prints (Eqs. 8-10, the exact
  viscous Rayleigh-Taylor relation, eta from lambda_c, the yield parameter Y), vectorised over k;
- :func:`analyse_interface` -- the growth analysis of an interface z(x, t) you already have, the
  same code path (and the same summary) as ``fingering images`` and ``fingering dumps``;
- :func:`images`, :func:`dumps` -- the two front ends with the command line's options as
  keywords; they run the ``fingering`` executable, so the files they write are the CLI's, bit for
  bit;
- :func:`read_results` -- a results.h5 file as NumPy arrays and its summary as a dict;
- :mod:`fingering.simulate` -- ``fingering simulate``'s configuration read, changed and
  written (:class:`fingering.simulate.Config`), and runs through the executable.

Units are the command line's: mm, cycles per mm, s, Pa s. Bad input raises
:class:`InputError` (a ``ValueError``) with the command line's one-line message.
"""
from ._core import InputError
from ._core import version as __version__
from . import theory
from .interface import InterfaceResult, analyse_interface
from .cli import ExecutableNotFound, dumps, find_executable, images, run
from .results import Results, read_results
from . import simulate

__all__ = [
    "__version__",
    "InputError",
    "ExecutableNotFound",
    "theory",
    "simulate",
    "analyse_interface",
    "InterfaceResult",
    "images",
    "dumps",
    "run",
    "find_executable",
    "read_results",
    "Results",
]
