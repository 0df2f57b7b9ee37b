"""Command-line values out of range: every number an option takes is checked against its documented
range before any work, and a grid beyond the sample budget is refused naming its count. Each refusal is one line
`bestpick: error: ...` naming the option and what was expected, exit 2, and no output file."""

import pytest

import bestpick
from bestpick import cli
from test_cli import run_cli

PART = str(bestpick.data_path("conrod/conrod.ply"))
WIREFRAME = str(bestpick.data_path("conrod/wireframe.json"))
SCENE = str(bestpick.data_path("demo_pile") / "scene.json")


def refusal(capsys, argv):
    """Runs the CLI in this process; returns its one error line (asserting exit 2 and one line)."""
    status = cli.main(argv)
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert status == 2, err
    assert len(lines) == 1, err
    assert lines[0].startswith("bestpick: error: "), err
    return lines[0]


# (arguments after the command's required ones, the option named, what it says was expected)
GENERATE = [
    (["--threads", "100000"], "--threads", "expected an integer 0 (all cores) or 1..1024, got '100000'"),
    (["--threads", "99999999999999999999"], "--threads", "expected an integer 0 (all cores) or 1..1024"),
    (["--threads", "-3"], "--threads", "expected an integer"),
    (["--threads", "two"], "--threads", "expected an integer"),
    (["--edges", "2147483648"], "--edges", "expected an integer in 3..32, got '2147483648'"),
    (["--edges", "1000000"], "--edges", "expected an integer in 3..32"),
    (["--edges", "2"], "--edges", "expected an integer in 3..32"),
    (["--step", "-1mm"], "--step", "expected a length in 0.1mm..1m"),
    (["--step", "1e-9"], "--step", "expected a length in 0.1mm..1m"),
    (["--step", "3furlong"], "--step", "length '3furlong': expected a number with an optional unit m, cm, mm or inch"),
    (["--step", "nan"], "--step", "length 'nan': expected a number"),
    (["--step", "1e999"], "--step", "expected a length in 0.1mm..1m, got '1e999'"),
    (["--angle-step", "-0.1"], "--angle-step", "expected a number 0 (automatic) or 0..3.14159"),
    (["--angle-step", "4"], "--angle-step", "expected a number 0 (automatic) or 0..3.14159"),
    (["--angle-step", "inf"], "--angle-step", "got 'inf'"),
    (["--epsilon", "-1e-3"], "--epsilon", "expected a length in 0..100mm"),
    (["--gamma", "0.5"], "--gamma", "expected a number in 1..100"),
    (["--gamma", "1e999"], "--gamma", "expected a number in 1..100"),
    (["--mu", "-.5"], "--mu", "expected a number in 0..10"),
    (["--contact-spacing", "1e-9"], "--contact-spacing", "expected a length 0 (the section's ends) or 0.1mm..1m"),
]


@pytest.mark.parametrize("extra, flag, expected", GENERATE)
def test_generate_options_out_of_range(extra, flag, expected, capsys, tmp_path):
    out = tmp_path / "grasps.json"
    line = refusal(capsys, ["generate", "--part", PART, "--wireframe", WIREFRAME, "-o", str(out)] + extra)
    assert f"argument {flag}" in line and expected in line, line
    assert not out.exists()


