#!/usr/bin/python3
"""Import probe for the report scripts: exit 0 when matplotlib, h5py and numpy import.

Otherwise print one line naming the missing Debian packages and exit 3. `fingering report` runs
this first, so a missing package gives one clear line instead of a traceback halfway through.
Standard library only (it has to run where the packages are missing).
"""
import importlib
import sys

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
    missing = missing_packages()
    if missing:
        print(message(missing))
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
