#!/usr/bin/python3
"""Import probe for the report scripts: exit 0 (printing ANSWER) when matplotlib, h5py and numpy
import.

Otherwise print one line naming the missing Debian packages and exit 3. `fingering report` runs
this first, so a missing package gives one clear line instead of a traceback halfway through.
Standard library only (it has to run where the packages are missing).
"""
import importlib
import os
import sys
import time

ANSWER = "fingering-report-deps: ok"  # apps/fingering/cmd_report.cpp's kProbeAnswer
# Python module -> the Debian package that provides it for /usr/bin/python3.
PACKAGES = (("numpy", "python3-numpy"), ("h5py", "python3-h5py"), ("matplotlib", "python3-matplotlib"))


def missing_packages():
    """(module, debian package, reason) for every dependency that does not import."""
    missing = []
    for module, package in PACKAGES:
        try:
            importlib.import_module(module)
        except Exception as e:  # ImportError, or a broken install raising something else
            missing.append((module, package, f"{type(e).__name__}: {e}".splitlines()[0]))
    return missing


def test_pause(phase, stopped=lambda: False):
    """A hook for the signal tests (tests/cli/test_report_hardening.py), so that they do not
    depend on how fast the machine is: with FINGERING_REPORT_TEST_PAUSE=PHASE, announce that the
    scripts reached PHASE by creating the file named by FINGERING_REPORT_TEST_READY, then wait
    there until a signal stops us (the default action, or a handler that raises, or one that
    records it and makes `stopped()` true). Does nothing otherwise."""
    if os.environ.get("FINGERING_REPORT_TEST_PAUSE") != phase:
        return
    ready = os.environ.get("FINGERING_REPORT_TEST_READY")
    if ready:
        with open(ready, "w", encoding="utf-8") as fh:
            fh.write(phase)
    while not stopped():
        time.sleep(0.05)  # a signal ends the sleep early; the loop re-checks


def message(missing):
    mods = ", ".join(m for m, _, _ in missing)
    pkgs = " ".join(p for _, p, _ in missing)
    return (f"the report needs Python module(s) {mods} under {sys.executable} "
            f"(install the Debian package(s): apt-get install {pkgs}; {missing[0][2]})")


def main():
    if sys.version_info < (3, 7):
        print(f"the report needs Python >= 3.7, {sys.executable} is {sys.version.split()[0]} "
              "(install the Debian package python3)")
        return 3
    test_pause("probe")
    missing = missing_packages()
    if missing:
        print(message(missing))
        return 3
    print(ANSWER)  # fingering report checks for it: an exit 0 alone could be a shell's
    return 0


if __name__ == "__main__":
    sys.exit(main())
