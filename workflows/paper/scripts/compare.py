#!/usr/bin/python3
"""The paper beside the generator: paper_comparison.json and report/index.html (the workflow's
last rule; workflows/paper/Snakefile, docs/paper-reproduction.md).

Reads, relative to the working directory (the workflow's DIR): ensemble/<point>.json (`fingering
ensemble` over a point's replicates), results/<point>_seed<s>.json (each run's dumps summary),
results/images_base.json (the base run read by `fingering images`), report/<series>/ (one
`fingering report` per series) and the paper's values (data/paper/liu.json). Writes, each
through a temporary file renamed at the end:
  - paper_comparison.json: per figure, per point - x, the paper's value and uncertainty (and
    where it is printed), fingering's value with its ensemble standard error, and a verdict;
  - report/index.html: that table per figure, the series' figures beside it, links to the reports.

The verdict: `agrees within errors` when |fingering - paper| <= 2 sqrt(se_f^2 + se_p^2), se_f the
ensemble s.e. (the spread over seeds) or, with one replicate that grew, its fit s.e.; `differs`
otherwise; `no value` where no replicate grew. Fig. 12 (Y at onset against Y_c = 15.7 +- 1.98):
`meets the criterion` when Y at onset >= Y_c within 2 sigma, else `below Y_c`. Nothing here depends
on the machine or the time: a laptop and a cluster write the same file.
"""
import argparse
import glob
import html
import json
import math
import os
import sys
import tempfile


