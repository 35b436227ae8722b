"""Builds the report folder: figures (PNG + SVG), index.html (self-contained) and report.pdf."""
import base64
import datetime
import html
import io
import json
import os
import re
import shutil
import sys
import tempfile
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402

import check_deps  # noqa: E402  (scripts/report, on sys.path: make_report.py puts it there)
from . import dumps, fluidisation, formatting as numbers, images, style, sweep  # noqa: E402
from .results import InputError, Missing, open_results, split_file_value  # noqa: E402

# One module per result kind, each with per_file_figures(r), summary_rows(r) and key_numbers(r);
# the builder dispatches on the file's kind and no kind module imports another kind's.
KINDS = {"images": images, "dumps": dumps, "fluidisation": fluidisation}


def kind_of(r):
    """The module for r's kind (open_results accepts only these kinds)."""
    return KINDS[r.kind]

MARKER = ".fingering-report"  # marks a folder this script wrote (so --force may replace it)
VECTOR_FORMATS = ("svg", "pdf", "eps")
HTML_DPI = 110  # the resolution of the figures embedded in index.html (the files keep --dpi)


# ---- output folder --------------------------------------------------------------------------

def check_out(out, force):
    """Refuses to overwrite what it should not; returns the absolute target."""
    out = os.path.abspath(out)
    parent = os.path.dirname(out)
    if not os.path.isdir(parent):
        raise InputError(f"--out {out}: the folder {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise InputError(f"--out {out}: cannot write in {parent} (permission denied)")
    if os.path.lexists(out):
        if not os.path.isdir(out) or os.path.islink(out):
            raise InputError(f"--out {out}: exists and is not a folder")
        entries = os.listdir(out)
        if entries and MARKER not in entries:
            raise InputError(f"--out {out}: exists, is not empty and is not a fingering report; "
                             "not replacing it (choose another folder)")
        if entries and not force:
            raise InputError(f"--out {out}: already holds a report; pass --force to replace it")
    return out


# Set by make_report.py's SIGTERM/SIGINT handler. The exception the handler raises can be
# swallowed when the signal lands inside a finalizer or an import ("Exception ignored in ..."),
# so the commit checks this too: a stopped report is never renamed into place.
STOP = {"signal": 0}


def commit(tmp, out):
    """Renames the finished temporary folder onto `out` (replacing an old report)."""
    if STOP["signal"]:
        raise KeyboardInterrupt()
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)
    old = None
    if os.path.isdir(out):
        if os.listdir(out):
            old = tempfile.mkdtemp(prefix=f".{os.path.basename(out)}.old-", dir=os.path.dirname(out))
            os.rmdir(old)
            os.rename(out, old)
        else:
            os.rmdir(out)
    os.rename(tmp, out)
    if old:
        shutil.rmtree(old, ignore_errors=True)


# ---- figures --------------------------------------------------------------------------------

class Figure:
    def __init__(self, name, heading, caption=None, missing=None, error=None, files=None, png=None):
        self.name = name
        self.heading = heading
        self.caption = caption
        self.missing = missing  # why it was not drawn (Missing)
        self.error = error  # a failure in the scripts (shown, and reported on stderr)
        self.files = files or []
        self.png = png


class Output:
    """How figures are written: PNG resolution (dots per inch, also recorded in the PNG's pHYs
    chunk) and the vector formats beside each PNG."""

    def __init__(self, dpi, vector):
        self.dpi = dpi
        self.vector = vector


def one_line(text):
    """A message on one line: an exception's text (h5py, numpy and matplotlib put newlines and
    indented detail into theirs) with its runs of white space made single spaces."""
    return " ".join(str(text).split())


def one_line_warnings(message, category, filename, lineno, file=None, line=None):
    """warnings.showwarning that prints one line, "warning: Category: text" (Python's own prints
    the file and line, then the source line below it: two lines per numpy RuntimeWarning)."""
    print(f"warning: {category.__name__}: {one_line(message)}", file=file or sys.stderr)


