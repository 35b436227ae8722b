"""The fluidisation curve of `fingering simulate fluidisation` (kind "fluidisation"; docs/gas.md):
its summary rows, its caption numbers and its one figure, pressure drop over the bed's weight
against the inlet velocity with the minimum-fluidisation velocities marked."""
import tomllib

import numpy as np

from .formatting import NA, num, pm, with_unit
from .results import finite
from .style import new_figure, title


def fixed_bed_fit(u, dp, W, ratio=None):
    """The fixed-bed branch fitted with no more parameters than its points carry, and U_mf where
    it meets the weight, with a standard error.

    An exact fit (as many parameters as points) has no error, so the model keeps at least one
    degree of freedom: Ergun's dp = a U + b U² with four or more fixed-bed points; with two or
    three, one parameter: Ergun's shape dp = c (U + r U²) with r = b/a from the bed and the gas
    (`ratio`, see ergun_ratio) when known, else Darcy's dp = c U. The parameters' covariance is
    s² (XᵀX)⁻¹ with s² the residual variance; U_mf solves a U + b U² = W and its error follows
    by the delta method. Returns a dict (model, a, b, u_mf, u_mf_err, dof, points) or None with
    fewer than two points or no positive root."""
    u, dp = np.asarray(u, dtype=float), np.asarray(dp, dtype=float)
    n = len(u)
    if n < 2:
        return None
    if n >= 4:
        X, model = np.column_stack([u, u ** 2]), "a U + b U² (Ergun, a and b fitted)"
    elif ratio is not None and finite(ratio) and ratio >= 0:
        X, model = (u + ratio * u ** 2)[:, None], f"c (U + r U²) (Ergun's r = {num(ratio, 3)} s/m)"
    else:
        X, model = u[:, None], "c U (Darcy)"
    p = X.shape[1]
    params, *_ = np.linalg.lstsq(X, dp, rcond=None)
    dof = n - p
    rss = float(np.sum((dp - X @ params) ** 2))
    cov = rss / dof * np.linalg.inv(X.T @ X)
    if p == 2:
        a, b = float(params[0]), float(params[1])
    else:
        c = float(params[0])
        a, b = c, (c * ratio if model.startswith("c (U") else 0.0)
    if abs(b) > 1e-12 * abs(a):
        disc = a * a + 4 * b * W
        if disc < 0:
            return None
        umf = (-a + np.sqrt(disc)) / (2 * b)
    elif a > 0:
        umf = W / a
    else:
        return None
    if not umf > 0:
        return None
    slope = a + 2 * b * umf  # d(aU + bU²)/dU at U_mf
    if p == 2:
        J = np.array([-umf / slope, -umf ** 2 / slope])
    else:  # a U + b U² = c x(U): dU/dc = −x(U)/(c x'(U)) = −(U + rU²)/slope
        J = np.array([-(umf + (b / a) * umf ** 2) / slope])
    err = float(np.sqrt(max(J @ cov @ J, 0.0)))
    return {"model": model, "a": a, "b": b, "u_mf": float(umf), "u_mf_err": err, "dof": dof,
            "points": n}


def ergun_ratio(r):
    """b/a of Ergun's fixed-bed law dp/L = 150 μ (1−ε)²/(ε³d²) U + 1.75 ρ_g (1−ε)/(ε³d) U²,
    i.e. 1.75 ρ_g d / (150 μ (1−ε)) in s/m, from the run's gas (config_toml in parameters_json),
    the particle diameter and the void fraction at the gas grid; None when one is missing."""
    try:
        config = tomllib.loads(r.parameters.get("config_toml") or "")
    except (tomllib.TOMLDecodeError, TypeError):
        return None
    gas = config.get("gas") or {}
    rho, mu = gas.get("density_kg_per_m3"), gas.get("viscosity_pa_s")
    d = r.attr("fluidisation", "diameter_mm")
    eps = r.attr("fluidisation", "bed_void_fraction_grid")
    if not all(finite(v) for v in (rho, mu, d, eps)) or mu <= 0 or not 0 < eps < 1:
        return None
    return 1.75 * float(rho) * float(d) * 1e-3 / (150 * float(mu) * (1 - float(eps)))


def _fit_of(r):
    s = r.summary
    pts = [p for p in (s.get("points") or []) if p.get("fixed_bed")]
    W = s.get("weight_per_area_pa")
    if not pts or not finite(W):
        return None
    return fixed_bed_fit([p.get("u_m_per_s") for p in pts],
                         [p.get("pressure_drop_pa") for p in pts], float(W), ergun_ratio(r))


def _fit_text(fit):
    if fit is None:
        return NA
    return (f"{pm(fit['u_mf'], fit['u_mf_err'], 'm/s')} ({fit['model']}, {fit['points']} "
            f"fixed-bed points, {fit['dof']} degree(s) of freedom)")


def summary_rows(r):
    s = r.summary
    return [
        ("kind", r.kind),
        ("bed", f"{num(s.get('particles'))} particles, d = {with_unit(s.get('diameter_mm'), 'mm')}, "
                f"ρ = {with_unit(s.get('density_kg_m3'), 'kg/m³')}"),
        ("buoyant weight / area W/A", with_unit(s.get("weight_per_area_pa"), "Pa")),
        ("void fraction (bed top / gas grid)",
         f"{num(s.get('bed_void_fraction_top'), 3)} / {num(s.get('bed_void_fraction_grid'), 3)}"),
        ("U_mf from the sweep (fixed-bed branch meets W/A)",
         with_unit(s.get("u_mf_sweep_m_per_s"), "m/s")),
        ("U_mf ± s.e., fixed-bed fit with free degrees", _fit_text(_fit_of(r))),
        ("U_mf Koch–Hill at the grid's void fraction", with_unit(s.get("u_mf_koch_hill_m_per_s"), "m/s")),
        ("U_mf Koch–Hill at void fraction 0.4", with_unit(s.get("u_mf_koch_hill_04_m_per_s"), "m/s")),
        ("U_mf Wen–Yu", with_unit(s.get("u_mf_wen_yu_m_per_s"), "m/s")),
        ("points", num(len(s.get("points") or []))),
    ]


