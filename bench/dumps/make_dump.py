#!/usr/bin/python3
"""Writes a LIGGGHTS-style `dump custom` text file for the parse-rate benchmark.

    /usr/bin/python3 bench/dumps/make_dump.py OUT.txt [--mb 100] [--snapshots 5] [--seed 1]

Several snapshots of the same N atoms (N chosen so the file is about --mb MB), the 16 columns of
the data_samples/liggghts dumps (id type x y z vx vy vz fx fy fz radius mass omegax omegay
omegaz), printed like LIGGGHTS: "%g" values separated by one space, a trailing space on every
line, atoms in a shuffled id order. Magnitudes follow a paper-sized bed (SI units).
"""
import argparse

import numpy as np

COLUMNS = "id type x y z vx vy vz fx fy fz radius mass omegax omegay omegaz"
BYTES_PER_LINE = 154.0  # measured for these magnitudes with "%g" (with the trailing space)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--mb", type=float, default=100.0, help="approximate file size, MB (1e6 bytes)")
    ap.add_argument("--snapshots", type=int, default=5)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    n = int(args.mb * 1e6 / BYTES_PER_LINE / args.snapshots)
    heavy = rng.uniform(size=n) < 0.5
    radius = np.where(heavy, 0.00058, 0.00085)
    mass = np.where(heavy, 6000.0, 2500.0) * 4.0 / 3.0 * np.pi * radius**3
    fmt = " ".join(["%d", "%d"] + ["%g"] * 14)
    with open(args.out, "w") as f:
        for s in range(args.snapshots):
            order = rng.permutation(n)
            table = np.column_stack([
                order + 1, np.where(heavy[order], 2, 1),
                0.2 * rng.uniform(size=n), 0.01 * rng.uniform(size=n), 0.2 * rng.uniform(size=n),
                0.05 * rng.standard_normal((n, 3)),
                1e-5 * rng.standard_normal((n, 3)),
                radius[order], mass[order],
                rng.standard_normal((n, 3)),
            ])
            f.write(f"ITEM: TIMESTEP\n{80000 + 1000 * s}\nITEM: NUMBER OF ATOMS\n{n}\n"
                    "ITEM: BOX BOUNDS ff pp ff\n0 0.2\n0 0.01\n0 0.2\n"
                    f"ITEM: ATOMS {COLUMNS} \n")
            np.savetxt(f, table, fmt=fmt, newline=" \n")
    print(f"wrote {args.out}: {args.snapshots} snapshots of {n} atoms")


if __name__ == "__main__":
    main()
