"""BOP input: a pile rendered here and saved in BOP's layout (scene_camera.json, scene_gt.json,
scene_gt_info.json with the renderer's visible fractions, depth/000000.png at depth_scale 0.1, gray/000000.png,
the model in mm), then `bestpick scene from-bop` from the ground truth and from a results CSV, `bestpick pick
--bop`, and every bad input that concerns BOP files: one line naming the file and field, exit 2."""

import json
import math
import shutil
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest

import bestpick
from bestpick.synth import render_pile

DEPTH_SCALE = 0.1  # BOP's depth_scale: mm per count
OBJ_ID = 1


def run_cli(*args):
    exe = Path(sys.executable).with_name("bestpick")
    command = [str(exe)] if exe.exists() else [sys.executable, "-m", "bestpick"]
    return subprocess.run(command + [str(a) for a in args], capture_output=True, text=True)


def refused(result, *words):
    """The command exited 2 with one line `bestpick: error: ...` holding every word."""
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 2, (result.returncode, result.stdout[-500:], result.stderr)
    assert len(lines) == 1 and lines[0].startswith("bestpick: error: "), result.stderr
    for word in words:
        assert word in lines[0], (word, lines[0])
    return lines[0]


def flat_pose(x, y, z, yaw_degrees):
    """A con-rod lying flat (its frame's z up) at (x, y, z), turned about z."""
    c, s = math.cos(math.radians(yaw_degrees)), math.sin(math.radians(yaw_degrees))
    pose = np.eye(4)
    pose[:2, :2] = [[c, -s], [s, c]]
    pose[:3, 3] = (x, y, z)
    return pose


def png_bytes(width, height, bit_depth, colour_type, rows):
    """A PNG of raw scanlines (filter 0), for the kinds of image the project's writer does not write (RGB)."""

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    header = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    data = zlib.compress(b"".join(b"\0" + row for row in rows))
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", data) + chunk(b"IEND", b"")


@pytest.fixture(scope="module")
def bop(tmp_path_factory):
    """A BOP split folder `test/` with scene 1, view 0: four con-rods on the bin floor (one across another), the
    fourth labelled obj_id 2; the model in mm; the ground truth in camera frame, metres, for the checks."""
    root = tmp_path_factory.mktemp("bop")
    conrod = bestpick.make_conrod()
    (root / "models").mkdir()
    model = root / "models" / "obj_000001.ply"
    bestpick.Mesh(np.asarray(conrod.vertices) * 1000.0, np.asarray(conrod.faces)).save(str(model))
    part = bestpick.Mesh.load(str(model), unit="mm")
    world_from_parts = [
        flat_pose(-0.10, -0.06, 0.011, 10),
        flat_pose(0.08, 0.07, 0.011, -30),
        flat_pose(-0.02, -0.02, 0.033, 80),
        flat_pose(0.10, -0.08, 0.011, 45),
    ]
    rendered = root / "rendered"
    rendered.mkdir()
    view = render_pile(part, world_from_parts, rendered, str(model), candidates=0, seed=3, bin=bestpick.Bin())
    camera_from_world = np.linalg.inv(view.scene.camera.world_from_left)
    truth = [camera_from_world @ pose for pose in world_from_parts]
    obj_ids = [OBJ_ID, OBJ_ID, OBJ_ID, 2]

    folder = root / "test" / "000001"
    (folder / "depth").mkdir(parents=True)
    (folder / "gray").mkdir()
    K = view.scene.camera.intrinsics.K
    (folder / "scene_camera.json").write_text(
        json.dumps({"0": {"cam_K": K.ravel().tolist(), "depth_scale": DEPTH_SCALE}})
    )
    gt = [
        {"cam_R_m2c": pose[:3, :3].ravel().tolist(), "cam_t_m2c": (1000 * pose[:3, 3]).tolist(), "obj_id": k}
        for pose, k in zip(truth, obj_ids)
    ]
    (folder / "scene_gt.json").write_text(json.dumps({"0": gt}))
    info = [{"visib_fract": float(f)} for f in view.visible_fractions]
    (folder / "scene_gt_info.json").write_text(json.dumps({"0": info}))
    counts = bestpick.depth_to_counts(view.depth, DEPTH_SCALE * 1e-3)
    bestpick.write_png(counts, str(folder / "depth" / "000000.png"))
    bestpick.write_png(view.left, str(folder / "gray" / "000000.png"))

    wireframe = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    grasps = bestpick.generate_grasps(part=part, wireframe=wireframe, gripper=bestpick.Gripper.default())
    grasps.save(str(root / "grasps.json"))
    return {
        "root": root,
        "dataset": root / "test",
        "folder": folder,
        "model": model,
        "truth": truth,
        "obj_ids": obj_ids,
        "fractions": np.asarray(view.visible_fractions),
        "grasps": root / "grasps.json",
        "size": (view.depth.shape[1], view.depth.shape[0]),
    }


