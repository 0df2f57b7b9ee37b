"""Piles of thin parts (the zoo's sheet-metal brackets) and piles that do not come to rest: bestpick synth settles
the brackets with the stiff contact model, and a pile that cannot settle is retried with the next seeds and then
refused in one line."""

import json

import numpy as np
import pytest

pytest.importorskip("mujoco")
pytest.importorskip("coacd")

import bestpick  # noqa: E402
from bestpick import cli, sim  # noqa: E402
from bestpick.synth import SEED_RETRIES, synthesize  # noqa: E402

FILES = ["left.png", "right.png", "depth.png", "calib.yml", "scene.json"]


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("convex")


@pytest.fixture(scope="module")
def parts(tmp_path_factory):
    """The zoo's brackets as the STL files `bestpick example-part NAME -o NAME.stl` writes."""
    folder = tmp_path_factory.mktemp("parts")
    paths = {}
    for name in ("t-bracket", "l-bracket"):
        paths[name] = folder / f"{name}.stl"
        bestpick.example_part(name).save(str(paths[name]))
    return paths


def _inside_the_walls(mesh, scene, tolerance=1e-3):
    """Every vertex of every part within the bin's walls and above its floor (it may stick out above the walls)."""
    b = scene.bin
    bin_from_world = np.linalg.inv(b.world_from_bin)
    vertices = np.asarray(mesh.vertices)
    for pose in scene.world_from_parts:
        pose = bin_from_world @ pose
        points = vertices @ pose[:3, :3].T + pose[:3, 3]
        points[:, 2] = np.minimum(points[:, 2], b.wall_height)
        if not all(b.inner_contains(p, tolerance) for p in points):
            return False
    return True


@pytest.mark.parametrize("name, seed", [("t-bracket", 1), ("t-bracket", 2), ("l-bracket", 1), ("l-bracket", 2)])
def test_thin_parts_settle_in_the_default_bin(parts, cache, tmp_path, monkeypatch, name, seed):
    piles = []
    drop_pile = sim.drop_pile
    monkeypatch.setattr(sim, "drop_pile", lambda *a, **k: piles.append(drop_pile(*a, **k)) or piles[-1])
    out = tmp_path / "pile"
    result = synthesize(parts[name], out, parts=13, seed=seed, cache_dir=cache)  # `bestpick synth`'s defaults
    for file in FILES:
        assert (out / file).is_file(), file
    scene = bestpick.Scene.load(str(out / "scene.json"))
    assert len(scene.world_from_parts) == 13 and len(result.scene.candidates) == 3
    assert _inside_the_walls(bestpick.Mesh.load(str(parts[name])), scene)
    # Settled with the seed given (no seed retry), with the stiff model from the first drop, and with the plates
    # apart: the standard model let them pass 1-2 mm into each other.
    assert "pile_seed" not in json.loads(scene.generator_json)
    [pile] = piles
    assert pile.at_rest and np.all(pile.timesteps < 1e-3)
    assert pile.max_penetration < 0.2e-3


def test_sheet_metal_is_thin_and_the_demo_part_is_not(parts):
    assert sim.thickness(bestpick.Mesh.load(str(parts["t-bracket"]))) < sim.THIN
    assert sim.thickness(bestpick.Mesh.load(str(parts["l-bracket"]))) < sim.THIN
    assert sim.thickness(bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))) > sim.THIN


def test_a_pile_that_never_settles_is_one_line_after_the_seed_retries(parts, cache, tmp_path):
    out = tmp_path / "pile"
    said = []
    with pytest.raises(bestpick.InputError) as raised:
        synthesize(parts["t-bracket"], out, parts=13, seed=1, cache_dir=cache, max_settle_time=0.01, log=said.append)
    message = str(raised.value)
    assert len(message.splitlines()) == 1
    assert message.startswith(f"synth: 13 parts of {parts['t-bracket']} did not come to rest inside the bin")
    assert "with seeds 1, 2, 3, 4 (with seed 4, part 0 of 13: still moving at " in message
    assert message.endswith("try fewer parts (--parts) or a larger bin (--bin)")
    assert sum("did not come to rest" in line for line in said) == SEED_RETRIES + 1
    assert not out.exists(), "nothing written, not even the folder"


def test_drop_pile_itself_still_raises_its_own_error(parts, cache):
    mesh = bestpick.Mesh.load(str(parts["t-bracket"]))
    with pytest.raises(bestpick.Error, match=r"^drop_pile: part 0 of 2 did not come to rest inside the bin in 1 "):
        sim.drop_pile(mesh, 2, 1, cache_dir=cache, retries=0, max_settle_time=0.01)


