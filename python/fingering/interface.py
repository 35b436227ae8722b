"""The growth analysis of an interface z(x, t) you already have (docs/python.md).

``analyse_interface`` hands the array to the same library call that ``fingering images`` and
``fingering dumps`` make after their front ends (growth::analyse_interfaces: spectra, every
mode's exponential fit, k_c, onset, the theory comparison), and ``InterfaceResult.summary()`` is
the same code that writes the analysis keys of their summary.json (results::analysis_summary).
"""
from __future__ import annotations

import json
from typing import Optional, Tuple

import numpy as np

from . import _core

__all__ = ["analyse_interface", "InterfaceResult"]


class InterfaceResult:
    """The analysis of one z(x, t). Numbers are None where no mode grew.

    Attributes: ``k_c_per_mm``, ``growth_rate_per_s`` (n at k_c), ``growth_rate_stderr_per_s``,
    ``onset_s``; ``modes`` (every analysed mode: ``k_per_mm``, ``status``,
    ``growth_rate_per_s``, ``growth_rate_stderr_per_s``, ``onset_s``, ``fit_window_start_s``,
    ``fit_window_end_s``, ... as arrays, NaN where a mode did not grow), ``spectra``
    (``k_per_mm``, ``time_s``, ``amplitude_mm`` [mode, time], ``mean_height_mm``), and
    ``dispersion`` (the modes that grew and the theory curves).
    """

    def __init__(self, core):
        self._core = core
        self.k_c_per_mm: Optional[float] = core.k_c_per_mm
        self.growth_rate_per_s: Optional[float] = core.growth_rate_per_s
        self.growth_rate_stderr_per_s: Optional[float] = core.growth_rate_stderr_per_s
        self.onset_s: Optional[float] = core.onset_s
        self.modes: dict = core.modes
        self.spectra: dict = core.spectra
        self.dispersion: dict = core.dispersion

    def summary(self) -> dict:
        """The analysis keys of summary.json, as ``fingering images``/``dumps`` write them."""
        return json.loads(self._core.summary_json())

    def __repr__(self):
        if self.k_c_per_mm is None:
            return "InterfaceResult(no mode grew)"
        return (f"InterfaceResult(k_c_per_mm={self.k_c_per_mm:.5g}, growth_rate_per_s="
                f"{self.growth_rate_per_s:.4g} +- {self.growth_rate_stderr_per_s:.2g}, "
                f"onset_s={self.onset_s:.4g})")


def analyse_interface(z_mm, x_mm, t_s, basis: str = "auto", *,
                      box_width_mm: Optional[float] = None, periodic_x: bool = False,
                      window: str = "none", max_mode: int = 0, max_k_per_mm: float = 0.0,
                      fit_window: Optional[Tuple[float, float]] = None,
                      onset_factor: float = 2.0, min_growth_factor: float = 3.0,
                      max_amplitude_per_lambda: float = 0.4, plateau_correction: bool = True,
                      rho_heavy: float = 6000.0, rho_light: float = 2500.0, phi: float = 0.6,
                      g: float = 9.81, eta_ratio: float = 1.0) -> InterfaceResult:
    """Analyses z(x, t): ``z_mm`` frames x columns (NaN where a column has no interface),
    ``x_mm`` the column positions from the left wall (increasing), ``t_s`` the frame times.

    ``box_width_mm``: the wall-to-wall width L (default: the columns' extent plus one spacing,
    i.e. cell-centred columns filling the box); ``periodic_x``: x is periodic with period L.
    The other keywords are the analysis flags of ``fingering images``/``dumps`` (same names
    without ``--``, same defaults): ``basis`` auto | wall | box | fft, ``window`` none | hann
    (fft only), ``max_mode`` (0 = automatic), ``max_k_per_mm`` (0 = all), ``fit_window``
    (t0, t1) in s instead of the automatic window, ``onset_factor``, ``min_growth_factor``,
    ``max_amplitude_per_lambda``, ``plateau_correction`` (False: ``--no-plateau-correction``),
    and the bed for the theory comparison. The GIL is released during the analysis.
    """
    z = np.ascontiguousarray(z_mm, dtype=float)
    x = np.ascontiguousarray(x_mm, dtype=float)
    t = np.ascontiguousarray(t_s, dtype=float)
    if box_width_mm is None:
        if x.ndim != 1 or x.size < 2:
            raise _core.InputError("x_mm: expected at least two column positions "
                                   "(or give box_width_mm)")
        box_width_mm = float(x[-1] - x[0]) * x.size / (x.size - 1)
    o = _core.AnalysisOptions()
    o.basis = str(basis)
    o.window = str(window)
    o.max_mode = int(max_mode)
    o.max_k_per_mm = float(max_k_per_mm)
    o.fit_window = None if fit_window is None else (float(fit_window[0]), float(fit_window[1]))
    o.onset_factor = float(onset_factor)
    o.min_growth_factor = float(min_growth_factor)
    o.max_amplitude_per_lambda = float(max_amplitude_per_lambda)
    o.plateau_correction = bool(plateau_correction)
    o.rho_heavy, o.rho_light = float(rho_heavy), float(rho_light)
    o.phi, o.g, o.eta_ratio = float(phi), float(g), float(eta_ratio)
    return InterfaceResult(_core.analyse_interface(z, x, t, float(box_width_mm),
                                                   bool(periodic_x), o))
