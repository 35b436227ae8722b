#!/usr/bin/python3
"""Figures and a self-contained HTML report (plus report.pdf) from fingering results.h5 files.

  /usr/bin/python3 scripts/report/make_report.py results.h5 [more.h5 ...] --out DIR
      [--sweep-key KEY] [--sweep-label TEXT] [--style paper|screen] [--dpi N]
      [--vector svg,pdf,eps|none] [--force] [--quiet]

Reads only results.h5 files (docs/formats.md); `fingering report` calls this script. Writes
DIR/index.html (figures embedded as base64 PNG), DIR/report.pdf, DIR/figures/*.png and *.svg.
The report is built in a temporary folder beside DIR and renamed at the end, so an error leaves
nothing half-written. Exit codes: 0 done, 2 bad input (one line on stderr), 1 internal error.
See docs/reports.md.
"""
import argparse
import os
import signal
import sys
import warnings

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True  # the scripts run from the source tree: leave no __pycache__ there

import check_deps  # noqa: E402  (standard library only)

PROG = "fingering"


def fail(message, code=2):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(code)


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, like the rest of the toolkit
        fail(f"{message} (see --help)")


def parse_args(argv):
    p = Parser(prog="make_report.py", description=__doc__.split("\n\n")[0],
               formatter_class=argparse.RawDescriptionHelpFormatter,
               epilog="Sweeps: with several files, --sweep-key NAME names the swept parameter. "
                      "It is looked up in each file's parameters_json, then summary_json, then "
                      "the generator's truth.json beside the frames, then the file's HDF5 "
                      "attributes; or give it per file as FILE:VALUE.")
    p.add_argument("results", nargs="+", metavar="RESULTS.h5[:VALUE]",
                   help="results files written by `fingering images` or `fingering dumps`")
    p.add_argument("--out", required=True, metavar="DIR", help="report folder (created)")
    p.add_argument("--sweep-key", metavar="KEY", default=None,
                   help="metadata key of the swept parameter (dotted or plain name)")
    p.add_argument("--sweep-label", metavar="TEXT", default=None,
                   help="axis label of the swept parameter (default: the key)")
    p.add_argument("--frames-root", metavar="DIR", action="append", default=[],
                   help="folder against which relative frame paths in /interface/frame_files are "
                        "resolved (repeatable; default: as recorded, then the folders above the "
                        "results file)")
    p.add_argument("--title", default="Fingering report", help="report title")
    p.add_argument("--style", choices=("paper", "screen"), default="paper",
                   help="figure style: paper (serif, no grid, ticks inside; default) or screen "
                        "(sans-serif with a light grid)")
    p.add_argument("--dpi", type=int, default=None, metavar="N",
                   help="PNG resolution in dots per inch (default: 300 for --style paper, 110 "
                        "for screen)")
    p.add_argument("--vector", default="svg", metavar="FORMATS",
                   help="vector files beside each PNG: a comma list of svg, pdf, eps, or none "
                        "(default: svg)")
    p.add_argument("--force", action="store_true", help="replace an existing report in DIR")
    p.add_argument("--quiet", action="store_true", help="print only where the report is")
    p.add_argument("--strict", action="store_true",
                   help="stop at the first figure that fails (for debugging the scripts)")
    return p.parse_args(argv)


class Terminated(BaseException):
    """SIGTERM (e.g. forwarded by `fingering report`): unwinds like Ctrl-C, so the temporary
    report folder is removed by the `finally` blocks on the way out. A BaseException, like
    KeyboardInterrupt, so that the figures' `except Exception` does not swallow it."""


SIGNAL = [0]  # the SIGTERM/SIGINT received, 0 for none
# While the dependencies are imported, a signal is only recorded: an exception raised inside a
# C extension's initialisation comes out as an ImportError or SystemError ("numpy: ImportError"),
# which the probe would take for a missing package. Checked as soon as the imports are done.
DEFER = [True]


def on_signal(signum, frame):
    SIGNAL[0] = signum
    if DEFER[0]:
        return
    build = sys.modules.get("fingering_report.build")
    stop = getattr(build, "STOP", None)  # None while build is still being imported
    if stop is not None:
        stop["signal"] = signum  # checked again before the commit
    warnings.simplefilter("ignore")  # an import cut short warns on its way out
    raise Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()


def stopped(e):
    """One line and 143 (SIGTERM) or 130 (SIGINT). The signal that stopped us wins over the
    exception seen: a swallowed Terminated ends as the commit's KeyboardInterrupt."""
    signum = SIGNAL[0]
    if signum == signal.SIGTERM or (not signum and isinstance(e, Terminated)):
        fail("terminated; nothing written", 143)
    fail("interrupted; nothing written", 130)


def quiet_unraisable(info):
    """A stop that lands in a finalizer is 'ignored' there: say nothing (STOP still holds)."""
    if not isinstance(info.exc_value, (Terminated, KeyboardInterrupt)):
        sys.__unraisablehook__(info)


def os_error_line(e, out):
    """One line naming the path and the OS error (ENOSPC, EFBIG, EIO, EACCES, ...)."""
    path = str(e.filename) if e.filename else None
    reason = e.strerror or str(e)
    if path is None:
        return f"{out}: {reason}; nothing written"
    if ".tmp-" in path:  # inside the temporary report folder: name the report and the file
        return f"{out}: cannot write the report ({reason}, at {os.path.basename(path)}); " \
               "nothing written"
    return f"{path}: {reason}; nothing written"


def main(argv=None):
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    sys.unraisablehook = quiet_unraisable
    args = parse_args(sys.argv[1:] if argv is None else argv)
    check_deps.test_pause("imports", lambda: SIGNAL[0] != 0)
    missing = check_deps.missing_packages()
    if not SIGNAL[0] and not missing:
        from fingering_report import build  # needs numpy, h5py, matplotlib
        from fingering_report.results import InputError
    DEFER[0] = False
    if SIGNAL[0]:  # a signal is a signal, whenever it came: not a missing package
        stopped(None)
    if missing:
        fail(check_deps.message(missing))
    try:
        index = build.make_report(args)
    except InputError as e:
        fail(str(e))
    except (KeyboardInterrupt, Terminated) as e:
        stopped(e)
    except OSError as e:
        if SIGNAL[0]:  # a write cut short by the stop
            stopped(e)
        fail(os_error_line(e, args.out))
    if not args.quiet:  # every path written; the last line stays the page (scripts read it)
        folder = os.path.dirname(index)
        figures = os.path.join(folder, "figures")
        print(f"report: wrote {os.path.join(folder, 'report.pdf')}, {figures}/ "
              f"({len(os.listdir(figures))} files)")
    print(f"report: {index}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except SystemExit:
        raise
    except (KeyboardInterrupt, Terminated) as e:  # before the report started (importing numpy)
        stopped(e)
    except Exception as e:  # a bug in the scripts: one line, traceback only on request
        if SIGNAL[0]:
            # The stop landed in a cleanup that then failed in its own way (matplotlib's PdfPages
            # closing a half-written page: "No offset for object N"): the signal is the cause.
            stopped(e)
        if os.environ.get("FINGERING_REPORT_DEBUG"):
            raise
        print(f"{PROG}: internal error: {type(e).__name__}: {e} "
              "(set FINGERING_REPORT_DEBUG=1 for the traceback)", file=sys.stderr)
        sys.exit(1)
