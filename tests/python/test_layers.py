"""docs/architecture.md and lib/CMakeLists.txt agree with the code: each layer declares exactly
the layers its files include, the page's graph and stack show those declarations, and its file
table names every header of each layer and nothing else."""

import glob
import os
import re

import pytest

from conftest import ROOT

LIB = os.path.join(ROOT, "lib")
ARCH = open(os.path.join(ROOT, "docs", "architecture.md")).read()


def declared():
    """{layer: set of DEPS}, in the order of lib/CMakeLists.txt."""
    text = open(os.path.join(LIB, "CMakeLists.txt")).read()
    out = {}
    for m in re.finditer(r"ocslam_layer\((\w+)([^)]*)\)", text):
        deps = re.search(r"DEPS\s+([\w\s]+?)(?:PUBLIC_LIBS|PRIVATE_LIBS|$)", m.group(2))
        out[m.group(1)] = set(deps.group(1).split()) if deps else set()
    return out


LAYERS = declared()


def included(layer):
    used = set()
    for f in glob.glob(os.path.join(LIB, "ocslam", layer, "*")):
        for inc in re.findall(r'#include\s+"ocslam/(\w+)/', open(f).read()):
            if inc != layer:
                used.add(inc)
    return used


def test_every_folder_is_a_layer():
    folders = {d for d in os.listdir(os.path.join(LIB, "ocslam"))
               if os.path.isdir(os.path.join(LIB, "ocslam", d))}
    assert folders == set(LAYERS)


@pytest.mark.parametrize("layer", sorted(LAYERS))
def test_a_layer_declares_exactly_what_its_files_include(layer):
    assert included(layer) == LAYERS[layer]


def test_the_graph_shows_the_declarations():
    graph = ARCH[ARCH.index("```mermaid"):]
    graph = graph[:graph.index("```", 3)]
    shown = {}
    for m in re.finditer(r"^\s+(\w+) --> ([\w &]+)$", graph, re.M):
        shown[m.group(1)] = set(x.strip() for x in m.group(2).split("&"))
    assert shown == {k: v for k, v in LAYERS.items() if v}


def test_the_stack_shows_the_declarations():
    for layer, deps in LAYERS.items():
        m = re.search(r"^    %s +([\w -]+?)(?: +\(\+.*\))?$" % layer, ARCH, re.M)
        assert m, layer
        words = set(m.group(1).split()) - {"-"}
        assert words == deps, layer


@pytest.mark.parametrize("layer", sorted(LAYERS))
def test_the_file_table_names_every_header_and_no_other(layer):
    row = re.search(r"^\| `%s/` \| (.*) \|$" % layer, ARCH, re.M)
    assert row, layer
    # The file stems are the backticked lower-case words of the row that name a header.
    headers = {os.path.basename(h)[:-2] for h in
               glob.glob(os.path.join(LIB, "ocslam", layer, "*.h"))}
    named = set(re.findall(r"`([a-z0-9_]+)`", row.group(1)))
    missing = headers - named
    assert not missing, "%s/ headers missing from docs/architecture.md: %s" % (layer, missing)
    # a snake_case name that is no header of the layer (a stale file name)
    stale = {n for n in named if "_" in n and n not in headers}
    allowed = {n for n in stale if any(n in open(f).read() for f in glob.glob(
        os.path.join(LIB, "ocslam", layer, "*")))}
    assert stale == allowed, "%s/: docs/architecture.md names %s" % (layer, stale - allowed)
