"""Hostile mesh files from the command line: a truncated, bit-flipped or mis-counted
PLY, a PLY cut inside its header, counts of 10^9, an OBJ vertex written "1,5" give one line and exit 2, at once."""

import random
import re

import bestpick
from test_cli import run_cli


def _demo_ply():
    return bestpick.data_path("conrod/conrod.ply").read_bytes()


def _refused(result):
    lines = result.stderr.strip().splitlines()
    return result.returncode == 2 and len(lines) == 1 and lines[0].startswith("bestpick: error: ")


def test_truncated_and_bit_flipped_ply_give_one_line_and_exit_2(tmp_path):
    ply = _demo_ply()
    header = ply.index(b"end_header") + 11
    cuts = [10, 60, header - 3, header + 1, header + 1000, len(ply) // 2, len(ply) - 1]
    rng = random.Random(3)
    flips = []
    for _ in range(6):
        data = bytearray(ply)
        at = rng.randrange(header) if len(flips) % 2 == 0 else rng.randrange(header, len(ply))
        data[at] ^= 1 << rng.randrange(8)
        flips.append(bytes(data))
    for i, data in enumerate([ply[:cut] for cut in cuts] + flips):
        path = tmp_path / f"part{i}.ply"
        path.write_bytes(data)
        result = run_cli("info", str(path))
        # A flipped coordinate bit may still be a mesh; nothing may crash (a signal) or print more than one line.
        assert result.returncode in (0, 2), (i, result.returncode, result.stderr)
        if i < len(cuts):
            assert _refused(result) and f"part{i}.ply" in result.stderr, (i, result.stderr)
    out = tmp_path / "grasps.json"
    result = run_cli("generate", "--part", str(tmp_path / "part5.ply"), "-o", str(out))
    assert _refused(result) and "not a readable mesh" in result.stderr and not out.exists()


def test_counts_and_numbers_that_used_to_hang_are_refused_at_once(tmp_path):
    ply = _demo_ply()
    cases = {
        "cut-header.ply": ply[: ply.index(b"end_header") - 1],
        # The shipped part's own vertex count (whatever it is) replaced by a billion.
        "billion.ply": re.sub(rb"element vertex \d+", b"element vertex 1000000000", ply, count=1),
        "comma.obj": b"v 0 0 0\nv 1,5 0 0\nv 0 1 0\nf 1 2 3\n",
        "billion.off": b"OFF\n1000000000 1000000000 0\n0 0 0\n",
    }
    for name, data in cases.items():
        path = tmp_path / name
        path.write_bytes(data)
        result = run_cli("info", str(path))
        assert _refused(result) and name in result.stderr, (name, result.stderr)


def test_outputs_are_checked_before_any_work(tmp_path):
    """An output that cannot be written is refused first: no work done, no partial file (generate -o '' used to
    print ': cannot write: Success' after the whole run; pick --png into a missing folder left picks.json)."""
    part = str(bestpick.data_path("conrod/conrod.ply"))
    wire = str(bestpick.data_path("conrod/wireframe.json"))
    afile = tmp_path / "afile"
    afile.write_text("x")
    for output, pattern in (
        ("", "expected a file path"),
        (str(afile / "g.json"), "is not a folder"),
        (str(tmp_path / "missing" / "g.json"), "does not exist"),
        (str(tmp_path), "is a folder, expected a file path"),
    ):
        result = run_cli("generate", "--part", part, "--wireframe", wire, "-o", output)
        assert _refused(result) and pattern in result.stderr, (output, result.stderr)
        assert "generate grasps" not in result.stderr  # refused before the sweep's progress bar
    scene = str(bestpick.data_path("demo_pile") / "scene.json")
    picks = tmp_path / "picks.json"
    result = run_cli(
        "pick",
        "--grasps",
        "unused.json",
        "--scene",
        scene,
        "-o",
        str(picks),
        "--png",
        str(tmp_path / "nowhere" / "best.png"),
    )
    assert _refused(result) and "nowhere" in result.stderr and not picks.exists()
    result = run_cli("synth", "--part", part, "-o", str(afile / "pile"))
    assert _refused(result) and "is not a folder" in result.stderr


def _one_error_line(result):
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 2 and len(lines) == 1 and lines[0].startswith("bestpick: error: "), (
        result.returncode,
        result.stderr,
    )
    return lines[0]


def test_outputs_that_are_inputs_or_unsaveable_are_refused_first(tmp_path):
    part = str(bestpick.data_path("conrod/conrod.ply"))
    wire = tmp_path / "wireframe.json"
    wire.write_bytes(bestpick.data_path("conrod/wireframe.json").read_bytes())
    line = _one_error_line(run_cli("generate", "--part", part, "--wireframe", str(wire), "-o", str(wire)))
    assert "-o/--output" in line and "is the input file of --wireframe" in line
    assert wire.read_bytes() == bestpick.data_path("conrod/wireframe.json").read_bytes()
    scene = str(bestpick.data_path("demo_pile") / "scene.json")
    line = _one_error_line(run_cli("pile", "--scene", scene, "-o", str(tmp_path / "pile.xyz")))
    assert "pile.xyz" in line and "expected a mesh file name ending in .ply, .stl or .obj" in line
    line = _one_error_line(
        run_cli(
            "pick",
            "--grasps",
            "g.json",
            "--scene",
            scene,
            "-o",
            str(tmp_path / "a.png"),
            "--png",
            str(tmp_path / "a.png"),
        )
    )
    assert "--png" in line and "is also the file of -o/--output" in line
    assert list(tmp_path.iterdir()) == [wire]


def test_a_read_only_folder_is_refused_before_any_work(tmp_path):
    import os

    import pytest

    folder = tmp_path / "locked"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        if os.access(folder, os.W_OK):
            pytest.skip("this user may write into a read-only folder (root)")
        part = str(bestpick.data_path("conrod/conrod.ply"))
        line = _one_error_line(run_cli("generate", "--part", part, "-o", str(folder / "g.json")))
        assert "cannot write into the folder" in line and "locked" in line
        line = _one_error_line(run_cli("make-conrod", "-o", str(folder / "out")))
        assert "cannot write into the folder" in line
    finally:
        folder.chmod(0o755)
    assert list(folder.iterdir()) == []


def test_a_folder_the_system_says_is_read_only_is_named(tmp_path, monkeypatch, capsys):
    """The same check as above for any user (root may write into a chmod 555 folder, not into a read-only file
    system): whatever os.access says for the folder is what the refusal follows."""
    import os

    from bestpick import cli

    real_access = os.access
    monkeypatch.setattr(
        os, "access", lambda path, mode: False if str(path) == str(tmp_path) else real_access(path, mode)
    )
    part = str(bestpick.data_path("conrod/conrod.ply"))
    assert cli.main(["generate", "--part", part, "-o", str(tmp_path / "g.json")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cannot write into the folder" in err and "read-only" in err
    assert list(tmp_path.iterdir()) == []


def _demo_grasps(tmp_path):
    """The demo con-rod's grasp set (plane contacts, as the demo's), made once per test."""
    from bestpick import cli

    out = tmp_path / "grasps.json"
    part = str(bestpick.data_path("conrod/conrod.ply"))
    wire = str(bestpick.data_path("conrod/wireframe.json"))
    assert cli.main(["generate", "--part", part, "--wireframe", wire, "--contact-model", "plane", "-o", str(out)]) == 0
    return out


def test_pick_writes_both_files_or_neither(tmp_path, monkeypatch, capsys):
    """A failure while drawing --png, after picks.json was made, leaves neither file (and no temporary one); an
    older picks.json stays as it was."""
    from bestpick import cli, plots

    grasps = _demo_grasps(tmp_path)
    scene = str(bestpick.data_path("demo_pile") / "scene.json")
    picks, png = tmp_path / "picks.json", tmp_path / "best.png"
    picks.write_text("older\n")

    def broken(*args, **kwargs):
        raise bestpick.InputError("best.png: cannot draw\nsecond line")

    monkeypatch.setattr(plots, "show_picks", broken)
    capsys.readouterr()
    assert cli.main(["pick", "--grasps", str(grasps), "--scene", scene, "-o", str(picks), "--png", str(png)]) == 2
    assert capsys.readouterr().err == "bestpick: error: best.png: cannot draw second line\n"
    assert picks.read_text() == "older\n" and not png.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["grasps.json", "picks.json"]
    monkeypatch.undo()
    assert cli.main(["pick", "--grasps", str(grasps), "--scene", scene, "-o", str(picks), "--png", str(png)]) == 0
    assert picks.read_text().startswith("{") and png.stat().st_size > 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["best.png", "grasps.json", "picks.json"]


def test_pick_png_on_a_depth_only_scene(tmp_path, capsys):
    """A scene with a depth map and no stereo pair: --png draws over the depth map (it used to fail with
    ': no such image file' after writing picks.json)."""
    import json
    import shutil

    from bestpick import cli

    grasps = _demo_grasps(tmp_path)
    source = bestpick.data_path("demo_pile")
    shutil.copy(source / "depth.png", tmp_path / "depth.png")
    scene = json.loads((source / "scene.json").read_text())
    scene["part"]["path"] = str(bestpick.data_path("conrod/conrod.ply"))
    scene["images"] = {"depth": "depth.png", "depth_metres_per_count": scene["images"]["depth_metres_per_count"]}
    scene.pop("stereo", None)
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    picks, png = tmp_path / "picks.json", tmp_path / "best.png"
    status = cli.main(
        ["pick", "--grasps", str(grasps), "--scene", str(tmp_path / "scene.json"), "-o", str(picks), "--png", str(png)]
    )
    assert status == 0, capsys.readouterr().err
    assert json.loads(picks.read_text())["picks"] and png.stat().st_size > 0


def test_make_conrod_leaves_no_partial_folder(tmp_path, monkeypatch, capsys):
    from bestpick import cli, nominal

    def broken(*args, **kwargs):
        raise bestpick.InputError("nominal: cannot write")

    monkeypatch.setattr(nominal, "save_grasp_poses", broken)
    assert cli.main(["make-conrod", "-o", str(tmp_path)]) == 2
    assert list(tmp_path.iterdir()) == []


def test_last_line_of_defence(monkeypatch, capsys, tmp_path):
    """Whatever reaches main: an InputError of several lines is one line; the core running out of memory or a
    number too large is a one-line error naming the command (exit 2); a file the system refuses names the file
    (exit 2); anything else stays a one-line internal error (exit 1)."""
    from bestpick import cli

    part = str(bestpick.data_path("conrod/conrod.ply"))
    argv = ["info", part]
    cases = [
        (bestpick.InputError("first\n  second\r\nthird"), 2, "bestpick: error: first second third"),
        (MemoryError("std::bad_alloc"), 2, "bestpick: error: info: the input needs more memory"),
        (
            OverflowError("Python int too large to convert to C int"),
            2,
            "bestpick: error: info: a number is too large (Python int too large to convert to C int)",
        ),
        (
            PermissionError(13, "Permission denied", str(tmp_path / "x.json")),
            2,
            f"bestpick: error: {tmp_path / 'x.json'}: Permission denied",
        ),
        (
            UnicodeDecodeError("utf-8", b"\xff", 0, 1, "invalid start byte"),
            2,
            "bestpick: error: info: a file holds text that is not UTF-8",
        ),
        (RuntimeError("oops\nmore"), 1, "bestpick: internal error: RuntimeError: oops more"),
    ]
    for error, status, start in cases:

        def raising(args, error=error):
            raise error

        monkeypatch.setattr(cli, "cmd_info", raising)
        assert cli.main(argv) == status, error
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith(start), (error, err)


def _stereo_scene(folder, edit_scene=None, edit_calibration=None):
    """The demo pile's stereo scene (its depth map left out, so that the pair is used) in `folder`, edited."""
    import json
    import shutil

    source = bestpick.data_path("demo_pile")
    for name in ("left.png", "right.png", "depth.png"):
        shutil.copy(source / name, folder / name)
    calibration = (source / "calib.yml").read_text()
    (folder / "calib.yml").write_text(edit_calibration(calibration) if edit_calibration else calibration)
    scene = json.loads((source / "scene.json").read_text())
    scene["part"]["path"] = str(bestpick.data_path("conrod/conrod.ply"))
    del scene["images"]["depth"], scene["images"]["depth_metres_per_count"]
    if edit_scene:
        edit_scene(scene)
    (folder / "scene.json").write_text(json.dumps(scene))
    return folder / "scene.json"


def test_stereo_parameters_images_and_calibration_are_checked_by_pile_and_pick(tmp_path):
    """pile and pick refuse, in one line and with exit 2, what they used to take without a word: a min_disparity
    beyond any image, a search that leaves the image's width, a 16-bit depth map as the left image, and an image
    size in the calibration file that is no number."""
    grasps = _demo_grasps(tmp_path)
    cases = {
        "million": (lambda s: s["stereo"].update(min_disparity=1_000_000), None, r"stereo\.min_disparity: expected"),
        "past the width": (lambda s: s["stereo"].update(min_disparity=600), None, r"leaves the 640-pixel-wide image"),
        "depth as left": (
            lambda s: s["images"].update(left="depth.png"),
            None,
            r"depth\.png: a 16-bit image.*images\.left",
        ),
        "height abc": (
            None,
            lambda c: c.replace("image_height: 480", "image_height: abc"),
            r"'image_height': expected an integer",
        ),
    }
    for i, (name, (edit_scene, edit_calibration, message)) in enumerate(cases.items()):
        folder = tmp_path / f"case{i}"
        folder.mkdir()
        scene = _stereo_scene(folder, edit_scene, edit_calibration)
        for command in (
            ["pile", "--scene", str(scene), "-o", str(folder / "pile.ply")],
            ["pick", "--scene", str(scene), "--grasps", str(grasps), "-o", str(folder / "picks.json")],
        ):
            result = run_cli(*command)
            assert _refused(result) and re.search(message, result.stderr), (name, command[0], result.stderr)
            assert not (folder / "pile.ply").exists() and not (folder / "picks.json").exists(), name
    # The unedited scene still plans.
    folder = tmp_path / "unedited"
    folder.mkdir()
    result = run_cli(
        "pick", "--scene", str(_stereo_scene(folder)), "--grasps", str(grasps), "-o", str(folder / "p.json")
    )
    assert result.returncode == 0, result.stderr