def test_the_cli_says_it_in_one_line_and_exits_2(parts, tmp_path, monkeypatch, capsys):
    def never(mesh, n, seed, **kwargs):
        error = sim.UnsettledError(f"drop_pile: part 5 of {n} did not come to rest inside the bin in 8 attempts: ...")
        error.part, error.reason = 5, "still moving at 0.03 m/s after 5.04 s"
        raise error

    monkeypatch.setattr(sim, "drop_pile", never)
    out = tmp_path / "pile"
    status = cli.main(["synth", "--part", str(parts["l-bracket"]), "--seed", "4294967294", "-o", str(out)])
    err = capsys.readouterr().err.strip()
    assert status == 2 and len(err.splitlines()) == 1, err
    assert err.startswith("bestpick: error: synth: 13 parts of ")
    # The next seeds wrap at the largest seed the CLI takes.
    assert "with seeds 4294967294, 4294967295, 0, 1 (with seed 1, part 5 of 13: still moving at 0.03 m/s" in err
    assert not out.exists()


def test_a_retried_seed_is_recorded_and_gives_the_files_of_that_seed(parts, tmp_path, cache, monkeypatch):
    part = parts["l-bracket"]
    drop_pile = sim.drop_pile

    def first_seed_fails(mesh, n, seed, **kwargs):
        if seed == 3:
            error = sim.UnsettledError("drop_pile: part 1 of 2 did not come to rest inside the bin in 4 attempts: ...")
            error.part, error.reason = 1, "still moving"
            raise error
        return drop_pile(mesh, n, seed, **kwargs)

    monkeypatch.setattr(sim, "drop_pile", first_seed_fails)
    said = []
    noise = {"sigma_translation": 0.002}  # drawn with the pile's seed too
    synthesize(part, tmp_path / "a", parts=2, candidates=1, seed=3, cache_dir=cache, log=said.append, **noise)
    monkeypatch.setattr(sim, "drop_pile", drop_pile)
    synthesize(part, tmp_path / "b", parts=2, candidates=1, seed=4, cache_dir=cache, **noise)
    assert any(line.endswith("with seed 4 (seed 3 did not)") for line in said), said
    scenes = [json.loads((tmp_path / f / "scene.json").read_text()) for f in "ab"]
    assert scenes[0]["generator"]["seed"] == 3 and scenes[0]["generator"]["pile_seed"] == 4
    assert "pile_seed" not in scenes[1]["generator"]
    for scene in scenes:
        del scene["generator"]
    assert scenes[0] == scenes[1]
    for file in FILES[:-1]:
        assert (tmp_path / "a" / file).read_bytes() == (tmp_path / "b" / file).read_bytes(), file


def test_a_bracket_lying_flat_is_picked_by_stopping_short(parts, cache, tmp_path):
    """On a bin of L-brackets (`bestpick synth`, `generate` and `pick` at their defaults) the pad contacts let the
    gripper stop short of what a bracket lies on; at the grasps' own poses every fingertip goes into it. (Of the
    three candidates of seed 3 two lie flat on the floor, which no stop clears: the tips would have to touch it.)"""
    out = tmp_path / "pile"
    synthesize(parts["l-bracket"], out, parts=13, seed=3, cache_dir=cache)
    mesh = bestpick.Mesh.load(str(parts["l-bracket"]))
    gripper = bestpick.Gripper.default()
    grasps = bestpick.generate_grasps(part=mesh, wireframe=None, gripper=gripper, contact_model="pad")
    part = bestpick.PartModel(mesh)
    stopped = bestpick.run_cycle(str(out / "scene.json"), grasps, gripper, part=part).picks
    at_pose = bestpick.run_cycle(str(out / "scene.json"), grasps, gripper, part=part, stop_short=0).picks
    assert stopped["max_stop_short"] == gripper.tip and at_pose["max_stop_short"] == 0
    assert len(at_pose["Q"]) == 0
    assert all(reason.startswith("every grasp swept collides") for reason in at_pose["reason_per_candidate"])
    with_pick = [c for c, n in enumerate(stopped["clear_per_candidate"]) if n > 0]
    assert len(with_pick) >= 1, stopped["reason_per_candidate"]
    stops = np.asarray(stopped["stop_short"])
    assert np.all((stops > 0) & (stops <= gripper.tip + 1e-12))
    # Each pick's pose is its grasp's, backed off along the approach by its stop.
    scene = bestpick.Scene.load(str(out / "scene.json"))
    poses = grasps.poses
    for k in range(len(stops)):
        camera_from_part = np.asarray(scene.candidates[stopped["candidate"][k]].camera_from_part)
        at_grasp = camera_from_part @ poses[int(stopped["grasp"][k])]
        back = np.eye(4)
        back[2, 3] = -stops[k]
        np.testing.assert_allclose(stopped["camera_from_gripper"][k], at_grasp @ back, atol=1e-9)