def view_args(bop, dataset_flag="--dataset", dataset=None):
    return [
        dataset_flag,
        dataset or bop["dataset"],
        "--scene",
        1,
        "--view",
        0,
        "--obj-id",
        OBJ_ID,
        "--part",
        bop["model"],
    ]


def copy_dataset(bop, tmp_path):
    """A copy of the split folder to damage."""
    copy = tmp_path / "test"
    shutil.copytree(bop["dataset"], copy)
    return copy, copy / "000001"


def test_from_bop_ground_truth_gives_the_true_poses_most_visible_first(bop, tmp_path):
    out = tmp_path / "scene.json"
    result = run_cli("scene", "from-bop", *view_args(bop), "--ground-truth", "-o", out)
    assert result.returncode == 0, result.stderr
    assert "3 of obj_id 1, 3 with visib_fract >= 0.5, 3 kept" in result.stdout
    scene = bestpick.Scene.load(str(out))
    expected = sorted((i for i, k in enumerate(bop["obj_ids"]) if k == OBJ_ID), key=lambda i: -bop["fractions"][i])
    assert [c.id for c in scene.candidates] == expected
    for c in scene.candidates:
        np.testing.assert_allclose(c.camera_from_part, bop["truth"][c.id], atol=1e-9)
        assert c.visible_fraction == pytest.approx(bop["fractions"][c.id])
    assert (scene.camera.intrinsics.width, scene.camera.intrinsics.height) == bop["size"]
    assert scene.depth_metres_per_count == pytest.approx(DEPTH_SCALE * 1e-3)
    assert Path(scene.depth_path) == bop["folder"] / "depth" / "000000.png"
    assert Path(scene.color_path) == bop["folder"] / "gray" / "000000.png"
    assert Path(scene.part_path) == bop["model"] and scene.part_unit == "mm"
    generator = json.loads(scene.generator_json)
    assert generator["command"].startswith("bestpick scene from-bop") and generator["bop"]["kept"] == 3
    # The threshold and --top keep the most visible.
    top = tmp_path / "top.json"
    assert run_cli("scene", "from-bop", *view_args(bop), "--min-visible", 0.95, "--top", 1, "-o", top).returncode == 0
    best = max(expected, key=lambda i: bop["fractions"][i])
    assert [c.id for c in bestpick.Scene.load(str(top)).candidates] == [best]


def test_the_python_reader_gives_the_same_scene(bop):
    scene = bestpick.scene_from_bop(str(bop["dataset"]), 1, 0, OBJ_ID, str(bop["model"]), min_visible=0)
    assert sorted(c.id for c in scene.candidates) == [0, 1, 2]
    truth = bestpick.load_bop_ground_truth(str(bop["folder"] / "scene_gt.json"))
    assert [i["obj_id"] for i in truth[0]] == bop["obj_ids"]
    np.testing.assert_allclose(truth[0][3]["camera_from_model"], bop["truth"][3], atol=1e-9)
    fractions = bestpick.io.load_bop_visible_fractions(str(bop["folder"] / "scene_gt_info.json"))
    np.testing.assert_allclose(fractions[0], bop["fractions"])


def write_results(path, rows):
    """A BOP results CSV as pose estimators write it (BOP's own writer: header, no final newline)."""
    lines = ["scene_id,im_id,obj_id,score,R,t,time"]
    for scene_id, im_id, obj_id, score, pose, seconds in rows:
        R = " ".join(f"{x:.9f}" for x in pose[:3, :3].ravel())
        t = " ".join(f"{1000 * x:.6f}" for x in pose[:3, 3])
        lines.append(f"{scene_id},{im_id},{obj_id},{score},{R},{t},{seconds}")
    Path(path).write_text("\n".join(lines))


