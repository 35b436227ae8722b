"""The report's figure style, shared by every kind's figures and the sweep figures: the Agg
backend, the colours used consistently (data black, exponential fit green as in the paper's
Fig. 5, plateau grey, onset red, fit window light green), the two styles (`--style paper`:
serif text, no grid, ticks inside, for a printed page at 300 dpi; `--style screen`: the HTML
page's sans-serif with a light grid), the figure factory, the title (what the figure shows; the
file it comes from goes in the caption) and readable log axes."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import ticker  # noqa: E402

C_FIT = "#2ca02c"
C_ONSET = "#d62728"
C_PLATEAU = "#7f7f7f"
C_WINDOW = "#2ca02c"
C_INTERFACE = "#e8202a"
C_INTERFACE_MAP = "white"
C_TRUTH = "#9467bd"

# Reproducible SVGs (no random ids, no date) with text as paths: no font needed to view them.
_COMMON = {"svg.hashsalt": "fingering-report", "svg.fonttype": "path", "font.size": 9.5}
STYLES = {
    "paper": {**_COMMON, "font.family": "serif", "font.serif": ["DejaVu Serif"],
              "mathtext.fontset": "dejavuserif", "axes.grid": False, "xtick.direction": "in",
              "ytick.direction": "in", "xtick.top": True, "ytick.right": True,
              "axes.linewidth": 0.8, "lines.linewidth": 1.2, "legend.framealpha": 0.9},
    "screen": {**_COMMON, "font.family": "sans-serif", "axes.grid": True, "grid.alpha": 0.25},
}
DEFAULT_DPI = {"paper": 300, "screen": 110}


def apply(style):
    """Sets the rcParams of `style` (a key of STYLES) for every figure drawn afterwards."""
    matplotlib.rcParams.update({k: v for k, v in matplotlib.rcParamsDefault.items()
                                if k != "backend"})
    matplotlib.rcParams.update(STYLES[style])


def new_figure(ncols=1, nrows=1, width=8.0, height=4.8, **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), layout="constrained",
                             squeeze=False, **kw)
    return fig, axes


def title(fig, r, what):
    """The figure's title says what it shows, never the file (the caption names the file: a
    figure goes into a paper under its own caption)."""
    fig.suptitle(what[:1].upper() + what[1:], fontsize=11)


def tick_text(v):
    """A log axis' tick label as a plain number: 0.01, 0.3, 1, 20, 300; powers of ten beyond
    10^±4 as 10ⁿ. Never 3×10⁰."""
    if v <= 0 or not math.isfinite(v):
        return ""
    e = math.floor(math.log10(v) + 1e-9)
    if -4 <= e <= 4:
        return format(v, ".3g")
    m = v / 10 ** e
    sup = str(e).translate(str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻"))
    return f"10{sup}" if abs(m - 1) < 1e-6 else f"{format(m, '.2g')}×10{sup}"


def log_ticks(ax, axis="y"):
    """Readable ticks on a log axis: decades labelled as plain numbers; when the axis spans less
    than about two decades, the 2 and 5 of each decade labelled as well (so a short axis still
    has labels), and the other minor ticks unlabelled."""
    a = ax.yaxis if axis == "y" else ax.xaxis
    lo, hi = ax.get_ylim() if axis == "y" else ax.get_xlim()
    span = math.log10(hi / lo) if lo > 0 and hi > lo else 10.0
    a.set_major_locator(ticker.LogLocator(base=10, numticks=12))
    a.set_major_formatter(ticker.FuncFormatter(lambda v, _pos: tick_text(v)))
    a.set_minor_locator(ticker.LogLocator(base=10, subs=tuple(range(2, 10)), numticks=12))
    labelled = (2.0, 5.0) if span < 2.2 else ()

    def minor(v, _pos):
        if v <= 0:
            return ""
        m = v / 10 ** math.floor(math.log10(v) + 1e-9)
        return tick_text(v) if any(abs(m - s) < 1e-6 for s in labelled) else ""

    a.set_minor_formatter(ticker.FuncFormatter(minor))
