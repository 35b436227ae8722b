"""Number formatting shared by the HTML tables, the figure captions and the PDF title page.

One rule everywhere, so a reader (and the tests) can find the summary's numbers in the report:
a value alone is printed with 4 significant digits (`format(x, ".4g")`, never the float's full
repr such as 0.30000000000000004); a value with a standard error is rounded to the error's
precision: the error to 2 significant digits and the value to the same decimal place
(`1.699 ± 0.042`, `(3.10 ± 0.25)×10⁻⁶`); a missing value (null in summary.json, NaN in
results.h5) is "n/a".
"""
import math

from .results import finite

NA = "n/a"
SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def num(x, digits=4):
    """4 significant digits (integers in full), or n/a."""
    if isinstance(x, int) and not isinstance(x, bool):
        return str(x)
    return format(float(x), f".{digits}g") if finite(x) else NA


def err(x, digits=2):
    return format(float(x), f".{digits}g") if finite(x) else NA


def round_to_error(value, error, digits=2):
    """(value text, error text, exponent) with the error rounded to `digits` significant digits
    and the value to the same decimal place; exponent is the power of ten factored out of both
    (0 when the numbers read well without one: the last digit at 10^-4 or above and the value
    below 10^6)."""
    value, error = float(value), abs(float(error))
    # Round the error first: 0.0996 to 2 digits is 0.10, whose last digit is at 10^-2, not 10^-3.
    e = float(format(error, f".{digits - 1}e"))
    last = math.floor(math.log10(e)) - (digits - 1)  # the decimal place of the last digit kept
    top = math.floor(math.log10(max(abs(value), e)))  # the leading digit of the larger number
    exponent = top if (last < -4 or top >= 6) and top != 0 else 0
    if exponent:
        last -= exponent
        value, e = value / 10 ** exponent, e / 10 ** exponent
    decimals = max(0, -last)
    v = round(value, -last) if last > 0 else value
    e = round(e, -last) if last > 0 else e
    vt = format(v, f".{decimals}f")
    if vt.lstrip("-").strip("0.") == "":  # -0.00 -> 0.00
        vt = vt.lstrip("-")
    return vt, format(e, f".{decimals}f"), exponent


def pm(value, error, unit="", digits=2):
    """'1.699 ± 0.042 s⁻¹': the value rounded to its error's precision (or n/a)."""
    if not finite(value):
        return NA
    u = f" {unit}" if unit else ""
    if not finite(error) or float(error) == 0:
        return f"{num(value)}{u}"
    vt, et, exponent = round_to_error(value, error, digits)
    if exponent:
        return f"({vt} ± {et})×10{str(exponent).translate(SUPERSCRIPT)}{u}"
    return f"{vt} ± {et}{u}"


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


def value_text(v):
    """A value from metadata (a swept value, a FILE:VALUE): numbers to 4 significant digits."""
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, (int, float)):
        return num(v)
    return str(v)
