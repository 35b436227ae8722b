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


def chi2(x):
    return f" (χ²/dof {num(x, 3)})" if finite(x) else ""
