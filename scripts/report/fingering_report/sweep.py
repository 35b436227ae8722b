"""Several results files as a sweep: n(k_c) and λ_c against a swept parameter (Figs. 7, 8a, 10).

The swept value of each file comes from, in order: FILE:VALUE on the command line; the key in the
file's parameters_json; in its summary_json; in the generator's truth.json beside the analysed
frames (synthetic runs) or the config.toml beside the analysed particles.h5 (`fingering simulate`
runs: contact.friction, ...); an attribute of that name on the root or any group of the file. A key
may be dotted (geometry.box_width_mm) or a plain name found at any depth.
"""
import json
import os
import tomllib

import h5py
import numpy as np

import matplotlib.pyplot as plt

from . import ensemble
from .growth import ModeFit, measured_dispersion
from .formatting import num, pm
from .results import Missing, _scalar, finite
from .style import log_ticks, new_figure


def _find(obj, key):
    """Dotted path, else the first (shallowest) value with this key at any depth."""
    if not isinstance(obj, dict):
        return None
    cur = obj
    for part in key.split("."):
        if isinstance(cur, dict) and part in cur:
            cur = cur[part]
        else:
            cur = None
            break
    if cur is not None:
        return cur
    level = [obj]
    while level:
        nxt = []
        for d in level:
            if key in d and d[key] is not None:
                return d[key]
            nxt += [v for v in d.values() if isinstance(v, dict)]
        level = nxt
    return None


def _as_value(v):
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, str):
        try:
            return float(v)
        except ValueError:
            return v
    if isinstance(v, (list, tuple)) and len(v) == 1:
        return _as_value(v[0])
    return json.dumps(v)


def lookup(r, key):
    """(value, where it came from) of the swept key for one file, or (None, None)."""
    v = _find(r.parameters, key)
    if v is not None:
        return _as_value(v), "parameters_json"
    v = _find(r.summary, key)
    if v is not None:
        return _as_value(v), "summary_json"
    for d in r.input_dirs():
        p = r.resolve(os.path.join(d, "truth.json"), beside=False)
        if p:
            try:
                with open(p, encoding="utf-8") as f:
                    truth = json.load(f)
            except (OSError, ValueError):
                continue
            v = _find(truth, key)
            if v is not None:
                return _as_value(v), f"truth.json beside the frames ({p})"
        # A run of `fingering simulate`: its effective config beside particles.h5.
        p = r.resolve(os.path.join(d, "config.toml"), beside=False)
        if p:
            try:
                with open(p, "rb") as f:
                    config = tomllib.load(f)
            except (OSError, ValueError):
                continue
            v = _find(config, key)
            if v is not None:
                return _as_value(v), f"config.toml of the simulated run ({p})"
    found = []

    def visit(name, obj):
        if not found and key in obj.attrs:
            found.append((_scalar(obj.attrs[key]), f"attribute /{name}@{key}"))

    if key in r.file.attrs:
        return _as_value(_scalar(r.file.attrs[key])), f"root attribute {key}"
    r.file.visititems(lambda n, o: visit(n, o) if isinstance(o, (h5py.Group, h5py.Dataset)) else None)
    if found:
        return _as_value(found[0][0]), found[0][1]
    return None, None


def assign(results, key, overrides):
    """Sets r.sweep_value / r.sweep_source on every file; returns notes for the report."""
    notes = []
    for r, override in zip(results, overrides):
        if override is not None:
            r.sweep_value, r.sweep_source = _as_value(override), "command line (FILE:VALUE)"
        elif key:
            r.sweep_value, r.sweep_source = lookup(r, key)
            if r.sweep_value is None:
                notes.append(f"{r.name}: no '{key}' in parameters_json, summary_json, truth.json "
                             "or the file's attributes (give it as FILE:VALUE)")
    return notes


