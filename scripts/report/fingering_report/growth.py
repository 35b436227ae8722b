"""The growth analysis both front ends share (images and dumps write the same /interface,
/spectra, /growth, /theory): its figures (the paper's Figs. 2, 4, 5, 6/8b), one function each, and
its summary rows and caption numbers. images.py and dumps.py build their kinds on it.

Each `fig_*(r)` takes a Results and returns (matplotlib Figure, caption text specific to the
figure). It raises Missing when the file lacks what the figure needs; the caller turns that into a
visible note. Lengths are in mm, wavenumbers in mm⁻¹ (k = 1/λ), times in s, as in results.h5.
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .formatting import NA, chi2, num, pm, window, with_unit, yes_no  # noqa: E402
from .results import Missing, finite  # noqa: E402
from . import theory  # noqa: E402
from .style import (C_FIT, C_INTERFACE, C_ONSET, C_PLATEAU, C_TRUTH, C_WINDOW,  # noqa: E402
                    log_ticks, new_figure, title)

def pick_indices(n, count):
    """Up to `count` indices spread over 0..n-1, first and last included."""
    if n <= 0:
        return []
    if n <= count:
        return list(range(n))
    return sorted(set(int(round(v)) for v in np.linspace(0, n - 1, count)))


def growth_times(t, ts, akc, count):
    """Indices into t to show: spread evenly in log A(k_c) when k_c grew, so that the flat early
    times do not crowd the picture (as in the paper's Fig. 4); else evenly in time."""
    if akc is None or len(t) <= count:
        return pick_indices(len(t), count)
    la = np.array([akc[nearest(ts, v)] for v in t], dtype=float)
    ok = np.isfinite(la) & (la > 0)
    if not ok[0] or ok.sum() < count:
        return pick_indices(len(t), count)
    la = np.log(np.where(ok, la, 1.0))
    top = int(np.flatnonzero(ok)[np.argmax(la[ok])])
    picked = {0, top}
    for level in np.linspace(la[0], la[top], count)[1:-1]:
        below = np.flatnonzero(ok & (la <= level))  # the last time still below: the crossing
        if len(below):
            picked.add(int(below[-1]))
    for i in pick_indices(len(t), count):  # a noisy or flat series: fill in evenly
        if len(picked) >= count:
            break
        picked.add(i)
    return sorted(picked)


def nearest(values, v):
    return int(np.argmin(np.abs(np.asarray(values, dtype=float) - v)))


def time_colours(n):
    cmap = plt.get_cmap("viridis")
    return [cmap(0.9 * i / max(n - 1, 1)) for i in range(n)]


def interface_rows(r, need):
    x = r.ds("interface/x_mm", need)
    z = np.array(r.ds("interface/z_mm", need), dtype=float)
    t = r.ds("interface/time_s", need)
    if z.ndim != 2 or z.shape != (len(t), len(x)):
        raise Missing(f"/interface/z_mm has shape {z.shape}, expected time × x = "
                      f"{len(t)} × {len(x)}")
    valid = r.ds_opt("interface/valid")
    if valid is not None and np.shape(valid) == z.shape:
        z = np.where(np.asarray(valid) > 0, z, np.nan)  # columns without an interface: gaps
    return x, z, t


# ---- Fig. 2: a frame / rendered snapshot with the detected interface --------------------------

def _have_pil():
    try:
        import PIL  # noqa: F401
        return True
    except Exception:
        return False


def read_frame(path):
    """A grey image (2D float array), or raises ValueError with a short reason."""
    ext = os.path.splitext(path)[1].lower()
    if ext != ".png" and not _have_pil():
        raise ValueError(f"reading {ext or 'this'} images needs Pillow (Debian package python3-pil)")
    try:
        img = mpimg.imread(path)
    except Exception as e:  # unreadable or unsupported: say so in the caption
        raise ValueError(f"cannot read {os.path.basename(path)} ({type(e).__name__}: {e})") from None
    img = np.asarray(img, dtype=float)
    if img.ndim == 3:
        img = img[..., :3].mean(axis=2) if img.shape[2] >= 3 else img[..., 0]
    return img


def _roi(r, width_px, height_px):
    """The analysed region in px as `fingering images` resolved it (/interface attributes)."""
    roi = [r.attr("interface", k) for k in ("roi_x_px", "roi_y_px", "roi_width_px", "roi_height_px")]
    if all(finite(v) for v in roi) and roi[2] > 0 and roi[3] > 0:
        return tuple(int(v) for v in roi)
    return 0, 0, width_px, height_px


def _px_per_mm(r, roi_width_px):
    ppm = r.attr("interface", "px_per_mm")
    if finite(ppm) and ppm > 0:
        return float(ppm)
    box = r.attr("interface", "box_width_mm")
    if finite(box) and box > 0 and roi_width_px > 0:
        return roi_width_px / float(box)  # the ROI spans the box wall to wall
    return None


def fig_snapshot(r):
    if r.kind == "dumps" or r.has("render/grey"):
        return _snapshot_render(r)
    return _snapshot_frames(r)


def _snapshot_frames(r):
    need = "the snapshot with the interface (Fig. 2)"
    x, z, t = interface_rows(r, need)
    files = r.ds_opt("interface/frame_files")
    rows = [0] if len(t) < 2 else [0, len(t) - 1]
    fig, axes = new_figure(ncols=len(rows), width=5.2 * len(rows) + 0.6, height=3.9)
    notes = []
    box = r.attr("interface", "box_width_mm")
    for ax, i in zip(axes[0], rows):
        recorded = files[i] if files is not None and i < len(files) else None
        path = r.resolve_frame(recorded) if recorded else None
        img, why = None, None
        if recorded is None:
            why = "the file has no /interface/frame_files"
        elif path is None:
            why = (f"frame file {recorded} not found (looked as recorded, in the folders above "
                   f"{r.name} and beside it; --frames-root names another folder)")
        else:
            try:
                img = read_frame(path)
            except ValueError as e:
                why = str(e)
        if img is not None:
            H, W = img.shape
            rx, ry, rw, rh = _roi(r, W, H)
            ppm = _px_per_mm(r, rw)
            if ppm is None:
                img, why = None, "no calibration (px_per_mm) on /interface"
        if img is not None:
            # x from the left wall = left edge of the ROI; z above the bottom edge of the ROI.
            extent = (-rx / ppm, (W - rx) / ppm, (ry + rh - H) / ppm, (ry + rh) / ppm)
            ax.imshow(img, cmap="gray", extent=extent, origin="upper", interpolation="nearest")
            ax.set_xlim(extent[0], extent[1])
            ax.set_ylim(extent[2], extent[3])
            notes.append(("shown", f"t = {num(t[i])} s: {path}"))
        else:
            notes.append(("missing", why))
            ax.text(0.5, 0.95, "frame not available", transform=ax.transAxes, ha="center",
                    va="top", color="0.3")
            if finite(box):
                ax.set_xlim(0, box)
            _, _, rw, rh = _roi(r, 0, 0)
            ppm = _px_per_mm(r, rw) if rw > 0 else None
            if ppm and rh > 0:
                ax.set_ylim(0, rh / ppm)  # the analysed region, as in the frame
            else:
                zmax = np.nanmax(z) if np.isfinite(z).any() else 1.0
                ax.set_ylim(0, 1.1 * zmax)
        ax.plot(x, z[i], color=C_INTERFACE, lw=1.4, label="detected interface z(x)")
        ax.grid(False)
        ax.set_aspect("equal")
        ax.set_xlabel("x from the left wall (mm)")
        ax.set_ylabel("z above the region bottom (mm)")
        ax.set_title(f"t = {num(t[i])} s", fontsize=10)  # the frame's file is in the caption
        ax.legend(loc="lower right", fontsize=8, framealpha=0.8)
    title(fig, r, "frame with the detected interface (cf. Fig. 2)")
    shown = [text for kind, text in notes if kind == "shown"]
    whys = []
    for kind, text in notes:
        if kind == "missing" and text not in whys:
            whys.append(text)
    cap = ("Frames " + "; ".join(shown) + "." if shown else "")
    if whys:
        cap += (" " if cap else "") + "Only the interface is drawn where the frame is not " \
            "available: " + "; ".join(whys) + "."
    return fig, cap + " Red: the detected interface z(x)."


def _snapshot_render(r):
    need = "the rendered snapshots (Fig. 2)"
    grey = r.ds("render/grey", need)
    tr = r.ds("render/time_s", need)
    ppm = r.attr("render", "px_per_mm")
    if not finite(ppm) or ppm <= 0:
        raise Missing(f"/render has no px_per_mm attribute in {r.name}")
    if grey.ndim != 3 or grey.shape[0] != len(tr):
        raise Missing(f"/render/grey has shape {grey.shape}, expected K × H × W with K = {len(tr)}")
    x, z, t = interface_rows(r, need)
    K, H, W = grey.shape
    fig, axes = new_figure(ncols=K, width=min(3.6 * K + 0.6, 14), height=4.4, sharey=True)
    lines = []
    for ax, k in zip(axes[0], range(K)):
        ax.imshow(grey[k], cmap="gray", vmin=0, vmax=255, extent=(0, W / ppm, 0, H / ppm),
                  origin="upper", interpolation="nearest")
        i = nearest(t, tr[k])
        ax.plot(x, z[i], color=C_INTERFACE, lw=1.4, label="interface")
        ax.grid(False)
        ax.set_aspect("equal")
        ax.set_xlabel("x from the left wall (mm)")
        if k == 0:
            ax.set_ylabel("z above the box bottom (mm)")
        ax.set_title(f"t = {num(tr[k])} s", fontsize=10)
        off = "" if abs(t[i] - tr[k]) < 1e-9 else f" (interface at t = {num(t[i])} s)"
        lines.append(f"t = {num(tr[k])} s{off}")
    axes[0][0].legend(loc="lower right", fontsize=8, framealpha=0.8)
    title(fig, r, "rendered slab (heavy light grey, light dark) with the interface (cf. Fig. 2)")
    return fig, ("Slab rendered along y at " + ", ".join(lines)
                 + f" ({num(ppm)} px/mm); red: the interface at the matching time.")


# ---- Fig. 4: z(x) at several times and A(k) --------------------------------------------------

def fig_interface_spectra(r):
    need = "z(x) and A(k) (Fig. 4)"
    x, z, t = interface_rows(r, need)
    k = r.ds("spectra/k_per_mm", need)
    A = r.ds("spectra/amplitude_mm", need)
    ts = r.ds("spectra/time_s", need)
    if A.shape != (len(k), len(ts)):
        raise Missing(f"/spectra/amplitude_mm has shape {A.shape}, expected modes × times = "
                      f"{len(k)} × {len(ts)}")
    ic = r.kc_index()
    idx = growth_times(t, ts, A[ic] if ic is not None and ic < len(k) else None, 6)
    cols = time_colours(len(idx))
    fig, axes = new_figure(ncols=2, width=11, height=4.6)
    a, b = axes[0]
    for c, i in zip(cols, idx):
        a.plot(x, z[i], color=c, lw=1.2, label=f"t = {num(t[i])} s")
        j = nearest(ts, t[i])
        b.plot(k, A[:, j], "o-", color=c, ms=3.5, lw=1, label=f"t = {num(ts[j])} s")
    a.set_xlabel("x from the left wall (mm)")
    a.set_ylabel("interface height z (mm)")
    a.set_title("(a) interface z(x)", fontsize=10)
    a.legend(fontsize=8, ncol=2)
    extra = ""
    if ic is not None and ic < len(k):
        b.axvline(k[ic], color=C_ONSET, ls="--", lw=1, label=f"k_c = {num(k[ic])} mm⁻¹")
        for c, i in zip(cols, idx):
            j = nearest(ts, t[i])
            b.plot([k[ic]], [A[ic, j]], "o", color=c, ms=8, mec="k")
        extra = f" Filled circles: A(k_c), k_c = {num(k[ic])} mm⁻¹."
    elif not r.has("growth"):
        extra = " /growth is missing from the file, so no k_c is marked."
    else:
        extra = " No mode grew, so no k_c is marked."
    positive = A[np.isfinite(A) & (A > 0)]
    if positive.size:
        b.set_yscale("log")
        log_ticks(b)
    b.set_xlabel("wavenumber k (mm⁻¹)")
    b.set_ylabel("amplitude A(k) (mm)")
    b.set_title("(b) amplitude spectra", fontsize=10)
    b.legend(fontsize=8, ncol=2)
    title(fig, r, "interface and its amplitude spectra (cf. Fig. 4)")
    basis = r.attr("spectra", "basis", "")
    return fig, (f"{len(idx)} of {len(t)} times. A(k) is the cosine amplitude of each mode "
                 f"(k = m / L_box, L_box = {num(r.attr('interface', 'box_width_mm'))} mm; "
                 f"{basis}).{extra}")


# ---- Fig. 5: A(k_c) against time with plateau, fit, window and onset ------------------------

class ModeFit:
    """The /growth entries of one mode."""

    def __init__(self, r, i):
        g = lambda name: r.ds(f"growth/{name}", "the growth fits")  # noqa: E731
        self.i = i
        self.k = float(g("k_per_mm")[i])
        self.status = g("status")[i]
        notes = r.ds_opt("growth/note")
        self.note = notes[i] if notes is not None and i < len(notes) else ""
        opt = lambda name: (float(r.ds(f"growth/{name}")[i])  # noqa: E731
                            if r.has(f"growth/{name}") else float("nan"))
        self.n = opt("growth_rate_per_s")
        self.n_err = opt("growth_rate_stderr_per_s")
        self.a0 = opt("a0_mm")
        self.t0 = opt("window_start_s")
        self.t1 = opt("window_end_s")
        self.plateau = opt("plateau_mm")
        self.onset = opt("onset_s")

    @property
    def grew(self):
        return self.status == "grew"


def _amplitude_series(r, need):
    k = r.ds("spectra/k_per_mm", need)
    A = r.ds("spectra/amplitude_mm", need)
    t = r.ds("spectra/time_s", need)
    if A.shape != (len(k), len(t)):
        raise Missing(f"/spectra/amplitude_mm has shape {A.shape}, expected {len(k)} × {len(t)}")
    return k, A, t


def growth_panel(ax, r, m, t, A, kc=False, compact=False):
    """A(t) of one mode on a log axis with its plateau, fit, fit window and onset (Fig. 5).

    compact: generic legend labels (for one shared legend) and the numbers in a corner box.
    """
    ok = np.isfinite(A) & (A > 0)
    ax.semilogy(t[ok], A[ok], "o", color="k", ms=3, label="A(k, t)")
    lo, hi = (np.min(A[ok]), np.max(A[ok])) if ok.any() else (1e-3, 1.0)
    frac = r.attr("growth", "max_amplitude_per_wavelength")
    if finite(frac) and m.k > 0:
        lim = frac / m.k
        if lim < hi * 3:
            ax.axhline(lim, color="0.6", ls=":", lw=1,
                       label=f"{num(frac)} λ: end of the linear regime")
            hi = max(hi, lim)
    fitted = m.grew and all(finite(v) for v in (m.n, m.a0, m.t0, m.t1))
    if fitted:
        ax.axvspan(m.t0, m.t1, color=C_WINDOW, alpha=0.12,
                   label="fit window" if compact else f"fit window {window([m.t0, m.t1])}")
        tt = np.linspace(t[0], t[-1], 400)
        fit = m.a0 * np.exp(m.n * tt)
        inside = (tt >= m.t0) & (tt <= m.t1)
        show = (fit >= lo / 3) & (fit <= hi * 3)
        ax.semilogy(tt[inside], fit[inside], "-", color=C_FIT, lw=2,
                    label="A₀ e^(nt) fit" if compact
                    else f"A₀ e^(nt), n = {pm(m.n, m.n_err, 's⁻¹')}")
        ax.semilogy(np.where(show & ~inside, tt, np.nan), fit, "--", color=C_FIT, lw=1,
                    label="fit extended")
        has_plateau = finite(m.plateau) and m.plateau > 0
        if has_plateau:
            if r.attr("growth", "plateau_correction"):
                # The fit treats A² = P² + (A₀ e^(nt))²: draw that model too.
                ax.semilogy(tt, np.sqrt(m.plateau ** 2 + fit ** 2), "-", color=C_FIT, lw=0.8,
                            alpha=0.55, label="√(P² + A₀² e^(2nt))")
            ax.axhline(m.plateau, color=C_PLATEAU, ls="-", lw=1,
                       label="plateau P" if compact else f"plateau P = {num(m.plateau)} mm")
            lo = min(lo, m.plateau)
        if finite(m.onset):
            ax.axvline(m.onset, color=C_ONSET, ls="-.", lw=1.2,
                       label="onset" if compact else f"onset {num(m.onset)} s")
            if has_plateau:
                ax.plot([m.onset], [m.plateau], "D", color=C_ONSET, ms=6)
    truth = r.true_mode(m.k)
    if truth is not None and all(finite(truth.get(k)) for k in ("A0_mm", "n_per_s", "plateau_mm")):
        # A synthetic run: the amplitude the generator drew (truth.json's model).
        tt = np.linspace(t[0], t[-1], 400)
        true_a = np.sqrt(truth["plateau_mm"] ** 2
                         + (truth["A0_mm"] * np.exp(truth["n_per_s"] * tt)) ** 2)
        keep = (true_a >= lo / 3) & (true_a <= hi * 3)
        ax.semilogy(np.where(keep, tt, np.nan), true_a, ":", color=C_TRUTH, lw=1.6,
                    label="truth (generator)" if compact
                    else f"truth: n = {num(truth['n_per_s'])} s⁻¹, onset "
                         f"{num(truth.get('onset_s'))} s")
    ax.set_ylim(lo / 2, hi * 2)
    log_ticks(ax)
    ax.set_xlim(t[0] - 0.02 * (t[-1] - t[0]), t[-1] + 0.02 * (t[-1] - t[0]))
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("amplitude A (mm)")
    tag = "k_c = " if kc else "k = "
    ax.set_title(f"{tag}{num(m.k)} mm⁻¹ (λ = {num(1 / m.k if m.k else float('nan'))} mm)"
                 + ("" if m.grew else f": {m.status}"), fontsize=10)
    if compact:
        text = (f"n = {pm(m.n, m.n_err, 's⁻¹')}\nwindow {window([m.t0, m.t1])}\n"
                f"onset {num(m.onset)} s") if fitted else m.status
        ax.text(0.97, 0.04, text, transform=ax.transAxes, ha="right", va="bottom", fontsize=8,
                bbox=dict(boxstyle="round", fc="white", ec="0.7", alpha=0.9))
    else:
        ax.legend(fontsize=7.5, loc="upper left", framealpha=0.85)


def fig_growth_kc(r):
    need = "A(k_c, t) (Fig. 5)"
    k, A, t = _amplitude_series(r, need)
    ic = r.kc_index()
    if ic is None:
        if not r.has("growth"):
            raise Missing(f"/growth is missing from {r.name}: no k_c, no fit window, no onset "
                          "(needed for the growth figure, Fig. 5)")
        # Nothing grew: still show how the modes evolved, without fits.
        fig, axes = new_figure(width=8, height=4.8)
        ax = axes[0][0]
        cols = time_colours(len(k))
        for c, j in zip(cols, range(len(k))):
            ok = np.isfinite(A[j]) & (A[j] > 0)
            ax.semilogy(t[ok], A[j][ok], "o-", color=c, ms=3, lw=1, label=f"k = {num(k[j])} mm⁻¹")
        ax.set_xlabel("time t (s)")
        ax.set_ylabel("amplitude A (mm)")
        log_ticks(ax)
        ax.legend(fontsize=8, ncol=2)
        title(fig, r, "mode amplitudes against time (no mode grew)")
        notes = r.ds_opt("growth/note") or []
        why = next((n for n in notes if n), "")
        return fig, ("No mode grew, so there is no k_c, fit or onset to draw"
                     + (f" (first reason in the file: {why})" if why else "") + ".")
    m = ModeFit(r, ic)
    fig, axes = new_figure(width=8, height=5)
    growth_panel(axes[0][0], r, m, t, A[ic], kc=True)
    title(fig, r, "growth of the characteristic mode (cf. Fig. 5)")
    corr = r.attr("growth", "plateau_correction")
    extra = " The plateau is removed in quadrature before the fit." if corr else ""
    truth = r.true_mode(m.k)
    if truth is not None:
        _, where = r.truth()
        extra += (f" Purple dotted: the generator's amplitude of this mode (n = "
                  f"{num(truth.get('n_per_s'))} s⁻¹, onset {num(truth.get('onset_s'))} s; "
                  f"{os.path.basename(where)} beside the frames).")
    return fig, (f"A(k_c, t) on a log axis; green: A₀ e^(nt) fitted on {window([m.t0, m.t1])} "
                 f"(n = {pm(m.n, m.n_err, 's⁻¹')}; shaded: n ± s.e. about the window's centre), "
                 f"dashed: its extension; grey: the plateau "
                 f"{num(m.plateau)} mm; red: onset {num(m.onset)} s (plateau ∩ exponential)."
                 + extra)


def fig_growth_modes(r):
    need = "the growth of the other modes"
    k, A, t = _amplitude_series(r, need)
    grew = [i for i in np.flatnonzero(r.grew_mask()) if i < len(k)]
    ic = r.kc_index()
    if not grew:
        raise Missing("no mode grew, so there are no further growth fits to show")
    if grew == [ic]:
        raise Missing("only k_c grew; its growth is shown above")
    n = len(grew)
    ncols = min(3, n)
    nrows = (n + ncols - 1) // ncols
    fig, axes = new_figure(ncols=ncols, nrows=nrows, width=4.2 * ncols, height=3.4 * nrows + 0.5)
    for a in axes.ravel()[n:]:
        a.set_visible(False)
    rows = []
    for ax, i in zip(axes.ravel(), grew):
        m = ModeFit(r, i)
        growth_panel(ax, r, m, t, A[i], kc=(i == ic), compact=True)
        rows.append(f"k = {num(m.k)} mm⁻¹: n = {pm(m.n, m.n_err, 's⁻¹')}, onset {num(m.onset)} s")
    # One legend for all panels: in a spare grid cell when there is one, else in the first panel.
    handles, labels = [], []
    for ax in axes.ravel()[:n]:  # every label any panel has (the truth only where it is known)
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    spare = axes.ravel()[n:]
    if len(spare):
        spare[0].set_visible(True)
        spare[0].axis("off")
        spare[0].legend(handles, labels, loc="center", fontsize=9, title="every panel")
    else:
        axes.ravel()[0].legend(handles, labels, loc="upper left", fontsize=7, framealpha=0.85)
    title(fig, r, "growth of every mode that grew (log axis)")
    return fig, "; ".join(rows) + "."


# ---- Fig. 6 / 8b: dispersion relation --------------------------------------------------------

# (dataset, label, line style, colour, width, η attribute); drawn in this order, so the dotted
# exact relation stays visible on top of Eq. (8) where the two coincide.
CURVES = (
    ("curve_eq8_fit_n_per_s", "Eq. (8), η fitted to n(k)", "-", "#1f77b4", 2.4, "eta_fit_pa_s"),
    ("curve_eq8_lambda_n_per_s", "Eq. (8), η from λ_c (Eq. 12)", "-.", "#ff7f0e", 1.6,
     "eta_from_lambda_pa_s"),
    ("curve_inviscid_n_per_s", "inviscid RT (η = 0): upper bound", "--", "0.45", 1.6, None),
    ("curve_chandrasekhar_fit_n_per_s", "exact viscous RT (Chandrasekhar), η fitted", ":",
     "#e377c2", 2.0, "eta_fit_pa_s"),
)


def measured_dispersion(r):
    """(k, n, err) of the modes that grew: /theory/measured_*, else /growth."""
    if r.has("theory/measured_k_per_mm"):
        k = r.ds("theory/measured_k_per_mm")
        n = r.ds("theory/measured_n_per_s")
        e = r.ds_opt("theory/measured_n_stderr_per_s")
    else:
        mask = r.grew_mask()
        k = r.ds("growth/k_per_mm")[mask]
        n = r.ds("growth/growth_rate_per_s")[mask]
        e = r.ds("growth/growth_rate_stderr_per_s")[mask] if r.has(
            "growth/growth_rate_stderr_per_s") else None
    k = np.asarray(k, dtype=float)
    n = np.asarray(n, dtype=float)
    e = np.zeros_like(n) if e is None or len(e) != len(n) else np.asarray(e, dtype=float)
    return k, n, e


def fig_dispersion(r):
    if not r.has("theory") and not r.has("growth"):
        raise Missing(f"/theory and /growth are missing from {r.name} (needed for n(k), Fig. 6)")
    k, n, e = measured_dispersion(r)
    if len(k) == 0:
        note = r.attr("theory", "note", "") or "no mode grew"
        raise Missing(f"no measured n(k) ({note})")
    ck = r.ds_opt("theory/curve_k_per_mm")
    missing = []
    # Two panels and, below them, one legend for both (it would hide curves inside a panel).
    fig = plt.figure(figsize=(11.5, 6.0), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=[5, 1.25])
    a, b = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    legend_ax = fig.add_subplot(grid[1, :])
    legend_ax.axis("off")
    top = float(np.nanmax(n + e))
    for ax in (a, b):
        ax.errorbar(k, n, yerr=e, fmt="x", color="k", ms=7, mew=1.6, capsize=2, zorder=5,
                    label="measured n(k) ± s.e.")
    drawn, above = [], []
    for key, label, ls, colour, lw, eta_attr in CURVES:
        y = r.ds_opt(f"theory/{key}")
        if ck is None or y is None or len(y) != len(ck):
            missing.append(f"/theory/{key}")
            continue
        eta = r.attr("theory", eta_attr) if eta_attr else None
        lab = label + (f", η = {num(eta)} Pa·s" if finite(eta) else "")
        for ax in (a, b):
            ax.plot(ck, y, ls=ls, color=colour, lw=lw, label=lab)
        drawn.append(lab)
        if np.nanmin(y) > 1.6 * top:
            above.append(label.split(":")[0])
    band, no_band = theory.band_of(r)
    if band is not None:
        bk, blo, bhi, eta, eta_err = band
        for ax in (a, b):
            ax.fill_between(bk, blo, bhi, color="#1f77b4", alpha=0.2, lw=0,
                            label=f"Eq. (8) with η ± s.e. = {pm(eta, eta_err, 'Pa·s')}")
    truth, where = r.truth()
    true_modes = [m for m in (truth or {}).get("modes", [])
                  if finite(m.get("k_per_mm")) and finite(m.get("n_per_s"))]
    if true_modes:
        tk = np.array([m["k_per_mm"] for m in true_modes])
        tn = np.array([m["n_per_s"] for m in true_modes])
        for ax in (a, b):
            ax.plot(tk, tn, "s", mfc="none", mec=C_TRUTH, ms=7, mew=1.3, zorder=4,
                    label="truth n(k) (generator)")
        top = max(top, float(np.nanmax(tn)))
    kc = r.s("k_c_per_mm")
    for ax in (a, b):
        if finite(kc):
            ax.axvline(kc, color=C_ONSET, lw=0.8, ls=(0, (2, 3)), label=f"k_c = {num(kc)} mm⁻¹")
        ax.set_xlabel("wavenumber k (mm⁻¹)")
        ax.set_ylabel("growth rate n (s⁻¹)")
        ax.set_xlim(0, float(np.nanmax(ck)) if ck is not None and len(ck) else float(k.max()) * 1.5)
    a.set_ylim(0, 1.6 * top)
    a.set_title("(a) near the measured rates", fontsize=10)
    handles, labels = a.get_legend_handles_labels()
    legend_ax.legend(handles, labels, loc="center", ncol=2, fontsize=8.5, frameon=False,
                     title=("above the range of (a), see (b): " + "; ".join(above)) if above
                     else None, title_fontsize=8.5)
    b.set_yscale("log")
    ys = [n[n > 0]]
    for key, *_rest in CURVES:
        y = r.ds_opt(f"theory/{key}")
        if y is not None:
            y = np.asarray(y, dtype=float)
            ys.append(y[np.isfinite(y) & (y > 0)])
    allv = np.concatenate([v for v in ys if len(v)]) if any(len(v) for v in ys) else np.array([1.0])
    b.set_ylim(max(allv.min(), 1e-3 * allv.max()) / 1.5, allv.max() * 1.5)
    log_ticks(b)
    b.set_title("(b) every curve, log scale", fontsize=10)
    title(fig, r, "dispersion relation n(k): data and theory (cf. Figs. 6, 8b)")
    cap = (f"{len(k)} modes grew. Curves from /theory: " + ("; ".join(drawn) if drawn else "none")
           + ".")
    if band is not None:
        cap += (f" Shaded: Eq. (8) with the fitted η ± its standard error "
                f"({pm(band[3], band[4], 'Pa·s')}).")
    elif drawn:
        cap += f" No band on the fitted curve: {no_band}."
    if true_modes:
        cap += (f" Open squares: the generator's n(k) ({os.path.basename(where)} beside the "
                "frames).")
    if missing:
        note = r.attr("theory", "note", "")
        cap += " Not in the file: " + ", ".join(missing) + (f" ({note})" if note else "") + "."
    return fig, cap


def figures():
    """(name, heading, function) of the growth figures, in report order."""
    return [
        ("snapshot", "Snapshot with the interface (Fig. 2)", fig_snapshot),
        ("interface_spectra", "Interface and spectra (Fig. 4)", fig_interface_spectra),
        ("growth_kc", "Growth of k_c (Fig. 5)", fig_growth_kc),
        ("growth_modes", "Growth of the modes that grew", fig_growth_modes),
        ("dispersion", "Dispersion relation (Figs. 6, 8b)", fig_dispersion),
    ]


# ---- the summary's rows and the caption's numbers --------------------------------------------

def summary_rows(r, count_label="frames", count=None):
    """(label, text) rows of the growth analysis' key numbers (its summary.json), the kind's
    count of analysed times first; the kind adds its own rows, then note_rows."""
    s = r.summary
    return [
        ("kind", r.kind),
        (count_label, num(s.get("frames") if count is None else count)),
        ("k_c", with_unit(s.get("k_c_per_mm"), "mm⁻¹")),
        ("λ_c = 1/k_c", with_unit(s.get("lambda_c_mm"), "mm")),
        ("n(k_c) ± standard error", pm(s.get("growth_rate_per_s"), s.get("growth_rate_stderr_per_s"),
                                       "s⁻¹")),
        ("fit window", window(s.get("fit_window_s"))),
        ("onset (plateau ∩ exponential)", with_unit(s.get("onset_s"), "s")),
        ("plateau of k_c", with_unit(s.get("plateau_mm"), "mm")),
        ("end of the linear regime", with_unit(s.get("linear_regime_end_s"), "s")),
        ("η from λ_c (Eq. 12)", with_unit(s.get("eta_from_lambda_pa_s"), "Pa·s")
         + chi2(s.get("eta_from_lambda_chi2_reduced"))),
        ("η fitted to n(k) (Eq. 8)", with_unit(s.get("eta_from_dispersion_fit_pa_s"), "Pa·s")
         + chi2(s.get("eta_fit_chi2_reduced"))),
        ("Eq. (8) n(k_c) with η from Eq. (12)",
         with_unit(s.get("eq8_n_at_k_c_with_eta_from_lambda_per_s"), "s⁻¹")),
        ("onset standard error", with_unit(s.get("onset_stderr_s"), "s")),
        ("standard errors of η (Eq. 12 / Eq. 8 fit)",
         with_unit(s.get("eta_from_lambda_stderr_pa_s"), "Pa·s") + " / "
         + with_unit(s.get("eta_from_dispersion_fit_stderr_pa_s"), "Pa·s")),
        ("Eq. (8) n_max with its peak at k_c (every η and φ)",
         with_unit(s.get("eq8_n_max_with_peak_at_k_c_per_s"), "s⁻¹")),
        ("gravity for which Eq. (8) gives the measured n(k_c)",
         with_unit(s.get("g_eff_to_match_measured_m_s2"), "m/s²")),
        ("largest-amplitude mode differs from k_c", yes_no(s.get("dominant_disagrees"))),
        ("one mode stays dominant", yes_no(s.get("dominant_mode_constant"))
         + (f" (k_c largest in {num(100 * s['dominant_is_kc_fraction'], 3)} % of its window)"
            if finite(s.get("dominant_is_kc_fraction")) else "")),
        ("η_H / η_L", num(s.get("eta_ratio"))),
        ("spectrum", s.get("spectrum_basis") or NA),
    ]


def note_rows(r):
    """The summary's note, last."""
    note = r.summary.get("note")
    return [("note", note)] if note else []


def key_numbers(r):
    """The one-line caption part every figure of a file carries: k_c, n ± err, onset, both η."""
    s = r.summary
    if not finite(s.get("k_c_per_mm")):
        return "no mode grew: no k_c, no growth rate, no onset, no viscosity" + (
            f" ({s['note']})" if s.get("note") else "")
    return "; ".join([
        f"k_c = {num(s['k_c_per_mm'])} mm⁻¹ (λ_c = {num(s.get('lambda_c_mm'))} mm)",
        f"n(k_c) = {pm(s.get('growth_rate_per_s'), s.get('growth_rate_stderr_per_s'), 's⁻¹')}"
        f" on {window(s.get('fit_window_s'))}",
        f"onset {with_unit(s.get('onset_s'), 's')}",
        f"η = {with_unit(s.get('eta_from_lambda_pa_s'), 'Pa·s')} (Eq. 12) / "
        f"{with_unit(s.get('eta_from_dispersion_fit_pa_s'), 'Pa·s')} (Eq. 8 fit)"])
