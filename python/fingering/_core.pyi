# Type stub of the compiled core fingering._core (python/src/module.cpp). Use the package's
# public functions (fingering.theory, fingering.analyse_interface): they add defaults and checks.
from typing import Optional, Tuple

import numpy as np
import numpy.typing as npt

version: str

class InputError(ValueError): ...

def dispersion_curve(model: str, k_per_mm: npt.ArrayLike, eta_heavy: float, eta_light: float,
                     surface_tension: float, rho_heavy: float, rho_light: float, phi: float,
                     g: float) -> dict: ...
def viscosity(lambda_mm: float, eta_ratio: float, rho_heavy: float, rho_light: float,
              phi: float, g: float) -> dict: ...
def yield_estimate(pressure_pa: float, lambda_mm: float, mu_s: float, critical: Optional[float],
                   rho_heavy: float, rho_light: float, phi: float, g: float) -> dict: ...
def correlation(shear_rate: float, phi: float) -> float: ...
def lambda_from_eta(eta_heavy: float, eta_light: float, rho_heavy: float, rho_light: float,
                    phi: float, g: float) -> float: ...

class AnalysisOptions:
    basis: str
    window: str
    max_mode: int
    max_k_per_mm: float
    fit_window: Optional[Tuple[float, float]]
    onset_factor: float
    min_growth_factor: float
    max_amplitude_per_lambda: float
    plateau_correction: bool
    rho_heavy: float
    rho_light: float
    phi: float
    g: float
    eta_ratio: float
    def __init__(self) -> None: ...

class InterfaceResult:
    @property
    def k_c_per_mm(self) -> Optional[float]: ...
    @property
    def growth_rate_per_s(self) -> Optional[float]: ...
    @property
    def growth_rate_stderr_per_s(self) -> Optional[float]: ...
    @property
    def onset_s(self) -> Optional[float]: ...
    @property
    def modes(self) -> dict: ...
    @property
    def spectra(self) -> dict: ...
    @property
    def dispersion(self) -> dict: ...
    def summary_json(self) -> str: ...

def analyse_interface(z_mm: np.ndarray, x_mm: np.ndarray, t_s: np.ndarray, box_width_mm: float,
                      periodic_x: bool, options: AnalysisOptions) -> InterfaceResult: ...
