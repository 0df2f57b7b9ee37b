"""Every file the bindings load or save may be given as a str or as a pathlib.Path (any os.PathLike)."""

from pathlib import Path

import numpy as np
import pytest

import bestpick

DATA = Path(bestpick.data_path(""))


def test_meshes_wireframes_grippers_and_scenes_take_a_path(tmp_path):
    mesh = bestpick.Mesh.load(DATA / "conrod" / "conrod.ply")
    assert mesh.num_faces == bestpick.Mesh.load(str(DATA / "conrod" / "conrod.ply")).num_faces
    mesh.save(tmp_path / "part.stl")
    assert bestpick.Mesh.load(tmp_path / "part.stl").num_faces == mesh.num_faces

    wireframe = bestpick.Wireframe.load(DATA / "conrod" / "wireframe.json")
    wireframe.save(tmp_path / "wireframe.json")
    assert len(bestpick.Wireframe.load(tmp_path / "wireframe.json")) == len(wireframe)

    gripper = bestpick.Gripper.default()
    gripper.save(tmp_path / "gripper.json")
    assert bestpick.Gripper.load(tmp_path / "gripper.json").opening == gripper.opening

    scene = bestpick.Scene.load(DATA / "demo_pile" / "scene.json")
    scene.save(tmp_path / "scene.json")
    assert len(bestpick.Scene.load(tmp_path / "scene.json").candidates) == len(scene.candidates)


def test_grasp_sets_and_cycles_take_a_path(tmp_path):
    part = bestpick.Mesh.load(DATA / "conrod" / "conrod.ply")
    grasps = bestpick.generate_grasps(
        part=part,
        wireframe=bestpick.Wireframe.load(DATA / "conrod" / "wireframe.json"),
        gripper=bestpick.Gripper.default(),
    )
    grasps.save(tmp_path / "grasps.json")
    loaded = bestpick.GraspSet.load(tmp_path / "grasps.json")
    np.testing.assert_array_equal(loaded.Q, grasps.Q)
    cycle = bestpick.run_cycle(DATA / "demo_pile" / "scene.json", tmp_path / "grasps.json")
    cycle.save(tmp_path / "picks.json")
    assert (tmp_path / "picks.json").stat().st_size > 0


@pytest.mark.parametrize("load", [bestpick.Mesh.load, bestpick.GraspSet.load, bestpick.Scene.load])
def test_a_missing_file_given_as_a_path_is_named(tmp_path, load):
    with pytest.raises(bestpick.InputError, match="missing"):
        load(tmp_path / "missing.json")