def fail(message):
    print(f"compare.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def mean_se(values):
    """Mean and the standard error of the spread (None for fewer than two values)."""
    v = [x for x in values if finite(x)]
    if not v:
        return None, None, 0
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, None, 1
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return m, sd / math.sqrt(len(v)), len(v)


class Point:
    """One point of the workflow: its ensemble and its replicates' summaries."""

    def __init__(self, pid, width, mu, e, seeds):
        self.pid, self.width, self.mu, self.e = pid, width, mu, e
        self.ensemble = load(os.path.join("ensemble", f"{pid}.json"))
        self.summaries = [load(os.path.join("results", f"{pid}_seed{s}.json")) for s in seeds]

    def ensemble_value(self, key, fit_key=None):
        """(value, s.e., what the s.e. is) of an ensemble quantity."""
        e = self.ensemble.get(key) or {}
        n = e.get("count", 0)
        if not n:
            return None, None, "no replicate grew"
        if n >= 2:
            return e.get("mean"), e.get("stderr"), f"ensemble s.e. of {n} replicates"
        grew = [r for r in self.ensemble.get("replicate_results", []) if r.get("grew")]
        fit = grew[0].get(fit_key) if grew and fit_key else None
        return e.get("mean"), fit, "fit s.e. (1 replicate)" if fit_key else "1 replicate"

    def summary_value(self, key, only_grown=False):
        values = [s.get(key) for s in self.summaries
                  if not only_grown or finite(s.get("growth_rate_per_s"))]
        m, se, n = mean_se(values)
        what = f"ensemble s.e. of {n} replicates" if n >= 2 else (
            "1 replicate" if n == 1 else "no value")
        return m, se, what


def verdict(f, f_se, p, p_se):
    if not finite(f):
        return "no value"
    sigma = math.hypot(f_se if finite(f_se) else 0.0, p_se if finite(p_se) else 0.0)
    if sigma == 0.0:
        return "agrees" if f == p else "differs (no error to compare within)"
    return "agrees within errors" if abs(f - p) <= 2.0 * sigma else "differs"


def entry(paper_point, x, f, f_se, what, reps, grew):
    p, p_se = paper_point["y"], paper_point.get("y_err")
    return {"x_name": paper_point["x_name"], "x": x, "quantity": paper_point["y_name"],
            "paper": p, "paper_uncertainty": p_se, "paper_source": paper_point["source"],
            "fingering": f if finite(f) else None, "fingering_se": f_se if finite(f_se) else None,
            "fingering_se_kind": what, "replicates": reps, "replicates_with_growth": grew,
            "verdict": verdict(f, f_se, p, p_se)}


QUANTITY = {  # paper y_name -> how fingering gives it
    "k_c_per_mm": ("ensemble", "k_c_per_mm", None),
    "lambda_c_mm": ("ensemble", "lambda_c_mm", None),
    "growth_rate_per_s": ("ensemble", "growth_rate_per_s", "growth_rate_stderr_per_s"),
    "onset_s": ("ensemble", "onset_s", "onset_stderr_s"),
    "solid_fraction_bulk": ("summary", "solid_fraction_bulk", False),
    "eta_from_lambda_pa_s": ("summary", "eta_from_lambda_pa_s", True),
}


def value_of(point, y_name):
    kind, key, extra = QUANTITY[y_name]
    if kind == "ensemble":
        f, se, what = point.ensemble_value(key, extra)
        if y_name == "lambda_c_mm" and finite(point.ensemble.get("lambda_c_error_mm")):
            se, what = point.ensemble["lambda_c_error_mm"], what + ", with the spectrum's resolution"
    else:
        f, se, what = point.summary_value(key, only_grown=extra)
    e = point.ensemble
    return f, se, what, e.get("replicates", len(point.summaries)), e.get("replicates_with_growth", 0)


def compare(paper, points, width_of):
    """The figures' entries: each paper point at the workflow point that stands for it."""
    by = {(p.width, p.mu, p.e): p for p in points.values()}
    wide = next((k for k, v in width_of.items() if v == 400), None)
    out = {}
    for fig, spec in paper["figures"].items():
        rows = []
        for pp in spec["points"]:
            if fig == "12":
                continue
            if pp["x_name"] == "box_width_mm":
                width = next((k for k, v in width_of.items() if v == pp["x"]), None)
                point = by.get((width, 0.3, 0.3))
            elif pp["x_name"] == "contact.friction":
                point = by.get((wide, pp["x"], 0.3))
            elif pp["x_name"] == "contact.restitution":
                point = by.get((wide, 0.3, pp["x"]))
            else:
                point = None
            if point is None:
                rows.append(entry(pp, pp["x"], None, None, "not run at this scale", 0, 0))
                continue
            rows.append(entry(pp, pp["x"], *value_of(point, pp["y_name"])))
        if fig == "12":
            yc = spec["points"][0]
            for pid, point in sorted(points.items()):
                f, se, what = point.summary_value("yield_at_onset", only_grown=True)
                row = entry(yc, pid, f, se, what, point.ensemble.get("replicates", 0),
                            point.ensemble.get("replicates_with_growth", 0))
                row["quantity"] = "yield_at_onset"
                if finite(f):
                    sigma = math.hypot(se if finite(se) else 0.0, yc["y_err"])
                    row["verdict"] = ("meets the criterion" if f >= yc["y"] - 2.0 * sigma
                                      else "below Y_c")
                rows.append(row)
        out[fig] = {"quantity": spec["quantity"], "points": rows}
    return out


def cross_check(base, seed):
    """The base run's first seed through both front ends: images on its rendered frames."""
    images = load(os.path.join("results", "images_base.json"))
    dumps = load(os.path.join("results", f"{base}_seed{seed}.json"))
    keys = ("k_c_per_mm", "growth_rate_per_s", "growth_rate_stderr_per_s", "onset_s")
    return {"run": f"{base}_seed{seed}", "dumps": {k: dumps.get(k) for k in keys},
            "images": {k: images.get(k) for k in keys}}


def write_atomic(path, text):
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(path)}.tmp-", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


# The series' figures beside each paper figure (report/<series>/figures/*, `fingering report`).
FIGURES = {"4": [("base", "*interface_spectra.png")], "5": [("base", "*growth_kc.png")],
           "7": [("width", "sweep_kc.png")], "8a": [("friction", "sweep_kc.png")],
           "10": [("restitution", "sweep_kc.png"), ("restitution", "sweep_growth.png")],
           "12": [("base", "*yield.png")], "B": [("base", "*pressure_profile.png")],
           "C1": [("base", "*void_fraction.png")]}


def fmt(v, se=None):
    if v is None:
        return "–"
    if not isinstance(v, (int, float)):
        return html.escape(str(v))
    if se is None:
        return f"{v:.4g}"
    return f"{v:.4g} ± {se:.2g}"


