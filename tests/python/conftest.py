"""pytest set-up: the report package (tools/ocslam_report) on the path, and where the build and
the committed reports are."""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools"))


def build_dir():
    return os.environ.get("OCSLAM_BUILD", os.path.join(ROOT, "build"))
