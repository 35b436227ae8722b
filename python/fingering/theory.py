"""The paper's theory: what ``fingering theory`` prints, as functions (docs/theory.md).

Every function takes the bed as keywords with the command line's defaults (the paper's bed):
``rho_heavy=6000``, ``rho_light=2500`` kg/m^3, ``phi=0.6``, ``g=9.81`` m/s^2. Wavenumbers k are
in cycles per mm (lambda = 1/k), growth rates in 1/s, viscosities in Pa s. The numbers are the
CLI's: ``dispersion(k, "eq8", eta=1.98)`` equals ``fingering theory dispersion --model eq8
--eta 1.98 --k-per-mm ... --json`` to the last bit.

Example::

    >>> import numpy as np, fingering
    >>> k = np.linspace(0.005, 0.1, 20)
    >>> c = fingering.theory.dispersion(k, "eq8", eta=1.98)
    >>> c.n_per_s.shape, round(c.lambda_max_mm, 1)  # Eq. (8)'s maximum; Eq. (12) gives 66.7
    ((20,), 63.9)
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from . import _core

__all__ = [
    "MODELS",
    "DispersionCurve",
    "dispersion",
    "growth_rate",
    "eq8",
    "eq10",
    "inviscid",
    "chandrasekhar",
    "viscosity",
    "eta_from_lambda",
    "lambda_from_eta",
    "yield_parameter",
    "correlation",
]

#: The dispersion relations: Eq. (8)-(9) (implicit, separate viscosities), Eq. (10) (its
#: simplification), inviscid, and Chandrasekhar's exact viscous relation (section 94).
MODELS = ("eq8", "eq10", "inviscid", "chandrasekhar")


@dataclass(frozen=True)
class DispersionCurve:
    """n(k) of one model and its fastest mode (the keys of ``theory dispersion --json``)."""

    model: str
    k_per_mm: np.ndarray
    n_per_s: np.ndarray
    status: List[str]  # per k: converged | closed form | stable | no convergence
    k_max_per_mm: Optional[float]  # None when there is no maximum
    lambda_max_mm: Optional[float]
    n_max_per_s: Optional[float]
    max_status: str
    note: Optional[str]


def _viscosities(model, eta, eta_heavy, eta_light):
    """(eta_H, eta_L) by the CLI's rules (theory_flags.cpp set_viscosities)."""
    heavy, light = eta_heavy is not None, eta_light is not None
    if model == "inviscid":
        if eta is not None or heavy or light:
            name = "eta" if eta is not None else "eta_heavy" if heavy else "eta_light"
            raise _core.InputError(
                f"{name}: the inviscid model has no viscosity (leave out eta, eta_heavy, "
                "eta_light)")
        return 0.0, 0.0
    if eta is not None:
        if heavy or light:
            raise _core.InputError("eta: give either eta or eta_heavy and eta_light, not both")
        return float(eta), float(eta)
    if heavy or light:
        if not heavy:
            raise _core.InputError("eta_heavy: needed together with eta_light")
        if not light:
            raise _core.InputError("eta_light: needed together with eta_heavy")
        return float(eta_heavy), float(eta_light)
    raise _core.InputError(
        f"eta: the {model} model needs a viscosity (eta, or eta_heavy and eta_light)")


def dispersion(k_per_mm, model: str = "eq8", *, eta: Optional[float] = None,
               eta_heavy: Optional[float] = None, eta_light: Optional[float] = None,
               surface_tension: float = 0.0, rho_heavy: float = 6000.0,
               rho_light: float = 2500.0, phi: float = 0.6, g: float = 9.81) -> DispersionCurve:
    """Growth rate n(k) of ``model`` at the wavenumbers ``k_per_mm`` and its fastest mode.

    ``eta`` sets both viscosities (Pa s), or give ``eta_heavy`` and ``eta_light``; the inviscid
    model takes none. ``surface_tension`` (N/m) only for ``chandrasekhar`` and ``inviscid``.
    The GIL is released while the roots are found.
    """
    model = str(model)
    eh, el = _viscosities(model, eta, eta_heavy, eta_light)
    if surface_tension and model not in ("chandrasekhar", "inviscid"):
        raise _core.InputError(f"surface_tension: the {model} model has no surface tension "
                               "(use chandrasekhar or inviscid)")
    k = np.atleast_1d(np.asarray(k_per_mm, dtype=float))
    d = _core.dispersion_curve(model, k, eh, el, float(surface_tension), float(rho_heavy),
                               float(rho_light), float(phi), float(g))
    return DispersionCurve(**d)


