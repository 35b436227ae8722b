"""Kind "dumps" (`fingering dumps`): the growth analysis (growth.py) plus the particle
dumps' own figures (the paper's Figs. 12, D1, C1/9e) and rows (φ, Y, Y_c)."""
import matplotlib.patheffects as patheffects
import numpy as np

from . import growth
from .formatting import num, pm, with_unit
from .results import Missing, finite
from .style import C_INTERFACE_MAP, C_ONSET, log_ticks, new_figure, title

def _box_origin(r):
    """(x0, z0) of the box in the fields' coordinates, in mm.

    /interface is measured from the left wall and the bottom of the box, /fields in the dump's
    coordinates; the map's cells tile the box, so its lower corner is the first centre minus half
    a cell.
    """
    for path in ("fields/map", "fields/profile"):
        xs = r.ds_opt(f"{path}/x_mm")
        zs = r.ds_opt(f"{path}/z_mm")
        if zs is not None and len(zs) >= 2:
            z0 = float(zs[0] - (zs[1] - zs[0]) / 2)
            x0 = float(xs[0] - (xs[1] - xs[0]) / 2) if xs is not None and len(xs) >= 2 else 0.0
            return x0, z0
    return 0.0, 0.0


def _has_contacts(r, count):
    h = r.ds_opt("yield/has_contacts")
    if h is None:
        return np.ones(count, dtype=bool)
    h = np.asarray(h).ravel()
    return h[:count] > 0 if len(h) >= count else np.ones(count, dtype=bool)


def fig_yield(r):
    need = "Y(t) (Fig. 12)"
    t = r.ds("yield/time_s", need)
    Y = np.asarray(r.ds("yield/yield_parameter", need), dtype=float)
    P = r.ds_opt("yield/pressure_interface_pa")
    yc = r.attr("yield", "Y_c")
    yce = r.attr("yield", "Y_c_error")
    onset = r.attr("yield", "onset_s")
    if not np.isfinite(Y).any():
        raise Missing("Y(t) is NaN at every snapshot (no contact forces given), so Fig. 12 has "
                      "no points")
    fig, axes = new_figure(ncols=2, width=11, height=4.5)
    a, b = axes[0]
    growing = (t >= onset) if finite(onset) else np.zeros(len(t), dtype=bool)
    ok = np.isfinite(Y)
    a.plot(t[ok & ~growing], Y[ok & ~growing], "s", color="k", ms=6, label="no exponential growth")
    if (ok & growing).any():
        a.plot(t[ok & growing], Y[ok & growing], "s", color=C_ONSET, ms=6, label="exponential growth")
    if (~ok).any():
        a.plot(t[~ok], np.full((~ok).sum(), 0.03), "|", color="0.45", ms=14, mew=1.5,
               transform=a.get_xaxis_transform(), clip_on=False, label="no contact forces: no Y")
    if finite(yc):
        a.axhline(yc, color=C_ONSET, ls="-.", lw=1.3, label=f"Y_c = {pm(yc, yce)}")
        if finite(yce):
            a.axhspan(yc - yce, yc + yce, color=C_ONSET, alpha=0.12)
    if finite(onset):
        a.axvline(onset, color="0.3", ls=":", lw=1, label=f"onset {num(onset)} s")
    a.set_yscale("log")
    pad = 0.04 * (t[-1] - t[0]) if len(t) > 1 else 0.1
    for ax in (a, b):
        ax.set_xlim(t[0] - pad, t[-1] + pad)
    a.set_xlabel("time t (s)")
    a.set_ylabel("yield parameter Y (dimensionless)")
    a.set_title("(a) Y = Δρ φ g λ_c / (μ_s P), Eq. (18)", fontsize=10)
    log_ticks(a)
    a.legend(fontsize=8, loc="best")
    if P is not None:
        P = np.asarray(P, dtype=float)
        okp = np.isfinite(P)
        b.plot(t[okp], P[okp], "o-", color="#1f77b4", ms=5)
    b.set_xlabel("time t (s)")
    b.set_ylabel("pressure at the interface P (Pa)")
    b.set_title("(b) mean P along the interface", fontsize=10)
    title(fig, r, "yield parameter against time (cf. Fig. 12)")
    lam = r.attr("yield", "lambda_c_mm")
    src = r.attr("yield", "lambda_c_source", "")
    nan = int((~ok).sum())
    cap = (f"Y at {int(ok.sum())} of {len(t)} snapshots (λ_c = {num(lam)} mm from {src}, "
           f"μ_s = {num(r.attr('yield', 'mu_s'))})")
    if nan:
        cap += f"; {nan} snapshots without contact forces have no Y"
    cap += f". Y at onset: {num(r.attr('yield', 'yield_at_onset'))}."
    note = r.attr("yield", "note", "")
    return fig, cap + (f" {note}." if note else "")