OTHERS = [
    (
        ["evaluate", "--part", PART, "--grasps", "g.json", "--angle-step", "4"],
        "--angle-step",
        "expected a number 0 (automatic) or 0..3.14159",
    ),
    (["evaluate", "--part", PART, "--grasps", "g.json", "--edges", "-8"], "--edges", "expected an integer in 3..32"),
    (
        ["generate", "--part", PART, "-o", "g.json", "--unit", "furlong"],
        "--unit",
        "expected one of m, cm, mm, inch, got 'furlong'",
    ),
    (
        ["skeleton", PART, "-o", "w.json", "--segments", "100000"],
        "--segments",
        "expected an integer 0 (as the shape needs) or 1..200",
    ),
    (["skeleton", PART, "-o", "w.json", "--step", "-3mm"], "--step", "expected a length in 0.1mm..1m"),
    (["show-grasps", "g.json", "-o", "g.png", "--max", "0"], "--max", "expected an integer in 1..1000000"),
    (["synth", "--part", PART, "-o", "pile", "--parts", "1000000"], "--parts", "expected an integer in 1..100"),
    (["synth", "--part", PART, "-o", "pile", "--candidates", "-1"], "--candidates", "expected an integer in 0..100"),
    (
        ["synth", "--part", PART, "-o", "pile", "--seed", "99999999999999999999"],
        "--seed",
        "expected an integer in 0..4294967295",
    ),
    (["synth", "--part", PART, "-o", "pile", "--bin", "400mm,300mm"], "--bin", "expected 3 comma-separated lengths"),
    (["synth", "--part", PART, "-o", "pile", "--bin", "400mm,-300mm,120mm"], "--bin", "got '-300mm'"),
    (["synth", "--part", PART, "-o", "pile", "--height", "0"], "--height", "expected a length in 10cm..10m"),
    (
        ["synth", "--part", PART, "-o", "pile", "--pose-noise-rotation", "-5"],
        "--pose-noise-rotation",
        "expected a number in 0..180",
    ),
    (["synth", "--part", PART, "-o", "pile", "--threads", "100000"], "--threads", "1..1024"),
    (
        ["pile", "--scene", SCENE, "-o", "p.ply", "--downsample", "0"],
        "--downsample",
        "expected auto or a grid step 1..64",
    ),
    (
        ["pile", "--scene", SCENE, "-o", "p.ply", "--stereo-level", "5"],
        "--stereo-level",
        "expected full, auto or a pyramid level 0..4",
    ),
    (
        ["pick", "--scene", SCENE, "--grasps", "g.json", "-o", "p.json", "--stereo-level", "half"],
        "--stereo-level",
        "expected full, auto or a pyramid level 0..4",
    ),
    (
        ["pile", "--scene", SCENE, "-o", "p.ply", "--b-init-depth", "-1m"],
        "--b-init-depth",
        "0 (the nearest valid depth) or 1cm..100m",
    ),
    (
        ["pick", "--grasps", "g.json", "--scene", SCENE, "-o", "p.json", "--eta", "99999999999999999999"],
        "--eta",
        "expected auto, 0 (all) or an integer in 1..1000000",
    ),
    (
        ["pick", "--grasps", "g.json", "--scene", SCENE, "-o", "p.json", "--top", "-1"],
        "--top",
        "expected an integer in 0..1000000",
    ),
    (
        ["pick", "--grasps", "g.json", "--scene", SCENE, "-o", "p.json", "--clearance", "3,1"],
        "--clearance",
        "expected ascending levels of 1, 2 and 3",
    ),
    (
        ["pick", "--grasps", "g.json", "--scene", SCENE, "-o", "p.json", "--clearance", "99999999999999999999"],
        "--clearance",
        "expected ascending levels",
    ),
    (
        ["compare", "--scene", SCENE, "--grasps", "g.json", "--nominal", "n.json", "--eta", "-1"],
        "--eta",
        "expected auto, 0 (all) or an integer in 1..1000000",
    ),
    (["experiment", "grasps", "-o", "x", "--seed", "-1"], "--seed", "expected an integer in 0..4294967295"),
    (["experiment", "grasps", "-o", "x", "--sim-piles", "0"], "--sim-piles", "expected an integer in 1..10000"),
]


