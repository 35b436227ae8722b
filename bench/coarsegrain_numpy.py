#!/usr/bin/python3
"""The Heaviside coarse-graining of bench/coarsegrain_bench.cpp in NumPy, vectorised the way a
researcher would write it (broadcasting over a fixed stencil of grid points around each particle
or contact, np.bincount to scatter, chunks to bound memory), for a side-by-side timing.

    fingering_coarsegrain_bench --dump /tmp/cgbench         # C++: times, and writes bed + results
    /usr/bin/python3 bench/coarsegrain_numpy.py /tmp/cgbench # NumPy: times the same bed and checks
                                                             # its fields against the C++ ones

Same definitions as lib/coarsegrain (docs/coarse-graining.md): Heaviside sphere of radius w,
1D profile in z averaged over the x-y box cross-section (marginal psi_1), 2D x-z map averaged
over y (marginal psi_2), contact stress -f (x) b integrated along the branch vector (analytic),
kinetic stress about the CG velocity interpolated at the particle, P = tr(sigma) / 3.
Only NumPy; runs under Debian's /usr/bin/python3.
"""
import argparse
import os
import time

import numpy as np

BOX = np.array([0.2, 0.01, 0.2])  # the bench bed: 200 x 10 x 200 mm


def psi1(u, w):
    """Heaviside sphere integrated over x and y: pi (w^2 - u^2) / V."""
    v = 4.0 / 3.0 * np.pi * w**3
    return np.where(np.abs(u) < w, np.pi * (w * w - u * u) / v, 0.0)


def psi2(r2, w):
    """Heaviside sphere integrated over y: 2 sqrt(w^2 - rho^2) / V."""
    v = 4.0 / 3.0 * np.pi * w**3
    return np.where(r2 < w * w, 2.0 * np.sqrt(np.maximum(w * w - r2, 0.0)) / v, 0.0)


def centres(n, length):
    return (np.arange(n) + 0.5) * (length / n)


# ---------------------------------------------------------------- 1D profile in z
def profile_1d(P, C, w, dz):
    nz = int(round(BOX[2] / dz))
    zc = centres(nz, BOX[2])
    h = BOX[2] / nz
    area = BOX[0] * BOX[1]
    x, v, r, m = P[:, 0:3], P[:, 3:6], P[:, 6], P[:, 7]
    vol = 4.0 / 3.0 * np.pi * r**3
    K = int(np.ceil(2 * w / h)) + 2
    k0 = np.ceil((x[:, 2] - w) / h - 0.5).astype(np.int64)
    idx = k0[:, None] + np.arange(K)[None, :]                     # N x K stencil
    ok = (idx >= 0) & (idx < nz)
    idxc = np.clip(idx, 0, nz - 1)
    wgt = psi1(zc[idxc] - x[:, 2:3], w) * ok

    def scatter(values):                                          # sum_i values_i psi over grid
        return np.bincount(idxc.ravel(), (wgt * values[:, None]).ravel(), minlength=nz) / area

    rho = scatter(m)
    phi = scatter(vol)
    mom = np.stack([scatter(m * v[:, a]) for a in range(3)], axis=1)
    # Two-pass kinetic stress: CG velocity interpolated at each particle (momentum and density
    # interpolated separately, as the C++ does).
    rho_i = np.interp(x[:, 2], zc, rho)
    u_i = np.stack([np.interp(x[:, 2], zc, mom[:, a]) for a in range(3)], axis=1)
    u_i = np.where(rho_i[:, None] > 0, u_i / np.where(rho_i > 0, rho_i, 1.0)[:, None], v)
    vp = v - u_i
    kin = np.stack([scatter(m * vp[:, a] * vp[:, a]) for a in range(3)], axis=1)

    # Contact stress: analytic line integral of psi_1 along b_z, in chunks of contacts.
    sig = np.zeros((nz, 4))                                       # xx yy zz xz
    i, j, f = C[:, 0].astype(np.int64), C[:, 1].astype(np.int64), C[:, 2:5]
    b = x[j] - x[i]
    T = np.stack([-f[:, 0] * b[:, 0], -f[:, 1] * b[:, 1], -f[:, 2] * b[:, 2], -f[:, 0] * b[:, 2]], axis=1)
    Kc = int(np.ceil((2 * w + np.abs(b[:, 2]).max()) / h)) + 2
    for s in range(0, len(C), 100000):
        zi, bz, Tc = x[i[s:s + 100000], 2], b[s:s + 100000, 2], T[s:s + 100000]
        lo = np.minimum(zi, zi + bz)
        kk = np.ceil((lo - w) / h - 0.5).astype(np.int64)[:, None] + np.arange(Kc)[None, :]
        ok = (kk >= 0) & (kk < nz)
        kkc = np.clip(kk, 0, nz - 1)
        p = zc[kkc] - zi[:, None]
        L = np.abs(bz)[:, None]
        seg = L > 1e-6 * w
        t0 = p * np.sign(bz)[:, None]
        ua = np.maximum(-t0, -w)
        ub = np.minimum(L - t0, w)
        F = lambda u: w * w * u - u**3 / 3.0
        val = np.where(ub > ua, (F(ub) - F(ua)) * (np.pi / (4.0 / 3.0 * np.pi * w**3)) / np.where(seg, L, 1.0), 0.0)
        val = np.where(seg, val, psi1(p, w)) * ok
        for c in range(4):
            sig[:, c] += np.bincount(kkc.ravel(), (val * Tc[:, c:c + 1]).ravel(), minlength=nz) / area
    pressure = (kin.sum(axis=1) + sig[:, 0] + sig[:, 1] + sig[:, 2]) / 3.0
    return dict(z=zc, x=np.zeros(nz), density=rho, solid_fraction=phi, momentum_z=mom[:, 2],
                kinetic_zz=kin[:, 2], contact_zz=sig[:, 2], contact_xz=sig[:, 3], pressure=pressure)


