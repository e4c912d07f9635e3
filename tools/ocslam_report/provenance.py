"""Where a report came from: the commit and the source trees it was made from, the build, the
libraries, the machine, the seeds, what each study cost, and the datasets' checksums."""

import hashlib
import os
import platform
import re
import subprocess
import time

from .formatting import secs
from .names import ROOT
from .studies import SEED, SEED_BLOCKS

# The folders whose content decides a report's figures: a committed report must have been made
# from the same trees as HEAD's (tests/python/test_provenance.py).
SOURCE_FOLDERS = ("lib", "apps", "bench", "tools")  # bench/: ocslam-perf, the cost study
LOCAL_CHANGES = " (with local changes in %s)" % ", ".join(f + "/" for f in SOURCE_FOLDERS)


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def dataset_checksums(datasets):
    """Every file | bytes | sha256 row of each SOURCE.md, checked against the file."""
    rows = []
    if not os.path.isdir(datasets):
        return rows
    for name in sorted(os.listdir(datasets)):
        src = os.path.join(datasets, name, "SOURCE.md")
        if not os.path.isfile(src):
            continue
        for line in open(src, errors="replace"):
            m = re.match(r"\|\s*`?([^|`]+?)`?\s*\|\s*(\d+)\s*\|\s*`?([0-9a-f]{64})`?\s*\|", line)
            if not m:
                continue
            path = os.path.join(datasets, name, m.group(1))
            if os.path.isfile(path):
                ok = "matches" if sha256(path) == m.group(3) else "DIFFERS"
            else:
                ok = "file absent"
            rows.append((name, m.group(1), m.group(3), ok))
    return rows


def cmd_out(argv):
    try:
        return subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                              text=True).stdout.strip()
    except OSError:
        return ""


def source_trees():
    """The git tree of each of SOURCE_FOLDERS at HEAD, whether the checkout's copies of them
    have local changes, and the commit: {"commit", "trees", "local_changes"} (None outside git).
    """
    commit = cmd_out(["git", "-C", ROOT, "rev-parse", "HEAD"])
    if not commit:
        return None
    trees = {f: cmd_out(["git", "-C", ROOT, "rev-parse", "HEAD:" + f]) for f in SOURCE_FOLDERS}
    changed = cmd_out(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=all",
                       "--"] + list(SOURCE_FOLDERS))
    return {"commit": commit, "trees": trees, "local_changes": bool(changed)}


def provenance(rep, wall_s):
    a = rep.args
    src = source_trees()
    commit = src["commit"] if src else "unknown (not a git checkout)"
    dirty = src and src["local_changes"]
    cache = {}
    cpath = os.path.join(a.bin, "CMakeCache.txt")
    if os.path.isfile(cpath):
        for line in open(cpath):
            m = re.match(r"([A-Z_]+):[A-Z]+=(.*)", line)
            if m:
                cache[m.group(1)] = m.group(2)
    compiler = cache.get("CMAKE_CXX_COMPILER", "")
    cpu = ""
    if os.path.isfile("/proc/cpuinfo"):
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    libs = []
    for pkg in ("libeigen3-dev", "libceres-dev", "libsuitesparse-dev",
                "libboost-program-options-dev", "libspdlog-dev", "nlohmann-json3-dev"):
        v = cmd_out(["dpkg-query", "-W", "-f=${Version}", pkg])
        libs.append("%s %s" % (pkg, v or "(not a Debian package here)"))
    md = ["<!-- provenance -->", "## Provenance\n",
          "| | |", "|---|---|",
          "| ocslam | %s, commit %s%s |" % (cmd_out([rep.runner.app("ocslam-replay"),
                                                     "--version"]),
                                            commit[:12], LOCAL_CHANGES if dirty else ""),
          "| command | `tools/ocslam-report%s --threads %d` |" % (" --quick" if a.quick else "",
                                                                a.threads),
          "| date | %s |" % time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
          "| build | %s, %s (%s) |" % (cache.get("CMAKE_BUILD_TYPE", "?"), compiler,
                                       cmd_out([compiler, "-dumpfullversion"]) if compiler
                                       else "?"),
          "| libraries | %s |" % "; ".join(libs),
          "| machine | %s, %d processors, %s, Python %s |" % (
              cpu or platform.processor(), os.cpu_count() or 0, platform.platform(),
              platform.python_version()),
          "| seeds | study seed %d, map seed 1; Table I and II in blocks of seeds %s |" % (
              SEED, ", ".join(str(x) for x in SEED_BLOCKS)),
          "| total wall time | %s |" % secs(wall_s), ""]
    md.append("| study | wall | CPU (children) | status |\n|---|---|---|---|")
    for name, w, c, st in rep.runner.studies:
        md.append("| %s | %s | %s | %s |" % (name, secs(w), secs(c), st))
    rows = dataset_checksums(a.datasets)
    md.append("\nDatasets (`%s`): the sha256 of each file listed in its SOURCE.md, checked.\n"
              % a.datasets)
    if rows:
        md.append("| dataset | files listed | sha256 checked | first file's sha256 |\n"
                  "|---|---|---|---|")
        for ds in sorted({r[0] for r in rows}):
            mine = [r for r in rows if r[0] == ds]
            bad = ["%s (%s)" % (f, ok) for _, f, _, ok in mine if ok != "matches"]
            md.append("| %s | %d | %s | %s `%s…` |" % (
                ds, len(mine), "all match" if not bad else "; ".join(bad), mine[0][1],
                mine[0][2][:16]))
        rep.checksums = rows
    else:
        md.append("No datasets found.")
    md.append("<!-- /provenance -->\n")
    return "\n".join(md)