@pytest.fixture(scope="module")
def estimates(bop):
    """A results CSV of the true poses with scores that rank them 2, 0, 1, and rows of other objects and images."""
    path = bop["root"] / "results.csv"
    truth = bop["truth"]
    write_results(
        path,
        [
            (1, 0, OBJ_ID, 0.4, truth[0], 0.25),
            (1, 0, OBJ_ID, 0.2, truth[1], 0.25),
            (1, 0, OBJ_ID, 0.9, truth[2], 0.25),
            (1, 0, 2, 0.99, truth[3], 0.25),
            (1, 1, OBJ_ID, 0.99, truth[0], 0.25),
            (7, 0, OBJ_ID, 0.99, truth[0], -1),
        ],
    )
    return path


def test_from_bop_estimates_gives_the_estimated_poses_best_score_first(bop, estimates, tmp_path):
    out = tmp_path / "scene.json"
    result = run_cli("scene", "from-bop", *view_args(bop), "--estimates", estimates, "--min-score", 0.3, "-o", out)
    assert result.returncode == 0, result.stderr
    assert "estimates of" in result.stdout and "3 of obj_id 1, 2 with score >= 0.3, 2 kept" in result.stdout
    scene = bestpick.Scene.load(str(out))
    # Ids are the lines of the CSV (the header is line 1): the rows of truth[2] and truth[0].
    assert [c.id for c in scene.candidates] == [4, 2]
    for c, part in zip(scene.candidates, (2, 0)):
        np.testing.assert_allclose(c.camera_from_part, bop["truth"][part], atol=1e-8)
        assert math.isnan(c.visible_fraction)
    rows = bestpick.load_bop_results(str(estimates))
    assert [r["line"] for r in rows] == [2, 3, 4, 5, 6, 7] and rows[-1]["time"] == -1


def test_pick_bop_plans_clear_picks_in_one_command(bop, estimates, tmp_path):
    out, png = tmp_path / "picks.json", tmp_path / "best.png"
    result = run_cli("pick", "--grasps", bop["grasps"], *view_args(bop, "--bop"), "--eta", 0, "-o", out, "--png", png)
    assert result.returncode == 0, result.stderr
    picks = json.loads(out.read_text())
    assert len(picks["picks"]) > 0 and picks["notes"] == []
    assert picks["scene"] == f"BOP {bop['folder']}, view 0, obj_id 1, ground truth"
    assert sorted(c["id"] for c in picks["candidates"]) == [0, 1, 2]
    assert png.stat().st_size > 10000
    # The same scene from its file gives the same picks.
    scene = tmp_path / "scene.json"
    assert run_cli("scene", "from-bop", *view_args(bop), "-o", scene).returncode == 0
    again = tmp_path / "again.json"
    assert run_cli("pick", "--grasps", bop["grasps"], "--scene", scene, "--eta", 0, "-o", again).returncode == 0
    assert [p["grasp"] for p in json.loads(again.read_text())["picks"]] == [p["grasp"] for p in picks["picks"]]
    # From the estimates, the best one only.
    top = tmp_path / "top.json"
    result = run_cli(
        "pick",
        "--grasps",
        bop["grasps"],
        *view_args(bop, "--bop"),
        "--estimates",
        estimates,
        "--top-candidates",
        1,
        "--eta",
        0,
        "-o",
        top,
    )
    assert result.returncode == 0, result.stderr
    picks = json.loads(top.read_text())
    assert [c["id"] for c in picks["candidates"]] == [4] and len(picks["picks"]) > 0
    assert picks["scene"].endswith("obj_id 1, estimates")


def test_a_depth_map_without_one_valid_pixel_gives_no_pick_and_the_reason(bop, tmp_path):
    dataset, folder = copy_dataset(bop, tmp_path)
    width, height = bop["size"]
    bestpick.write_png(np.zeros((height, width), np.uint16), str(folder / "depth" / "000000.png"))
    shutil.rmtree(folder / "gray")  # the picture is then the (empty) depth map
    out, png = tmp_path / "picks.json", tmp_path / "best.png"
    result = run_cli("pick", "--grasps", bop["grasps"], *view_args(bop, "--bop", dataset), "-o", out, "--png", png)
    assert result.returncode == 0, result.stderr
    assert "note: " in result.stdout and "no valid pixel" in result.stdout
    picks = json.loads(out.read_text())
    assert picks["picks"] == [] and "depth/000000.png: the depth map has no valid pixel" in picks["notes"][0]
    assert [c["clear"] for c in picks["candidates"]] == [0, 0, 0]
    assert png.exists()
    # The same through Python: a CycleResult that says why.
    scene = bestpick.scene_from_bop(str(dataset), 1, 0, OBJ_ID, str(bop["model"]))
    cycle = bestpick.run_cycle(scene, str(bop["grasps"]))
    assert len(cycle.picks["Q"]) == 0 and "no valid pixel" in cycle.notes[0]


