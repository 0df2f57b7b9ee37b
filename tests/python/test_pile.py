"""The pile model: from the demo pile's scene, from a depth map; the occupancy semantics; bad input."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bestpick

DEMO_SCENE = Path(bestpick.data_path("demo_pile")) / "scene.json"


def run_cli(*args):
    exe = Path(sys.executable).with_name("bestpick")
    command = [str(exe)] if exe.exists() else [sys.executable, "-m", "bestpick"]
    return subprocess.run(command + [str(a) for a in args], capture_output=True, text=True)


def translation(x, y, z):
    pose = np.eye(4)
    pose[:3, 3] = (x, y, z)
    return pose


@pytest.fixture(scope="module")
def demo_pile():
    return bestpick.PileModel.from_scene(str(DEMO_SCENE))


def test_demo_pile_model(demo_pile):
    scene = bestpick.Scene.load(str(DEMO_SCENE))
    assert demo_pile.num_instances == 3 and demo_pile.has_bin
    stages = [name for name, _ in demo_pile.stage_times]
    assert stages[:3] == ["part model", "read", "disparity (SGBM)"] and "fill" in stages
    assert demo_pile.surface_depth.shape == (120, 160)
    mesh = demo_pile.mesh()
    assert mesh.num_faces > 2 * 159 * 119
    # A small box inside a candidate part collides; one 25 cm above the bin floor's centre is clear; one under
    # the floor (behind the surface) collides.
    inside = scene.candidates[0].camera_from_part @ translation(0.05, 0, 0)  # on the shank
    floor_centre = np.linalg.inv(scene.camera.world_from_left) @ scene.bin.world_from_bin
    above = floor_centre @ translation(0, 0, 0.25)
    below = floor_centre @ translation(0, 0, -0.05)
    hits = demo_pile.collides([0.004, 0.004, 0.004], np.stack([inside, above, below]))
    assert hits.tolist() == [True, False, True]
    assert demo_pile.collides([0.01, 0.01, 0.01], above) is False


def test_pile_from_a_depth_map_buried_box_collides():
    K = np.array([[200.0, 0, 79.5], [0, 200.0, 59.5], [0, 0, 1]])
    depth = np.full((120, 160), 1.0, dtype=np.float32)
    depth[40:60, 50:90] = 0  # a hole in a plane
    pile = bestpick.PileModel.from_depth(depth, K, options=bestpick.PileOptions(downsample=2))
    assert pile.surface_depth.shape == (60, 80)
    np.testing.assert_allclose(pile.surface_depth[10:50, 10:70], 1.0, atol=1e-4)
    box = [0.02, 0.02, 0.02]
    assert pile.collides(box, translation(0, 0, 0.9)) is False
    assert pile.collides(box, translation(0, 0, 1.2)) is True  # buried: behind the surface
    part = bestpick.make_conrod()
    with_part = bestpick.PileModel.from_depth(depth, K, candidates=[translation(0, 0, 0.9)], part=part)
    assert with_part.collides([0.004] * 3, translation(0.05, 0, 0.9)) is True


def test_fast_and_paper_fill_give_close_surfaces():
    K = np.array([[200.0, 0, 79.5], [0, 200.0, 59.5], [0, 0, 1]])
    v, u = np.mgrid[0:120, 0:160]
    depth = (1.0 - 0.0005 * u).astype(np.float32)
    depth[50:54, 60:64] = 0
    fast = bestpick.PileModel.from_depth(depth, K, options=bestpick.PileOptions(downsample=2))
    paper = bestpick.PileModel.from_depth(depth, K, options=bestpick.PileOptions(downsample=2, fill_method="paper"))
    np.testing.assert_allclose(fast.surface_depth, paper.surface_depth, atol=1e-4)


def test_bad_input_is_an_input_error(tmp_path):
    K = np.array([[200.0, 0, 79.5], [0, 200.0, 59.5], [0, 0, 1]])
    unmeasured = bestpick.PileModel.from_depth(np.zeros((120, 160), np.float32), K)  # a model, not an error
    assert not unmeasured.has_measurement and unmeasured.collides([0.01, 0.01, 0.01], translation(0, 0, 0.5))
    with pytest.raises(bestpick.InputError, match="empty"):
        bestpick.PileModel.from_depth(np.zeros((0, 0), np.float32), K)
    nan_pose = translation(0, 0, 1)
    nan_pose[0, 3] = np.nan
    with pytest.raises(bestpick.InputError, match="candidates"):
        bestpick.PileModel.from_depth(
            np.ones((120, 160), np.float32), K, candidates=[nan_pose], part=bestpick.make_conrod()
        )
    pile = bestpick.PileModel.from_depth(np.ones((120, 160), np.float32), K)
    with pytest.raises(bestpick.InputError):
        pile.collides([0.01, 0.01, 0.01], nan_pose)
    with pytest.raises(bestpick.InputError, match="fill_method"):
        bestpick.PileOptions(fill_method="magic")
    # A scene whose right image has another size, and one whose calibration file is broken.
    broken = tmp_path / "pile"
    shutil.copytree(DEMO_SCENE.parent, broken)
    scene = bestpick.Scene.load(str(broken / "scene.json"))
    scene.part_path = str(Path(bestpick.data_path("conrod/conrod.ply")))
    scene.save(str(broken / "scene.json"))
    right = bestpick.read_gray_image(str(broken / "right.png"))
    bestpick.write_png(np.ascontiguousarray(right[:, :600]), str(broken / "right.png"))
    with pytest.raises(bestpick.InputError, match="right.png: the image is 600 x 480, the camera.s 640 x 480"):
        bestpick.PileModel.from_scene(str(broken / "scene.json"))
    # Truncated images, decoded side by side: the left one's error is reported when both are broken.
    for name in ("left.png", "right.png"):
        (broken / name).write_bytes((DEMO_SCENE.parent / name).read_bytes()[:5000])
    with pytest.raises(bestpick.InputError, match="left.png"):
        bestpick.PileModel.from_scene(str(broken / "scene.json"))
    shutil.copy(DEMO_SCENE.parent / "left.png", broken / "left.png")
    with pytest.raises(bestpick.InputError, match="right.png"):
        bestpick.PileModel.from_scene(str(broken / "scene.json"))
    shutil.copy(DEMO_SCENE.parent / "right.png", broken / "right.png")
    (broken / "calib.yml").write_text("%YAML:1.0\n---\nK1: 3\n")
    with pytest.raises(bestpick.InputError, match="calib.yml"):
        bestpick.PileModel.from_scene(str(broken / "scene.json"))


def test_pile_cli_writes_the_mesh_and_prints_the_stages(tmp_path):
    out = tmp_path / "pile.ply"
    result = run_cli("pile", "--scene", DEMO_SCENE, "-o", out)
    assert result.returncode == 0, result.stderr
    assert "disparity (SGBM)" in result.stdout and "fill" in result.stdout and "total" in result.stdout
    assert bestpick.Mesh.load(str(out)).num_faces > 30000
    bad = run_cli("pile", "--scene", tmp_path / "none.json", "-o", out)
    assert bad.returncode == 2 and "none.json" in bad.stderr


def test_pile_cli_on_a_bop_depth_png(tmp_path):
    """A BOP-style uint16 depth PNG and camera file, at the 2064 x 1544 of a Photoneo scan (rendered here)."""
    bin_ = bestpick.Bin()
    camera = bestpick.StereoCamera.looking_down([0, 0, 0], 1.0)
    camera.intrinsics = bestpick.PinholeCamera(2064, 1544, 2600.0, 2600.0, 1031.5, 771.5)
    scene = bestpick.RenderScene.from_parts(bestpick.make_conrod(), [translation(0, 0, 0.011)], bin_)
    depth = bestpick.render(scene, camera, mode="depth_sensor")["depth"]
    counts = bestpick.depth_to_counts(depth, 1e-4)  # BOP depth_scale 0.1: 0.1 mm per count
    bestpick.write_png(counts, str(tmp_path / "depth.png"))
    K = camera.intrinsics.K
    entry = {"cam_K": [float(x) for x in K.ravel()], "depth_scale": 0.1}
    (tmp_path / "scene_camera.json").write_text(json.dumps({"0": entry}))
    result = run_cli(
        "pile",
        "--depth",
        tmp_path / "depth.png",
        "--camera",
        tmp_path / "scene_camera.json",
        "--downsample",
        8,
        "-o",
        tmp_path / "pile.ply",
    )
    assert result.returncode == 0, result.stderr
    assert "258 x 193 grid" in result.stdout
    # The automatic step: cells of about 5 mm at the map's typical depth, 2600 px x 5 mm / ~1 m -> 13.
    automatic = run_cli(
        "pile",
        "--depth",
        tmp_path / "depth.png",
        "--camera",
        tmp_path / "scene_camera.json",
        "-o",
        tmp_path / "pile.ply",
    )
    assert automatic.returncode == 0, automatic.stderr
    assert "158 x 118 grid" in automatic.stdout
    missing = run_cli("pile", "--depth", tmp_path / "depth.png", "-o", tmp_path / "p.ply")
    assert missing.returncode == 2 and "--camera" in missing.stderr


def test_the_grid_step_and_the_stereo_level(tmp_path):
    """The demo pair: the automatic step is 4 (160 x 120); SGBM on pyramid level 1 (stereo_level auto) builds the
    same grid, with a pyramid stage; a level that does not divide the step is refused."""
    full = bestpick.PileModel.from_scene(str(DEMO_SCENE))
    assert full.surface_depth.shape == (120, 160)
    assert "pyramid" not in dict(full.stage_times)
    level = bestpick.PileModel.from_scene(str(DEMO_SCENE), bestpick.PileOptions(stereo_level=-1))
    assert level.surface_depth.shape == (120, 160)
    assert "pyramid" in dict(level.stage_times)
    # Both see the same pile: the measured depths agree within a few mm at the median.
    both = (np.asarray(full.measured_depth) > 0) & (np.asarray(level.measured_depth) > 0)
    assert both.mean() > 0.6
    assert np.median(np.abs(np.asarray(full.measured_depth) - np.asarray(level.measured_depth))[both]) < 0.003
    with pytest.raises(bestpick.InputError, match="stereo_level 1 needs a grid step .* multiple of 2, got 5"):
        bestpick.PileModel.from_scene(str(DEMO_SCENE), bestpick.PileOptions(downsample=5, stereo_level=1))
    result = run_cli("pile", "--scene", DEMO_SCENE, "--stereo-level", "auto", "-o", tmp_path / "p.ply")
    assert result.returncode == 0 and "pyramid" in result.stdout, result.stderr
    assert "refine (full resolution)" in result.stdout


def test_the_refined_level_is_closer_to_full_resolution_than_the_level_alone(tmp_path):
    """stereo_refine (the default on a level): the level's disparity searched again at full resolution. Its grid
    agrees with the full-resolution one better than the level's own disparity does; without it there is no refine
    stage; the CLI takes --stereo-refine on|off."""
    full = np.asarray(bestpick.PileModel.from_scene(str(DEMO_SCENE)).measured_depth)
    refined = bestpick.PileModel.from_scene(str(DEMO_SCENE), bestpick.PileOptions(stereo_level=-1))
    raw = bestpick.PileModel.from_scene(str(DEMO_SCENE), bestpick.PileOptions(stereo_level=-1, stereo_refine=False))
    assert "refine (full resolution)" in dict(refined.stage_times)
    assert "refine (full resolution)" not in dict(raw.stage_times)
    assert bestpick.PileOptions().stereo_refine

    def differences(model):
        depth = np.asarray(model.measured_depth)
        both = (full > 0) & (depth > 0)
        return np.abs(full - depth)[both]

    refined_error, raw_error = differences(refined), differences(raw)
    assert np.percentile(refined_error, 90) < np.percentile(raw_error, 90)
    assert np.mean(refined_error > 0.01) < np.mean(raw_error > 0.01)  # fewer cells a part's thickness off
    off = run_cli(
        "pile", "--scene", DEMO_SCENE, "--stereo-level", "auto", "--stereo-refine", "off", "-o", tmp_path / "p.ply"
    )
    assert off.returncode == 0 and "pyramid" in off.stdout and "refine (full" not in off.stdout, off.stderr
    bad = run_cli("pile", "--scene", DEMO_SCENE, "--stereo-refine", "maybe", "-o", tmp_path / "p.ply")
    assert bad.returncode == 2 and "--stereo-refine" in bad.stderr


def test_depth_counts_build_the_model_of_their_depths():
    """from_depth_counts (the sensor path: the block median on the counts) equals from_depth on the same depths."""
    rng = np.random.default_rng(3)
    counts = rng.integers(8000, 10000, size=(240, 320), dtype=np.uint16)
    counts[rng.random(counts.shape) < 0.2] = 0  # dropouts
    K = np.array([[400.0, 0, 159.5], [0, 400.0, 119.5], [0, 0, 1]])
    from_counts = bestpick.PileModel.from_depth_counts(counts, 1e-4, K)
    from_depth = bestpick.PileModel.from_depth(counts.astype(np.float32) * np.float32(1e-4), K)
    assert from_counts.surface_depth.shape == from_depth.surface_depth.shape == (120, 160)  # step 2
    np.testing.assert_allclose(from_counts.measured_depth, from_depth.measured_depth, rtol=1e-6)
    # The fill starts from grids one float rounding apart and stops within its tolerance of the same fixed point.
    np.testing.assert_allclose(from_counts.surface_depth, from_depth.surface_depth, atol=0.003)
    with pytest.raises(bestpick.InputError, match="depth scale"):
        bestpick.PileModel.from_depth_counts(counts, -1.0, K)
