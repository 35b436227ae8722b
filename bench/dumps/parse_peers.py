#!/usr/bin/python3
"""Parse rate of a `dump custom` text file with numpy.loadtxt or pandas.read_csv (one thread),
the peers of fingering's DumpCustomReader in bench/dumps/run.sh.

    /usr/bin/python3 bench/dumps/parse_peers.py numpy|pandas|pandas-onepass DUMP.txt

Each returns one float64 table per snapshot (all 16 columns), the way a researcher would:
  numpy           the 9 header lines with readline() (NUMBER OF ATOMS gives N), then
                  numpy.loadtxt(f, max_rows=N) on the same file object, snapshot after snapshot;
  pandas          pandas.read_csv(path, sep=" ", header=None, skiprows=..., nrows=N, C engine)
                  per snapshot (the trailing-space column dropped with usecols);
  pandas-onepass  one read_csv of the whole file with comment="I" (the ITEM: lines vanish, the
                  short header value lines become NaN rows that split the snapshots).
Only the parse is timed (not the interpreter start-up and imports). Prints one line:
    peer=numpy seconds=4.20 cpu_seconds=4.18 mb=100.0 mb_per_s=23.8 snapshots=5 atoms=636942 checksum=...
"""
import io
import os
import sys
import time

import numpy as np

HEADER_LINES = 9


def read_numpy(path):
    tables = []
    with open(path) as f:
        while True:
            header = [f.readline() for _ in range(HEADER_LINES)]
            if not header[0]:
                break
            n = int(header[3])
            tables.append(np.loadtxt(f, max_rows=n))
    return tables


def read_pandas(path):
    """One read_csv per snapshot: skip to its atom lines (the layout is known from the first
    header: 9 header lines + N atom lines per snapshot), read N rows."""
    import pandas as pd

    with open(path) as f:
        header = [f.readline() for _ in range(HEADER_LINES)]
    n = int(header[3])
    ncol = len(header[8].split()) - 2                   # "ITEM: ATOMS name..."
    tables = []
    k = 0
    while True:
        try:
            df = pd.read_csv(path, sep=" ", header=None, skiprows=k * (n + HEADER_LINES) + HEADER_LINES,
                             nrows=n, usecols=range(ncol), engine="c")
        except pd.errors.EmptyDataError:                 # skipped past the last snapshot
            break
        tables.append(df.to_numpy(dtype=np.float64))
        if len(df) < n:
            break
        k += 1
    return tables


def read_pandas_onepass(path):
    """One read_csv over the whole file: comment="I" blanks the ITEM: lines, the short header
    value lines become rows of NaN past their first columns and are dropped, and the table is
    split into snapshots at those rows."""
    import pandas as pd

    with open(path) as f:
        header = [f.readline() for _ in range(HEADER_LINES)]
    ncol = len(header[8].split()) - 2
    df = pd.read_csv(path, sep=" ", header=None, comment="I", names=range(ncol + 1),
                     usecols=range(ncol), engine="c")
    a = df.to_numpy(dtype=np.float64)
    header_row = np.isnan(a[:, 2])
    edges = np.flatnonzero(np.diff(header_row.astype(np.int8)))
    return [t[~np.isnan(t[:, 2])] for t in np.split(a, edges + 1) if not np.isnan(t[0, 2])]


def main():
    readers = {"numpy": read_numpy, "pandas": read_pandas, "pandas-onepass": read_pandas_onepass}
    if len(sys.argv) != 3 or sys.argv[1] not in readers:
        sys.exit(__doc__)
    peer, path = sys.argv[1], sys.argv[2]
    reader = readers[peer]
    t0, c0 = time.perf_counter(), time.process_time()
    tables = reader(path)
    seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    mb = os.path.getsize(path) / 1e6
    atoms = sum(len(t) for t in tables)
    # A checksum of the parsed values, so that the peers can be compared with each other.
    checksum = sum(float(np.abs(t).sum()) for t in tables)
    print(f"peer={peer} seconds={seconds:.3f} cpu_seconds={cpu:.3f} mb={mb:.1f} mb_per_s={mb / seconds:.1f} "
          f"snapshots={len(tables)} atoms={atoms} checksum={checksum:.9e}")


if __name__ == "__main__":
    main()