def test_multi_sensor_names(bop, tmp_path):
    dataset, folder = copy_dataset(bop, tmp_path)
    for name in ("scene_camera", "scene_gt", "scene_gt_info"):
        (folder / f"{name}.json").rename(folder / f"{name}_photoneo.json")
    (folder / "depth").rename(folder / "depth_photoneo")
    (folder / "gray").rename(folder / "rgb_photoneo")
    out = tmp_path / "scene.json"
    assert (
        run_cli("scene", "from-bop", *view_args(bop, dataset=dataset), "--sensor", "photoneo", "-o", out).returncode
        == 0
    )
    scene = bestpick.Scene.load(str(out))
    assert Path(scene.depth_path).parent.name == "depth_photoneo"
    assert Path(scene.color_path).parent.name == "rgb_photoneo"
    refused(
        run_cli("scene", "from-bop", *view_args(bop, dataset=dataset), "-o", out),
        "scene_camera.json: no such file; the scene's sensors are photoneo",
    )


def test_missing_view_object_and_field_exit_2_naming_them(bop, tmp_path):
    out = tmp_path / "scene.json"
    args = view_args(bop)
    refused(
        run_cli("scene", "from-bop", *args[:4], "--view", 4, *args[6:], "-o", out),
        "depth/000004.png: no such depth map (view 4)",
    )
    refused(
        run_cli("scene", "from-bop", *args[:6], "--obj-id", 9, *args[8:], "-o", out),
        'scene_gt.json: ["0"]: no instance of obj_id 9 (the image has obj_ids 1, 2)',
    )
    dataset, folder = copy_dataset(bop, tmp_path)
    shutil.copy(folder / "depth" / "000000.png", folder / "depth" / "000004.png")
    refused(
        run_cli("scene", "from-bop", *view_args(bop, dataset=dataset)[:4], "--view", 4, *args[6:], "-o", out),
        "scene_camera.json: expected an entry for image id '4', got none",
    )
    gt = json.loads((folder / "scene_gt.json").read_text())
    del gt["0"][1]["cam_R_m2c"]
    (folder / "scene_gt.json").write_text(json.dumps(gt))
    refused(
        run_cli("scene", "from-bop", *view_args(bop, dataset=dataset), "-o", out),
        'scene_gt.json: ["0"][1].cam_R_m2c: expected 9 numbers, got nothing',
    )
    info = json.loads((folder / "scene_gt_info.json").read_text())
    (folder / "scene_gt.json").write_text(
        json.dumps({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 900], "obj_id": 1}]})
    )
    refused(
        run_cli("scene", "from-bop", *view_args(bop, dataset=dataset), "-o", out),
        'scene_gt_info.json: ["0"]: expected 1 entries',
        f"got {len(info['0'])}",
    )
    (folder / "scene_gt_info.json").write_text(json.dumps({"0": [{"px_count_all": 10}]}))
    refused(
        run_cli("scene", "from-bop", *view_args(bop, dataset=dataset), "-o", out),
        'scene_gt_info.json: ["0"][0].visib_fract: expected a number in [0, 1], got nothing',
    )
    assert not out.exists()


def with_field(row, index, text):
    """A results CSV row with field `index` (0 scene_id, ..., 4 R, 5 t, 6 time) replaced."""
    fields = row.split(",")
    fields[index] = text
    return ",".join(fields)


@pytest.mark.parametrize(
    "change, words",
    [
        (lambda row: row.rsplit(",", 1)[0], ["line 2: expected 7 comma-separated fields", "got 6"]),
        (lambda row: with_field(row, 3, "nan"), ["line 2, score: expected a finite number, got 'nan'"]),
        (
            lambda row: with_field(row, 4, "1 0 0 0 1 0 0 0.5 1"),
            ["line 2, R: expected a rotation (orthonormal within 0.001, determinant +1)"],
        ),
        (
            lambda row: with_field(row, 5, " ".join(f"{float(x) / 1000:.6f}" for x in row.split(",")[5].split())),
            ["line 2, t: t looks like metres (every component below 10 mm); BOP expects millimetres"],
        ),
    ],
)
def test_bad_results_csv_exits_2_naming_the_line_and_field(bop, estimates, tmp_path, change, words):
    lines = estimates.read_text().split("\n")
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join([lines[0], change(lines[1])] + lines[2:]))
    assert bad.read_text() != estimates.read_text()
    refused(
        run_cli("scene", "from-bop", *view_args(bop), "--estimates", bad, "-o", tmp_path / "s.json"), "bad.csv", *words
    )