def forms_sweep(results, key, overrides):
    """(True, None) when the files form a sweep, else (False, why) for a note in the report.

    A sweep is two or more results of one kind (images or dumps: their k_c and n(k_c) are
    measured differently, so a trend across kinds would mix methods with the swept parameter)
    with a swept value: --sweep-key, or FILE:VALUE for every file. A file whose value was not
    found stays in the sweep with its own note (see assign()); a sweep needs one value at least.
    """
    if len(results) < 2:
        return False, None
    kinds = sorted({r.kind for r in results})
    if len(kinds) > 1:
        return False, (f"no sweep figures: the files are of different kinds ({', '.join(kinds)}); "
                       "a sweep compares results of one kind")
    if kinds == ["fluidisation"]:
        return False, "no sweep figures: fluidisation curves have no growth rates to compare"
    if not key and any(v is None for v in overrides):
        return False, (f"no sweep figures: {len(results)} files but no swept parameter (give "
                       "--sweep-key KEY, or FILE:VALUE for every file)")
    if all(r.sweep_value is None for r in results):
        return False, f"no sweep figures: no file has a value of '{key}'"
    return True, None


def _positions(results):
    """x positions and tick labels: numbers when every value is one, else categories (one per
    distinct value, so that replicates of a value share its position)."""
    vals = [r.sweep_value for r in results]
    if vals and all(finite(v) for v in vals):
        return [float(v) for v in vals], None
    labels, xs = [], []
    for v, r in zip(vals, results):
        text = str(v) if v is not None else r.name
        if text not in labels:
            labels.append(text)
        xs.append(labels.index(text))
    return xs, labels


def _axis(ax, label, ticks):
    ax.set_xlabel(label)
    if ticks is not None:
        ax.set_xticks(range(len(ticks)))
        ax.set_xticklabels(ticks, rotation=20, ha="right", fontsize=8)


# The paper's n(k_c) for its two contact sweeps (docs/paper-notes.md; Fig. 8a: 1.45 s⁻¹ for
# μ_p ≥ 0.1 and 5.3 s⁻¹ at μ_p = 0; Fig. 10: one fit of 1.48 s⁻¹ for every e), drawn beside ours
# when the swept key is the generator's key for that parameter (fingering simulate --sweep).
PAPER_SWEEPS = {
    "contact.friction": ([(0.0, 5.3), (0.1, 1.45), (0.3, 1.45)],
                         "paper Fig. 8a (200 mm bed): n(k_c) ≈ 1.45 s⁻¹ for μ_p ≥ 0.1, 5.3 s⁻¹ "
                         "at μ_p = 0"),
    "contact.restitution": ([(0.06, 1.48), (0.3, 1.48), (0.98, 1.48)],
                            "paper Fig. 10 (200 mm bed): n(k_c) ≈ 1.48 s⁻¹ for e = 0.06, 0.30 "
                            "and 0.98 (one fit)"),
}


def paper_values(key):
    """[(value, n(k_c))] and their source for a swept key, or (None, None)."""
    return PAPER_SWEEPS.get(key or "", (None, None))


def _mode_spacing(r):
    """Δk at k_c (the spectrum's resolution there), mm⁻¹, or NaN."""
    k = r.ds_opt("growth/k_per_mm")
    i = r.kc_index()
    if k is None or i is None or len(k) < 2 or i >= len(k):
        return float("nan")
    j = i + 1 if i + 1 < len(k) else i - 1
    return abs(float(k[j]) - float(k[i]))


def ensemble_beside(results):
    """A `fingering ensemble` output (ensemble.json, any *.json of that format) in the folder of
    these replicates whose `replicate_results` are exactly these files (by name), parsed, or
    None: where it is there the figure quotes its numbers, not a recomputation."""
    names = sorted(r.name for r in results)
    for d in sorted({os.path.dirname(os.path.abspath(r.path)) for r in results}):
        try:
            candidates = sorted(f for f in os.listdir(d) if f.endswith(".json"))
        except OSError:
            continue
        for f in candidates:
            try:
                with open(os.path.join(d, f), encoding="utf-8") as fh:
                    e = json.load(fh)
            except (OSError, ValueError):
                continue
            if not isinstance(e, dict) or e.get("format") != "fingering-ensemble":
                continue
            files = sorted(os.path.basename(str(x.get("file", "")))
                           for x in e.get("replicate_results") or [] if isinstance(x, dict))
            if files == names:
                return e
    return None