# ---------------------------------------------------------------- 2D map in x-z
def map_2d(P, C, w, dx, dz):
    nx, nz = int(round(BOX[0] / dx)), int(round(BOX[2] / dz))
    hx, hz = BOX[0] / nx, BOX[2] / nz
    xc, zc = centres(nx, BOX[0]), centres(nz, BOX[2])
    depth = BOX[1]
    x, v, r, m = P[:, 0:3], P[:, 3:6], P[:, 6], P[:, 7]
    vol = 4.0 / 3.0 * np.pi * r**3
    Kx, Kz = int(np.ceil(2 * w / hx)) + 2, int(np.ceil(2 * w / hz)) + 2
    ix = np.ceil((x[:, 0] - w) / hx - 0.5).astype(np.int64)[:, None, None] + np.arange(Kx)[None, None, :]
    iz = np.ceil((x[:, 2] - w) / hz - 0.5).astype(np.int64)[:, None, None] + np.arange(Kz)[None, :, None]
    ok = (ix >= 0) & (ix < nx) & (iz >= 0) & (iz < nz)
    ixc, izc = np.clip(ix, 0, nx - 1), np.clip(iz, 0, nz - 1)
    flat = (izc * nx + ixc) + 0 * ok                              # N x Kz x Kx
    r2 = (xc[ixc] - x[:, 0, None, None]) ** 2 + (zc[izc] - x[:, 2, None, None]) ** 2
    wgt = psi2(r2, w) * ok

    def scatter(values):
        return np.bincount(flat.ravel(), (wgt * values[:, None, None]).ravel(), minlength=nx * nz) / depth

    rho = scatter(m)
    phi = scatter(vol)
    mom = np.stack([scatter(m * v[:, a]) for a in range(3)], axis=1)
    # Bilinear interpolation of momentum and density at each particle (clamped at the edges).
    fx = np.clip((x[:, 0] / hx - 0.5), 0, nx - 1)
    fz = np.clip((x[:, 2] / hz - 0.5), 0, nz - 1)
    i0, k0 = np.minimum(fx.astype(np.int64), nx - 2), np.minimum(fz.astype(np.int64), nz - 2)
    tx, tz = fx - i0, fz - k0

    def interp(field):
        g = field.reshape(nz, nx)
        return ((1 - tx) * (1 - tz) * g[k0, i0] + tx * (1 - tz) * g[k0, i0 + 1] +
                (1 - tx) * tz * g[k0 + 1, i0] + tx * tz * g[k0 + 1, i0 + 1])

    rho_i = interp(rho)
    u_i = np.stack([interp(mom[:, a]) for a in range(3)], axis=1)
    u_i = np.where(rho_i[:, None] > 0, u_i / np.where(rho_i > 0, rho_i, 1.0)[:, None], v)
    vp = v - u_i
    kin = np.stack([scatter(m * vp[:, a] * vp[:, a]) for a in range(3)], axis=1)

    # Contact stress: analytic line integral of psi_2 along the branch's x-z projection.
    vnorm = 4.0 / 3.0 * np.pi * w**3
    sig = np.zeros((nx * nz, 4))
    i, j, f = C[:, 0].astype(np.int64), C[:, 1].astype(np.int64), C[:, 2:5]
    b = x[j] - x[i]
    T = np.stack([-f[:, 0] * b[:, 0], -f[:, 1] * b[:, 1], -f[:, 2] * b[:, 2], -f[:, 0] * b[:, 2]], axis=1)
    Kcx = int(np.ceil((2 * w + np.abs(b[:, 0]).max()) / hx)) + 2
    Kcz = int(np.ceil((2 * w + np.abs(b[:, 2]).max()) / hz)) + 2
    chunk = 50000
    for s in range(0, len(C), chunk):
        ri, bc, Tc = x[i[s:s + chunk]], b[s:s + chunk], T[s:s + chunk]
        lox, loz = np.minimum(ri[:, 0], ri[:, 0] + bc[:, 0]), np.minimum(ri[:, 2], ri[:, 2] + bc[:, 2])
        jx = np.ceil((lox - w) / hx - 0.5).astype(np.int64)[:, None, None] + np.arange(Kcx)[None, None, :]
        jz = np.ceil((loz - w) / hz - 0.5).astype(np.int64)[:, None, None] + np.arange(Kcz)[None, :, None]
        ok = (jx >= 0) & (jx < nx) & (jz >= 0) & (jz < nz)
        jxc, jzc = np.clip(jx, 0, nx - 1), np.clip(jz, 0, nz - 1)
        px = xc[jxc] - ri[:, 0, None, None]
        pz = zc[jzc] - ri[:, 2, None, None]
        L = np.hypot(bc[:, 0], bc[:, 2])[:, None, None]
        seg = L > 1e-6 * w
        Ls = np.where(seg, L, 1.0)
        ex, ez = bc[:, 0, None, None] / Ls, bc[:, 2, None, None] / Ls
        t0 = px * ex + pz * ez
        d2 = np.maximum(px * px + pz * pz - t0 * t0, 0.0)
        h2 = w * w - d2
        hh = np.sqrt(np.maximum(h2, 0.0))
        ua = np.maximum(-t0, -hh)
        ub = np.minimum(L - t0, hh)
        hs = np.where(hh > 0, hh, 1.0)
        F = lambda u: 0.5 * (u * np.sqrt(np.maximum(h2 - u * u, 0.0)) + h2 * np.arcsin(np.clip(u / hs, -1, 1)))
        val = np.where((h2 > 0) & (ub > ua), 2.0 / vnorm * (F(ub) - F(ua)) / Ls, 0.0)
        val = np.where(seg, val, psi2(px * px + pz * pz, w)) * ok
        flatc = (jzc * nx + jxc) + 0 * ok
        for c in range(4):
            sig[:, c] += np.bincount(flatc.ravel(), (val * Tc[:, c, None, None]).ravel(), minlength=nx * nz) / depth
    pressure = (kin.sum(axis=1) + sig[:, 0] + sig[:, 1] + sig[:, 2]) / 3.0
    X, Z = np.meshgrid(xc, zc)
    return dict(z=Z.ravel(), x=X.ravel(), density=rho, solid_fraction=phi, momentum_z=mom[:, 2],
                kinetic_zz=kin[:, 2], contact_zz=sig[:, 2], contact_xz=sig[:, 3], pressure=pressure)


