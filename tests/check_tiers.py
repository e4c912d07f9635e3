#!/usr/bin/env python3
"""Checks that every test file has a tier and a layer, and every case fits its file's tier.

The tier of a test file is in its name (tests/README.md): <topic>_test.cpp unit,
<topic>_app_test.cpp app, <topic>_dataset_test.cpp dataset, <topic>_app_dataset_test.cpp app and
dataset, <topic>_soak_test.cpp soak; the file lives in tests/<layer>/, a layer of lib/ocslam.
A test case runs an app when its body, or a function or class of its file or of a header of its
folder that it uses (followed to any depth), calls appPath(), run() or names OCSLAM_BIN_DIR; it
reads the datasets when they call datasetsDir(), datasetAvailable() or SKIP_WITHOUT(). A unit
case may need neither, an app case may run apps, a dataset case may read the datasets, an
app-and-dataset case both; a soak case anything. Parameterised cases are reported under each
INSTANTIATE_TEST_SUITE_P prefix of their file, as Prefix/Suite.Name/0.

Usage: check_tiers.py TESTS_DIR (prints each misplaced file or case; exit status 1 if any).
"""

import os
import re
import sys

MARKERS = {
    # run( as a call of testing::run, not a member's call or definition (Oracle::run()).
    "app": re.compile(r"\bappPath\s*\(|\bOCSLAM_BIN_DIR\b|(?<![\w.>])(?<!void )run\s*\("),
    "dataset": re.compile(r"\bdatasetsDir\s*\(|\bdatasetAvailable\s*\(|\bSKIP_WITHOUT\s*\("),
}
LAYERS = ("core", "models", "io", "sim", "estimators", "association", "eval", "batch",
          "registry", "replay", "output", "app")
# File-name ending -> (tier, what its cases may need); the longest endings first.
TIERS = (
    ("_app_dataset_test.cpp", "app and dataset", {"app", "dataset"}),
    ("_app_test.cpp", "app", {"app"}),
    ("_dataset_test.cpp", "dataset", {"dataset"}),
    ("_soak_test.cpp", "soak", {"app", "dataset"}),
    ("_test.cpp", "unit", set()),
)
TEST_HEAD = re.compile(r"\bTEST(_F|_P)?\s*\(\s*(\w+)\s*,\s*(\w+)\s*\)\s*$")
FUNCTION_HEAD = re.compile(r"(\w+)\s*\((?:[^()]|\([^()]*\))*\)\s*(?:const\s*)?(?:->[^{]*)?$")
CLASS_HEAD = re.compile(r"\b(?:class|struct)\s+(\w+)\b[^;]*$")


def strip(text):
    """The text without comments and with every string or character literal emptied."""
    out, i, n = [], 0, len(text)
    while i < n:
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
        elif text.startswith('R"', i) and (i == 0 or not re.match(r"\w", text[i - 1])):
            delim = re.match(r'R"([^(\s]*)\(', text[i:]).group(1)
            j = text.find(")" + delim + '"', i)
            i = n if j < 0 else j + len(delim) + 2
            out.append('""')
        elif text[i] in "\"'" and not (text[i] == "'" and i > 0 and text[i - 1].isdigit()):
            quote, j = text[i], i + 1
            while j < n and text[j] != quote:
                j += 2 if text[j] == "\\" else 1
            out.append(quote * 2)
            i = j + 1
        else:
            out.append(text[i])
            i += 1
    return "".join(out)


def top_level_blocks(text):
    """(header, body) of every brace block outside any other, looking through namespaces."""
    blocks, namespaces = [], []
    depth, start, head_start, last = 0, None, 0, 0
    for i, c in enumerate(text):
        if c == "{":
            if depth == len(namespaces) and re.search(r"\bnamespace\b[^;{}]*$", text[last:i]):
                namespaces.append(depth)
                depth += 1
                last = i + 1
                continue
            if depth == len(namespaces):
                start, head_start = i, last
            depth += 1
        elif c == "}":
            depth -= 1
            if namespaces and depth == namespaces[-1]:
                namespaces.pop()
                last = i + 1
            elif depth == len(namespaces) and start is not None:
                blocks.append((text[head_start:start].strip(), text[start:i + 1]))
                start, last = None, i + 1
        elif c == ";" and depth == len(namespaces):
            last = i + 1
    return blocks


