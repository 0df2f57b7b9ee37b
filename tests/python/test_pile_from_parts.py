"""PileModel.from_parts and plan_picks(..., candidates=...) (Section 4.2.1: piles of known parts, no camera)."""

import numpy as np
import pytest

import bestpick


@pytest.fixture(scope="module")
def conrod():
    part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    wire = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    gripper = bestpick.Gripper.default()
    grasps = bestpick.generate_grasps(part=part, wireframe=wire, gripper=gripper)
    return part, gripper, grasps


def lying(x, y, z=0.0, yaw=0.0):
    """A con-rod lying flat (its 22 mm thickness along z, bottom face at height z), turned by yaw about z."""
    pose = np.eye(4)
    c, s = np.cos(yaw), np.sin(yaw)
    pose[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    pose[:3, 3] = [x, y, z + 0.011]  # the demo con-rod's frame is at mid-thickness
    return pose


def test_from_parts_has_no_surface_and_solid_parts(conrod):
    part, _, _ = conrod
    poses = np.array([lying(-0.1, 0.0), lying(0.05, 0.05)])
    pile = bestpick.PileModel.from_parts(part=bestpick.PartModel(part), poses=poses, bin=bestpick.Bin())
    assert not pile.has_surface and pile.has_bin and pile.num_instances == 2
    np.testing.assert_allclose(pile.camera_from_parts, poses)
    assert pile.stage_times == [] and pile.filled_fraction == 0
    with pytest.raises(bestpick.Error, match="no surface"):
        pile.surface_depth
    cube = [0.005, 0.005, 0.005]
    high = np.eye(4)
    high[:3, 3] = [0, 0, 0.5]
    floor = np.eye(4)
    floor[:3, 3] = [0.15, -0.1, 0.0]
    assert not pile.collides(cube, high)  # nothing above the pile: no surface, nothing "behind"
    assert pile.collides(cube, floor)  # the bin's floor counts
    assert pile.mesh().num_faces == 2 * part.num_faces + 60
    # A Mesh works as the part too; a single pose as 4 x 4.
    assert bestpick.PileModel.from_parts(part, lying(0, 0)).num_instances == 1


def test_from_parts_refuses_bad_input(conrod):
    part, _, _ = conrod
    with pytest.raises(bestpick.InputError, match="part"):
        bestpick.PileModel.from_parts(part=None, poses=[np.eye(4)])
    with pytest.raises(bestpick.InputError):
        bestpick.PileModel.from_parts(part=part, poses=np.zeros((2, 3, 3)))
    bad = lying(0, 0)
    bad[0, 3] = np.nan
    with pytest.raises(bestpick.InputError, match=r"poses\[0\].*finite"):
        bestpick.PileModel.from_parts(part, bad[None])


def test_candidates_pick_a_subset_and_every_part_blocks(conrod):
    part, gripper, grasps = conrod
    alone = bestpick.PileModel.from_parts(part, np.array([lying(0.0, 0.0)]))
    free = bestpick.plan_picks(grasps, alone, gripper, eta=None, clearance=[1])
    # A con-rod alone in free space: every grasp of the set is clear, since the candidate's own instance blocks no
    # feasible grasp (the offline feasibility test and the pile model agree).
    assert free["clear_per_candidate"] == [len(grasps)]
    # Surround it: a con-rod on each side (1 mm apart) and one on top. Planning on it alone (candidates=[0]) still
    # sees all of them.
    crowd = np.array([lying(0.0, 0.0), lying(0.0, 0.063), lying(0.0, -0.063), lying(0.0, 0.0, z=0.022)])
    pile = bestpick.PileModel.from_parts(part, crowd)
    one = bestpick.plan_picks(grasps, pile, gripper, eta=None, clearance=[1], candidates=[0])
    assert len(one["clear_per_candidate"]) == 4  # one entry per instance
    assert one["clear_per_candidate"][1:] == [0, 0, 0]
    assert one["clear_per_candidate"][0] < free["clear_per_candidate"][0]
    assert set(one["candidate"]) <= {0}
    top = bestpick.plan_picks(grasps, pile, gripper, eta=None, clearance=[1], candidates=[3])
    assert top["clear_per_candidate"][3] > 0 and set(top["candidate"]) == {3}
    # None = every instance, and the same as listing them all, in any order.
    every = bestpick.plan_picks(grasps, pile, gripper, eta=None, clearance=[1])
    listed = bestpick.plan_picks(grasps, pile, gripper, eta=None, clearance=[1], candidates=[3, 2, 0, 1])
    assert every["clear_per_candidate"] == listed["clear_per_candidate"]
    np.testing.assert_array_equal(every["grasp"], listed["grasp"])
    np.testing.assert_array_equal(every["candidate"], listed["candidate"])
    assert every["clear_per_candidate"][3] == top["clear_per_candidate"][3]
    for bad, message in (([4], "does not exist"), ([1, 1], "twice"), ([-1], ">= 0"), ([], "at least one")):
        with pytest.raises(bestpick.InputError, match=message):
            bestpick.plan_picks(grasps, pile, gripper, candidates=bad)
