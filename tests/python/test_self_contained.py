"""The project stands on its own: a plain clone has everything its tests read, and its text speaks to a reader
who has only the clone (no folder beside it, no tracker)."""

import hashlib
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TEST_DATA = ROOT / "tests" / "data"


def _project_files():
    """The files of the project: git's list when this is a clone, else every file outside the build folders."""
    try:
        listed = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
        return [ROOT / name for name in listed.decode().split("\0") if name]
    except (OSError, subprocess.CalledProcessError):
        skip = {".git", ".venv", "build", "dist", "__pycache__"}
        return [p for p in ROOT.rglob("*") if p.is_file() and not skip.intersection(p.relative_to(ROOT).parts)]


def _text_files():
    for path in _project_files():
        if not path.is_file():
            continue  # deleted in the work tree but still in git's index
        data = path.read_bytes()
        if b"\0" in data[:8192]:
            continue  # binary (PNG, STL, PLY)
        yield path, data.decode("utf-8", errors="replace")


def _offending_lines(pattern):
    found = []
    for path, text in _text_files():
        for number, line in enumerate(text.splitlines(), 1):
            if pattern.search(line):
                found.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()[:100]}")
    return found


def test_no_file_reads_or_names_a_folder_beside_the_clone():
    # Written in two pieces so that this file does not name it either.
    beside = re.compile(re.escape("..") + r"/" + "shared" + r"\b")
    assert _offending_lines(beside) == []


def test_no_tracker_numbers_in_code_docs_tests_or_messages():
    tracker = re.compile(r"\bissue" + r"s? +#?[0-9]", re.IGNORECASE)
    assert _offending_lines(tracker) == []


def test_no_sections_of_a_design_document_outside_the_clone():
    # The docs/ pages are the design as it is; sections of a document a clone does not have mean nothing.
    section = re.compile("DESIGN" + r"(\s*§|\s+default|:)")
    assert _offending_lines(section) == []


def _provenance_rows():
    """(file, sha256) of every mesh that tests/data/PROVENANCE.md lists."""
    text = (TEST_DATA / "PROVENANCE.md").read_text()
    names = re.findall(r"^\| `([^`]+)` \|", text, re.MULTILINE)
    hashes = dict((name, digest) for digest, name in re.findall(r"^([0-9a-f]{64})  (\S+)$", text, re.MULTILINE))
    return names, hashes


def test_every_third_party_mesh_has_its_source_licence_and_checksum():
    names, hashes = _provenance_rows()
    on_disk = sorted(p.name for p in TEST_DATA.iterdir() if p.is_file() and p.name != "PROVENANCE.md")
    assert sorted(names) == on_disk, "tests/data/PROVENANCE.md must list exactly the meshes of tests/data/"
    text = (TEST_DATA / "PROVENANCE.md").read_text()
    for name in names:
        row = next(line for line in text.splitlines() if line.startswith(f"| `{name}` |"))
        assert re.search(r"`[0-9a-f]{40}`", row), f"{name}: no commit of its source repository"
        licence_files = re.findall(r"`(licenses/[^`]+)`", row)
        assert licence_files and all((TEST_DATA / f).is_file() for f in licence_files), f"{name}: licence notice"
        assert hashlib.sha256((TEST_DATA / name).read_bytes()).hexdigest() == hashes[name], f"{name} changed"


@pytest.mark.parametrize("name", ["LICENSE", "CITATION.cff", "CHANGELOG.md", "CONTRIBUTING.md"])
def test_the_files_a_first_user_looks_for_are_there(name):
    assert (ROOT / name).is_file()


def test_the_licence_is_the_one_pyproject_declares():
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert 'license = { text = "MIT" }' in (ROOT / "pyproject.toml").read_text()


def test_the_citation_names_the_thesis_and_the_workshop_paper():
    text = (ROOT / "CITATION.cff").read_text()
    assert text.startswith("cff-version: 1.2.0")
    assert "preferred-citation:" in text and "references:" in text
    assert text.count("Two-Fingered Grasp Planning for Randomized Bin-Picking") >= 2