def needs(body, helpers):
    """The tiers `body` needs, directly or through the helpers (name -> (pattern, tiers))."""
    found = {tier for tier, marker in MARKERS.items() if marker.search(body)}
    for pattern, tiers in helpers.values():
        if pattern.search(body):
            found |= tiers
    return found


def file_tier(name):
    """(tier, what its cases may need) of a test file's name."""
    for ending, tier, allowed in TIERS:
        if name.endswith(ending):
            return tier, allowed
    raise ValueError(name)


def helper_needs(texts):
    """name -> (pattern, tiers) of the functions and classes of `texts` that need a tier."""
    helpers, bodies = {}, {}
    for text in texts:
        for head, body in top_level_blocks(text):
            if TEST_HEAD.search(head):
                continue
            m = CLASS_HEAD.search(head)
            if m:
                bodies[m.group(1)] = (re.compile(r"\b%s\b" % m.group(1)), body)
                continue
            m = FUNCTION_HEAD.search(head)
            if m and m.group(1) not in ("if", "for", "while", "switch"):
                name = m.group(1)
                pattern = re.compile(r"(?<![\w.>])%s\s*[(<]" % name)
                old = bodies.get(name, (pattern, ""))[1]
                bodies[name] = (pattern, old + body)  # overloads share a name
    changed = True
    while changed:
        changed = False
        for name, (pattern, body) in bodies.items():
            tiers = needs(body, {k: v for k, v in helpers.items() if k != name})
            if tiers and helpers.get(name, (None, set()))[1] != tiers:
                helpers[name] = (pattern, tiers)
                changed = True
    return helpers


def misplaced(tests_dir):
    problems, checked = [], 0
    paths = []
    for root, dirs, files in os.walk(tests_dir):
        dirs[:] = sorted(d for d in dirs if d not in ("corpus", "python"))
        paths += [os.path.join(root, f) for f in sorted(files) if f.endswith("_test.cpp")]
    for path in paths:
        rel = os.path.relpath(path, tests_dir)
        folder = os.path.dirname(rel)
        if folder not in LAYERS:
            problems.append("%s: not in a layer folder tests/<layer>/ (%s)"
                            % (rel, ", ".join(LAYERS)))
            continue
        tier, allowed = file_tier(os.path.basename(path))
        text = strip(open(path, encoding="utf-8").read())
        # The headers of the file's own folder that it includes (its <topic>_fixtures.h).
        local = []
        if folder:
            for inc in re.findall(r'#include\s*"([^"/]+)"', open(path, encoding="utf-8").read()):
                header = os.path.join(os.path.dirname(path), inc)
                if os.path.exists(header):
                    local.append(strip(open(header, encoding="utf-8").read()))
        helpers = helper_needs(local + [text])
        prefixes = {}
        for m in re.finditer(r"INSTANTIATE_TEST_SUITE_P\s*\(\s*(\w+)\s*,\s*(\w+)", text):
            prefixes.setdefault(m.group(2), []).append(m.group(1))
        for head, body in top_level_blocks(text):
            m = TEST_HEAD.search(head)
            what = needs(body, helpers) if m else set()
            if not what:
                continue
            kind, suite, case = m.groups()
            names = ["%s.%s" % (suite, case)]
            if kind == "_P":
                names = ["%s/%s.%s/0" % (p, suite, case) for p in prefixes.get(suite, [])]
            for name in names:
                checked += 1
                if not what <= allowed:
                    problems.append("%s: %s needs %s, but the file's tier is %s" % (
                        rel, name, " and ".join(sorted(what)), tier))
    return problems, checked, len(paths)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    problems, checked, files = misplaced(sys.argv[1])
    for line in problems:
        print("misplaced: " + line)
    print("%d test files; %d test cases run an app or read the datasets; %d problems"
          % (files, checked, len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
