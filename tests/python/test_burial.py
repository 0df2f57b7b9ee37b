"""Burial from Python and the command line: measure_burial on a rendered pile with a con-rod
buried on purpose, the per-candidate fields of plan_picks and picks.json, `pick --max-burial`, and the validation
against the renderer's ground truth; `pile --png`."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bestpick
from bestpick.experiments.burial import agreement, burial_agreement, summarize

DEMO_SCENE = Path(bestpick.data_path("demo_pile")) / "scene.json"
PART_PATH = bestpick.data_path("conrod/conrod.ply")


def run_cli(*args):
    exe = Path(sys.executable).with_name("bestpick")
    command = [str(exe)] if exe.exists() else [sys.executable, "-m", "bestpick"]
    return subprocess.run(command + [str(a) for a in args], capture_output=True, text=True)


def lying(part, x, y, z, yaw):
    """A pose of `part` lying flat on the plane at height z, its box centre over (x, y), turned by yaw about z."""
    lo, hi = part.bounds
    centre = 0.5 * (np.asarray(lo) + np.asarray(hi))
    c, s = math.cos(yaw), math.sin(yaw)
    pose = np.eye(4)
    pose[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    pose[:3, 3] = np.array([x, y, z - lo[2]]) - pose[:3, :3] @ np.array([centre[0], centre[1], 0.0])
    return pose


@pytest.fixture(scope="module")
def conrod():
    return bestpick.Mesh.load(str(PART_PATH))


@pytest.fixture(scope="module")
def buried_pile(conrod):
    """Con-rod 0 on the bin's floor with con-rod 1 lying on it (12 mm along its axis), con-rod 2 alone."""
    lo, hi = conrod.bounds
    thickness = hi[2] - lo[2]
    return [
        lying(conrod, -0.06, -0.05, 0.0, 0.3),
        lying(conrod, -0.06 + 0.012 * math.cos(0.3), -0.05 + 0.012 * math.sin(0.3), thickness + 5e-4, 0.3),
        lying(conrod, 0.09, 0.07, 0.0, -1.0),
    ]


@pytest.fixture(scope="module")
def buried_scene(tmp_path_factory, conrod, buried_pile):
    """The pile rendered as `bestpick synth` writes it (stereo pair and depth sensor), all three as candidates."""
    from bestpick import synth

    folder = tmp_path_factory.mktemp("buried")
    rendered = synth.render_pile(conrod, buried_pile, folder, str(PART_PATH), candidates=3, seed=3, bin=bestpick.Bin())
    return folder / "scene.json", rendered


@pytest.fixture(scope="module")
def grasps_file(tmp_path_factory, conrod):
    wire = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    grasps = bestpick.generate_grasps(part=conrod, wireframe=wire, gripper=bestpick.Gripper.default())
    path = tmp_path_factory.mktemp("grasps") / "grasps.json"
    grasps.save(str(path))
    return path


def test_burial_agreement_finds_the_buried_conrod_and_matches_the_truth(tmp_path, conrod, buried_pile):
    rows = burial_agreement(conrod, buried_pile, bestpick.Bin(), tmp_path)
    assert [r["part"] for r in rows] == [0, 1, 2]
    assert rows[0]["true_covered"] > 0.5 and rows[1]["true_covered"] < 0.01 and rows[2]["true_covered"] < 0.01
    for source in ("depth_sensor", "stereo"):
        assert rows[0][source]["burial"] > 0.6, source
        # Above the truth: its visible slivers lie at depth edges, where the sensors leave holes more often.
        assert rows[0]["true_covered"] < rows[0][source]["burial"] < rows[0]["true_covered"] + 0.3, source
        assert rows[1][source]["burial"] < 0.05 and rows[2][source]["burial"] < 0.05, source
        assert all(r[source]["silhouette"] > 100 and 0 <= r[source]["unmeasured"] < 0.8 for r in rows)
    summary = summarize(rows, threshold=0.3)
    assert summary["depth_sensor"]["burial"]["n"] == 3 and summary["depth_sensor"]["burial"]["classification"] == 1
    assert summary["stereo"]["holes_as_uncovered"]["n"] == 3 and 0 < summary["stereo"]["mean_unmeasured"] < 0.5


