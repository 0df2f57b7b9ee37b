import pytest

import bestpick


def test_default_gripper_matches_shipped_file_and_repr_round_trips():
    g = bestpick.Gripper.default()
    assert g.opening == pytest.approx(0.08)
    assert bestpick.Gripper.load(path=str(bestpick.data_path("grippers/default.json"))) == g
    assert eval("bestpick." + repr(g)) == g


def test_gripper_save_load_and_bodies(tmp_path):
    g = bestpick.Gripper(name="wide", opening=0.1, finger_width=0.03)
    g.save(path=str(tmp_path / "g.json"))
    assert bestpick.Gripper.load(str(tmp_path / "g.json")) == g
    bodies = g.bodies(clearance=3)
    assert [b[0] for b in bodies] == ["finger+x", "finger-x", "palm"]
    name, size, pose = bodies[0]
    assert size == pytest.approx([0.01 * 1.4, 0.03 * 1.4, 0.045 * 1.07])
    assert pose.shape == (4, 4) and pose[0, 3] == pytest.approx(0.055)
    assert g.bodies(margin=0.001)[0][1] == pytest.approx([0.012, 0.032, 0.047])


def test_gripper_bad_input(tmp_path):
    with pytest.raises(bestpick.InputError, match="opening must be between 0.1 mm and 10 m, got 0 mm"):
        bestpick.Gripper(opening=0.0)
    with pytest.raises(bestpick.InputError, match="clearance level: expected 1, 2 or 3"):
        bestpick.Gripper.default().bodies(clearance=5)
    (tmp_path / "g.json").write_text('{"format": "bestpick.gripper", "version": 2}')
    with pytest.raises(bestpick.InputError, match="g.json: version: expected 1"):
        bestpick.Gripper.load(str(tmp_path / "g.json"))
