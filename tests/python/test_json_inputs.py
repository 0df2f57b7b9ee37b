"""Hostile JSON through the bindings and the command line: a number beyond a double or
invalid UTF-8 is an InputError of one line naming the file and the field (or line and column), and the CLI exits 2
with one line ``bestpick: error: ...``, not an internal error."""

import json

import pytest

import bestpick
from test_cli import run_cli


def _gripper_with_overflow(tmp_path):
    text = bestpick.Gripper.default().to_json()
    data = json.loads(text)
    data["finger"]["width"] = "@@"
    path = tmp_path / "g.json"
    path.write_text(json.dumps(data).replace('"@@"', "1e999"))
    return path


def _wireframe_with_bad_utf8(tmp_path):
    path = tmp_path / "w.json"
    path.write_bytes(
        b'{"format": "bestpick.wireframe", "version": 1, "unit": "m\xff",\n'
        b' "segments": [{"a": [0, 0, 0], "b": [0, 0, 0.1]}]}'
    )
    return path


def _one_line(message, file_name):
    assert "\n" not in message.strip(), message
    assert "json.exception" not in message and "last read" not in message, message
    assert file_name in message, message


def test_the_bindings_raise_input_error_naming_file_and_field(tmp_path):
    gripper = _gripper_with_overflow(tmp_path)
    with pytest.raises(bestpick.InputError) as e:
        bestpick.Gripper.load(path=str(gripper))
    _one_line(str(e.value), "g.json")
    assert "finger.width: expected a finite number, got 1e999" in str(e.value)

    wireframe = _wireframe_with_bad_utf8(tmp_path)
    with pytest.raises(bestpick.InputError) as e:
        bestpick.Wireframe.load(path=str(wireframe))
    _one_line(str(e.value), "w.json")
    assert "line 1, column 58: invalid UTF-8 in a string" in str(e.value)

    with pytest.raises(bestpick.InputError) as e:
        bestpick.pose_from_json(text='{"position": [0, 0, -1e999], "quaternion": [0, 0, 0, 1]}')
    assert "position[2]: expected a finite number, got -1e999" in str(e.value)


def test_the_cli_exits_2_with_one_line(tmp_path):
    part = str(bestpick.data_path("conrod/conrod.ply"))
    wire = str(bestpick.data_path("conrod/wireframe.json"))
    out = tmp_path / "grasps.json"
    cases = [
        (["--wireframe", wire, "--gripper", str(_gripper_with_overflow(tmp_path))], "g.json: finger.width"),
        (["--wireframe", str(_wireframe_with_bad_utf8(tmp_path))], "w.json: line 1, column 58"),
    ]
    for extra, expected in cases:
        result = run_cli("generate", "--part", part, *extra, "-o", str(out))
        lines = result.stderr.strip().splitlines()
        assert result.returncode == 2, result.stderr
        assert len(lines) == 1 and lines[0].startswith("bestpick: error: "), result.stderr
        assert expected in lines[0], lines[0]
        assert not out.exists()