def fig_pressure_profile(r):
    need = "P(z) (Fig. D1)"
    z = r.ds("fields/profile/z_mm", need)
    P = np.asarray(r.ds("fields/profile/pressure_pa", need), dtype=float)
    t = r.ds("fields/time_s", need)
    if P.shape != (len(t), len(z)):
        raise Missing(f"/fields/profile/pressure_pa has shape {P.shape}, expected {len(t)} × {len(z)}")
    phi = r.ds_opt("fields/profile/solid_fraction")
    contacts = _has_contacts(r, len(t))
    h = r.ds_opt("yield/interface_height_mm")
    _, z0 = _box_origin(r)
    idx = growth.pick_indices(len(t), 6)
    cols = growth.time_colours(len(idx))
    fig, axes = new_figure(ncols=2, width=11, height=4.6)
    a, b = axes[0]
    for c, i in zip(cols, idx):
        lab = f"t = {num(t[i])} s" + ("" if contacts[i] else " (no contacts: kinetic only)")
        ls = "-" if contacts[i] else ":"
        a.plot(z, P[i], ls=ls, color=c, lw=1.5, label=lab)
        if phi is not None and np.shape(phi) == P.shape:
            b.plot(z, phi[i], color=c, lw=1.2, label=f"t = {num(t[i])} s")
        if h is not None and i < len(h) and finite(h[i]):
            for ax in (a, b):
                ax.axvline(h[i] + z0, color=c, lw=0.8, ls="--",
                           label="mean interface height" if (ax is b and i == idx[0]) else None)
    # Show the bed, not the empty box above it.
    filled = (np.asarray(phi) > 0.005).any(axis=0) if phi is not None and np.shape(phi) == P.shape \
        else (np.nan_to_num(P) > 0).any(axis=0)
    if filled.any():
        top = float(z[np.flatnonzero(filled)[-1]])
        for ax in (a, b):
            ax.set_xlim(float(z[0]) - 1, top + 0.08 * (top - float(z[0])))
    a.set_xlabel("height z (mm, dump coordinates)")
    a.set_ylabel("granular pressure P (Pa)")
    a.set_title("(a) P(z), averaged over x and y", fontsize=10)
    a.legend(fontsize=7.5, loc="best")
    b.set_xlabel("height z (mm, dump coordinates)")
    b.set_ylabel("solid fraction φ (1)")
    b.set_title("(b) φ(z)", fontsize=10)
    b.legend(fontsize=7.5, loc="lower left", bbox_to_anchor=(0.40, 0.03))
    if phi is None:
        b.text(0.5, 0.5, "no /fields/profile/solid_fraction", transform=b.transAxes, ha="center")
    title(fig, r, "pressure profile at several times (cf. Fig. D1)")
    cap = (f"{len(idx)} of {len(t)} snapshots; dashed verticals: the mean interface height "
           f"(box bottom at z = {num(z0)} mm, inferred from the map cells).")
    if not contacts.all():
        cap += (f" {int((~contacts).sum())} snapshots had no contact forces; their P is the "
                "kinetic part only (dotted).")
    return fig, cap


def _gas_void_maps(r, t):
    """The coupled run's own gas void fraction [snapshot, z, x] with x and z (per snapshot) in
    dump coordinates, or None when the results have no /fields/gas."""
    if not r.has("fields/gas/void_fraction"):
        return None
    need = "the gas void-fraction maps"
    gx = r.ds("fields/gas/x_mm", need)
    gz = r.ds("fields/gas/z_mm", need)
    bottom = r.ds("fields/gas/grid_bottom_z_mm", need)
    eps = np.asarray(r.ds("fields/gas/void_fraction", need), dtype=float)
    if eps.shape != (len(t), len(gz), len(gx)) or len(bottom) != len(t):
        raise Missing(f"/fields/gas/void_fraction has shape {eps.shape}, expected "
                      f"{len(t)} × {len(gz)} × {len(gx)}")
    return gx, [gz + b for b in bottom], eps


