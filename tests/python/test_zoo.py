"""Grasp sets for any real part with no hand-made input: the automatic wire-frame, repairs, coverage
and resting poses, from the command line and from Python, on the zoo of example parts and the shared meshes."""

import json
import math

import numpy as np
import pytest

import bestpick
from conftest import TEST_DATA
from test_cli import run_cli

EXAMPLES = ["t-bracket", "l-bracket", "gear", "ring", "pulley", "shaft", "two-shells"]


def _punched_bracket(path):
    """The T-bracket with small holes punched in its faces: an open mesh, as exports often are."""
    mesh = bestpick.example_part("t-bracket")
    centroids = mesh.vertices[mesh.faces].mean(axis=1)
    holes = np.array([[0, -40, 0.9], [30, 35, 0.9], [-30, 50, -0.9]]) * 1e-3
    near = (np.linalg.norm(centroids[:, None, :] - holes[None, :, :], axis=2) <= 1.5e-3).any(axis=1)
    bestpick.Mesh(vertices=np.array(mesh.vertices), faces=np.array(mesh.faces[~near])).save(str(path))
    return path


@pytest.fixture(scope="module")
def zoo(tmp_path_factory):
    """(name, path, unit) of every zoo part, written as the files a user would have."""
    folder = tmp_path_factory.mktemp("zoo")
    parts = []
    for name in EXAMPLES:
        path = folder / f"{name}.ply"
        result = run_cli("example-part", name, "-o", str(path))
        assert result.returncode == 0, result.stderr
        parts.append((name, path, "m"))
    parts.append(("punched-t-bracket", _punched_bracket(folder / "punched.ply"), "m"))
    parts.append(("conrod-cad", TEST_DATA / "conrod_cad_inch.stl", "inch"))
    parts.append(("hexnut-tn06", TEST_DATA / "hexnut_tn06_mm.obj", "mm"))
    return parts


def test_example_part_command_lists_and_writes():
    result = run_cli("example-part", "--list")
    assert result.returncode == 0, result.stderr
    for name in EXAMPLES:
        assert name in result.stdout
    result = run_cli("example-part", "bracket", "-o", "x.ply")
    assert result.returncode == 2 and "unknown" in result.stderr and "t-bracket" in result.stderr


@pytest.mark.parametrize("index", range(10))
def test_generate_without_a_wireframe_on_every_zoo_part(zoo, tmp_path, index):
    """`bestpick generate --part X` alone: the funnel, the coverage and the resting-pose table, robust grasps
    spread over the part (coverage above the threshold of the C++ zoo test), and all of it in the file."""
    name, path, unit = zoo[index]
    out = tmp_path / "grasps.json"
    result = run_cli("generate", "--part", str(path), "--unit", unit, "-o", str(out))
    assert result.returncode == 0, result.stderr
    text = result.stdout
    for row in (
        "wire-frame: solid 1 of 1:",
        "grasp samples",
        "robust",
        "coverage:",
        "resting poses on a plane",
        "pickable",
        "pad contacts",
    ):
        assert row in text, (name, row, text)
    grasps = bestpick.GraspSet.load(str(out))
    assert len(grasps) > 0
    analysis = grasps.analysis
    assert analysis["coverage"]["covered_fraction"] >= 0.6
    assert math.isclose(sum(p["probability"] for p in analysis["resting_poses"]), 1.0, rel_tol=1e-9)
    assert analysis["wireframe"] and grasps.parameters["contact_model"] == "pad"
    # The grid is closed under the twin map.
    assert grasps.parameters["n_theta"] % 4 == 0 and grasps.parameters["n_phi"] % 2 == 1
    if name in ("punched-t-bracket", "conrod-cad", "hexnut-tn06", "two-shells"):
        assert analysis["preparation"] and "repaired:" in text
    document = json.loads(out.read_text())
    assert "analysis" in document and document["parameters"]["contact_model"] == "pad"


def test_skeleton_says_which_method_and_refuses_one_that_does_not_fit(zoo, tmp_path):
    paths = {name: (path, unit) for name, path, unit in zoo}
    for name, method in (("t-bracket", "plate"), ("gear", "ring"), ("shaft", "curve"), ("conrod-cad", "curve")):
        path, unit = paths[name]
        result = run_cli("skeleton", str(path), "--unit", unit, "-o", str(tmp_path / "w.json"))
        assert result.returncode == 0, result.stderr
        assert f": {method} (" in result.stdout, result.stdout
        wire = bestpick.Wireframe.load(str(tmp_path / "w.json"))
        assert min(np.linalg.norm(wire.b - wire.a, axis=1)) >= 0.003
    path, unit = paths["conrod-cad"]
    out = tmp_path / "plate.json"
    result = run_cli("skeleton", str(path), "--unit", unit, "--method", "plate", "-o", str(out))
    assert result.returncode == 2
    assert result.stderr.startswith("bestpick: error: ") and "not a plate" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and not out.exists()
    # The curve method keeps the old form: about K segments.
    result = run_cli("skeleton", str(path), "--unit", unit, "--method", "curve", "--segments", "5", "-o", str(out))
    assert result.returncode == 0, result.stderr
    assert len(bestpick.Wireframe.load(str(out))) == 5