def test_agreement_figures_on_known_values():
    a = agreement([0.0, 0.5, 1.0, 0.2], [0.1, 0.4, float("nan"), 0.5], threshold=0.3)
    assert a["n"] == 3  # the NaN pair is left out
    assert a["mean_abs_diff"] == pytest.approx((0.1 + 0.1 + 0.3) / 3)
    assert a["classification"] == pytest.approx(2 / 3)  # 0.2 vs 0.5 straddles the threshold
    assert a["confusion"] == {"buried_both": 1, "buried_truth_only": 0, "buried_measure_only": 1, "clear_both": 1}
    assert a["correlation"] == pytest.approx(np.corrcoef([0.0, 0.5, 0.2], [0.1, 0.4, 0.5])[0, 1])
    assert agreement([], [])["n"] == 0


def test_measure_burial_by_keyword_on_instances_and_given_poses(buried_scene, conrod, buried_pile):
    scene_path, rendered = buried_scene
    scene = bestpick.Scene.load(str(scene_path))
    pile = bestpick.PileModel.from_scene(str(scene_path), part=bestpick.PartModel(conrod))
    on_instances = bestpick.measure_burial(pile_model=pile)
    assert isinstance(on_instances, bestpick.Burial)
    order = [c.part_index for c in scene.candidates]
    buried = order.index(0)
    assert on_instances.burial[buried] > 0.6
    assert all(on_instances.burial[i] < 0.05 for i in range(3) if i != buried)
    assert on_instances.silhouette.dtype.kind == "i" and on_instances.covered[buried] <= on_instances.measured[buried]
    # One pose gives one entry; a larger tolerance sees less burial; another part mesh is taken when given.
    one = bestpick.measure_burial(
        pile_model=pile, camera_from_parts=scene.candidates[buried].camera_from_part, tolerance=0.005
    )
    assert one.covered[0] == on_instances.covered[buried]
    loose = bestpick.measure_burial(pile_model=pile, tolerance=0.05)
    assert loose.burial[buried] < on_instances.burial[buried]
    given = bestpick.measure_burial(pile_model=pile, camera_from_parts=pile.camera_from_parts, part=conrod)
    np.testing.assert_array_equal(given.covered, on_instances.covered)
    with pytest.raises(bestpick.InputError, match="tolerance: expected metres >= 0"):
        bestpick.measure_burial(pile_model=pile, tolerance=-0.001)
    known = bestpick.PileModel.from_parts(conrod, buried_pile)
    with pytest.raises(bestpick.Error, match="no measured depth"):
        bestpick.measure_burial(pile_model=known)


def test_plan_picks_reports_burial_and_skips_beyond_max_burial(buried_scene, conrod, grasps_file):
    scene_path, _ = buried_scene
    scene = bestpick.Scene.load(str(scene_path))
    buried = [c.part_index for c in scene.candidates].index(0)
    grasps = bestpick.GraspSet.load(str(grasps_file))
    pile = bestpick.PileModel.from_scene(str(scene_path), part=bestpick.PartModel(conrod))
    gripper = bestpick.Gripper.default()
    every = bestpick.plan_picks(grasps, pile, gripper)
    assert every.burial_per_candidate[buried] > 0.6 and list(every.skipped_per_candidate) == ["", "", ""]
    skipping = bestpick.plan_picks(grasps, pile, gripper, max_burial=0.3, burial_tolerance=0.005)
    assert skipping.skipped_per_candidate[buried].startswith("burial ")
    assert "above max_burial 0.30" in skipping.skipped_per_candidate[buried]
    assert buried not in set(skipping.candidate) and skipping.clear_per_candidate[buried] == 0
    for key in ("silhouette_per_candidate", "measured_per_candidate", "covered_per_candidate"):
        np.testing.assert_array_equal(every[key], skipping[key])
    with pytest.raises(bestpick.InputError, match=r"max_burial: expected a share in \[0, 1\]"):
        bestpick.plan_picks(grasps, pile, gripper, max_burial=1.5)
    # picks_to_json writes what plan_picks found.
    document = json.loads(bestpick.picks_to_json(skipping, scene, grasps, [], max_burial=0.3))
    assert document["options"]["max_burial"] == 0.3
    assert document["candidates"][buried]["skipped"] == skipping.skipped_per_candidate[buried]
    assert document["candidates"][buried]["burial"] == pytest.approx(skipping.burial_per_candidate[buried])