def test_a_non_orthonormal_rotation_is_refused(bop, tmp_path):
    pose = bop["truth"][0].copy()
    pose[:3, :3] *= 1.01  # a scaled rotation
    bad = tmp_path / "scaled.csv"
    write_results(bad, [(1, 0, OBJ_ID, 0.5, pose, -1)])
    refused(
        run_cli("scene", "from-bop", *view_args(bop), "--estimates", bad, "-o", tmp_path / "s.json"),
        "scaled.csv: line 2, R: expected a rotation",
        "max |R^T R - I| = 0.020",
    )


@pytest.mark.parametrize("kind", ["8-bit", "rgb", "empty", "size"])
def test_bad_depth_maps_exit_2_naming_the_file(bop, tmp_path, kind):
    dataset, folder = copy_dataset(bop, tmp_path)
    depth = folder / "depth" / "000000.png"
    width, height = bop["size"]
    if kind == "8-bit":
        bestpick.write_png(np.full((height, width), 100, np.uint8), str(depth))
        words = ["expected a 16-bit single-channel depth image, got 8-bit grey"]
    elif kind == "rgb":
        depth.write_bytes(png_bytes(width, height, 8, 2, [bytes(3 * width)] * height))
        words = ["expected a 16-bit single-channel depth image, got 8-bit colour"]
    elif kind == "empty":
        depth.write_bytes(b"")
        words = ["not a PNG file"]
    else:
        bestpick.write_png(np.full((height // 2, width // 2), 9000, np.uint16), str(depth))
        words = [
            f"the depth map is {width // 2} x {height // 2}, but cam_K of",
            "scene_camera.json",
            f"which implies about {width} x {height}",
        ]
    line = refused(run_cli("scene", "from-bop", *view_args(bop, dataset=dataset), "-o", tmp_path / "s.json"), *words)
    assert "depth/000000.png" in line
    refused(
        run_cli("pick", "--grasps", bop["grasps"], *view_args(bop, "--bop", dataset), "-o", tmp_path / "p.json"), *words
    )
    assert not (tmp_path / "s.json").exists() and not (tmp_path / "p.json").exists()


def test_option_mistakes_are_one_line(bop, estimates, tmp_path):
    out = tmp_path / "s.json"
    refused(
        run_cli("scene", "from-bop", *view_args(bop), "--min-score", 0.5, "-o", out), "--min-score needs --estimates"
    )
    refused(
        run_cli("scene", "from-bop", *view_args(bop), "--estimates", estimates, "--min-visible", 0.5, "-o", out),
        "--min-visible is for the ground truth",
    )
    refused(
        run_cli("scene", "from-bop", *view_args(bop), "--estimates", estimates, "--ground-truth", "-o", out),
        "not allowed with argument",
    )
    refused(
        run_cli("scene", "from-bop", "--dataset", bop["dataset"], "--scene", 1, "-o", out),
        "give --view, --obj-id, --part",
    )
    refused(
        run_cli("scene", "from-bop", *view_args(bop)[:2], "--scene", 1000000, *view_args(bop)[4:], "-o", out),
        "--scene: expected an integer in 0..999999",
    )
    refused(run_cli("scene", "from-bop", *view_args(bop), "--sensor", "a/b", "-o", out), "BOP sensor 'a/b'")
    refused(
        run_cli(
            "pick", "--grasps", bop["grasps"], "--scene", tmp_path / "x.json", "--view", 0, "-o", tmp_path / "p.json"
        ),
        "pick: --view is an option of a BOP dataset: give --bop DIR too",
    )
    refused(
        run_cli(
            "pick",
            "--grasps",
            bop["grasps"],
            *view_args(bop, "--bop")[:2],
            "--scene",
            "scene.json",
            *view_args(bop)[4:],
            "-o",
            tmp_path / "p.json",
        ),
        "--scene scene.json: expected the BOP scene id",
    )
    refused(
        run_cli("scene", "from-bop", *view_args(bop), "--estimates", estimates, "-o", estimates),
        "is the input file of --estimates",
    )
    assert not out.exists()
