"""The fluidisation curve of `fingering simulate fluidisation` (kind "fluidisation"; docs/gas.md):
its summary rows, its caption numbers and its one figure, pressure drop over the bed's weight
against the inlet velocity with the minimum-fluidisation velocities marked."""
import numpy as np

from .formatting import num, with_unit
from .results import finite
from .style import new_figure, title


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
        ("U_mf Koch–Hill at the grid's void fraction", with_unit(s.get("u_mf_koch_hill_m_per_s"), "m/s")),
        ("U_mf Koch–Hill at void fraction 0.4", with_unit(s.get("u_mf_koch_hill_04_m_per_s"), "m/s")),
        ("U_mf Wen–Yu", with_unit(s.get("u_mf_wen_yu_m_per_s"), "m/s")),
        ("points", num(len(s.get("points") or []))),
    ]


def key_numbers(r):
    s = r.summary
    return (f"U_mf = {with_unit(s.get('u_mf_sweep_m_per_s'), 'm/s')} (sweep), "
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
    if not finite(W) or W <= 0:
        W = 1.0
    fig, axes = new_figure(width=7.0, height=4.6)
    ax = axes[0][0]
    title(fig, r, "fluidisation curve")
    ax.plot(u[fixed], dp[fixed] / W, "o", mfc="white", mec="k", label="fixed bed (short hold)")
    ax.plot(u[~fixed], dp[~fixed] / W, "o", color="k", label="fluidised (mean over the hold)")
    ax.plot(u, (dp + bottom - rate) / W, "x", color="#7f7f7f",
            label="(Δp + distributor − momentum rate) / (W/A)")
    ax.axhline(1.0, color="#1f77b4", lw=1, ls="--", label="buoyant weight per area")
    # The fixed-bed branch dp = a U + b U^2 (least squares on the fixed points), up to U_mf.
    umf = r.attr("fluidisation", "u_mf_sweep_m_per_s")
    if fixed.sum() >= 2:
        A = np.column_stack([u[fixed], u[fixed] ** 2])
        (a, b), *_ = np.linalg.lstsq(A, dp[fixed], rcond=None)
        top = umf if finite(umf) else u.max()
        uu = np.linspace(0, top, 100)
        ax.plot(uu, (a * uu + b * uu ** 2) / W, "-", color="#2ca02c", lw=1,
                label="fixed-bed branch a U + b U²")
    marks = [("u_mf_sweep_m_per_s", "U_mf sweep", "#2ca02c"),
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
    return fig, caption


def per_file_figures(r):
    return [("fluidisation", "Fluidisation curve (pressure drop vs U)", fig_fluidisation)]