def sweep_points(results):
    """Per sweep position with a k_c: (x, [results], ensemble.Group), ascending x; and the
    positions where no file has a k_c, with their files. Several files at one value are
    replicates (other seeds or runs of the same system)."""
    xs, _ = _positions(results)
    by_x = {}
    for x, r in zip(xs, results):
        by_x.setdefault(x, []).append(r)
    points, empty = [], []
    for x in sorted(by_x):
        grew = [r for r in by_x[x] if finite(r.s("growth_rate_per_s")) and finite(r.s("lambda_c_mm"))]
        if not grew:
            empty.append((x, by_x[x]))
            continue
        rows = [(float(r.s("growth_rate_per_s")), r.s("growth_rate_stderr_per_s"),
                 float(r.s("lambda_c_mm")), _mode_spacing(r)) for r in grew]
        g = ensemble.Group(rows)
        e = ensemble_beside(by_x[x]) if len(by_x[x]) > 1 else None
        points.append((x, grew, g.use_ensemble_json(e) if e else g))
    return points, empty


def fig_sweep_kc(results, label, key=None):
    """n(k_c) ± s.e. and λ_c against the swept parameter (Figs. 7, 8a), with the paper's values
    when the key is one the paper swept. A value with replicates shows their mean ± the s.e. of
    their spread (the ensemble error) and each replicate faintly; a value where no mode grew is
    a dotted line across both panels, never a point at n = 0 or λ_c = 0."""
    _, ticks = _positions(results)
    points, empty = sweep_points(results)
    skipped = [r.name for r in results if not finite(r.s("growth_rate_per_s"))]
    paper, paper_src = paper_values(key)
    if paper and ticks is not None:
        paper = None  # the paper's values need a numeric axis
    if not points and not paper:
        raise Missing("no file of the sweep has a mode that grew")
    x = np.array([p[0] for p in points], dtype=float)
    n = np.array([g.n_mean for _, _, g in points], dtype=float)
    # One file: its fit's s.e.; replicates: the s.e. of their spread.
    e = np.array([g.n_se if g.count > 1 else (rs[0].s("growth_rate_stderr_per_s") or 0)
                  for _, rs, g in points], dtype=float)
    lam = np.array([g.lambda_mean for _, _, g in points], dtype=float)
    le = np.array([g.lambda_error if g.count > 1 else 0 for _, _, g in points], dtype=float)
    replicated = any(g.count > 1 for _, _, g in points)
    fig, axes = new_figure(nrows=2, width=7.5, height=6.2, sharex=True)
    a, b = axes[0][0], axes[1][0]
    # Replicates: also the 95 % interval, ± t_{N-1}(0.975) s.e. (`half_width_95` of `fingering
    # ensemble`): with the s.e. estimated from few replicates, ± 2 s.e. covers only 70 % (N = 2).
    hw = np.array([g.n_half_width_95 if g.count > 1 else np.nan for _, _, g in points],
                  dtype=float)
    if points:
        if replicated:
            m = np.isfinite(hw)
            a.errorbar(x[m], n[m], yerr=hw[m], fmt="none", ecolor="#9ecae1", elinewidth=4,
                       capsize=0, label="95 % interval (± t_{N−1} s.e.)")
        a.errorbar(x, n, yerr=e, fmt="s-", color="#1f77b4", ms=6, capsize=3,
                   label="mean n(k_c) ± ensemble s.e." if replicated else "n(k_c) ± s.e.")
        b.errorbar(x, lam, yerr=le, fmt="o-", color="#d62728", ms=6, capsize=3,
                   label="mean λ_c ± error" if replicated else "λ_c")
    if replicated:
        rx = [p[0] for p in points for _ in p[1]]
        a.plot(rx, [r.s("growth_rate_per_s") for p in points for r in p[1]], ".", color="0.55",
               ms=5, label="replicates")
        b.plot(rx, [r.s("lambda_c_mm") for p in points for r in p[1]], ".", color="0.55", ms=5)
    for i, (ex, _) in enumerate(empty):  # no point: a line at the value, named in the legend
        for ax in (a, b):
            ax.axvline(ex, color="0.5", ls=":", lw=1.2, label="no mode grew" if i == 0 else None)
    top = float(np.nanmax(np.fmax(n + e, n + hw))) if points else 1.0
    if paper:
        px, pn = zip(*paper)
        a.plot(px, pn, "D--", color="#ff7f0e", mfc="none", ms=7, lw=1,
               label="paper, 200 mm bed")
        top = max(top, max(pn))
    if empty or paper or replicated:
        a.legend(fontsize=8, loc="upper right")
    a.set_ylabel("growth rate n(k_c) (s⁻¹)")
    a.set_ylim(0, 1.25 * top)
    a.set_title("(a) growth rate of the characteristic mode", fontsize=10)
    b.set_ylabel("characteristic wavelength λ_c (mm)")
    b.set_ylim(0, 1.25 * float(np.nanmax(lam + le)) if points else 1.0)
    b.set_title("(b) characteristic wavelength λ_c = 1/k_c", fontsize=10)
    if ticks is None and empty:  # keep the no-growth lines inside the axis
        lo = min([p[0] for p in points] + [v for v, _ in empty])
        hi = max([p[0] for p in points] + [v for v, _ in empty])
        pad = 0.08 * (hi - lo) if hi > lo else 1.0
        b.set_xlim(lo - pad, hi + pad)
    _axis(b, label, ticks)
    fig.suptitle(f"sweep of {len(results)} results files: n(k_c) and λ_c against {label} "
                 "(cf. Figs. 7, 8a)", fontsize=11)
    parts = []
    for _, rs, g in points:
        if g.count == 1:
            r = rs[0]
            parts.append(f"{label} = {_v(r)}: n(k_c) = "
                         f"{pm(r.s('growth_rate_per_s'), r.s('growth_rate_stderr_per_s'), 's⁻¹')}, "
                         f"λ_c = {num(r.s('lambda_c_mm'))} mm")
            continue
        chi = (f", χ²/dof {num(g.chi2_reduced, 3)} (p {num(g.p_value, 2)}"
               f"{': the spread exceeds the fit errors' if g.spread_exceeds else ''})"
               if finite(g.chi2_reduced) else "")
        parts.append(f"{label} = {_v(rs[0])}: {g.count} replicates, mean n(k_c) = "
                     f"{pm(g.n_mean, g.n_se, 's⁻¹')} (ensemble s.e.; 95 %: "
                     f"± {num(g.n_half_width_95, 2)} = t_{g.count - 1} {num(g.t95, 3)} s.e.){chi}, "
                     f"λ_c = {pm(g.lambda_mean, g.lambda_error, 'mm')}")
    cap = "; ".join(parts) + ("." if parts else "")
    if replicated:
        cap += (" Grey dots: the replicates; a value's error bar is the s.e. of their spread "
                "(λ_c's with the spectrum's resolution in quadrature), the wide pale bar n(k_c)'s "
                "95 % interval, ± t_{N−1}(0.975) s.e., as `fingering ensemble` (`half_width_95`).")
    if skipped:
        cap += " No mode grew in: " + ", ".join(skipped) + " (dotted where no file of a value grew)."
    if paper:
        cap += f" Open diamonds: {paper_src}."
    return fig, cap.strip()