def key_numbers(r):
    s = r.summary
    fit = _fit_of(r)
    fitted = (f"{pm(fit['u_mf'], fit['u_mf_err'], 'm/s')} (fixed-bed fit, {fit['model']})"
              if fit else f"{with_unit(s.get('u_mf_sweep_m_per_s'), 'm/s')} (sweep)")
    return (f"U_mf = {fitted}, "
            f"{with_unit(s.get('u_mf_koch_hill_m_per_s'), 'm/s')} (Koch–Hill), "
            f"{with_unit(s.get('u_mf_wen_yu_m_per_s'), 'm/s')} (Wen–Yu); "
            f"W/A = {with_unit(s.get('weight_per_area_pa'), 'Pa')}")


def fig_fluidisation(r):
    u = r.ds("fluidisation/u_m_per_s", "the fluidisation curve")
    dp = r.ds("fluidisation/pressure_drop_pa", "the fluidisation curve")
    fixed = r.ds("fluidisation/fixed_bed", "the fluidisation curve").astype(bool)
    bottom = r.ds("fluidisation/distributor_pa", "the balance")
    rate = r.ds("fluidisation/momentum_rate_pa", "the balance")
    W = r.attr("fluidisation", "weight_per_area_pa")
    has_weight = finite(W) and W > 0
    if not has_weight:
        W = 1.0
    fig, axes = new_figure(width=7.0, height=4.6)
    ax = axes[0][0]
    title(fig, r, "fluidisation curve")
    ax.plot(u[fixed], dp[fixed] / W, "o", mfc="white", mec="k", label="fixed bed (short hold)")
    ax.plot(u[~fixed], dp[~fixed] / W, "o", color="k", label="fluidised (mean over the hold)")
    ax.plot(u, (dp + bottom - rate) / W, "x", color="#7f7f7f",
            label="(Δp + distributor − momentum rate) / (W/A)")
    ax.axhline(1.0, color="#1f77b4", lw=1, ls="--", label="buoyant weight per area")
    # The fixed-bed branch with a degree of freedom left (fixed_bed_fit), up to its U_mf, and
    # U_mf ± its standard error as a band.
    fit = fixed_bed_fit(u[fixed], dp[fixed], W, ergun_ratio(r)) if has_weight else None
    if fit is not None:
        uu = np.linspace(0, fit["u_mf"], 100)
        ax.plot(uu, (fit["a"] * uu + fit["b"] * uu ** 2) / W, "-", color="#2ca02c", lw=1,
                label=f"fixed-bed fit {fit['model']}")
        ax.axvline(fit["u_mf"], color="#2ca02c", lw=1.2,
                   label=f"U_mf fit {pm(fit['u_mf'], fit['u_mf_err'], 'm/s')}")
        ax.axvspan(fit["u_mf"] - fit["u_mf_err"], fit["u_mf"] + fit["u_mf_err"], color="#2ca02c",
                   alpha=0.15, lw=0)
    marks = [("u_mf_sweep_m_per_s", "U_mf sweep (file)", "#8c564b"),
             ("u_mf_koch_hill_m_per_s", "U_mf Koch–Hill", "#d62728"),
             ("u_mf_wen_yu_m_per_s", "U_mf Wen–Yu", "#9467bd")]
    for key, label, colour in marks:
        v = r.attr("fluidisation", key)
        if finite(v):
            ax.axvline(v, color=colour, lw=1, ls=":", label=f"{label} {num(v, 3)} m/s")
    ax.set_xlabel("superficial inlet velocity U (m/s)")
    ax.set_ylabel("pressure drop / (W/A)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7, loc="lower right")
    s = r.summary
    caption = (f"Bed of {num(s.get('particles'))} particles of "
               f"{with_unit(s.get('diameter_mm'), 'mm')} ({with_unit(s.get('density_kg_m3'), 'kg/m³')}); "
               f"W/A = {with_unit(W, 'Pa')}. The pressure drop rises along the fixed-bed branch and "
               "levels at the weight once the bed floats; a bubbling bed's mean differs from it by "
               "the change of its momentum (grey crosses: the balance, 1 when the exchange is "
               "consistent).")
    if fit is not None:
        caption += (f" Green: the fixed-bed branch fitted as {fit['model']} on {fit['points']} "
                    f"points ({fit['dof']} degree(s) of freedom left, so the fit has an error); "
                    f"U_mf = {pm(fit['u_mf'], fit['u_mf_err'], 'm/s')} (shaded: ± s.e.).")
        last_fixed = float(np.max(u[fixed])) if fixed.any() else None
        first_fluid = float(np.min(u[~fixed])) if (~fixed).any() else None
        if (last_fixed is not None and fit["u_mf"] < last_fixed) or (
                first_fluid is not None and fit["u_mf"] > first_fluid):
            caption += (" The fitted U_mf lies outside the bracket of the points (fixed up to "
                        f"{num(last_fixed)} m/s, fluidised from {num(first_fluid)} m/s): the "
                        "model does not describe this bed.")
    else:
        caption += " Fewer than two fixed-bed points: no fitted U_mf."
    return fig, caption


def per_file_figures(r):
    return [("fluidisation", "Fluidisation curve (pressure drop vs U)", fig_fluidisation)]

