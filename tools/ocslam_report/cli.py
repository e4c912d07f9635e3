"""The command line: options, the temporary folder, the signals, the final rename."""

import argparse
import os
import shutil
import signal
import sys
import tempfile
import time

from . import claims as claims_mod
from .names import MARKER, ROOT
from .provenance import cmd_out
from .rendering import tidy_figures, write_report
from .formatting import secs
from .runner import Interrupted, Report, study
from .studies import SIZES, STUDIES


def version():
    return "ocslam-report " + (cmd_out([os.path.join(ROOT, "build", "apps", "ocslam-replay"),
                                        "--version"]).split(" ")[-1] or "?")


def main(argv=None):
    p = argparse.ArgumentParser(
        prog="ocslam-report",
        description="Reruns the paper's studies with the ocslam apps and writes a Markdown "
                    "report with the paper's figures beside ocslam's and a verdict on each "
                    "claim (docs/report.md).")
    p.add_argument("--out", required=False, help="the report folder (new, empty, or a "
                   "previous report, which is replaced)")
    p.add_argument("--quick", action="store_true",
                   help="fewer runs, loops and poses (under 2 minutes on 2 cores)")
    p.add_argument("--datasets", default=os.environ.get(
        "OCSLAM_DATASETS", os.path.join(ROOT, "..", "shared", "datasets")),
        help="the datasets folder (default $OCSLAM_DATASETS or ../shared/datasets)")
    p.add_argument("--threads", type=int, default=2, help="Monte-Carlo worker threads (2)")
    p.add_argument("--bin", default=os.environ.get("OCSLAM_BUILD", os.path.join(ROOT, "build")),
                   help="the build folder holding apps/ and bench/ (default build/)")
    p.add_argument("--only", default="", help="comma-separated studies to run (default all): " +
                   ",".join(n for n, _ in STUDIES))
    p.add_argument("-q", "--quiet", action="store_true", help="no progress messages")
    p.add_argument("--version", action="store_true", help="print the version and exit")
    a = p.parse_args(argv)
    if a.version:
        print(version())
        return 0
    if not a.out:
        p.error("--out DIR is required")
    if a.threads < 1:
        p.error("--threads must be at least 1")
    a.bin = os.path.abspath(a.bin)
    a.datasets = os.path.abspath(a.datasets)
    out = os.path.abspath(a.out)
    only = [s for s in a.only.split(",") if s]
    for s in only:
        if s not in dict(STUDIES):
            p.error("--only: unknown study '%s'" % s)
    if os.path.exists(out):
        if not os.path.isdir(out):
            print("ocslam-report: %s: exists and is not a folder" % out, file=sys.stderr)
            return 2
        if os.listdir(out) and not os.path.exists(os.path.join(out, MARKER)):
            print("ocslam-report: %s: a non-empty folder that is not an ocslam report; refusing "
                  "to replace it" % out, file=sys.stderr)
            return 2
    if not os.path.isdir(os.path.dirname(out)):
        print("ocslam-report: %s: the parent folder does not exist" % out, file=sys.stderr)
        return 2
    app_dir = os.path.join(a.bin, "apps")
    if not os.access(os.path.join(app_dir, "ocslam-replay"), os.X_OK):
        print("ocslam-report: %s: no ocslam apps there (build first, or --bin)" % app_dir,
              file=sys.stderr)
        return 2

    state = {"rep": None, "work": None}

    def on_signal(sig, _frame):
        if state["rep"] is not None:
            state["rep"].runner.stop_child(sig)
        raise Interrupted(sig)

    os.environ.setdefault("OCSLAM_PLOT_DPI", "60" if a.quick else "80")
    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, on_signal)
    t0 = time.monotonic()
    work = None
    try:
        work = tempfile.mkdtemp(prefix="." + os.path.basename(out) + ".tmp-",
                                dir=os.path.dirname(out))
        rep = state["rep"] = Report(a, work, SIZES)
        for d in ("json", "figures", "logs"):
            os.makedirs(os.path.join(work, d))
        for name, fn in STUDIES:
            if not only or name in only:
                study(name, fn)(rep)
        tidy_figures(os.path.join(work, "figures"))
        claims = write_report(rep, time.monotonic() - t0)
        # Replace the old report only now, in two renames.
        old = None
        if os.path.exists(out):
            old = tempfile.mkdtemp(prefix="." + os.path.basename(out) + ".old-",
                                   dir=os.path.dirname(out))
            os.rename(out, os.path.join(old, "r"))
        os.rename(work, out)
        if old:
            shutil.rmtree(old, ignore_errors=True)
    except Interrupted as e:
        if work:
            shutil.rmtree(work, ignore_errors=True)
        print("ocslam-report: interrupted by signal %d; no report written" % e.sig,
              file=sys.stderr)
        return 128 + e.sig
    except BaseException:
        if work:
            shutil.rmtree(work, ignore_errors=True)
        raise
    counts, total = claims_mod.tally(claims)
    print("%s/README.md: %d claims (%d hold, %d do not, %d undecided), %d studies, %s" % (
        a.out, total, counts[claims_mod.HOLDS], counts[claims_mod.FAILS],
        counts[claims_mod.UNDECIDED], len(rep.runner.studies), secs(time.monotonic() - t0)))
    if rep.runner.failures:
        for f in rep.runner.failures:
            print("ocslam-report: " + f, file=sys.stderr)
        return 1
    return 0