def _v(r):
    v = r.sweep_value
    return num(v) if finite(v) else (str(v) if v is not None else r.name)


def fig_sweep_growth(results, label, key=None):
    """A(k_c, t) of every file with its fit (Fig. 10)."""
    fig, axes = new_figure(width=8, height=5)
    ax = axes[0][0]
    cols = file_colours(len(results))
    drawn = []
    xs = _positions(results)[0]
    for i in sorted(range(len(results)), key=lambda j: xs[j]):  # legend in sweep order
        r, c = results[i], cols[i]  # one colour per file in every sweep figure
        ic = r.kc_index()
        if ic is None or not r.has("spectra/amplitude_mm"):
            continue
        A = r.ds("spectra/amplitude_mm")[ic]
        t = r.ds("spectra/time_s")
        m = ModeFit(r, ic)
        ok = np.isfinite(A) & (A > 0)
        ax.semilogy(t[ok], A[ok], "o", color=c, ms=3,
                    label=f"{label} = {_v(r)}: k_c = {num(m.k)} mm⁻¹, "
                          f"n = {pm(m.n, m.n_err, 's⁻¹')}")
        if all(finite(v) for v in (m.a0, m.n, m.t0, m.t1)):
            tt = np.linspace(m.t0, m.t1, 100)
            ax.semilogy(tt, m.a0 * np.exp(m.n * tt), "-", color=c, lw=2)
        drawn.append(r.name)
    if not drawn:
        plt_close(fig)
        raise Missing("no file of the sweep has a k_c whose growth could be drawn")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("amplitude A(k_c) (mm)")
    log_ticks(ax)
    ax.legend(fontsize=7.5, loc="upper left")
    fig.suptitle(f"sweep: growth of k_c in each file against time, by {label} (cf. Fig. 10)",
                 fontsize=11)
    return fig, (f"Markers: A(k_c, t) of each file; lines: its exponential fit over its window. "
                 f"{len(drawn)} of {len(results)} files had a k_c.")


