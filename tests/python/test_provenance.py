"""The committed reports were made from the code of HEAD, and README.md quotes their own wall
times (docs/report.md, "The committed examples")."""

import json
import os
import re
import subprocess

import pytest

from conftest import ROOT
from ocslam_report.provenance import SOURCE_FOLDERS

pytestmark = pytest.mark.app
REPORTS = {"full": "docs/report-full", "quick": "docs/report-quick"}


def git(*args):
    try:
        r = subprocess.run(["git", "-C", ROOT] + list(args), stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL, text=True)
    except OSError:
        return None
    return r.stdout.strip() if r.returncode == 0 else None


def report_json(kind):
    with open(os.path.join(ROOT, REPORTS[kind], "report.json")) as f:
        return json.load(f)


@pytest.mark.parametrize("kind", sorted(REPORTS))
def test_each_committed_report_was_made_from_heads_lib_apps_and_tools(kind):
    if git("rev-parse", "HEAD") is None:
        pytest.skip("not a git checkout")
    src = report_json(kind)["source"]
    assert src is not None, "the report was made outside git"
    assert not src["local_changes"], "made with local changes in lib/, apps/, bench/ or tools/"
    for folder in SOURCE_FOLDERS:
        assert src["trees"][folder] == git("rev-parse", "HEAD:" + folder), (
            "%s/ changed since %s was made at %s: regenerate it (docs/report.md)"
            % (folder, REPORTS[kind], src["commit"][:12]))


def test_readme_quotes_the_committed_reports_wall_times():
    text = open(os.path.join(ROOT, "README.md")).read()
    for kind in REPORTS:
        wall = report_json(kind)["wall_s"]
        m = re.search(r"the %s report took ([0-9.]+) (s|min)\b" % kind, text)
        assert m, "README.md does not quote the %s report's wall time" % kind
        quoted = float(m.group(1)) * (60 if m.group(2) == "min" else 1)
        assert abs(quoted - wall) <= 0.051 * (60 if m.group(2) == "min" else 1), (
            "README.md says %s %s, the %s report's provenance %.1f s" % (
                m.group(1), m.group(2), kind, wall))
