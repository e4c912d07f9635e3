#!/usr/bin/env python3
"""Checks that every test case that runs an app or reads the datasets has a tier (tests/README.md).

A test case runs an app when its body, or a function or class of its file that it uses (followed
to any depth), calls appPath(), run() or names OCSLAM_BIN_DIR; it reads the datasets when they
call datasetsDir(), datasetAvailable() or SKIP_WITHOUT(). Such a case must be matched by a
pattern of a list of tests/CMakeLists.txt that fits (otherwise it lands in `unit`): one that runs
an app by the app or the app-and-dataset list, one that reads the datasets by the dataset or the
app-and-dataset list, one that does both by the app-and-dataset list; the soak list fits all.
Parameterised cases are checked under each INSTANTIATE_TEST_SUITE_P prefix of their file, as
Prefix/Suite.Name/0.

Usage: check_tiers.py TESTS_DIR (prints each case without a fitting tier; exit status 1 if any).
"""

import fnmatch
import glob
import os
import re
import sys

MARKERS = {
    # run( as a call of testing::run, not a member's call or definition (Oracle::run()).
    "app": re.compile(r"\bappPath\s*\(|\bOCSLAM_BIN_DIR\b|(?<![\w.>])(?<!void )run\s*\("),
    "dataset": re.compile(r"\bdatasetsDir\s*\(|\bdatasetAvailable\s*\(|\bSKIP_WITHOUT\s*\("),
}
LISTS = ("OCSLAM_SOAK_TESTS", "OCSLAM_DATASET_TESTS", "OCSLAM_APP_TESTS",
         "OCSLAM_APP_DATASET_TESTS")
# The lists that fit a case, by what it needs.
FITTING = {
    frozenset({"app"}): {"OCSLAM_APP_TESTS", "OCSLAM_APP_DATASET_TESTS", "OCSLAM_SOAK_TESTS"},
    frozenset({"dataset"}): {"OCSLAM_DATASET_TESTS", "OCSLAM_APP_DATASET_TESTS",
                             "OCSLAM_SOAK_TESTS"},
    frozenset({"app", "dataset"}): {"OCSLAM_APP_DATASET_TESTS", "OCSLAM_SOAK_TESTS"},
}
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


def tier_patterns(cmake_text):
    """List name -> its gtest name patterns."""
    patterns = {}
    for name in LISTS:
        m = re.search(r"set\(" + name + r"\s(.*?)\)\s*$", cmake_text, re.S | re.M)
        if not m:
            sys.exit("check_tiers.py: no list %s in tests/CMakeLists.txt" % name)
        patterns[name] = re.findall(r'"([^"]+)"', m.group(1))
    return patterns


def untiered(tests_dir):
    patterns = tier_patterns(open(os.path.join(tests_dir, "CMakeLists.txt")).read())
    missing, checked = [], 0
    for path in sorted(glob.glob(os.path.join(tests_dir, "*_test.cpp"))):
        text = strip(open(path, encoding="utf-8").read())
        blocks = top_level_blocks(text)
        prefixes = {}
        for m in re.finditer(r"INSTANTIATE_TEST_SUITE_P\s*\(\s*(\w+)\s*,\s*(\w+)", text):
            prefixes.setdefault(m.group(2), []).append(m.group(1))
        # The file's functions and classes, and what each needs, to a fixed point.
        helpers, bodies = {}, {}
        for head, body in blocks:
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
        for head, body in blocks:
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
                lists = [k for k, ps in patterns.items()
                         if any(fnmatch.fnmatchcase(name, p) for p in ps)]
                if not set(lists) & FITTING[frozenset(what)]:
                    missing.append("%s: %s (%s; in %s)" % (
                        os.path.basename(path), name, " and ".join(sorted(what)),
                        " and ".join(lists) if lists else "no list, so unit"))
    return missing, checked


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    missing, checked = untiered(sys.argv[1])
    for line in missing:
        print("no fitting tier: " + line)
    print("%d test cases run an app or read the datasets; %d have no fitting tier"
          % (checked, len(missing)))
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
