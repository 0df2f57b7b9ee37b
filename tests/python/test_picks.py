"""The clear-pick sweep from Python (issue 6, first part): plan_picks on the demo pile."""

from pathlib import Path

import numpy as np
import pytest

import bestpick

DEMO_SCENE = Path(bestpick.data_path("demo_pile")) / "scene.json"


@pytest.fixture(scope="module")
def demo():
    part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    wire = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    gripper = bestpick.Gripper.default()
    grasps = bestpick.generate_grasps(part=part, wireframe=wire, gripper=gripper)
    pile = bestpick.PileModel.from_scene(str(DEMO_SCENE), part=bestpick.PartModel(part))
    return grasps, pile, gripper


def test_plan_picks_ranks_clear_picks(demo):
    grasps, pile, gripper = demo
    picks = bestpick.plan_picks(grasps, pile, gripper, eta=120, clearance=(1, 2, 3))
    n = len(picks["Q"])
    assert n > 0 and picks["checks"] >= 3 * 120
    assert picks["camera_from_gripper"].shape == (n, 4, 4)
    assert np.all(np.diff(picks["Q"]) <= 0)
    assert set(np.unique(picks["clearance_level"])) <= {1, 2, 3}
    assert sum(picks["clear_per_candidate"]) == n and len(picks["clear_per_candidate"]) == 3
    assert np.all(picks["grasp"] < 120)
    everything = bestpick.plan_picks(grasps, pile, gripper, eta=None)
    assert len(everything["Q"]) >= n
    # Each pick's pose is its candidate's pose times its grasp's.
    scene = bestpick.Scene.load(str(DEMO_SCENE))
    c, g = picks["candidate"][0], picks["grasp"][0]
    np.testing.assert_allclose(picks["camera_from_gripper"][0],
                               scene.candidates[c].camera_from_part @ grasps.poses[g], atol=1e-12)
    # A pick clear at level 3 is clear with level 3 alone.
    level3 = bestpick.plan_picks(grasps, pile, gripper, clearance=(3,))
    assert len(level3["Q"]) == int((picks["clearance_level"] == 3).sum())


def test_plan_picks_does_not_depend_on_threads(demo):
    grasps, pile, gripper = demo
    bestpick.set_num_threads(1)
    one = bestpick.plan_picks(grasps, pile, gripper, eta=None)
    bestpick.set_num_threads(2)
    two = bestpick.plan_picks(grasps, pile, gripper, eta=None)
    for key in ("candidate", "grasp", "clearance_level"):
        np.testing.assert_array_equal(one[key], two[key])


def test_plan_picks_refuses_another_gripper_and_bad_options(demo):
    grasps, pile, _ = demo
    with pytest.raises(bestpick.InputError, match="made for gripper"):
        bestpick.plan_picks(grasps, pile, bestpick.Gripper(opening=0.1))
    with pytest.raises(bestpick.InputError, match="levels 1, 2 or 3"):
        bestpick.plan_picks(grasps, pile, bestpick.Gripper.default(), clearance=(4,))
    with pytest.raises(bestpick.InputError, match="eta"):
        bestpick.plan_picks(grasps, pile, bestpick.Gripper.default(), eta=0)


def run_cli(*args):
    import subprocess
    import sys

    exe = Path(sys.executable).with_name("bestpick")
    command = [str(exe)] if exe.exists() else [sys.executable, "-m", "bestpick"]
    return subprocess.run(command + [str(a) for a in args], capture_output=True, text=True)


def test_pick_cli_writes_picks_json_and_the_picture(demo, tmp_path):
    import json

    grasps, _, _ = demo
    grasps.save(str(tmp_path / "grasps.json"))
    result = run_cli("pick", "--grasps", tmp_path / "grasps.json", "--scene", DEMO_SCENE, "-o", tmp_path / "picks.json",
                     "--png", tmp_path / "best.png")
    assert result.returncode == 0, result.stderr
    assert "sweep" in result.stdout and "disparity (SGBM)" in result.stdout and " rank " in result.stdout
    document = json.loads((tmp_path / "picks.json").read_text())
    assert document["format"] == "bestpick.picks" and document["version"] == 1
    assert [c["id"] for c in document["candidates"]] == [0, 1, 2]
    assert sum(c["clear"] for c in document["candidates"]) == len(document["picks"]) > 0
    best = document["picks"][0]
    assert set(best) >= {"candidate", "grasp", "Q", "q", "r", "camera_from_gripper", "contacts", "clearance_level"}
    assert len(best["contacts"]["points"]) == len(best["contacts"]["normals"]) >= 2
    assert "total" in document["timing"]
    assert (tmp_path / "best.png").stat().st_size > 10000
    # A grasp set made for another part is refused.
    data = json.loads((tmp_path / "grasps.json").read_text())
    data["part"]["hash"] = "fnv1a64:0000000000000000"
    (tmp_path / "other.json").write_text(json.dumps(data))
    bad = run_cli("pick", "--grasps", tmp_path / "other.json", "--scene", DEMO_SCENE, "-o", tmp_path / "p.json")
    assert bad.returncode == 2 and "not for the pile's part" in bad.stderr
    assert not (tmp_path / "p.json").exists()
