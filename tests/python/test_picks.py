"""The clear-pick sweep from Python: plan_picks on the demo pile."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

import bestpick
from bestpick import cli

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
    np.testing.assert_allclose(
        picks["camera_from_gripper"][0], scene.candidates[c].camera_from_part @ grasps.poses[g], atol=1e-12
    )
    # A pick clear at level 3 is clear with level 3 alone.
    level3 = bestpick.plan_picks(grasps, pile, gripper, eta=120, clearance=(3,))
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


def pose_matrix(pose):
    """The 4x4 matrix of a JSON pose {position, quaternion [x, y, z, w]}."""
    m = np.eye(4)
    x, y, z, w = pose["quaternion"]
    m[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    m[:3, 3] = pose["position"]
    return m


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
    result = run_cli(
        "pick",
        "--grasps",
        tmp_path / "grasps.json",
        "--scene",
        DEMO_SCENE,
        "-o",
        tmp_path / "picks.json",
        "--png",
        tmp_path / "best.png",
    )
    assert result.returncode == 0, result.stderr
    assert "sweep" in result.stdout and "disparity (SGBM)" in result.stdout and " rank " in result.stdout
    document = json.loads((tmp_path / "picks.json").read_text())
    assert document["format"] == "bestpick.picks" and document["version"] == 2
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
    # Only the explicit option uses it; an empty hash is no way around the check (the file is refused).
    forced = run_cli(
        "pick", "--grasps", tmp_path / "other.json", "--scene", DEMO_SCENE, "-o", tmp_path / "p.json", "--no-hash-check"
    )
    assert forced.returncode == 0, forced.stderr
    data["part"]["hash"] = ""
    (tmp_path / "empty.json").write_text(json.dumps(data))
    empty = run_cli("pick", "--grasps", tmp_path / "empty.json", "--scene", DEMO_SCENE, "-o", tmp_path / "q.json")
    assert empty.returncode == 2 and "empty.json: part.hash" in empty.stderr, empty.stderr


def test_one_cycle_and_one_writer_on_every_path(demo, tmp_path):
    """`bestpick pick`, run_cycle (the C++ RunCycle) and picks_document of plan_cycle give the same picks.json on the
    demo pile: one cycle, one writer. Only the stage times differ."""
    import json

    grasps, pile, gripper = demo
    grasps_path = tmp_path / "grasps.json"
    grasps.save(str(grasps_path))
    result = run_cli("pick", "--grasps", grasps_path, "--scene", DEMO_SCENE, "-o", tmp_path / "picks.json")
    assert result.returncode == 0, result.stderr
    from_cli = json.loads((tmp_path / "picks.json").read_text())

    cycle = bestpick.run_cycle(str(DEMO_SCENE), str(grasps_path))
    assert repr(cycle).startswith(f"<bestpick.CycleResult: {len(cycle.picks['Q'])} clear picks on 3 candidates")
    cycle.save(str(tmp_path / "run_cycle.json"))
    from_run_cycle = json.loads((tmp_path / "run_cycle.json").read_text())
    assert json.loads(cycle.to_json()) == from_run_cycle

    from bestpick.picking import picks_document, plan_cycle

    picks, scene, loaded, stages = plan_cycle(DEMO_SCENE, grasps_path)
    from_python = picks_document(picks, scene, loaded, stages, str(DEMO_SCENE), str(grasps_path))

    timings = [doc.pop("timing") for doc in (from_cli, from_run_cycle, from_python)]
    assert from_cli == from_run_cycle == from_python
    # The demo pile regenerated with the filleted part: 3 clear picks among this set's top 120 (the
    # whole set finds many more), against more than 10 on the sharp part's pile.
    assert len(from_cli["picks"]) >= 3
    # The stages: reading the scene and the grasps, the pile model's, the sweep (and the command's total).
    assert list(timings[1]) == [name for name, _ in cycle.stages]
    assert [name for name, _ in cycle.stages][:2] == ["read scene.json", "read grasps"]
    assert cycle.stages[-1][0] == "sweep" and "total" in timings[0]
    # The same picks as plan_picks on the pile model built by hand.
    by_hand = bestpick.plan_picks(grasps, pile, gripper)
    for key in ("candidate", "grasp", "Q", "clearance_level"):
        assert np.array_equal(cycle.picks[key], by_hand[key])
    assert cycle.pile.num_instances == pile.num_instances
    part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    assert bestpick.PartModel(part).content_hash == bestpick.content_hash(part) == grasps.part_hash


def test_run_cycle_refuses_bad_input_by_name(demo, tmp_path):
    grasps, _, _ = demo
    with pytest.raises(bestpick.InputError, match="none.json: no such file"):
        bestpick.run_cycle(str(tmp_path / "none.json"), grasps)
    with pytest.raises(bestpick.InputError, match="g.json: no such file"):
        bestpick.run_cycle(str(DEMO_SCENE), str(tmp_path / "g.json"))
    with pytest.raises(bestpick.InputError, match="grasps: expected a bestpick.GraspSet or the path of a grasp file"):
        bestpick.run_cycle(str(DEMO_SCENE), 42)
    with pytest.raises(bestpick.InputError, match="clearance"):
        bestpick.run_cycle(str(tmp_path / "none.json"), grasps, clearance=[4])  # options before any file


def test_compare_counts_clear_picks_per_level_for_both_sets(demo, tmp_path):
    """bestpick compare: the Table 4.7 row of the demo pile, checked against plan_picks run by hand."""
    import json

    from bestpick.picking import clear_by_level, compare_grasp_sets

    grasps, pile, gripper = demo
    part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    names, poses = bestpick.load_grasp_poses(str(bestpick.data_path("conrod/nominal.json")))
    nominal = bestpick.evaluate_grasps(part=part, gripper=gripper, poses=poses, names=names, reference=grasps)
    row = compare_grasp_sets(DEMO_SCENE, grasps, bestpick.data_path("conrod/nominal.json"), gripper)
    by_hand = {
        "G": bestpick.plan_picks(grasps, pile, gripper, eta=120),
        "N": bestpick.plan_picks(nominal, pile, gripper, eta=None),
    }
    for key in ("N", "G"):
        assert row[key] == clear_by_level(by_hand[key], (1, 2, 3))
        counts = [cell["clear"] for cell in row[key]]
        assert counts == sorted(counts, reverse=True)  # monotone in the clearance level
    assert row["G"][0]["clear"] == len(by_hand["G"]["Q"]) > 0
    assert row["G"][0]["best_Q"] == pytest.approx(by_hand["G"]["Q"][0])
    assert row["checks"]["N"] <= 3 * 12 * 3

    # The command line: the same row from a grasp set file of {N}, printed and written.
    grasps.save(str(tmp_path / "grasps.json"))
    nominal.save(str(tmp_path / "nominal.json"))
    result = run_cli(
        "compare",
        "--scene",
        DEMO_SCENE,
        "--grasps",
        tmp_path / "grasps.json",
        "--nominal",
        tmp_path / "nominal.json",
        "-o",
        tmp_path / "row.json",
    )
    assert result.returncode == 0, result.stderr
    assert "Table 4.7 row" in result.stdout and "sweep {G}" in result.stdout
    written = json.loads((tmp_path / "row.json").read_text())
    assert written["N"] == row["N"] and written["G"] == row["G"]

    # Bad input: a nominal file that is neither a grasp set nor a pose file, a missing one.
    (tmp_path / "bad.json").write_text('{"format": "something else"}')
    for bad_nominal, message in ((tmp_path / "bad.json", "bad.json"), (tmp_path / "none.json", "none.json")):
        bad = run_cli(
            "compare",
            "--scene",
            DEMO_SCENE,
            "--grasps",
            tmp_path / "grasps.json",
            "--nominal",
            bad_nominal,
            "-o",
            tmp_path / "bad_row.json",
        )
        assert bad.returncode == 2 and message in bad.stderr and len(bad.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "bad_row.json").exists()


def test_clear_by_level_marks_unstable_and_empty_cells():
    from bestpick.picking import clear_by_level

    picks = {"Q": np.array([-1.0, -1.0]), "clearance_level": np.array([3, 1])}
    assert clear_by_level(picks, (1, 2, 3)) == [
        {"level": 1, "clear": 2, "best_Q": -1.0},
        {"level": 2, "clear": 1, "best_Q": -1.0},
        {"level": 3, "clear": 1, "best_Q": -1.0},
    ]
    empty = {"Q": np.zeros(0), "clearance_level": np.zeros(0, dtype=int)}
    assert clear_by_level(empty, (1, 2))[1] == {"level": 2, "clear": 0, "best_Q": None}


def test_eta_counts_the_grasps_within_the_approach_cone(demo, tmp_path):
    """Reachability before eta: with a cone, every candidate gets up to eta grasps that pass it."""
    import json

    grasps, pile, gripper = demo
    view = [0.0, 0.0, 1.0]
    # eta 60: on the demo pile regenerated with the filleted part no grasp among the first 20 reachable
    # ones is clear; among the first 60 there are (it was 20 on the sharp part's pile).
    unfiltered = bestpick.plan_picks(grasps, pile, gripper, eta=60)
    coned = bestpick.plan_picks(grasps, pile, gripper, eta=60, approach_axis=view, approach_half_angle=math.radians(30))
    n = len(grasps)
    for i in range(pile.num_instances):
        reachable, filtered = coned["reachable_per_candidate"][i], coned["filtered_per_candidate"][i]
        assert reachable + filtered == n and 0 < reachable < n
        assert unfiltered["reachable_per_candidate"][i] == n and unfiltered["filtered_per_candidate"][i] == 0
    # Every pick approaches within the cone, and the sweep checked eta reachable grasps per candidate.
    approach = np.asarray(coned["camera_from_gripper"])[:, :3, 2]
    assert len(approach) > 0 and np.all(approach @ np.asarray(view) >= math.cos(math.radians(30)) - 1e-12)
    assert coned["checks"] >= 60 * pile.num_instances
    grasps.save(str(tmp_path / "grasps.json"))
    result = run_cli(
        "pick",
        "--grasps",
        tmp_path / "grasps.json",
        "--scene",
        DEMO_SCENE,
        "-o",
        tmp_path / "p.json",
        "--eta",
        "60",
        "--approach-cone",
        "30deg",
    )
    assert result.returncode == 0, result.stderr
    assert "reachable grasps per candidate" in result.stdout
    written = json.loads((tmp_path / "p.json").read_text())
    assert written["options"]["approach_axis"] == [0, 0, 1]
    assert written["options"]["approach_half_angle"] == pytest.approx(math.radians(30))
    assert [c["reachable"] for c in written["candidates"]] == list(coned["reachable_per_candidate"])
    assert len(written["picks"]) == len(coned["Q"])
    for bad in ("0", "200deg", "abc"):
        refused = run_cli(
            "pick",
            "--grasps",
            tmp_path / "grasps.json",
            "--scene",
            DEMO_SCENE,
            "-o",
            tmp_path / "q.json",
            "--approach-cone",
            bad,
        )
        assert refused.returncode == 2 and "--approach-cone: expected a half-angle in (0deg, 180deg]" in refused.stderr
    assert not (tmp_path / "q.json").exists()


def test_a_pregrasp_is_checked_and_written(demo, tmp_path):
    import json

    grasps, pile, gripper = demo
    plain = bestpick.plan_picks(grasps, pile, gripper)
    back = bestpick.plan_picks(grasps, pile, gripper, pregrasp=0.05)
    assert 0 < len(back["Q"]) <= len(plain["Q"])
    # Every pick with a pre-grasp is a pick without one, at a level no higher.
    plain_level = {(c, g): lv for c, g, lv in zip(plain["candidate"], plain["grasp"], plain["clearance_level"])}
    for c, g, lv in zip(back["candidate"], back["grasp"], back["clearance_level"]):
        assert (c, g) in plain_level and lv <= plain_level[(c, g)]
    offset = back["camera_from_pregrasp"][:, :3, 3] - back["camera_from_gripper"][:, :3, 3]
    assert np.allclose(offset, -0.05 * back["camera_from_gripper"][:, :3, 2], atol=1e-12)
    grasps.save(str(tmp_path / "grasps.json"))
    result = run_cli(
        "pick",
        "--grasps",
        tmp_path / "grasps.json",
        "--scene",
        DEMO_SCENE,
        "-o",
        tmp_path / "p.json",
        "--pregrasp",
        "50mm",
    )
    assert result.returncode == 0, result.stderr
    written = json.loads((tmp_path / "p.json").read_text())
    assert written["options"]["pregrasp_distance"] == pytest.approx(0.05)
    assert len(written["picks"]) == len(back["Q"]) and "camera_from_pregrasp" in written["picks"][0]
    refused = run_cli(
        "pick",
        "--grasps",
        tmp_path / "grasps.json",
        "--scene",
        DEMO_SCENE,
        "-o",
        tmp_path / "q.json",
        "--pregrasp",
        "2m",
    )
    assert refused.returncode == 2 and "--pregrasp: expected a length in 0..1m" in refused.stderr


def test_picks_in_the_world_and_flange_frames(demo, tmp_path):
    """A scene with the camera's pose (the demo pile's) and a gripper with flange_from_tcp give world and flange
    poses that compose exactly; a scene without the pose gives the camera frame only."""
    import json

    grasps, _, _ = demo
    flange_from_tcp = np.eye(4)
    flange_from_tcp[:3, 3] = [0.0, 0.0, 0.15]
    mounted = bestpick.Gripper(flange_from_tcp=flange_from_tcp)
    assert np.allclose(mounted.flange_from_tcp, flange_from_tcp)
    assert bestpick.content_hash(mounted) == bestpick.content_hash(bestpick.Gripper())  # no grasp changes
    scene = bestpick.Scene.load(str(DEMO_SCENE))
    assert scene.camera_pose_given
    part = bestpick.PartModel(bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply"))))
    cycle = bestpick.run_cycle(str(DEMO_SCENE), grasps, bestpick.Gripper.default(), part=part, pregrasp=0.05)
    cycle.save(str(tmp_path / "picks.json"))
    plain = json.loads((tmp_path / "picks.json").read_text())
    assert "world_from_gripper" in plain["picks"][0] and "world_from_flange" not in plain["picks"][0]

    # The default gripper with the flange offset (same hash: the grasp set still fits it).
    default = bestpick.Gripper.default()
    mounted_default = bestpick.Gripper(
        name=default.name,
        opening=default.opening,
        finger_thickness=default.finger_thickness,
        finger_width=default.finger_width,
        finger_length=default.finger_length,
        tip=default.tip,
        palm_size=default.palm_size,
        flange_from_tcp=flange_from_tcp,
    )
    cycle = bestpick.run_cycle(str(DEMO_SCENE), grasps, mounted_default, part=part, pregrasp=0.05)
    cycle.save(str(tmp_path / "mounted.json"))
    mounted_picks = json.loads((tmp_path / "mounted.json").read_text())["picks"]
    world_from_camera = np.asarray(scene.camera.world_from_left)
    for rank, pick in enumerate(mounted_picks[:10]):
        world_from_gripper = pose_matrix(pick["world_from_gripper"])
        assert np.allclose(world_from_gripper, world_from_camera @ cycle.picks.camera_from_gripper[rank], atol=1e-9)
        assert np.allclose(pose_matrix(pick["world_from_flange"]) @ flange_from_tcp, world_from_gripper, atol=1e-9)
        assert np.allclose(
            pose_matrix(pick["world_from_pregrasp"]),
            world_from_camera @ cycle.picks.camera_from_pregrasp[rank],
            atol=1e-9,
        )
    # Without the camera's pose: the camera frame only.
    scene.camera_pose_given = False
    scene.camera.world_from_left = np.eye(4)
    text = bestpick.picks_to_json(cycle.picks, scene, grasps, cycle.stages, gripper=mounted_default)
    assert "world_from_gripper" not in text and "world_from_camera" not in scene.to_json()


def depth_only_scene(path, depth_path=None):
    """The demo scene without its stereo pair, written to `path`: its depth map (or `depth_path`), absolute paths."""
    source = bestpick.Scene.load(str(DEMO_SCENE))
    scene = bestpick.Scene.load(str(DEMO_SCENE))
    scene.left_path = scene.right_path = scene.calibration_path = ""
    scene.part_path = str(Path(source.resolve(source.part_path)).resolve())
    scene.depth_path = depth_path or str(Path(source.resolve(source.depth_path)).resolve())
    Path(path).parent.mkdir(exist_ok=True)
    scene.save(str(path))
    return scene


def test_png_on_stereo_depth_only_and_colour_scenes(demo, tmp_path):
    """--png draws over the left image, else the scene's colour image (images.color), else the depth map."""
    import matplotlib.image

    grasps, _, _ = demo
    grasps.save(str(tmp_path / "grasps.json"))
    source = bestpick.Scene.load(str(DEMO_SCENE))
    depth_only_scene(tmp_path / "depth" / "scene.json")
    colour = bestpick.Scene.load(str(tmp_path / "depth" / "scene.json"))
    grey = bestpick.read_gray_image(source.resolve(source.left_path))
    matplotlib.image.imsave(str(tmp_path / "colour.png"), np.stack([grey, grey // 2, 255 - grey], axis=-1))
    colour.color_path = str(tmp_path / "colour.png")
    (tmp_path / "colour").mkdir()
    colour.save(str(tmp_path / "colour" / "scene.json"))
    assert bestpick.Scene.load(str(tmp_path / "colour" / "scene.json")).color_path == str(tmp_path / "colour.png")
    for name, scene_path in (
        ("stereo", DEMO_SCENE),
        ("depth", tmp_path / "depth" / "scene.json"),
        ("colour", tmp_path / "colour" / "scene.json"),
    ):
        picture = tmp_path / f"{name}.png"
        result = run_cli(
            "pick",
            "--grasps",
            tmp_path / "grasps.json",
            "--scene",
            scene_path,
            "-o",
            tmp_path / f"{name}.json",
            "--png",
            picture,
        )
        assert result.returncode == 0, (name, result.stderr)
        assert picture.stat().st_size > 1000 and (tmp_path / f"{name}.json").exists(), name
    # A colour image of the wrong size: one line naming it, and neither output.
    matplotlib.image.imsave(str(tmp_path / "small.png"), np.zeros((10, 10, 3)))
    colour.color_path = str(tmp_path / "small.png")
    colour.save(str(tmp_path / "colour" / "scene.json"))
    bad = run_cli(
        "pick",
        "--grasps",
        tmp_path / "grasps.json",
        "--scene",
        tmp_path / "colour" / "scene.json",
        "-o",
        tmp_path / "bad.json",
        "--png",
        tmp_path / "bad.png",
    )
    assert bad.returncode == 2 and "small.png: the colour image is 10 x 10" in bad.stderr
    assert not (tmp_path / "bad.json").exists() and not (tmp_path / "bad.png").exists()


def test_bad_depth_maps_are_named_and_an_all_invalid_one_gives_zero_picks(demo, tmp_path):
    """Depth maps that are 8-bit, RGB, empty or of another size than the camera: one line naming the file, exit 2.
    One without a valid pixel: a cycle with zero picks and the reason (picks.json "notes"), exit 0."""
    import matplotlib.image

    grasps, _, _ = demo
    grasps.save(str(tmp_path / "grasps.json"))
    source = depth_only_scene(tmp_path / "scene.json", depth_path="depth.png")
    width, height = source.camera.intrinsics.width, source.camera.intrinsics.height

    def pick(name):
        return run_cli(
            "pick",
            "--grasps",
            tmp_path / "grasps.json",
            "--scene",
            tmp_path / "scene.json",
            "-o",
            tmp_path / f"{name}.json",
            "--png",
            tmp_path / f"{name}.png",
        )

    bestpick.write_png(np.zeros((height, width), np.uint16), str(tmp_path / "depth.png"))
    empty = pick("invalid")
    assert empty.returncode == 0, empty.stderr
    assert "depth.png: the depth map has no valid pixel" in empty.stdout and "0 clear picks" in empty.stdout
    written = json.loads((tmp_path / "invalid.json").read_text())
    assert written["picks"] == [] and "no valid pixel" in written["notes"][0]
    assert (tmp_path / "invalid.png").stat().st_size > 1000
    cases = {
        "8-bit": lambda p: bestpick.write_png(np.zeros((height, width), np.uint8), p),
        "RGB": lambda p: matplotlib.image.imsave(p, np.zeros((height, width, 3))),
        "empty": lambda p: Path(p).write_bytes(b""),
        "size": lambda p: bestpick.write_png(np.zeros((height // 2, width), np.uint16), p),
    }
    for name, write in cases.items():
        write(str(tmp_path / "depth.png"))
        result = pick(name)
        assert result.returncode == 2, (name, result.stdout)
        line = result.stderr.strip()
        assert "depth.png" in line and "\n" not in line, (name, line)
        assert not (tmp_path / f"{name}.json").exists() and not (tmp_path / f"{name}.png").exists(), name


def test_eta_auto_sweeps_the_whole_set_when_it_fits_the_budget(demo):
    """The default eta is 'auto': the whole robust set when its sweep fits the budget (the demo pile's three
    candidates do at the default 30 ms), else the most grasps per candidate that fit it, from the count of checks."""
    grasps, pile, gripper = demo
    automatic = bestpick.plan_picks(grasps, pile, gripper)
    whole = bestpick.plan_picks(grasps, pile, gripper, eta=None)
    assert automatic["whole_set"] and automatic["eta"] == len(grasps)
    for key in ("candidate", "grasp", "clearance_level"):
        np.testing.assert_array_equal(automatic[key], whole[key])
    assert list(automatic["swept_per_candidate"]) == [len(grasps)] * pile.num_instances
    # A budget of 3 levels x 3 candidates x 40 grasps of checks: the best 40 of each.
    budget = 3 * 3 * 40 / bestpick.SWEEP_CHECKS_PER_SECOND
    cut = bestpick.plan_picks(grasps, pile, gripper, sweep_budget=budget)
    assert not cut["whole_set"] and cut["eta"] == 40 and cut["checks"] <= 3 * 3 * 40
    # The budget's 40 skip near-duplicates (spread 'auto': BUDGET_SPREAD under eta 'auto'); a given eta takes the
    # top 40 by Q unless told otherwise.
    assert cut["spread"] == bestpick.BUDGET_SPREAD == 0.010
    assert automatic["spread"] == bestpick.BUDGET_SPREAD  # recorded, though the whole set left nothing to skip
    assert bestpick.plan_picks(grasps, pile, gripper, eta=40)["spread"] == 0
    top = bestpick.plan_picks(grasps, pile, gripper, eta=40, spread=bestpick.BUDGET_SPREAD)
    for key in ("candidate", "grasp", "clearance_level"):
        np.testing.assert_array_equal(cut[key], top[key])
    # The same choice on one thread and on two.
    bestpick.set_num_threads(1)
    one = bestpick.plan_picks(grasps, pile, gripper, sweep_budget=budget)
    bestpick.set_num_threads(2)
    two = bestpick.plan_picks(grasps, pile, gripper, sweep_budget=budget)
    assert one["eta"] == two["eta"] and one["checks"] == two["checks"]
    np.testing.assert_array_equal(one["grasp"], two["grasp"])
    assert one["reason_per_candidate"] == two["reason_per_candidate"]


@pytest.mark.parametrize("eta", ["sometimes", -1, 0, 1.5, True])
def test_a_bad_eta_is_refused_by_name(demo, eta):
    grasps, pile, gripper = demo
    with pytest.raises(bestpick.InputError, match="eta"):
        bestpick.plan_picks(grasps, pile, gripper, eta=eta)


@pytest.mark.parametrize("spread", ["wide", -1, -0.001, 0.2, math.nan, None])
def test_a_bad_spread_is_refused_by_name(demo, spread):
    grasps, pile, gripper = demo
    with pytest.raises(bestpick.InputError, match="spread: expected"):
        bestpick.plan_picks(grasps, pile, gripper, spread=spread)


@pytest.mark.parametrize("budget", [0.0, -0.02, math.nan, 10.5])
def test_a_bad_sweep_budget_is_refused_by_name(demo, budget):
    grasps, pile, gripper = demo
    with pytest.raises(bestpick.InputError, match=r"sweep_budget: expected seconds in \(0, 10\]"):
        bestpick.plan_picks(grasps, pile, gripper, sweep_budget=budget)
    with pytest.raises(bestpick.InputError, match="sweep_budget"):
        bestpick.run_cycle(str(DEMO_SCENE), grasps, gripper, sweep_budget=budget)


@pytest.mark.parametrize(
    "option, value, expected",
    [
        ("--eta", "-3", "--eta: expected auto, 0 (all) or an integer in 1..1000000, got '-3'"),
        ("--eta", "often", "--eta: expected auto, 0 (all) or an integer in 1..1000000, got 'often'"),
        ("--eta", "2.5", "--eta: expected auto, 0 (all) or an integer in 1..1000000, got '2.5'"),
        ("--sweep-budget", "0", "--sweep-budget: expected a time in (0, 10s] like 20ms or 0.5s, got '0'"),
        ("--sweep-budget", "-5ms", "--sweep-budget: expected a time in (0, 10s] like 20ms or 0.5s, got '-5ms'"),
        ("--sweep-budget", "nan", "--sweep-budget: expected a time in (0, 10s] like 20ms or 0.5s, got 'nan'"),
        ("--sweep-budget", "11s", "--sweep-budget: expected a time in (0, 10s] like 20ms or 0.5s, got '11s'"),
    ],
)
def test_pick_refuses_a_bad_eta_or_budget_in_one_line(tmp_path, option, value, expected):
    result = run_cli(
        "pick", "--grasps", "g.json", "--scene", DEMO_SCENE, "-o", tmp_path / "p.json", f"{option}={value}"
    )
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], result.stderr
    assert not (tmp_path / "p.json").exists()


def test_every_candidate_without_a_pick_says_why(demo, tmp_path):
    """picks.json, the CLI and the Python result give each candidate without a pick a reason; here the approach
    cone removes every grasp, then the bin and the neighbours block every grasp of a candidate."""
    import json

    grasps, pile, gripper = demo
    grasps.save(str(tmp_path / "grasps.json"))
    sideways = run_cli(
        "pick",
        "--grasps",
        tmp_path / "grasps.json",
        "--scene",
        DEMO_SCENE,
        "-o",
        tmp_path / "cone.json",
        "--approach-axis",
        "1,0,0",
        "--approach-cone",
        "1deg",
    )
    assert sideways.returncode == 0, sideways.stderr
    written = json.loads((tmp_path / "cone.json").read_text())
    assert written["version"] == 2 and written["options"]["eta"] == "auto"
    for candidate in written["candidates"]:
        if candidate["clear"] == 0 and candidate["reachable"] == 0:
            assert candidate["reason"] == "no grasp within the 1° approach cone"
            assert f"candidate {candidate['id']}: no pick: no grasp within the 1° approach cone" in sideways.stdout
    assert any(c["reason"] for c in written["candidates"])

    # Known parts on a bin's floor 1 m thick: sunk into it, every grasp of the candidate meets the bin.
    part = bestpick.PartModel(bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply"))))
    sunk = np.eye(4)
    sunk[2, 3] = -0.5
    buried = bestpick.PileModel.from_parts(part, [sunk], bestpick.Bin(floor_thickness=1.0))
    picks = bestpick.plan_picks(grasps, buried, gripper)
    n = len(grasps)
    assert picks["clear_per_candidate"] == [0] and picks["swept_per_candidate"] == [n]
    assert picks["blocked_per_candidate"][0] == {"surface": 0, "bin": n, "instances": {}, "pregrasp": 0, "lift": 0}
    assert picks["reason_per_candidate"] == [f"every grasp swept collides at clearance level 1: {n} with the bin"]
    # Two con-rods crossed at right angles: the second is named among what the first one's grasps meet, and every
    # swept grasp that is no pick is counted once.
    crossed = np.eye(4)
    crossed[:2, :2] = [[0.0, -1.0], [1.0, 0.0]]
    pile2 = bestpick.PileModel.from_parts(part, [np.eye(4), crossed], bestpick.Bin())
    picks = bestpick.plan_picks(grasps, pile2, gripper, candidates=[0])
    blocked = picks["blocked_per_candidate"][0]
    assert blocked["instances"].get(1, 0) > 0 and blocked["surface"] == 0
    assert blocked["bin"] + sum(blocked["instances"].values()) == n - picks["clear_per_candidate"][0]
    assert picks["reason_per_candidate"][1] == "" and picks["swept_per_candidate"][1] == 0  # not a candidate


def test_picks_a_robot_programmer_can_use_as_they_are(demo, tmp_path):
    """picks.json states its units and frames, and gives each pick its approach in the camera and world frames, the
    opening to command (the width at the contacts plus a margin, at most the gripper's) and a lift pose, checked for
    collision like the pre-grasp, back along the approach or up in the world."""
    import json

    grasps, _, gripper = demo
    grasps.save(str(tmp_path / "grasps.json"))
    scene = bestpick.Scene.load(str(DEMO_SCENE))
    world_from_camera = np.asarray(scene.camera.world_from_left)
    common = ["pick", "--grasps", tmp_path / "grasps.json", "--scene", DEMO_SCENE]
    result = run_cli(
        *common, "-o", tmp_path / "p.json", "--lift", "100mm", "--lift-along", "up", "--opening-margin", "5mm"
    )
    assert result.returncode == 0, result.stderr
    assert " opening" in result.stdout
    document = json.loads((tmp_path / "p.json").read_text())
    assert document["units"] == {"length": "m", "angle": "rad", "time": "s"}
    assert "a_from_b is the pose of frame b in frame a" in document["frames"]
    up_in_camera = world_from_camera[:3, :3].T @ [0.0, 0.0, 1.0]
    assert document["options"]["lift_distance"] == pytest.approx(0.1)
    np.testing.assert_allclose(document["options"]["lift_axis"], up_in_camera, atol=1e-12)
    assert document["options"]["opening_margin"] == pytest.approx(0.005)
    assert document["picks"], result.stdout
    for pick in document["picks"][:20]:
        approach = np.asarray(pick["approach"]["camera"])
        assert np.linalg.norm(approach) == pytest.approx(1)
        np.testing.assert_allclose(pick["approach"]["world"], world_from_camera[:3, :3] @ approach, atol=1e-12)
        camera_from_gripper = pose_matrix(pick["camera_from_gripper"])
        np.testing.assert_allclose(approach, camera_from_gripper[:3, 2], atol=1e-9)
        lifted = pose_matrix(pick["camera_from_lift"])
        np.testing.assert_allclose(lifted[:3, 3] - camera_from_gripper[:3, 3], 0.1 * up_in_camera, atol=1e-9)
        np.testing.assert_allclose(pose_matrix(pick["world_from_lift"]), world_from_camera @ lifted, atol=1e-9)
        # The width along the closing direction (the gripper's x), plus 5 mm, at most the opening.
        width = np.ptp(np.asarray(pick["contacts"]["points"]) @ camera_from_gripper[:3, 0])
        assert pick["opening"] == pytest.approx(min(width + 0.005, gripper.opening), abs=1e-9)
    # The same through Python, with the lift back along the approach; a lift that no pick clears gives none.
    along = bestpick.run_cycle(str(DEMO_SCENE), grasps, gripper, lift=0.1)
    offsets = along.picks["camera_from_lift"][:, :3, 3] - along.picks["camera_from_gripper"][:, :3, 3]
    np.testing.assert_allclose(offsets, -0.1 * along.picks["camera_from_gripper"][:, :3, 2], atol=1e-9)
    plain = bestpick.run_cycle(str(DEMO_SCENE), grasps, gripper)
    assert 0 < len(along.picks["Q"]) <= len(plain.picks["Q"])
    # --lift-along up needs the camera's pose in the world.
    without = depth_only_scene(tmp_path / "nopose" / "scene.json")
    without.camera_pose_given = False
    without.camera.world_from_left = np.eye(4)
    without.save(str(tmp_path / "nopose" / "scene.json"))
    refused = run_cli(
        "pick",
        "--grasps",
        tmp_path / "grasps.json",
        "--scene",
        tmp_path / "nopose" / "scene.json",
        "-o",
        tmp_path / "q.json",
        "--lift",
        "50mm",
        "--lift-along",
        "up",
    )
    assert refused.returncode == 2 and "--lift-along up: the scene gives no camera.world_from_camera" in refused.stderr
    assert not (tmp_path / "q.json").exists()


@pytest.mark.parametrize("stop_short", ["far", -0.001, 0.06, math.nan, None])
def test_a_bad_stop_short_is_refused_by_name(demo, stop_short):
    grasps, pile, gripper = demo
    with pytest.raises(bestpick.InputError, match="stop_short: expected"):
        bestpick.plan_picks(grasps, pile, gripper, stop_short=stop_short)


def test_the_plane_contacts_of_the_demo_set_do_not_stop_short(demo):
    grasps, pile, gripper = demo
    picks = bestpick.plan_picks(grasps, pile, gripper)
    assert picks["max_stop_short"] == 0 and len(picks["Q"]) > 0 and not np.any(picks["stop_short"])
    # Asked to, they do: a grasp that met the pile at its pose is a pick backed off, the others are unchanged.
    allowed = bestpick.plan_picks(grasps, pile, gripper, stop_short=0.005)
    assert allowed["max_stop_short"] == 0.005 and len(allowed["Q"]) >= len(picks["Q"])
    stopped = np.asarray(allowed["stop_short"]) > 0
    assert np.all(np.asarray(allowed["stop_short"]) <= 0.005 + 1e-12)
    kept = {(c, g) for c, g, s in zip(allowed["candidate"], allowed["grasp"], stopped) if not s}
    assert kept == set(zip(picks["candidate"], picks["grasp"]))


@pytest.mark.parametrize("value", ["60mm", "-1mm", "far"])
def test_a_bad_stop_short_option_exits_2(tmp_path, capsys, value):
    status = cli.main(
        [
            "pick",
            "--scene",
            str(DEMO_SCENE),
            "--grasps",
            "g.json",
            "-o",
            str(tmp_path / "p.json"),
            "--stop-short",
            value,
        ]
    )
    err = capsys.readouterr().err
    assert status == 2 and "--stop-short" in err, err
    assert not (tmp_path / "p.json").exists()