def test_pick_cli_prints_the_burial_and_skips_a_buried_candidate(tmp_path, buried_scene, grasps_file):
    scene_path, _ = buried_scene
    scene = bestpick.Scene.load(str(scene_path))
    buried = [c.part_index for c in scene.candidates].index(0)
    out = tmp_path / "picks.json"
    result = run_cli("pick", "--grasps", grasps_file, "--scene", scene_path, "--max-burial", "0.3", "-o", out)
    assert result.returncode == 0, result.stderr
    assert "burial per candidate (covered share of the measured silhouette): " in result.stdout
    assert f"candidate {scene.candidates[buried].id}: no pick: burial " in result.stdout
    assert " rank  candidate  grasp        Q        q        r  level  burial" in result.stdout
    document = json.loads(out.read_text())
    entry = document["candidates"][buried]
    assert entry["burial"] > 0.6 and entry["skipped"].startswith("burial") and entry["clear"] == 0
    assert entry["silhouette"] > 100 and 0 <= entry["unmeasured"] <= 1
    others = [c for i, c in enumerate(document["candidates"]) if i != buried]
    assert all(c["burial"] < 0.05 and c["skipped"] is None for c in others)
    assert document["options"]["max_burial"] == 0.3 and document["options"]["burial_tolerance"] == 0.005
    assert all(p["candidate"] != scene.candidates[buried].id for p in document["picks"])


@pytest.mark.parametrize(
    "args, message",
    [
        (["--max-burial", "1.5"], "argument --max-burial: expected a number in 0..1, got '1.5'"),
        (["--max-burial", "-0.1"], "argument --max-burial: expected a number in 0..1, got '-0.1'"),
        (["--burial-tolerance", "-1mm"], "argument --burial-tolerance: expected a length in 0..100mm, got '-1mm'"),
    ],
)
def test_pick_cli_refuses_bad_burial_options_in_one_line(tmp_path, args, message):
    result = run_cli(
        "pick", "--grasps", tmp_path / "none.json", "--scene", DEMO_SCENE, *args, "-o", tmp_path / "picks.json"
    )
    assert result.returncode == 2
    assert result.stderr.strip().count("\n") == 0 and message in result.stderr
    assert not (tmp_path / "picks.json").exists()


def test_pile_image_marks_the_holes_the_fill_made_up():
    pytest.importorskip("matplotlib")
    from bestpick.plots import pile_image

    pile = bestpick.PileModel.from_scene(str(DEMO_SCENE))
    image = pile_image(pile)
    holes = ~(np.asarray(pile.measured_depth) > 0)
    assert image.shape == pile.surface_depth.shape + (3,) and image.dtype == np.uint8
    assert holes.any() and (~holes).any()  # the demo pile's SGBM leaves holes
    marked = (image[..., 0] > 127) & (image[..., 1] < 128)
    np.testing.assert_array_equal(marked, holes)


def test_pile_cli_png_draws_the_depth_and_the_holes(tmp_path):
    pytest.importorskip("matplotlib")
    from matplotlib import image as mpimg

    png = tmp_path / "pile.png"
    result = run_cli("pile", "--scene", DEMO_SCENE, "--png", png)
    assert result.returncode == 0, result.stderr
    assert f"wrote {png} (the grid's depth, filled holes tinted magenta)" in result.stdout
    picture = mpimg.imread(str(png))
    assert picture.shape[:2] == (682, 880)  # 8 x 6.2 inches at 110 dpi
    rgb = np.round(255 * picture[..., :3]).astype(int)
    assert ((rgb[..., 0] > 127) & (rgb[..., 1] < 128) & (rgb[..., 2] > 127)).sum() > 50  # the holes' tint
    # With -o too both files are written; with neither, one line and exit 2.
    both = run_cli("pile", "--scene", DEMO_SCENE, "--png", tmp_path / "b.png", "-o", tmp_path / "b.ply")
    assert both.returncode == 0 and (tmp_path / "b.png").exists() and (tmp_path / "b.ply").exists()
    neither = run_cli("pile", "--scene", DEMO_SCENE)
    assert neither.returncode == 2 and "give -o/--output (the mesh), --png (its picture) or both" in neither.stderr
    assert neither.stderr.strip().count("\n") == 0
    folder = run_cli("pile", "--scene", DEMO_SCENE, "--png", tmp_path)
    assert folder.returncode == 2 and "--png" in folder.stderr
