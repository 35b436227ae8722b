"""Number formatting shared by the HTML tables, the figure captions and the PDF title page.

One rule everywhere, so a reader (and the tests) can find the summary's numbers in the report:
every value is printed with 4 significant digits (`format(x, ".4g")`), a standard error with 2
(`format(e, ".2g")`), a missing value (null in summary.json, NaN in results.h5) as "n/a".
"""
from .results import finite

NA = "n/a"


def num(x, digits=4):
    """4 significant digits (integers in full), or n/a."""
    if isinstance(x, int) and not isinstance(x, bool):
        return str(x)
    return format(float(x), f".{digits}g") if finite(x) else NA


def err(x, digits=2):
    return format(float(x), f".{digits}g") if finite(x) else NA


def pm(value, error, unit="", digits=2):
    """'1.699 ± 0.0042 s⁻¹' (or n/a)."""
    if not finite(value):
        return NA
    u = f" {unit}" if unit else ""
    if not finite(error):
        return f"{num(value)}{u}"
    return f"{num(value)} ± {err(error, digits)}{u}"


def with_unit(x, unit):
    return f"{num(x)} {unit}" if finite(x) else NA


def window(w, unit="s"):
    """[t0, t1] -> '3.2–6 s'."""
    if isinstance(w, (list, tuple)) and len(w) == 2 and finite(w[0]) and finite(w[1]):
        return f"{num(w[0])}–{num(w[1])} {unit}"
    return NA


def yes_no(v):
    if v is None:
        return NA
    return "yes" if v else "no"


def summary_rows(r):
    """(label, text) rows of the key numbers of one results file (its summary.json)."""
    if r.kind == "fluidisation":
        from . import fluidisation  # noqa: PLC0415 (it imports this module)
        return fluidisation.summary_rows(r)
    s = r.summary
    rows = [
        ("kind", r.kind),
        ("frames" if r.kind != "dumps" else "snapshots",
         num(s.get("frames") if r.kind != "dumps" else s.get("snapshots", s.get("frames")))),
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
    if r.kind == "images":
        rows += [("input", s.get("input") or NA),
                 ("skipped frames", num(s.get("skipped_frames"))),
                 ("frames with overhangs", num(s.get("frames_with_overhangs")))]
    if r.kind == "dumps":
        rows += [("bulk solid fraction φ", num(s.get("solid_fraction_bulk"))),
                 ("Y at onset (Eq. 18)", num(s.get("yield_at_onset"))),
                 ("critical Y_c", pm(s.get("Y_c"), s.get("Y_c_error"), digits=4)),
                 ("λ_c used for Y", with_unit(s.get("lambda_c_for_yield_mm"), "mm")),
                 ("yield note", s.get("yield_note") or "")]
    if s.get("note"):
        rows.append(("note", s.get("note")))
    return rows


def chi2(x):
    return f" (χ²/dof {num(x, 3)})" if finite(x) else ""


def key_numbers(r):
    """The one-line caption part every figure of a file carries: k_c, n ± err, onset, both η."""
    if r.kind == "fluidisation":
        from . import fluidisation  # noqa: PLC0415 (it imports this module)
        return fluidisation.key_numbers(r)
    s = r.summary
    if not finite(s.get("k_c_per_mm")):
        return "no mode grew: no k_c, no growth rate, no onset, no viscosity" + (
            f" ({s['note']})" if s.get("note") else "")
    parts = [f"k_c = {num(s['k_c_per_mm'])} mm⁻¹ (λ_c = {num(s.get('lambda_c_mm'))} mm)",
             f"n(k_c) = {pm(s.get('growth_rate_per_s'), s.get('growth_rate_stderr_per_s'), 's⁻¹')}"
             f" on {window(s.get('fit_window_s'))}",
             f"onset {with_unit(s.get('onset_s'), 's')}",
             f"η = {with_unit(s.get('eta_from_lambda_pa_s'), 'Pa·s')} (Eq. 12) / "
             f"{with_unit(s.get('eta_from_dispersion_fit_pa_s'), 'Pa·s')} (Eq. 8 fit)"]
    if r.kind == "dumps":
        parts.append(f"Y at onset {num(s.get('yield_at_onset'))}, bulk φ "
                     f"{num(s.get('solid_fraction_bulk'))}")
    return "; ".join(parts)