COLUMNS = ["x", "z", "density", "solid_fraction", "momentum_z", "kinetic_zz", "contact_zz", "contact_xz", "pressure"]


def compare(name, ours, reference):
    worst = 0.0
    for c, key in enumerate(COLUMNS):
        ref = reference[:, c]
        scale = np.abs(ref).max()
        if scale == 0:
            continue
        dev = np.abs(ours[key] - ref).max() / scale
        worst = max(worst, dev)
    print(f"  {name}: largest difference from the C++ fields {worst:.1e} (relative to each field's maximum)")
    return worst


def make_bed(n, seed=2024):
    """The bench recipe (jittered lattice, +x and +z neighbour contacts), NumPy's own random numbers."""
    rng = np.random.default_rng(seed)
    a = (BOX.prod() / n) ** (1 / 3)
    nx, ny = int(round(BOX[0] / a)), int(round(BOX[1] / a))
    nz = -(-n // (nx * ny))
    g = np.stack(np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij"), -1).reshape(-1, 3)
    g = g[np.lexsort((g[:, 0], g[:, 1], g[:, 2]))][:n]
    spacing = BOX / np.array([nx, ny, nz])
    x = (g + 0.5 + 0.1 * rng.uniform(-1, 1, g.shape)) * spacing
    heavy = g[:, 2] >= nz // 2
    r = np.where(heavy, 0.58e-3, 0.62e-3) * (1 + 0.1 * rng.uniform(-1, 1, n))
    m = np.where(heavy, 6000.0, 2500.0) * 4 / 3 * np.pi * r**3
    P = np.column_stack([x, 0.01 * rng.standard_normal((n, 3)), r, m, np.where(heavy, 2.0, 1.0)])
    lut = -np.ones((nx, ny, nz), np.int64)
    lut[g[:, 0], g[:, 1], g[:, 2]] = np.arange(n)
    pairs = []
    for d in ([1, 0, 0], [0, 0, 1]):
        h = g + d
        ok = (h[:, 0] < nx) & (h[:, 2] < nz)
        jj = np.full(n, -1)
        jj[ok] = lut[h[ok, 0], h[ok, 1], h[ok, 2]]
        ok &= jj >= 0
        pairs.append(np.column_stack([np.nonzero(ok)[0], jj[ok]]))
    ij = np.concatenate(pairs)
    b = x[ij[:, 1]] - x[ij[:, 0]]
    f = -1e-3 * (1 + 0.5 * rng.uniform(-1, 1, len(ij)))[:, None] * b / np.linalg.norm(b, axis=1)[:, None]
    f += 1e-4 * rng.standard_normal(f.shape)
    return P, np.column_stack([ij.astype(float), f])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data", nargs="?", help="folder written by fingering_coarsegrain_bench --dump")
    ap.add_argument("--particles", type=int, default=200000, help="bed size when no folder is given")
    ap.add_argument("--width-mm", type=float, default=2.0, help="kernel width w (the C++ bench default)")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    w = args.width_mm * 1e-3
    if args.data:
        P = np.load(os.path.join(args.data, "particles.npy"))
        C = np.load(os.path.join(args.data, "contacts.npy"))
    else:
        P, C = make_bed(args.particles)
    print(f"bed: {len(P)} particles, {len(C)} contacts; Heaviside, w = {args.width_mm:.2f} mm, NumPy {np.__version__}")

    def timed(fn):
        runs = []
        for _ in range(args.repeat):
            t0, c0 = time.perf_counter(), time.process_time()
            out = fn()
            runs.append((time.perf_counter() - t0, time.process_time() - c0))
        runs.sort()
        return out, runs[len(runs) // 2]

    prof, (t1, c1) = timed(lambda: profile_1d(P, C, w, 1e-3))
    print(f"1D profile z ({len(prof['z'])} points):      wall {t1:.3f} s, cpu {c1:.3f} s")
    mp, (t2, c2) = timed(lambda: map_2d(P, C, w, 1e-3, 1e-3))
    print(f"2D map x-z (200 x 200 points): wall {t2:.3f} s, cpu {c2:.3f} s")
    print(f"(median of {args.repeat} runs)")
    if args.data:
        compare("1D profile", prof, np.load(os.path.join(args.data, "profile_z.npy")))
        compare("2D map", mp, np.load(os.path.join(args.data, "map_xz.npy")))


if __name__ == "__main__":
    main()
