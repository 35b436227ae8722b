#!/usr/bin/python3
"""The `fingering images` pipeline written the way a researcher would, with OpenCV, NumPy and
SciPy, as the peer of bench/images/run.sh (Debian: python3-opencv python3-numpy python3-scipy).

    /usr/bin/python3 bench/images/pipeline.py /tmp/bench_frames --px-per-mm 5 --fps 50 \
        --roi 4,0,1016,1024 [--processes 2]

Per frame: cv2.imread(IMREAD_UNCHANGED) (colour -> grey), crop to the ROI, cut wall_px columns
at each wall, Otsu threshold (cv2.threshold on 8-bit, a NumPy histogram Otsu on 16-bit), and per
column the first heavy -> light change scanning down (the paper's rule; heavy = bright on top);
z = (H - r) / px_per_mm with r the first light row. Then np.fft.rfft of z(x) - mean over the
analysed columns, amplitudes A_m(t) = 2 |Z_m| / N, and scipy.optimize.curve_fit of
A = a exp(n t) for the dominant modes (largest final amplitude), fitted while
2 * plateau < A < 0.4 * wavelength (the paper's linear-regime bound).

--processes 1 (default) is the plain script; --processes N maps the per-frame part over a
multiprocessing Pool(N). Prints one machine-readable line:
    pipeline frames=500 processes=1 seconds=12.3 fps=40.6 dominant_m=3 n_per_s=1.70
"""
import argparse
import multiprocessing
import os
import sys
import time

import cv2
import numpy as np
from scipy.optimize import curve_fit

IMAGE_EXT = (".png", ".tif", ".tiff", ".jpg", ".jpeg", ".bmp")


def otsu16(region):
    """Otsu on a 65536-bin histogram (cv2.threshold's Otsu accepts 8-bit only)."""
    hist = np.bincount(region.ravel(), minlength=65536).astype(np.float64)
    levels = np.arange(hist.size, dtype=np.float64)
    w0 = np.cumsum(hist)
    m0 = np.cumsum(hist * levels)
    total, mtotal = w0[-1], m0[-1]
    w1 = total - w0
    with np.errstate(divide="ignore", invalid="ignore"):
        between = (mtotal * w0 / total - m0) ** 2 / (w0 * w1)
    return float(np.nanargmax(between))


def interface_of(args):
    """z(x) in mm of one frame, per analysed column (the column rule)."""
    path, roi, wall_px, px_per_mm = args
    img = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if img is None:
        raise SystemExit(f"{path}: cannot decode image")
    if img.ndim == 3:
        img = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY if img.shape[2] == 3 else cv2.COLOR_BGRA2GRAY)
    x, y, w, h = roi
    region = img[y:y + h, x + wall_px:x + w - wall_px]
    if region.dtype == np.uint8:
        t, _ = cv2.threshold(region, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
    else:
        t = otsu16(region)
    heavy = region > t
    # First heavy -> light change scanning down each column: row r is the first light pixel.
    change = heavy[:-1] & ~heavy[1:]
    found = change.any(axis=0)
    r = np.where(found, change.argmax(axis=0) + 1, np.where(heavy[0], h, 0))
    return (h - r) / px_per_mm


def exp_model(t, a, n):
    return a * np.exp(n * t)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder")
    ap.add_argument("--px-per-mm", type=float, required=True)
    ap.add_argument("--fps", type=float, required=True)
    ap.add_argument("--roi", required=True, help="x,y,w,h in px")
    ap.add_argument("--wall-px", type=int, default=10)
    ap.add_argument("--processes", type=int, default=1)
    ap.add_argument("--modes", type=int, default=5, help="dominant modes fitted")
    args = ap.parse_args()

    t_start = time.perf_counter()
    files = sorted(f for f in os.listdir(args.folder) if f.lower().endswith(IMAGE_EXT))
    if not files:
        sys.exit(f"{args.folder}: no image files")
    roi = tuple(int(v) for v in args.roi.split(","))
    jobs = [(os.path.join(args.folder, f), roi, args.wall_px, args.px_per_mm) for f in files]
    if args.processes > 1:
        with multiprocessing.Pool(args.processes) as pool:
            rows = pool.map(interface_of, jobs, chunksize=8)
    else:
        rows = [interface_of(j) for j in jobs]
    z = np.array(rows)                                   # [frame, column], mm
    t = np.arange(len(files)) / args.fps

    ncol = z.shape[1]
    width_mm = ncol / args.px_per_mm                     # the analysed window (walls cut)
    spectrum = np.fft.rfft(z - z.mean(axis=1, keepdims=True), axis=1)
    amplitude = 2.0 * np.abs(spectrum) / ncol            # [frame, mode], mm
    wavelength = width_mm / np.maximum(np.arange(amplitude.shape[1]), 1)

    final = amplitude[-1, 1:]
    dominant = 1 + np.argsort(final)[::-1][:args.modes]
    rates = {}
    for m in dominant:
        a = amplitude[:, m]
        plateau = np.median(a[: max(5, len(a) // 20)])
        window = (a > 2.0 * plateau) & (a < 0.4 * wavelength[m])
        if window.sum() < 5:
            continue
        tw, aw = t[window], a[window]
        n0 = np.polyfit(tw, np.log(aw), 1)[0]            # start from the log-linear fit
        (a0, n), _ = curve_fit(exp_model, tw, aw, p0=(aw[0] * np.exp(-n0 * tw[0]), n0))
        rates[int(m)] = n
    seconds = time.perf_counter() - t_start
    best = int(dominant[0])
    print(f"pipeline frames={len(files)} processes={args.processes} seconds={seconds:.3f} "
          f"fps={len(files) / seconds:.1f} dominant_m={best} "
          f"n_per_s={rates.get(best, float('nan')):.3f} "
          f"rates={','.join(f'{m}:{n:.3f}' for m, n in sorted(rates.items()))}")


if __name__ == "__main__":
    main()