def fig_sweep_dispersion(results, label, key=None):
    """Measured n(k) of every file, with each file's Eq. (8) fit (Fig. 8b)."""
    fig, axes = new_figure(width=8, height=5)
    ax = axes[0][0]
    cols = file_colours(len(results))
    drawn = 0
    for c, r in zip(cols, results):
        try:
            k, n, e = measured_dispersion(r)
        except Missing:
            continue
        if len(k) == 0:
            continue
        ax.errorbar(k, n, yerr=e, fmt="o", color=c, ms=5, capsize=3, label=f"{label} = {_v(r)}")
        ck = r.ds_opt("theory/curve_k_per_mm")
        cy = r.ds_opt("theory/curve_eq8_fit_n_per_s")
        if ck is not None and cy is not None and len(ck) == len(cy):
            ax.plot(ck, cy, "-", color=c, lw=1, alpha=0.8)
        drawn += 1
    if not drawn:
        plt_close(fig)
        raise Missing("no file of the sweep has measured n(k)")
    ax.set_xlabel("wavenumber k (mm⁻¹)")
    ax.set_ylabel("growth rate n (s⁻¹)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8)
    fig.suptitle(f"sweep: measured dispersion relations by {label} (cf. Fig. 8b)", fontsize=11)
    return fig, ("Markers: n(k) ± s.e. of the modes that grew in each file; lines: Eq. (8) with "
                 f"each file's fitted η. {drawn} of {len(results)} files had modes that grew.")


def plt_close(fig):
    plt.close(fig)


def file_colours(n):
    """Distinct colours for the files of a sweep (tab10, then viridis for long sweeps)."""
    if n <= 10:
        return [plt.get_cmap("tab10")(i) for i in range(n)]
    return [plt.get_cmap("viridis")(0.9 * i / (n - 1)) for i in range(n)]


def sweep_figures():
    return [
        ("sweep_kc", "n(k_c) and λ_c against the swept parameter (Figs. 7, 8a)", fig_sweep_kc),
        ("sweep_growth", "Growth of k_c across the sweep (Fig. 10)", fig_sweep_growth),
        ("sweep_dispersion", "Dispersion relations across the sweep (Fig. 8b)", fig_sweep_dispersion),
    ]
