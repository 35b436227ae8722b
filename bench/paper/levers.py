#!/usr/bin/python3
"""Issue 20's lever study: what keeps the generator's paper bed from moving, one change at a time.

Each lever is a `fingering simulate` run of the same narrow copy of the `paper` preset (20 mm
wide, 300 mm domain), started from the same settled state (`--initial`, a snapshot of the
headroom run) with one setting changed. This script reads the finished runs and prints, per
run, the force balance and the interface's yield parameter:

  /usr/bin/python3 bench/paper/levers.py --bin build/ci/apps/fingering/fingering \
      RUN_DIR [RUN_DIR ...] [--from 0.5]

Columns (all averaged over the snapshots at t >= --from, i.e. over whole vibration periods:
the snapshots every 0.05 s fall on two opposite phases of the 10 Hz vibration, and the granular
pressure at the interface differs by ~2x between them, so only a mean over both is a number):
  gas/W      pressure drop inlet -> outlet over the bed's weight per area (1 = fully carried)
  light/W_L  pressure drop across 0..100 mm over the light layer's weight per area
  walls/W    mean normal force of the four side walls (log.csv) over the weight
  phi        bulk solid fraction (fingering dumps)
  P_i        granular pressure at the interface, Pa (fingering dumps, coarse-grained contacts)
  Y          the paper's yield parameter (Eq. 18) from that mean P_i with lambda_c = 66.7 mm,
             and its largest single-snapshot value (the low-pressure phase)
  top, light top   highest particle top and the light layer's 99th-percentile centre, mm
  v_rms      rms particle speed relative to the bed's mean velocity, m/s (granular agitation)
"""
import argparse
import csv
import os
import subprocess
import sys

import h5py
import numpy as np

LAMBDA_C_MM = 66.7  # the paper's Fig. 4, l_x = 200 mm


def dumps(binary, run):
    out = os.path.join(run, "levers-dumps.h5")
    if not os.path.exists(out):
        subprocess.run([binary, "dumps", os.path.join(run, "particles.h5"), "--lambda-c-mm",
                        str(LAMBDA_C_MM), "--out", out], check=True, stdout=subprocess.DEVNULL)
    with h5py.File(out, "r") as f:
        y = f["yield"]
        return {k: y[k][...] for k in ("time_s", "pressure_interface_pa", "yield_parameter",
                                       "solid_fraction_bulk", "tau_y_pa")}


def particles(run, t_from):
    rows = []
    with h5py.File(os.path.join(run, "particles.h5"), "r") as f:
        snaps = f["snapshots"]
        for key in sorted(snaps):
            s = snaps[key]
            t = float(s.attrs["time_s"])
            if t < t_from - 1e-9:
                continue
            lo, hi = s.attrs["box_lo_m"], s.attrs["box_hi_m"]
            area = (hi[0] - lo[0]) * (hi[1] - lo[1])
            z = s["position"][:, 2]
            r = s["radius"][...]
            m = s["mass"][...]
            typ = s["type"][...]
            v = s["velocity"][...]
            light = typ == typ.min()
            p = s["gas/pressure"][...].mean(axis=(1, 2))  # per z cell
            nz = p.size
            dz = (hi[2] - lo[2]) / nz
            zc = lo[2] + (np.arange(nz) + 0.5) * dz
            g = 9.81
            w_pa = m.sum() * g / area
            wl_pa = m[light].sum() * g / area
            # Inlet pressure: the first cell's, extrapolated half a cell down; outlet: the top cell's.
            p_in = p[0] + 0.5 * (p[0] - p[1])
            i100 = int(np.searchsorted(zc, 0.1))
            rows.append({
                "t": t,
                "gas": (p_in - p[-1]) / w_pa,
                "light": (p_in - p[i100]) / wl_pa,
                "top": 1e3 * float((z + r).max()),
                "light_top": 1e3 * float(np.percentile(z[light], 99)),
                "v_rms": float(np.sqrt(((v - v.mean(axis=0)) ** 2).sum(axis=1).mean())),
                "weight_n": m.sum() * g,
            })
    return rows


def walls(run, t_from, weight_n):
    with open(os.path.join(run, "log.csv")) as f:
        rows = [r for r in csv.DictReader(f) if float(r["time_s"]) >= t_from - 1e-9]
    cols = ("x_lo_fx_n", "x_hi_fx_n", "y_lo_fy_n", "y_hi_fy_n")
    return float(np.mean([sum(abs(float(r[c])) for c in cols) for r in rows])) / weight_n


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True, help="the fingering executable")
    ap.add_argument("--from", dest="t_from", type=float, default=0.5,
                    help="average over snapshots at t >= this, s (default 0.5)")
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    head = ("run", "t_end", "gas/W", "light/W_L", "walls/W", "phi", "P_i Pa", "Y(mean P)",
            "Y max", "top mm", "light top", "v_rms")
    print(" | ".join(head))
    print(" | ".join("---" for _ in head))
    for run in a.runs:
        d = dumps(a.bin, run)
        keep = d["time_s"] >= a.t_from - 1e-9
        rows = particles(run, a.t_from)
        w = walls(run, a.t_from, rows[0]["weight_n"])
        p_mean = float(d["pressure_interface_pa"][keep].mean())
        # Y = (drho g phi lambda) / tau_y with tau_y = mu_s P: the same Y the dumps computed
        # per snapshot, recomputed from the period-mean pressure (Y scales as 1/P at fixed phi).
        y_snap = d["yield_parameter"][keep]
        p_snap = d["pressure_interface_pa"][keep]
        y_mean = float(np.mean(y_snap * p_snap) / p_mean)
        mean = lambda k: float(np.mean([r[k] for r in rows]))
        print(" | ".join([
            os.path.basename(os.path.normpath(run)), f"{d['time_s'][-1]:.2f}",
            f"{mean('gas'):.3f}", f"{mean('light'):.3f}", f"{w:.2f}",
            f"{float(d['solid_fraction_bulk'][keep].mean()):.3f}", f"{p_mean:.0f}",
            f"{y_mean:.1f}", f"{float(y_snap.max()):.1f}", f"{mean('top'):.1f}",
            f"{mean('light_top'):.1f}", f"{mean('v_rms'):.3f}"]))


if __name__ == "__main__":
    sys.exit(main())
