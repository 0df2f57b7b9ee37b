"""Synthetic bins end to end: bestpick synth's files, their reproducibility, the shipped demo pile."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bestpick

pytest.importorskip("mujoco")

ROOT = Path(__file__).resolve().parents[2]
CONROD = bestpick.data_path("conrod/conrod.ply")
DEMO_PILE = bestpick.data_path("demo_pile")
FILES = ["left.png", "right.png", "depth.png", "calib.yml", "scene.json"]


def run_cli(*args, cwd=None):
    exe = Path(sys.executable).with_name("bestpick")
    command = [str(exe)] if exe.exists() else [sys.executable, "-m", "bestpick"]
    return subprocess.run(command + [str(a) for a in args], capture_output=True, text=True, cwd=cwd)


def scene_without_part_path(path):
    """scene.json with the part's path dropped: it is relative to the folder the file is in."""
    data = json.loads(Path(path).read_text())
    data["part"].pop("path")
    return data


@pytest.fixture(scope="module")
def small_pile(tmp_path_factory):
    out = tmp_path_factory.mktemp("synth") / "a"
    result = run_cli("synth", "--part", CONROD, "--parts", 4, "--candidates", 2, "--seed", 3, "-o", out)
    assert result.returncode == 0, result.stderr
    return out, result.stdout


def test_synth_writes_the_scene_and_the_files_it_names(small_pile):
    out, stdout = small_pile
    for name in FILES:
        assert (out / name).is_file(), name
    for stage in ("simulate:", "render:", "write:"):
        assert stage in stdout
    scene = bestpick.Scene.load(str(out / "scene.json"))
    assert len(scene.world_from_parts) == 4
    assert [c.id for c in scene.candidates] == [0, 1]
    assert scene.bin is not None
    left = bestpick.read_gray_image(scene.resolve(scene.left_path))
    assert left.shape == (480, 640)
    depth = bestpick.counts_to_depth(
        bestpick.read_depth_png(scene.resolve(scene.depth_path)), scene.depth_metres_per_count
    )
    assert 0.8 < np.median(depth[depth > 0]) < 1.1  # the bin floor is 1 m from the camera
    calibration = bestpick.load_stereo_calibration(str(out / "calib.yml"))
    assert calibration.baseline == pytest.approx(0.12)
    np.testing.assert_allclose(calibration.Q, scene.camera.Q)
    # Candidates: the most visible parts, their poses the true ones (no noise asked for).
    fractions = [c.visible_fraction for c in scene.candidates]
    assert fractions == sorted(fractions, reverse=True)
    for i, c in enumerate(scene.candidates):
        np.testing.assert_allclose(c.camera_from_part, scene.true_camera_from_part(i), atol=1e-12)
    assert not list(out.glob(".*tmp*")), "no temporary file left behind"


def test_one_seed_gives_identical_files(small_pile):
    first, _ = small_pile
    second = first.parent / "b"
    result = run_cli("synth", "--part", CONROD, "-o", second, "--parts", 4, "--candidates", 2, "--seed", 3)
    assert result.returncode == 0, result.stderr
    for name in FILES:
        assert (first / name).read_bytes() == (second / name).read_bytes(), name


def test_pose_noise_perturbs_the_candidates_only(tmp_path):
    out = tmp_path / "noisy"
    result = run_cli(
        "synth",
        "--part",
        CONROD,
        "--parts",
        3,
        "--candidates",
        2,
        "--seed",
        3,
        "--pose-noise-translation",
        "2mm",
        "--pose-noise-rotation",
        2,
        "-o",
        out,
    )
    assert result.returncode == 0, result.stderr
    scene = bestpick.Scene.load(str(out / "scene.json"))
    for i, c in enumerate(scene.candidates):
        error = np.linalg.norm(c.camera_from_part[:3, 3] - scene.true_camera_from_part(i)[:3, 3])
        assert 0 < error < 0.02


@pytest.mark.parametrize(
    "args, message",
    [
        (["--parts", "0"], "argument --parts: expected an integer in 1..100, got '0'"),
        (["--parts", "2", "--candidates", "3"], "candidates: expected a number in 0..2"),
        (["--bin", "50mm,50mm,50mm"], "bin"),
        (["--height", "-1"], "argument --height: expected a length in 10cm..10m"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(tmp_path, args, message):
    result = run_cli("synth", "--part", CONROD, "-o", tmp_path / "x", *args)
    assert result.returncode == 2, result.stdout + result.stderr
    assert result.stderr.startswith("bestpick: error:") and message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_missing_part_is_an_input_error(tmp_path):
    result = run_cli("synth", "--part", tmp_path / "none.ply", "-o", tmp_path / "x")
    assert result.returncode == 2 and "none.ply" in result.stderr


def test_demo_pile_regenerates_exactly(tmp_path):
    """data/demo_pile is what its documented command writes, byte for byte (the part path aside)."""
    out = tmp_path / "demo_pile"
    result = run_cli(
        "synth", "--part", "data/conrod/conrod.ply", "--parts", 13, "--candidates", 3, "--seed", 7, "-o", out, cwd=ROOT
    )  # the documented command, from the repository's root
    assert result.returncode == 0, result.stderr
    for name in FILES[:-1]:
        assert (out / name).read_bytes() == (Path(DEMO_PILE) / name).read_bytes(), name
    assert scene_without_part_path(out / "scene.json") == scene_without_part_path(Path(DEMO_PILE) / "scene.json")
    generator = json.loads((Path(DEMO_PILE) / "scene.json").read_text())["generator"]
    assert generator["command"] == "bestpick synth --part data/conrod/conrod.ply --parts 13 --candidates 3 --seed 7"


def test_demo_pile_is_small_and_sgbm_sees_most_of_the_bin():
    assert sum(p.stat().st_size for p in Path(DEMO_PILE).iterdir()) < 3e6
    scene = bestpick.Scene.load(str(Path(DEMO_PILE) / "scene.json"))
    assert len(scene.world_from_parts) == 13 and len(scene.candidates) == 3
    left = bestpick.read_gray_image(scene.resolve(scene.left_path))
    right = bestpick.read_gray_image(scene.resolve(scene.right_path))
    disparity = bestpick.compute_disparity(left, right, scene.stereo)
    # The bin's inner floor, projected into the left image.
    camera_from_world = np.linalg.inv(scene.camera.world_from_left)
    b = scene.bin
    corners = [
        camera_from_world @ b.world_from_bin @ np.array([x, y, 0, 1])
        for x in (-b.inner_x / 2, b.inner_x / 2)
        for y in (-b.inner_y / 2, b.inner_y / 2)
    ]
    uv = np.array([scene.camera.intrinsics.project(c[:3]) for c in corners])
    u0, v0 = np.floor(uv.min(axis=0)).astype(int)
    u1, v1 = np.ceil(uv.max(axis=0)).astype(int)
    valid = disparity[v0:v1, u0:u1] >= scene.stereo.min_disparity
    assert valid.mean() > 0.8