def page(result, report_dir):
    parts = ["<!doctype html><html><head><meta charset='utf-8'>",
             f"<title>The paper reproduced ({html.escape(result['scale'])})</title>",
             "<style>body{font-family:sans-serif;max-width:70em;margin:auto}"
             "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px}"
             ".agrees{background:#e6f4e6}.differs{background:#fbe9e9}img{max-width:100%}</style>",
             "</head><body>",
             f"<h1>Liu et al. beside fingering's generator — scale <code>{html.escape(result['scale'])}</code></h1>",
             f"<p>{html.escape(result['about'])}. Verdicts: {html.escape(result['verdict_rule'])}</p>",
             "<p>Reports: " + ", ".join(f"<a href='{s}/index.html'>{s}</a>"
                                       for s in ("base", "friction", "restitution", "width")) + "</p>"]
    for fig, spec in result["figures"].items():
        parts.append(f"<h2>Fig. {html.escape(fig)}: {html.escape(spec['quantity'])}</h2>")
        if spec["points"]:
            parts.append("<table><tr><th>x</th><th>quantity</th><th>paper</th><th>fingering</th>"
                         "<th>error</th><th>replicates (grew)</th><th>verdict</th><th>source</th></tr>")
            for r in spec["points"]:
                cls = "agrees" if r["verdict"].startswith(("agrees", "meets")) else "differs"
                parts.append(
                    f"<tr class='{cls}'><td>{fmt(r['x'])}</td><td>{html.escape(r['quantity'])}</td>"
                    f"<td>{fmt(r['paper'], r['paper_uncertainty'])}</td>"
                    f"<td>{fmt(r['fingering'], r['fingering_se'])}</td>"
                    f"<td>{html.escape(r['fingering_se_kind'])}</td>"
                    f"<td>{r['replicates']} ({r['replicates_with_growth']})</td>"
                    f"<td>{html.escape(r['verdict'])}</td><td>{html.escape(r['paper_source'])}</td></tr>")
            parts.append("</table>")
        for series, pattern in FIGURES.get(fig, []):
            for png in sorted(glob.glob(os.path.join(report_dir, series, "figures", pattern)))[:1]:
                rel = os.path.relpath(png, report_dir)
                parts.append(f"<p><img src='{html.escape(rel)}' alt='{html.escape(rel)}'></p>")
    c = result["cross_check"]
    parts.append("<h2>The two front ends on the base run</h2><table><tr><th></th>" +
                 "".join(f"<th>{k}</th>" for k in c["dumps"]) + "</tr>")
    for side in ("dumps", "images"):
        parts.append(f"<tr><td>{side}</td>" +
                     "".join(f"<td>{fmt(v)}</td>" for v in c[side].values()) + "</tr>")
    parts.append("</table></body></html>")
    return "\n".join(parts)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--paper", required=True)
    ap.add_argument("--scale", required=True)
    ap.add_argument("--about", default="")
    ap.add_argument("--base", required=True)
    ap.add_argument("--points", nargs="+", required=True, help="ID=WIDTH,MU,E")
    ap.add_argument("--widths", nargs="+", required=True, help="NAME=PAPER_MM")
    ap.add_argument("--seeds", nargs="+", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--html", required=True)
    a = ap.parse_args(argv)
    paper = load(a.paper)
    width_of = {}
    for w in a.widths:
        name, mm = w.split("=", 1)
        width_of[name] = float(mm)
    points = {}
    for spec in a.points:
        pid, rest = spec.split("=", 1)
        width, mu, e = rest.split(",")
        points[pid] = Point(pid, width, float(mu), float(e), a.seeds)
    result = {"format": "fingering-paper-comparison", "version": 1, "scale": a.scale,
              "about": a.about or f"scale {a.scale}: {len(points)} points x {len(a.seeds)} seeds",
              "paper": paper["paper"],
              "verdict_rule": "agrees within errors when |fingering - paper| <= 2 sqrt(se_f^2 + "
                              "se_p^2) (se_f: the ensemble s.e. over seeds, or one replicate's "
                              "fit s.e.); Fig. 12: Y at onset >= Y_c within 2 sigma",
              "figures": compare(paper, points, width_of),
              "cross_check": cross_check(a.base, a.seeds[0])}
    write_atomic(a.out, json.dumps(result, indent=1, sort_keys=False, allow_nan=False) + "\n")
    write_atomic(a.html, page(result, os.path.dirname(os.path.abspath(a.html))))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
