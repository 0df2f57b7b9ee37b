"""The modules the command line calls for the demo: the nominal grasps and their pose file (bestpick.nominal), the
part's figures and record (bestpick.parts) and the demo pipeline (bestpick.demo)."""

import json

import numpy as np
import pytest

import bestpick
from bestpick import demo, nominal, parts


def test_save_grasp_poses_round_trip(tmp_path):
    poses = nominal.conrod_nominal_poses()
    assert len(poses) == 12
    path = tmp_path / "nominal.json"
    nominal.save_grasp_poses(poses, path)
    names, loaded = bestpick.load_grasp_poses(str(path))
    assert names == [name for name, _ in poses]
    for (_, pose), back in zip(poses, loaded):
        np.testing.assert_allclose(back, pose, atol=1e-12)
    assert list(tmp_path.iterdir()) == [path]
    # The shipped file is this writer's output, byte for byte.
    assert path.read_bytes() == bestpick.data_path("conrod/nominal.json").read_bytes()


def test_save_grasp_poses_refuses_a_bad_pose_and_writes_nothing(tmp_path):
    path = tmp_path / "poses.json"
    path.write_text("older\n")
    bad = np.eye(4)
    bad[0, 0] = 2.0  # not a rotation
    with pytest.raises(bestpick.InputError, match="orthonormal"):
        nominal.save_grasp_poses([("good", np.eye(4)), ("bad", bad)], path)
    assert path.read_text() == "older\n" and list(tmp_path.iterdir()) == [path]


def test_conrod_nominal_poses_are_still_in_the_cli():
    from bestpick import cli

    assert cli.conrod_nominal_poses is nominal.conrod_nominal_poses


def test_mesh_info_and_record_part_file(tmp_path):
    path = bestpick.data_path("conrod/conrod.ply")
    info = parts.mesh_info(bestpick.Mesh.load(str(path)), path, "m")
    # The filleted demo part: 51.76 cm³, the sharp one's 53.75 cm³ less its rounded edges and draft.
    assert info["closed"] and info["volume"] == pytest.approx(51.756e-6, rel=1e-3)
    json.dumps(info)  # JSON-ready

    class Record:
        pass

    record = Record()
    parts.record_part_file(record, path, "mm")
    assert (record.part_name, record.part_path, record.part_unit) == ("conrod", str(path.resolve()), "mm")


def test_save_conrod_files(tmp_path):
    files = demo.save_conrod_files(tmp_path / "conrod")
    assert files.part == tmp_path / "conrod" / "conrod.ply"
    for path in (files.part, files.wireframe, files.nominal):
        assert path.read_bytes() == bestpick.data_path("conrod/" + path.name).read_bytes()
    assert files.mesh.num_faces == bestpick.Mesh.load(str(files.part)).num_faces


def test_run_demo_result_and_its_cache(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "demo"
    first = demo.run_demo(out)
    assert not first.cached and first.generation_seconds > 0
    assert first.grasps_path == out / "grasps.json" and first.grasps_path.is_file()
    assert [p.name for p in first.results] == ["nominal_evaluated.json", "grasps.png", "picks.json", "best.png"]
    assert all(p.is_file() for p in first.results)
    assert sorted(p.name for p in out.iterdir()) == sorted(["grasps.json"] + [p.name for p in first.results])
    assert len(first.grasps) > 0 and len(first.nominal) == 12
    assert first.grasps.part_name == "conrod" and first.grasps.part_unit == "m"
    assert first.scene_path.name == "scene.json" and first.cycle_seconds > 0
    picks = json.loads((out / "picks.json").read_text())
    assert len(picks["picks"]) == len(first.cycle.picks["Q"]) > 0

    again = demo.run_demo(out)
    assert again.cached and again.generation_seconds is None
    assert np.array_equal(again.grasps.Q, first.grasps.Q)
    assert np.array_equal(again.cycle.picks["Q"], first.cycle.picks["Q"])

    # The grasp set finds its part again, and refuses another one.
    part = parts.load_recorded_part(again.grasps)
    assert bestpick.content_hash(mesh=part) == again.grasps.part_hash
    other = tmp_path / "gear.ply"
    bestpick.example_part("gear").save(str(other))
    with pytest.raises(bestpick.InputError, match="is not the part of grasps.json"):
        parts.load_recorded_part(again.grasps, other, source="grasps.json")


def test_run_demo_refuses_a_file_as_its_folder(tmp_path):
    (tmp_path / "demo").write_text("x")
    with pytest.raises(bestpick.InputError, match="exists and is not a folder"):
        demo.run_demo(tmp_path / "demo")


def test_run_demo_writes_its_results_all_or_none(tmp_path, monkeypatch):
    """A failure in the last step (the picture of the best picks) leaves none of the results, only the grasp set,
    which is a cache kept alone."""
    pytest.importorskip("matplotlib")
    from bestpick import plots

    def broken(*args, **kwargs):
        raise bestpick.InputError("best.png: cannot draw")

    monkeypatch.setattr(plots, "show_picks", broken)
    with pytest.raises(bestpick.InputError, match="cannot draw"):
        demo.run_demo(tmp_path)
    assert [p.name for p in tmp_path.iterdir()] == ["grasps.json"]