@pytest.mark.parametrize("argv, flag, expected", OTHERS)
def test_every_command_checks_its_numbers(argv, flag, expected, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line = refusal(capsys, argv)
    assert f"argument {flag}" in line and expected in line, line
    assert list(tmp_path.iterdir()) == []


def test_the_ranges_are_in_the_help():
    help_text = run_cli("generate", "--help").stdout
    for text in ("threads, 1..1024", "3..32", "0.1mm..1m", "50,000,000 samples", "1..100", "0..10"):
        assert text in " ".join(help_text.split()), text


def test_dash_leading_values_reach_their_option(capsys):
    parser = cli.build_parser()
    args = parser.parse_args(["generate", "--part", "p.ply", "-o", "-x.json", "--mu", "-0", "--step", "0.3mm"])
    assert args.output == "-x.json" and args.mu == 0 and args.step == pytest.approx(3e-4)
    # A missing value followed by another option is still a missing value, not a file called --part.
    line = refusal(capsys, ["generate", "-o", "--part", "p.ply"])
    assert "-o/--output: expected one argument" in line


def test_the_values_that_crashed_or_hung_exit_2_at_once(tmp_path):
    """In a process of their own, as the campaign ran them: they used to crash (-11), hang or print an internal
    error."""
    out = tmp_path / "grasps.json"
    base = ["generate", "--part", PART, "--wireframe", WIREFRAME, "-o", str(out)]
    for extra in (["--threads", "100000"], ["--edges", "1000000"], ["--angle-step", "1e-6"], ["--step", "1e-9"]):
        result = run_cli(*base, *extra)
        lines = result.stderr.strip().splitlines()
        assert result.returncode == 2 and len(lines) == 1 and lines[0].startswith("bestpick: error: "), (
            extra,
            result.returncode,
            result.stderr,
        )
        assert extra[0] in lines[0] and not out.exists()
    result = run_cli(
        "pick", "--grasps", "g.json", "--scene", SCENE, "-o", str(tmp_path / "p.json"), "--eta", "99999999999999999999"
    )
    assert result.returncode == 2 and "--eta" in result.stderr and "internal" not in result.stderr


def test_a_grid_beyond_the_budget_is_refused_with_its_count(capsys, tmp_path):
    out = tmp_path / "grasps.json"
    base = ["generate", "--part", PART, "--wireframe", WIREFRAME, "-o", str(out)]
    line = refusal(capsys, base + ["--angle-step", "1e-6"])
    # The shipped wire-frame of the filleted part (the whole rod axis: 277 mm of segments); 1.36e+15 on the
    # sharp part's 203 mm.
    assert "the grid would have 1.86e+15 samples, more than the limit of 50000000" in line, line
    assert "(Δd = 3 mm now) or angle step (1e-06 rad now) (--step, --angle-step)" in line, line
    line = refusal(capsys, base + ["--step", "0.1mm"])
    assert "more than the limit of 50000000: choose a larger step (Δd = 0.1 mm now)" in line, line
    count = float(line.split("would have ")[1].split(" samples")[0])
    assert count > bestpick.MAX_GRID_SAMPLES
    # Without a wire-frame file the grid is counted on the automatic wire-frame (it used to be swept until the
    # machine ran out of memory).
    line = refusal(capsys, ["generate", "--part", PART, "-o", str(out), "--step", "0.2mm", "--angle-step", "0.001"])
    assert "the grid would have" in line and "(Δd = 0.2 mm now) or angle step (0.001 rad now)" in line, line
    assert not out.exists()


def test_a_scene_beyond_the_candidate_limit_is_refused_before_the_pile(tmp_path):
    """A scene of 5000 candidates used to run for many minutes without a word (the sweep is quadratic)."""
    import json

    source = bestpick.data_path("demo_pile")
    scene = json.loads((source / "scene.json").read_text())
    for key in ("left", "right", "calibration", "depth"):
        scene["images"][key] = str(source / scene["images"][key])
    scene["part"]["path"] = PART
    scene["candidates"] = [dict(scene["candidates"][i % 3], id=i) for i in range(5000)]
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    out = tmp_path / "picks.json"
    grasps = tmp_path / "g.json"  # never read: the scene is refused first
    for argv in (
        ["pick", "--grasps", str(grasps), "--scene", str(path), "-o", str(out)],
        ["compare", "--scene", str(path), "--grasps", str(grasps), "--nominal", str(grasps)],
    ):
        result = run_cli(*argv)
        lines = result.stderr.strip().splitlines()
        assert result.returncode == 2 and len(lines) == 1, result.stderr
        assert f"{path}: candidates: expected an array of 1 to {cli.MAX_CANDIDATES}, got 5000" in lines[0]
    assert not out.exists()