def fig_void_fraction(r):
    need = "void-fraction maps (Figs. C1, 9e)"
    t = r.ds("fields/time_s", need)
    gas = _gas_void_maps(r, t)
    if gas is None:
        x = r.ds("fields/map/x_mm", need)
        zz = r.ds("fields/map/z_mm", need)
        phi = np.asarray(r.ds("fields/map/solid_fraction", need), dtype=float)
        if phi.shape != (len(t), len(zz), len(x)):
            raise Missing(f"/fields/map/solid_fraction has shape {phi.shape}, expected "
                          f"{len(t)} × {len(zz)} × {len(x)}")
        zs, eps = [zz] * len(t), 1 - phi
    else:
        x, zs, eps = gas
        zz = zs[0]
    x0, z0 = _box_origin(r)
    try:
        ix, iz, it = growth.interface_rows(r, need)
    except Missing:
        ix = None
    idx = growth.pick_indices(len(t), 4)
    n = len(idx)
    aspect = (zz[-1] - zz[0] + 1e-9) / (x[-1] - x[0] + 1e-9)
    width = min(3.3 * n + 1.4, 14.5)
    fig, axes = new_figure(ncols=n, width=width, height=min(3.0 * aspect + 1.6, 7), sharey=True)
    im = None
    for ax, i in zip(axes[0], idx):
        im = ax.pcolormesh(x, zs[i], eps[i], cmap="viridis", vmin=0, vmax=1, shading="nearest")
        if ix is not None:
            j = growth.nearest(it, t[i])
            ax.plot(ix + x0, iz[j] + z0, color=C_INTERFACE_MAP, lw=1.6,
                    path_effects=[patheffects.Stroke(linewidth=3.2, foreground="black"),
                                  patheffects.Normal()])
        ax.set_aspect("equal")
        ax.grid(False)
        ax.set_xlabel("x (mm, dump coordinates)")
        ax.set_title(f"t = {num(t[i])} s", fontsize=10)
    axes[0][0].set_ylabel("z (mm, dump coordinates)")
    origin = (f"white: the interface (box origin {num(x0)}, {num(z0)} mm inferred from the map "
              f"cells)." + ("" if ix is not None else " No /interface to overlay."))
    if gas is not None:
        fig.colorbar(im, ax=axes[0].tolist(), label="gas void fraction ε_f (1)", shrink=0.8,
                     aspect=30)
        title(fig, r, "gas void fraction maps (cf. Figs. C1, 9e)")
        cx, cz = r.attr("fields/gas", "cell_x_mm"), r.attr("fields/gas", "cell_z_mm")
        return fig, (f"ε_f of the coupled run's gas on its own grid ({num(cx)} × {num(cz)} mm "
                     f"cells, averaged over y; the field its drag saw), {n} of {len(t)} "
                     f"snapshots; " + origin)
    fig.colorbar(im, ax=axes[0].tolist(), label="void fraction 1 − φ (1)", shrink=0.8, aspect=30)
    title(fig, r, "void fraction maps (cf. Figs. C1, 9e)")
    w = r.attr("fields", "width_mm")
    return fig, (f"1 − φ on the x–z map (averaged over y; {r.attr('fields', 'kernel', '')} kernel, "
                 f"width {num(w)} mm), {n} of {len(t)} snapshots; " + origin)


def per_file_figures(r):
    """(name, heading, function) of the figures for one file, in report order."""
    return growth.figures() + [
        ("yield", "Yield parameter Y(t) (Fig. 12)", fig_yield),
        ("pressure_profile", "Pressure profile P(z) (Fig. D1)", fig_pressure_profile),
        ("void_fraction", "Void fraction 1 − φ (Figs. C1, 9e)", fig_void_fraction),
    ]


def summary_rows(r):
    s = r.summary
    return growth.summary_rows(r, "snapshots", s.get("snapshots", s.get("frames"))) + [
        ("bulk solid fraction φ", num(s.get("solid_fraction_bulk"))),
        ("Y at onset (Eq. 18)", num(s.get("yield_at_onset"))),
        ("critical Y_c", pm(s.get("Y_c"), s.get("Y_c_error"))),
        ("λ_c used for Y", with_unit(s.get("lambda_c_for_yield_mm"), "mm")),
        ("yield note", s.get("yield_note") or ""),
    ] + growth.note_rows(r)


def key_numbers(r):
    s = r.summary
    text = growth.key_numbers(r)
    if finite(s.get("k_c_per_mm")):
        text += (f"; Y at onset {num(s.get('yield_at_onset'))}, bulk φ "
                 f"{num(s.get('solid_fraction_bulk'))}")
    return text
