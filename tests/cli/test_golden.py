"""Golden results, in the manner of LAMMPS' force-style tests: each tests/golden/*.json holds a
command (run from the source tree), the toolkit version and date it was generated with, a
tolerance per summary key, and the summary.json that command wrote. The test re-runs every
command and compares key by key, so a change that moves a number fails loudly, naming the key,
both values and the tolerance.

Regenerate after an intended change (then say why in the commit):
    FINGERING_BIN=build/ci/apps/fingering/fingering FINGERING_SOURCE_DIR=. \
        /usr/bin/python3 tests/cli/test_golden.py --regenerate
"""
import datetime
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

BIN = os.environ["FINGERING_BIN"]
SOURCE = os.environ["FINGERING_SOURCE_DIR"]
GOLDEN = os.path.join(SOURCE, "tests", "golden")
REGENERATE = "--regenerate" in sys.argv

# Default tolerances: rates, heights and pressures are computed deterministically from the same
# inputs (rel 1e-9 would pass on one machine; 1e-6 leaves room for another libm). Optimiser
# outputs (eta fitted with NLopt) converge to a tolerance of their own.
DEFAULT_TOLERANCE = {"rel": 1e-6, "abs": 1e-12}
TOLERANCES = {
    "eta_from_dispersion_fit_pa_s": {"rel": 1e-4, "abs": 0},
    "eta_fit_chi2_reduced": {"rel": 1e-3, "abs": 0},
}
# Keys that describe the run rather than measure it (provenance: version, command line, time and
# source commit, different at every run; test_provenance checks them).
IGNORED = {"input", "provenance"}


def run_command(command, tmp):
    out = os.path.join(tmp, "r.h5")
    summary = os.path.join(tmp, "s.json")
    args = [BIN, *command, "--out", out, "--summary", summary, "--force", "--quiet"]
    p = subprocess.run(args, capture_output=True, text=True, cwd=SOURCE, timeout=900)
    if p.returncode != 0:
        raise AssertionError(f"{' '.join(command)} failed ({p.returncode}): {p.stderr}")
    with open(summary) as f:
        return json.load(f)


def version():
    return subprocess.run([BIN, "--version"], capture_output=True, text=True).stdout.strip()


def compare(path, golden, got, tol, problems):
    if isinstance(golden, dict):
        if not isinstance(got, dict):
            problems.append(f"{path}: expected an object, got {got!r}")
            return
        for k, v in golden.items():
            if path == "" and k in IGNORED:
                continue
            if k not in got:
                problems.append(f"{path}{k}: missing from the new summary")
                continue
            compare(f"{path}{k}.", v, got[k], TOLERANCES.get(k, tol), problems)
    elif isinstance(golden, list):
        if not isinstance(got, list) or len(got) != len(golden):
            problems.append(f"{path[:-1]}: expected a list of {len(golden)}, got {got!r}")
            return
        for i, (a, b) in enumerate(zip(golden, got)):
            compare(f"{path}{i}.", a, b, tol, problems)
    elif isinstance(golden, bool) or golden is None or isinstance(golden, str):
        if golden != got:
            problems.append(f"{path[:-1]}: expected {golden!r}, got {got!r}")
    elif isinstance(golden, (int, float)):
        if isinstance(got, bool) or not isinstance(got, (int, float)):
            problems.append(f"{path[:-1]}: expected {golden!r}, got {got!r}")
            return
        if math.isnan(golden) and math.isnan(got):
            return
        allowed = tol["abs"] + tol["rel"] * abs(golden)
        if not abs(got - golden) <= allowed:
            problems.append(f"{path[:-1]}: expected {golden!r}, got {got!r} "
                            f"(|diff| {abs(got - golden):.3g} > {allowed:.3g}: rel {tol['rel']}, "
                            f"abs {tol['abs']})")


class GoldenSummaries(unittest.TestCase):
    def test_every_golden_file(self):
        files = sorted(f for f in os.listdir(GOLDEN) if f.endswith(".json"))
        self.assertTrue(files, "no golden files in tests/golden")
        for name in files:
            with self.subTest(golden=name):
                path = os.path.join(GOLDEN, name)
                with open(path) as f:
                    g = json.load(f)
                with tempfile.TemporaryDirectory(prefix="fingering_golden_") as tmp:
                    got = run_command(g["command"], tmp)
                if REGENERATE:
                    g["toolkit_version"] = version()
                    g["date_generated"] = datetime.date.today().isoformat()
                    g["summary"] = got
                    with open(path, "w") as f:
                        json.dump(g, f, indent=1, sort_keys=True)
                        f.write("\n")
                    continue
                self.assertTrue(g["summary"], f"{name}: no golden summary (run --regenerate)")
                problems = []
                compare("", g["summary"], got, g.get("tolerance", DEFAULT_TOLERANCE), problems)
                self.assertFalse(problems, f"{name} ({' '.join(g['command'])}):\n  " +
                                 "\n  ".join(problems))


if __name__ == "__main__":
    unittest.main(argv=[a for a in sys.argv if a != "--regenerate"])
