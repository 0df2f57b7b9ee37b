"""The C++ modules include only modules below them (docs/architecture.md, "The modules"), read from the #include
lines of include/ and src/."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# Bottom to top. synth (rendering, sensor models) is a leaf: it may include anything, nothing in the library
# includes it.
ORDER = ["core", "mesh", "gripper", "grasp", "quality", "perception", "pile", "picks", "io", "cycle"]
LEAVES = ["synth"]
_INCLUDE = re.compile(r'^\s*#\s*include\s+[<"](?:bestpick/)?([a-z_]+)/[^>"]+[>"]', re.M)


def module_of(path):
    parts = path.relative_to(ROOT).parts
    return parts[2] if parts[0] == "include" else parts[1]


def edges():
    """(including file, its module, the included module) for every project include of the library's code."""
    files = [*ROOT.glob("include/bestpick/*/*.hpp"), *ROOT.glob("src/*/*.hpp"), *ROOT.glob("src/*/*.cpp")]
    for path in files:
        module = module_of(path)
        if module == "bench":
            continue  # the benchmark executable is a user of the library, not part of it
        for included in _INCLUDE.findall(path.read_text()):
            if included in ORDER + LEAVES and included != module:
                yield path.relative_to(ROOT), module, included


def test_every_module_is_known():
    modules = {module_of(p) for p in ROOT.glob("src/*/*.cpp")} - {"bench"}
    assert modules == set(ORDER + LEAVES)


def test_modules_include_only_modules_below_them():
    against = [(str(f), m, i) for f, m, i in edges() if m in ORDER and (i in LEAVES or ORDER.index(i) > ORDER.index(m))]
    assert against == []


def test_nothing_in_the_library_includes_synth():
    assert [str(f) for f, m, i in edges() if i == "synth"] == []


def test_the_check_sees_the_includes():
    # The graph is not empty: pile builds on perception, io on pile, the cycle on io.
    found = {(m, i) for _, m, i in edges()}
    assert {("pile", "perception"), ("io", "pile"), ("cycle", "io"), ("synth", "pile")} <= found