def test_info_says_what_would_be_repaired(zoo):
    paths = {name: (path, unit) for name, path, unit in zoo}
    for name, expected in (
        ("punched-t-bracket", "fill 3 holes"),
        ("conrod-cad", "unite 3 overlapping shells"),
        ("hexnut-tn06", "flip"),
        ("gear", "none needed"),
    ):
        path, unit = paths[name]
        result = run_cli("info", str(path), "--unit", unit)
        assert result.returncode == 0, result.stderr
        assert "repair:" in result.stdout and expected in result.stdout, result.stdout
        assert "()" not in result.stdout  # no C++ function names
    result = run_cli("info", str(paths["conrod-cad"][0]), "--unit", "inch", "--json")
    assert json.loads(result.stdout)["repair"]["shells"] == 3


def _write_obj(path, vertices, faces):
    lines = [f"v {x} {y} {z}" for x, y, z in vertices] + [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_bad_input_exits_2_with_a_reason_and_no_file(zoo, tmp_path, box_stl):
    paths = {name: (path, unit) for name, path, unit in zoo}
    far = tmp_path / "far.json"
    far.write_text(
        json.dumps({"format": "bestpick.wireframe", "version": 1, "segments": [{"a": [1, 0, 0], "b": [1.05, 0, 0]}]})
    )
    zero = tmp_path / "zero.json"
    zero.write_text(
        json.dumps({"format": "bestpick.wireframe", "version": 1, "segments": [{"a": [0, 0, 0], "b": [0, 0, 0]}]})
    )
    nan = tmp_path / "nan.json"
    nan.write_text('{"format": "bestpick.wireframe", "version": 1, "segments": [{"a": [0, 0, NaN], "b": [0, 0, 1]}]}')
    flat = _write_obj(tmp_path / "flat.obj", [(0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0)], [(0, 1, 2), (1, 2, 3)])
    gear, _ = paths["gear"]
    cases = [
        (["--part", str(box_stl), "--unit", "mm", "--step", "50mm"], "smaller than the grid step"),
        (["--part", str(box_stl), "--unit", "cm"], "wider than the gripper's opening of 80 mm"),
        (["--part", str(gear), "--wireframe", str(far)], "wire-frame: segment 0 lies 961 mm from the part"),
        (
            ["--part", str(gear), "--wireframe", str(zero)],
            "zero.json: segments[0]: expected a segment of length > 0, got a = b",
        ),
        (["--part", str(gear), "--wireframe", str(nan)], "nan.json"),
        (["--part", str(paths["shaft"][0]), "--wireframe-method", "plate"], "not a plate"),
        (["--part", str(gear), "--wireframe-method", "ring", "--contact-model", "line"], "invalid choice"),
        (["--part", str(flat)], "flat.obj"),
    ]
    for args, pattern in cases:
        out = tmp_path / "g.json"
        result = run_cli("generate", *args, "-o", str(out))
        assert result.returncode == 2, (args, result.stderr)
        # One line of error, last (a long sweep's progress bar may have printed its end before it).
        lines = result.stderr.strip().splitlines()
        assert lines[-1].startswith("bestpick: error: ") and pattern in lines[-1], (args, result.stderr)
        assert sum("bestpick:" in line for line in lines) == 1, result.stderr
        assert not out.exists()


def test_python_api_of_the_automatic_wireframe_and_the_analysis():
    bracket = bestpick.example_part("t-bracket")
    wire, solids, description = bestpick.auto_wireframe(mesh=bracket, method="auto", step=0.003)
    assert solids[0]["method"] == "plate" and solids[0]["segments"] == (0, len(wire))
    assert description[0].startswith("solid 1 of 1: plate")
    with pytest.raises(bestpick.InputError, match="not rotational"):
        bestpick.auto_wireframe(mesh=bracket, method="ring")
    diagnosis = bestpick.diagnose_solid(mesh=bracket)
    assert diagnosis["planned"] == [] and diagnosis["shells"] == 1
    surface, solid, actions = bestpick.prepare_solid(mesh=bracket)
    assert actions == [] and solid.num_faces == bracket.num_faces
    poses = bestpick.resting_poses(mesh=bracket)
    assert poses[0]["probability"] > 0.4 and abs(poses[0]["down"][2]) > 0.99
    grasps = bestpick.generate_grasps(part=bracket, gripper=bestpick.Gripper.default(), step=0.006, contact_model="pad")
    analysis = grasps.analysis
    assert analysis["wireframe"][0].startswith("solid 1 of 1: plate")
    assert 0 < analysis["coverage"]["covered_fraction"] <= 1
    assert analysis["resting_poses"][0]["table_from_part"].shape == (4, 4)
    # Extrusions and revolutions for a user's own test parts.
    square = np.array([[0, 0], [0.02, 0], [0.02, 0.02], [0, 0.02]], dtype=float)
    block = bestpick.extrude(outer=square, z1=0.01)
    assert block.volume == pytest.approx(4e-6, rel=1e-12)
    disc = bestpick.revolve(profile=np.array([[0, 0], [0.01, 0], [0.01, 0.005], [0, 0.005]], dtype=float), segments=64)
    assert disc.volume == pytest.approx(math.pi * 1e-4 * 0.005, rel=0.01)
