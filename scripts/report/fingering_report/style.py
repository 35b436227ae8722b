"""The report's figure style, shared by every kind's figures and the sweep figures: the Agg
backend, the colours used consistently (data black, exponential fit green as in the paper's
Fig. 5, plateau grey, onset red, fit window light green), the figure factory and its title."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

C_FIT = "#2ca02c"
C_ONSET = "#d62728"
C_PLATEAU = "#7f7f7f"
C_WINDOW = "#2ca02c"
C_INTERFACE = "#e8202a"
C_INTERFACE_MAP = "white"


def new_figure(ncols=1, nrows=1, width=8.0, height=4.8, **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), layout="constrained",
                             squeeze=False, **kw)
    return fig, axes


def title(fig, r, what):
    fig.suptitle(f"{r.name} ({r.kind}): {what}", fontsize=11)