def render(name, heading, make, outdir, pdf, strict, log, output, source=None):
    """Calls make() -> (fig, caption); saves the PNG, the vector files and a PDF page. `source`
    (the results file's name) goes into the caption and the PDF page's footer, not the title."""
    try:
        fig, caption = make()
    except Missing as e:
        return Figure(name, heading, missing=str(e))
    except Exception as e:  # a bug or an unforeseen file: visible note, not a traceback
        if strict:
            raise
        log(f"warning: figure {name} failed: {type(e).__name__}: {one_line(e)}")
        plt.close("all")
        return Figure(name, heading, error=f"{type(e).__name__}: {e}")
    try:
        png = os.path.join(outdir, "figures", name + ".png")
        fig.savefig(png, dpi=output.dpi, metadata={"Software": "fingering report"})
        # The layout is settled now; keeping it saves a third of the time per figure.
        fig.set_layout_engine("none")
        files = ["figures/" + name + ".png"]
        for ext in output.vector:
            meta = {"Creator": "fingering report"}
            meta.update({"Date": None} if ext == "svg" else
                        {"CreationDate": None} if ext == "pdf" else {})
            fig.savefig(os.path.join(outdir, "figures", f"{name}.{ext}"),
                        metadata=meta if ext != "eps" else None)
            files.append(f"figures/{name}.{ext}")
        footer = fig.text(0.995, 0.002, source, fontsize=6, color="0.4", ha="right",
                          va="bottom") if source else None
        pdf.savefig(fig)  # report.pdf's pages name their file (the figure files do not)
        if footer is not None:
            footer.remove()
        if output.dpi > HTML_DPI:
            # index.html embeds a screen copy: a page of 300-dpi figures would weigh megabytes.
            buf = io.BytesIO()
            fig.savefig(buf, format="png", dpi=HTML_DPI, metadata={"Software": "fingering report"})
            data = buf.getvalue()
        else:
            with open(png, "rb") as f:
                data = f.read()
    finally:
        plt.close(fig)
    if source:
        caption = f"File {source}. {caption}"
    return Figure(name, heading, caption=caption, png=data, files=files)


def sweep_text(v):
    if v is None:
        return "n/a"
    return numbers.num(v) if numbers.finite(v) else str(v)


def safe(text):
    return re.sub(r"[^A-Za-z0-9_-]+", "_", text).strip("_") or "results"


def text_page(pdf, title_text, lines):
    """A PDF page of text (the numbers), split over pages when long."""
    per_page = 48
    for start in range(0, max(len(lines), 1), per_page):
        fig = plt.figure(figsize=(8.27, 11.69))
        fig.text(0.07, 0.95, title_text, fontsize=13, weight="bold", va="top")
        y = 0.91
        for line in lines[start:start + per_page]:
            fig.text(0.07, y, line[:110], fontsize=8.5, va="top", family="DejaVu Sans")
            y -= 0.0178
        pdf.savefig(fig)
        plt.close(fig)


# ---- HTML -----------------------------------------------------------------------------------

CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;max-width:1200px;margin:1.5em auto;
padding:0 1em;color:#222;line-height:1.4}
h1{margin-bottom:.2em} h2{border-bottom:2px solid #ccc;padding-bottom:.2em;margin-top:2em}
h3{margin-top:1.5em}
table{border-collapse:collapse;margin:.6em 0;font-size:.93em}
td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left;vertical-align:top}
th{background:#f3f3f3} td.num{font-variant-numeric:tabular-nums;white-space:nowrap}
figure{margin:1em 0 2em 0} figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.92em;color:#333;margin-top:.3em} .key{font-weight:600}
.note{background:#fff4d6;border-left:4px solid #e0a800;padding:.5em .8em;margin:.6em 0}
.error{background:#fde2e1;border-left:4px solid #d62728;padding:.5em .8em;margin:.6em 0}
.files a{margin-right:.8em;font-size:.85em} code,pre{font-size:.85em;background:#f6f6f6}
pre{padding:.5em;overflow-x:auto;white-space:pre-wrap}
"""


def esc(x):
    return html.escape(str(x), quote=True)


def html_table(rows, header=None, cls="num"):
    out = ["<table>"]
    if header:
        out.append("<tr>" + "".join(f"<th>{esc(h)}</th>" for h in header) + "</tr>")
    for row in rows:
        out.append("<tr>" + "".join(
            f"<th>{esc(c)}</th>" if j == 0 and header is None
            else f'<td class="{cls if len(str(c)) < 40 else "text"}">{esc(c)}</td>'
            for j, c in enumerate(row)) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def html_figure(fig, key_numbers):
    if fig.missing:
        return (f'<div class="note missing" data-figure="{esc(fig.name)}"><b>{esc(fig.heading)}: '
                f"not drawn.</b> {esc(fig.missing)}</div>")
    if fig.error:
        return (f'<div class="error" data-figure="{esc(fig.name)}"><b>{esc(fig.heading)}: figure '
                f"failed</b> ({esc(fig.error)}). Please report this with the results file.</div>")
    b64 = base64.b64encode(fig.png).decode("ascii")
    links = " ".join(f'<a href="{esc(f)}">{esc(os.path.splitext(f)[1][1:].upper())}</a>'
                     for f in fig.files)
    key = f'<span class="key">{esc(key_numbers)}.</span> ' if key_numbers else ""
    return (f'<figure id="{esc(fig.name)}" data-file="{esc(fig.files[0])}">'
            f'<img alt="{esc(fig.heading)}" src="data:image/png;base64,{b64}">'
            f"<figcaption><b>{esc(fig.heading)}.</b> {key}{esc(fig.caption)} "
            f'<span class="files">{links}</span></figcaption></figure>')


def modes_table(r):
    modes = r.s("modes") or []
    if not modes:
        return ""
    rows = [[numbers.num(m.get("k_per_mm")),
             numbers.num(1 / m["k_per_mm"])
             if numbers.finite(m.get("k_per_mm")) and m["k_per_mm"] else "n/a",
             numbers.pm(m.get("growth_rate_per_s"), m.get("growth_rate_stderr_per_s")),
             numbers.window(m.get("fit_window_s")), numbers.num(m.get("onset_s"))] for m in modes]
    return ("<h4>Modes that grew</h4>" + html_table(
        rows, header=["k (mm⁻¹)", "λ (mm)", "n ± s.e. (s⁻¹)", "fit window", "onset (s)"]))


def overview(results):
    header = ["file", "kind", "k_c (mm⁻¹)", "λ_c (mm)", "n(k_c) ± s.e. (s⁻¹)", "fit window",
              "onset (s)", "η Eq. 12 (Pa·s)", "η Eq. 8 fit (Pa·s)", "Y at onset", "bulk φ"]
    rows = []
    for r in results:
        s = r.summary
        rows.append([r.name, r.kind, numbers.num(s.get("k_c_per_mm")), numbers.num(s.get("lambda_c_mm")),
                     numbers.pm(s.get("growth_rate_per_s"), s.get("growth_rate_stderr_per_s")),
                     numbers.window(s.get("fit_window_s")), numbers.num(s.get("onset_s")),
                     numbers.num(s.get("eta_from_lambda_pa_s")),
                     numbers.num(s.get("eta_from_dispersion_fit_pa_s")),
                     numbers.num(s.get("yield_at_onset")) if r.kind == "dumps" else "–",
                     numbers.num(s.get("solid_fraction_bulk")) if r.kind == "dumps" else "–"])
    return html_table(rows, header=header)


def file_section(r, figs):
    out = [f'<section id="file-{esc(r.id)}"><h2>{esc(r.name)} <small>({esc(r.kind)})</small></h2>']
    prov = [["file", r.abspath], ["kind", r.kind],
            ["written by", f"fingering {r.root_attr('toolkit_version', '?')} at "
                           f"{r.root_attr('created_utc', '?')}"],
            ["command line", r.root_attr("command_line", "n/a")]]
    if r.sweep_value is not None:
        prov.append(["swept value",
                     f"{numbers.value_text(r.sweep_value)} (from {r.sweep_source})"])
    out.append(html_table(prov, cls="text"))
    for n in r.notes:
        out.append(f'<div class="note">{esc(r.name)}: {esc(n)}</div>')
    # The paper's puzzle (docs/theory.md): Eq. (8) cannot give the measured rate for any eta.
    puzzle = r.summary.get("note") if isinstance(r.summary, dict) else None
    if puzzle:
        out.append(f'<div class="note puzzle"><b>Theory vs measurement:</b> {esc(puzzle)}</div>')
    out.append("<h3>Numbers (summary)</h3>")
    out.append(html_table(kind_of(r).summary_rows(r)))
    out.append(modes_table(r))
    out.append("<h3>Figures</h3>")
    key = kind_of(r).key_numbers(r)
    out += [html_figure(f, key) for f in figs]
    out.append("<details><summary>parameters_json (every effective option)</summary><pre>"
               + esc(json.dumps(r.parameters, indent=1, sort_keys=True)) + "</pre></details>")
    out.append("</section>")
    return "\n".join(out)


def page(title, body):
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{esc(title)}"
            f"</title><style>{CSS}</style></head><body>\n{body}\n</body></html>\n")


# ---- the report -----------------------------------------------------------------------------

def output_of(args):
    """The figures' PNG resolution and vector formats from --dpi, --style and --vector."""
    dpi = args.dpi if args.dpi is not None else style.DEFAULT_DPI[args.style]
    if not 20 <= dpi <= 2400:
        raise InputError(f"--dpi {dpi}: expected 20 to 2400 dots per inch")
    vector = [] if args.vector == "none" else [v for v in args.vector.split(",") if v]
    for v in vector:
        if v not in VECTOR_FORMATS:
            raise InputError(f"--vector {args.vector}: expected a comma list of "
                             f"{', '.join(VECTOR_FORMATS)}, or none")
    return Output(dpi, vector)


def make_report(args):
    log = (lambda m: None) if args.quiet else (lambda m: print(m, file=sys.stderr))
    output = output_of(args)
    style.apply(args.style)
    warn = lambda m: print(m, file=sys.stderr)  # noqa: E731
    warnings.showwarning = one_line_warnings
    # 1. Validate every input and the output folder before writing anything.
    pairs = [split_file_value(a) for a in args.results]
    results = []
    try:
        for path, _ in pairs:
            results.append(open_results(path))
            results[-1].frames_roots = list(args.frames_root)
        out = check_out(args.out, args.force)
        for i, r in enumerate(results):
            r.id = f"{i + 1:02d}_{safe(os.path.splitext(r.name)[0])}"
        label = args.sweep_label or args.sweep_key or "results file"
        overrides = [v for _, v in pairs]
        global_notes = sweep.assign(results, args.sweep_key, overrides)
        is_sweep, why_not = sweep.forms_sweep(results, args.sweep_key, overrides)
        if why_not:
            global_notes.append(why_not)
        # 2. Build in a temporary folder beside the target.
        tmp = tempfile.mkdtemp(prefix=f".{os.path.basename(out)}.tmp-", dir=os.path.dirname(out))
        try:
            os.mkdir(os.path.join(tmp, "figures"))
            check_deps.test_pause("report")  # the signal tests stop us here (check_deps.py)
            sections, sweep_figs, all_figs = [], [], []
            with PdfPages(os.path.join(tmp, "report.pdf"), metadata={
                    "Title": args.title, "Creator": "fingering report", "CreationDate": None}) as pdf:
                lines = []
                for r in results:
                    lines.append(f"{r.name} ({r.kind}): {r.abspath}")
                    lines += [f"    {k}: {v}" for k, v in kind_of(r).summary_rows(r)]
                    lines += [f"    NOTE: {n}" for n in r.notes]
                    lines.append("")
                lines += [f"NOTE: {n}" for n in global_notes]
                text_page(pdf, args.title, lines)
                if is_sweep:
                    for name, heading, fn in sweep.sweep_figures():
                        log(f"report: sweep figure {name}")
                        f = render(name, heading, lambda fn=fn: fn(results, label, args.sweep_key), tmp, pdf,
                                   args.strict, log, output)
                        sweep_figs.append(f)
                for r in results:
                    log(f"report: {r.path}")
                    figs = []
                    for name, heading, fn in kind_of(r).per_file_figures(r):
                        figs.append(render(f"{r.id}_{name}", heading, lambda fn=fn: fn(r), tmp, pdf,
                                           args.strict, log, output, r.label()))
                    all_figs += figs
                    sections.append(file_section(r, figs))
            all_figs += sweep_figs
            # 3. index.html
            now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
            body = [f"<h1>{esc(args.title)}</h1>",
                    f"<p>{len(results)} results file(s), written {esc(now)}. Figures are embedded; "
                    "the PNG/SVG links point to the files in <code>figures/</code>, and "
                    '<a href="report.pdf">report.pdf</a> holds every figure.</p>']
            body += [f'<div class="note">{esc(n)}</div>' for n in global_notes]
            body.append("<h2>Overview</h2>" + overview(results))
            if sweep_figs:
                body.append(f"<h2>Sweep over {esc(label)}</h2>")
                srows = [[r.name, sweep_text(r.sweep_value),
                          r.sweep_source or "–"] for r in results]
                body.append(html_table(srows, header=["file", f"swept value ({label})", "value from"],
                                       cls="text"))
                body += [html_figure(f, None) for f in sweep_figs]
            body += sections
            with open(os.path.join(tmp, "index.html"), "w", encoding="utf-8") as fh:
                fh.write(page(args.title, "\n".join(body)))
            with open(os.path.join(tmp, MARKER), "w", encoding="utf-8") as fh:
                json.dump({"inputs": [r.abspath for r in results],
                           "figures": [p for f in all_figs for p in f.files]}, fh, indent=1)
            # One warning line for all failed figures, with the first reason (each figure's
            # own line is progress: shown without --quiet); the report holds every note.
            failed = [f for f in all_figs if f.error]
            if failed:
                warn(f"warning: {len(failed)} figure(s) failed: "
                     f"{', '.join(f.name for f in failed)} (first: {one_line(failed[0].error)}; "
                     "notes in the report)")
            commit(tmp, out)
            tmp = None
        finally:
            if tmp and os.path.isdir(tmp):
                shutil.rmtree(tmp, ignore_errors=True)
    finally:
        for r in results:
            r.close()
    return os.path.join(out, "index.html")
