"""The nominal set {N} of the demo con-rod: Figure 4.2's shape, every grasp a sample of the
sampling grid, and a nominal grasp that is not robust flagged (robust False, Q = -1) instead of rated."""

import numpy as np
import pytest

import bestpick
from bestpick import nominal


@pytest.fixture(scope="module")
def demo():
    part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    wireframe = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    names, poses = bestpick.load_grasp_poses(str(bestpick.data_path("conrod/nominal.json")))
    return part, wireframe, names, np.asarray(poses)


def _nearest_grid_sample(grid, pose):
    poses, indices = grid.poses()
    error = np.abs(poses - pose).max(axis=(1, 2))
    best = int(np.argmin(error))
    return float(error[best]), indices[best]


def test_the_shipped_set_is_the_one_made_now(demo):
    part, _, names, poses = demo
    made = nominal.conrod_nominal_poses(bestpick.ConrodParams.demo(), mesh=part)
    assert names == [name for name, _ in made]
    np.testing.assert_allclose(poses, np.array([pose for _, pose in made]), atol=1e-12)


@pytest.mark.parametrize("angle_step", [0.1, 0.25, 0.2618, 0.3, 0.4])
def test_no_nominal_pose_is_off_the_grid(demo, angle_step):
    # On the grid at the paper's 3 mm step for any angular step: theta = 0 or pi and phi = pi/2 lie on every grid
    # closed under the twin, and each centre is a whole number of steps along the rod-axis segment.
    part, wireframe, names, poses = demo
    grid = bestpick.SamplingGrid(wireframe, nominal.GRID_STEP, angle_step)
    seen = set()
    for name, pose in zip(names, poses):
        error, index = _nearest_grid_sample(grid, pose)
        assert error < 1e-9, f"{name} is {error:.3g} off the grid"
        segment, m, k, j = (int(v) for v in index)
        assert segment == 0 and j == (grid.n_phi - 1) // 2  # the rod axis, approach perpendicular to it
        assert 1 <= m <= grid.num_positions(0) - 2  # interior: all stencil neighbours exist
        seen.add((m, k))
    assert len(seen) == 12  # twelve distinct samples


def test_figure_4_2_six_top_view_pinches_times_two_approaches(demo):
    _, _, names, poses = demo
    assert len(poses) == 12
    for pose in poses:
        assert abs(pose[2, 0]) < 1e-12  # the pinch lies in the top view (the part's xy-plane)
        assert abs(abs(pose[2, 2]) - 1) < 1e-12  # the approach is along the thickness axis
    for a, b in zip(poses[0::2], poses[1::2]):  # each pinch from +z and from -z: mirror twins
        np.testing.assert_allclose(a[:3, 3], b[:3, 3], atol=1e-12)
        assert a[2, 2] == pytest.approx(-1) and b[2, 2] == pytest.approx(1)
    details = nominal.conrod_nominal_poses(bestpick.ConrodParams.demo(), details=True)
    for _, _, info in details:  # how each was chosen: snapped to the grid by less than half a step
        assert info["snapped_mm"] <= 1000 * nominal.GRID_STEP / 2 + 1e-9
    centres = {info["station"]: info["x"] for _, _, info in details}
    assert centres["big end across, through the bore centre"] == pytest.approx(0, abs=1e-12)
    assert centres["small end across, through the bore centre"] == pytest.approx(0.105, abs=1e-12)


def _box(length=0.06, width=0.02, height=0.02):
    x, y, z = length / 2, width / 2, height / 2
    vertices = np.array([[sx * x, sy * y, sz * z] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    faces = np.array(
        [
            [0, 1, 3],
            [0, 3, 2],
            [4, 6, 7],
            [4, 7, 5],
            [0, 4, 5],
            [0, 5, 1],
            [2, 3, 7],
            [2, 7, 6],
            [0, 2, 6],
            [0, 6, 4],
            [1, 5, 7],
            [1, 7, 3],
        ],
        dtype=np.int32,
    )
    return bestpick.Mesh(vertices=vertices, faces=faces)


def _across_y(x):
    pose = np.eye(4)  # pinch along y, approach -z (from above), gripper y = approach x pinch = +x
    pose[:3, 0], pose[:3, 2] = [0, 1, 0], [0, 0, -1]
    pose[:3, 1] = np.cross(pose[:3, 2], pose[:3, 0])
    pose[0, 3] = x
    return pose


def _middle_and_overhanging():
    """Two grasps across the box: in its middle (robust), and 8 mm past its end, where the fingers still hold a 2 mm
    strip (stable) but the neighbour one step further out grips nothing (not robust); and the generated set."""
    part = _box()
    gripper = bestpick.Gripper.default()
    wireframe = bestpick.Wireframe(a=[[-0.03, 0, 0]], b=[[0.03, 0, 0]])
    reference = bestpick.generate_grasps(part=part, wireframe=wireframe, gripper=gripper)
    evaluated = bestpick.evaluate_grasps(
        part=part,
        gripper=gripper,
        poses=[_across_y(0.0), _across_y(0.038)],
        names=["middle", "overhanging"],
        reference=reference,
    )
    return evaluated, reference


def test_a_stable_grasp_with_an_unstable_neighbour_is_flagged_not_rated():
    evaluated, _ = _middle_and_overhanging()
    robust, q, r, Q = (np.asarray(v) for v in (evaluated.robust, evaluated.q, evaluated.r, evaluated.Q))
    assert robust[0] and Q[0] > 0
    assert not robust[1]
    assert q[1] > 0 and np.isfinite(r[1]) and r[1] > 0  # stable, its q and r kept
    assert Q[1] == -1  # but not rated
    assert evaluated.funnel["robust"] == 1


def test_the_flag_survives_the_grasp_file(tmp_path):
    evaluated, reference = _middle_and_overhanging()
    evaluated.save(str(tmp_path / "n.json"))
    again = bestpick.GraspSet.load(str(tmp_path / "n.json"))
    assert list(again.robust) == [True, False]
    assert list(again.Q) == list(evaluated.Q)
    assert all(reference.robust)  # every generated grasp is robust
