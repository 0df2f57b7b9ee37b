"""The one atomic-write helper (no partial output file: docs/bad-input.md): a file appears whole or not at all, and
a failure leaves neither the file nor its temporary one; an older file stays as it was."""

import os

import pytest

import bestpick
from bestpick._outputs import StagedOutputs, atomic_path, output_folder, temporary_path, write_text_atomic


def test_temporary_path_is_beside_its_target_with_its_extension_and_new_each_time(tmp_path):
    target = tmp_path / "picks.json"
    first, second = temporary_path(target), temporary_path(target)
    assert first.parent == second.parent == tmp_path
    assert first.suffix == second.suffix == ".json"
    assert first.name.startswith(".picks.tmp") and str(os.getpid()) in first.name
    assert first != second


def test_atomic_path_renames_into_place_on_success(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("older\n")
    with atomic_path(target) as path:
        assert path != target and path.parent == tmp_path
        path.write_text("new\n")
        assert target.read_text() == "older\n"  # not yet
    assert target.read_text() == "new\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


@pytest.mark.parametrize("older", [None, "older\n"])
@pytest.mark.parametrize("error", [bestpick.InputError("cannot write"), KeyboardInterrupt()])
def test_atomic_path_leaves_no_file_and_no_temporary_on_failure(tmp_path, older, error):
    target = tmp_path / "out.png"
    if older is not None:
        target.write_text(older)
    with pytest.raises(type(error)):
        with atomic_path(target) as path:
            path.write_bytes(b"half a file")
            raise error
    assert sorted(p.name for p in tmp_path.iterdir()) == ([] if older is None else ["out.png"])
    if older is not None:
        assert target.read_text() == older


def test_write_text_atomic(tmp_path):
    target = tmp_path / "report.md"
    assert write_text_atomic(target, "σ ≥ 0\n") == target
    assert target.read_text(encoding="utf-8") == "σ ≥ 0\n"
    assert [p.name for p in tmp_path.iterdir()] == ["report.md"]


def test_write_text_atomic_failure_leaves_nothing(tmp_path):
    with pytest.raises(TypeError):
        write_text_atomic(tmp_path / "x.json", object())  # not text: fails while writing
    assert list(tmp_path.iterdir()) == []


def test_staged_outputs_all_or_none(tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.png"
    b.write_text("older\n")
    with pytest.raises(bestpick.InputError):
        with StagedOutputs() as outputs:
            outputs.path(a).write_text("a\n")
            outputs.path(b).write_text("b\n")
            raise bestpick.InputError("the second step failed")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.png"] and b.read_text() == "older\n"
    with StagedOutputs() as outputs:
        outputs.path(a).write_text("a\n")
        outputs.path(b).write_text("b\n")
    assert a.read_text() == "a\n" and b.read_text() == "b\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json", "b.png"]


def test_output_folder(tmp_path):
    folder = tmp_path / "a" / "b"
    assert output_folder(folder, create=False) == folder and not folder.exists()
    assert output_folder(folder) == folder and folder.is_dir()
    (tmp_path / "file").write_text("x")
    with pytest.raises(bestpick.InputError, match="exists and is not a folder"):
        output_folder(tmp_path / "file")
