"""Eq. (8)–(9) of the paper (the implicit viscous dispersion relation), evaluated here only to
draw the uncertainty band of the fitted curve: n(k) at η ± its standard error. The curves
themselves come from the results file (/theory/curve_*, computed by lib/theory); before a band is
drawn, this evaluation must reproduce the file's own curve at the fitted η (band_of checks it),
so a file written with another relation or other constants gets no band rather than a wrong one.
docs/theory.md gives the relation; SI inside, k in mm⁻¹ (cycles per mm) at the edges."""
import numpy as np

from .results import finite


def eq8(k_per_mm, eta_light, eta_heavy, rho_heavy, rho_light, phi, g):
    """The unstable root n (1/s) of Eq. (8), vectorised over k, by bisection on
    R(n) = S n² + 4 K n / M(n) − gΔK, which increases strictly from −gΔK at n = 0 and is positive
    at the inviscid rate sqrt(A g K) (docs/theory.md), so the bracket always holds."""
    K = 2 * np.pi * 1e3 * np.asarray(k_per_mm, dtype=float)
    S = phi * (rho_heavy + rho_light)
    D = phi * (rho_heavy - rho_light)

    def R(n):
        M = (1 / (eta_heavy * K + np.sqrt(eta_light ** 2 * K ** 2 + phi * rho_light * n * eta_light))
             + 1 / (eta_light * K + np.sqrt(eta_heavy ** 2 * K ** 2 + phi * rho_heavy * n * eta_heavy)))
        return S * n ** 2 + 4 * K * n / M - g * D * K

    lo = np.zeros_like(K)
    hi = np.sqrt(D / S * g * K)
    for _ in range(80):  # 2^-80: below the double's resolution of any bracket
        mid = 0.5 * (lo + hi)
        up = R(mid) > 0
        hi = np.where(up, mid, hi)
        lo = np.where(up, lo, mid)
    return 0.5 * (lo + hi)


def band_of(r):
    """(k, n_low, n_high, eta, eta_err) of Eq. (8) with the fitted η ± its standard error, or
    (None, why) when the file cannot carry one."""
    k = r.ds_opt("theory/curve_k_per_mm")
    stored = r.ds_opt("theory/curve_eq8_fit_n_per_s")
    if k is None or stored is None or len(k) != len(stored):
        return None, "no fitted Eq. (8) curve in the file"
    eta = r.attr("theory", "eta_fit_pa_s")
    err = r.attr("theory", "eta_fit_stderr_pa_s")
    names = ("rho_heavy_kg_m3", "rho_light_kg_m3", "phi", "g_m_s2", "eta_ratio")
    bed = [r.attr("theory", n) for n in names]
    if any(v is None or not finite(v) for v in [eta, err] + bed):
        return None, "the file has no standard error of the fitted η"
    if not err > 0:
        return None, "the fitted η has no positive standard error"
    rho_h, rho_l, phi, g, ratio = (float(v) for v in bed)
    k = np.asarray(k, dtype=float)
    ok = k > 0

    def n_at(e):
        out = np.full_like(k, np.nan)
        out[ok] = eq8(k[ok], e, ratio * e, rho_h, rho_l, phi, g)
        return out

    mine = n_at(float(eta))
    stored = np.asarray(stored, dtype=float)
    both = ok & np.isfinite(stored) & (stored > 0)
    if not both.any() or np.max(np.abs(mine[both] / stored[both] - 1)) > 1e-6:
        return None, "the report's Eq. (8) does not reproduce the file's curve"
    lo_eta = max(float(eta) - float(err), 1e-9 * float(eta))
    a, b = n_at(lo_eta), n_at(float(eta) + float(err))
    return (k, np.fmin(a, b), np.fmax(a, b), float(eta), float(err)), None