def growth_rate(k_per_mm, model: str = "eq8", **kwargs) -> np.ndarray:
    """n(k) in 1/s, an array shaped like ``k_per_mm`` (a float for a scalar k)."""
    shape = np.shape(k_per_mm)
    n = dispersion(np.ravel(np.asarray(k_per_mm, dtype=float)), model, **kwargs).n_per_s
    return float(n[0]) if shape == () else n.reshape(shape)


def eq8(k_per_mm, eta: Optional[float] = None, **kwargs):
    """Eq. (8)-(9): the implicit viscous relation (``eta`` or ``eta_heavy``/``eta_light``)."""
    return growth_rate(k_per_mm, "eq8", eta=eta, **kwargs)


def eq10(k_per_mm, eta: Optional[float] = None, **kwargs):
    """Eq. (10): the simplified relation (rho n << eta K^2)."""
    return growth_rate(k_per_mm, "eq10", eta=eta, **kwargs)


def inviscid(k_per_mm, **kwargs):
    """n = sqrt(A g K) (with ``surface_tension``: sqrt(K (g Delta - T K^2) / S))."""
    return growth_rate(k_per_mm, "inviscid", **kwargs)


def chandrasekhar(k_per_mm, eta: Optional[float] = None, **kwargs):
    """The exact relation for two semi-infinite viscous fluids (Chandrasekhar 1961, section 94)."""
    return growth_rate(k_per_mm, "chandrasekhar", eta=eta, **kwargs)


def viscosity(lambda_mm: float, eta_ratio: float = 1.0, *, rho_heavy: float = 6000.0,
              rho_light: float = 2500.0, phi: float = 0.6, g: float = 9.81) -> dict:
    """The granular viscosity a characteristic wavelength implies (``theory viscosity``).

    Returns the keys of ``fingering theory viscosity --json``: ``eta_pa_s`` (Eq. 12 inverse, the
    mean of ``eta_heavy_pa_s`` and ``eta_light_pa_s``), ``eta_eq8_pa_s`` (Eq. 8's fastest mode
    at k_c), and the growth rates at k_c ``n_eq8_at_kc_per_s``, ``n_eq10_at_kc_per_s``,
    ``n_eq8_at_kc_eta_eq8_per_s``.
    """
    d = _core.viscosity(float(lambda_mm), float(eta_ratio), float(rho_heavy), float(rho_light),
                        float(phi), float(g))
    d.update(rho_heavy_kg_m3=float(rho_heavy), rho_light_kg_m3=float(rho_light),
             phi=float(phi), g_m_s2=float(g))
    return d


def eta_from_lambda(lambda_mm, eta_ratio: float = 1.0, **bed):
    """Eq. (12) inverse: the mean viscosity (Pa s) for lambda_c in mm (vectorised)."""
    f = np.vectorize(lambda lam: viscosity(lam, eta_ratio, **bed)["eta_pa_s"], otypes=[float])
    out = f(np.asarray(lambda_mm, dtype=float))
    return float(out) if np.ndim(out) == 0 else out


def lambda_from_eta(eta: float, eta_light: Optional[float] = None, *, rho_heavy: float = 6000.0,
                    rho_light: float = 2500.0, phi: float = 0.6, g: float = 9.81) -> float:
    """Eq. (12) forward: lambda_c in mm from eta (both layers), or eta_heavy=eta, eta_light."""
    el = eta if eta_light is None else eta_light
    return _core.lambda_from_eta(float(eta), float(el), float(rho_heavy), float(rho_light),
                                 float(phi), float(g))


def yield_parameter(pressure_pa: float, lambda_mm: float, mu_s: float = 0.38,
                    critical: Optional[float] = None, *, rho_heavy: float = 6000.0,
                    rho_light: float = 2500.0, phi: float = 0.6, g: float = 9.81) -> dict:
    """Yield stress (Eq. 17) and yield parameter Y (Eq. 18) (``theory yield --json``).

    With ``critical`` = Y_c (paper: 15.7) also ``critical_pressure_pa`` and
    ``fingering_expected`` (Y > Y_c).
    """
    d = _core.yield_estimate(float(pressure_pa), float(lambda_mm), float(mu_s),
                             None if critical is None else float(critical), float(rho_heavy),
                             float(rho_light), float(phi), float(g))
    d.update(rho_heavy_kg_m3=float(rho_heavy), rho_light_kg_m3=float(rho_light),
             phi=float(phi), g_m_s2=float(g))
    return d


def correlation(shear_rate: float, phi: float = 0.6) -> float:
    """The viscosity correlation of ref. [26], eta_air exp(k0 + k1 rate + k2 phi), in Pa s."""
    return _core.correlation(float(shear_rate), float(phi))
