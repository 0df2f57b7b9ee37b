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
