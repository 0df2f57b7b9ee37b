import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bestpick


def run_cli(*args):
    exe = Path(sys.executable).with_name("bestpick")
    return subprocess.run([str(exe), *args], capture_output=True, text=True)


@pytest.fixture(scope="module")
def demo():
    part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    wireframe = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    return part, wireframe, bestpick.Gripper.default()


@pytest.fixture(scope="module")
def coarse_set(demo):
    part, wireframe, gripper = demo
    return bestpick.generate_grasps(part=part, wireframe=wireframe, gripper=gripper, step=0.006, angle_step=0.25)


def test_generated_set_is_ranked_with_numpy_views(coarse_set):
    gs = coarse_set
    n = len(gs)
    assert n > 0 and gs.funnel["robust"] == n
    f = gs.funnel
    assert f["samples"] >= f["feasible"] >= f["stable"] >= f["robust"]
    assert gs.poses.shape == (n, 4, 4) and gs.q.shape == (n,) and gs.grid.shape == (n, 4)
    assert np.all(np.diff(gs.Q) <= 0)  # best first
    assert np.all(gs.q > 0) and gs.Q[0] <= 1 + 1e-12
    points, normals = gs.contacts(index=0)
    assert points.shape == normals.shape and points.shape[0] >= 2
    assert np.allclose(np.linalg.norm(normals, axis=1), 1)
    assert len(gs.top(eta=5)) == min(5, n)
    assert len(gs.top_fraction(f=0.1)) == int(np.ceil(0.1 * n))
    with pytest.raises(bestpick.InputError):
        gs.contacts(index=n)


def test_save_load_round_trip(coarse_set, tmp_path):
    coarse_set.save(path=str(tmp_path / "g.json"))
    back = bestpick.GraspSet.load(path=str(tmp_path / "g.json"))
    assert len(back) == len(coarse_set)
    assert np.array_equal(back.Q, coarse_set.Q) and np.array_equal(back.grid, coarse_set.grid)
    assert np.allclose(back.poses, coarse_set.poses, atol=1e-15)
    loaded = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    assert back.part_hash == coarse_set.part_hash == bestpick.content_hash(mesh=loaded)


def test_output_does_not_depend_on_threads(demo, tmp_path):
    part, wireframe, gripper = demo
    files = []
    for threads in (1, 2):
        bestpick.set_num_threads(n=threads)
        gs = bestpick.generate_grasps(part=part, wireframe=wireframe, gripper=gripper, step=0.009, angle_step=0.3)
        assert len(gs) > 0
        files.append(tmp_path / f"t{threads}.json")
        gs.save(str(files[-1]))
    bestpick.set_num_threads(n=0)
    assert files[0].read_bytes() == files[1].read_bytes()


def test_bad_files_raise_input_error(coarse_set, tmp_path):
    path = tmp_path / "g.json"
    coarse_set.save(str(path))
    text = path.read_text()
    (tmp_path / "truncated.json").write_text(text[: len(text) // 3])
    with pytest.raises(bestpick.InputError, match=r"truncated.json: line \d+, column \d+: unexpected end of file"):
        bestpick.GraspSet.load(str(tmp_path / "truncated.json"))
    data = json.loads(text)
    data["version"] = 7
    (tmp_path / "v7.json").write_text(json.dumps(data))
    with pytest.raises(bestpick.InputError, match="version: expected 1"):
        bestpick.GraspSet.load(str(tmp_path / "v7.json"))
    data = json.loads(text)
    del data["grasps"][0]["Q"]
    (tmp_path / "noQ.json").write_text(json.dumps(data))
    with pytest.raises(
        bestpick.InputError, match=r"grasps\[0\]\.Q: expected a number, got nothing \(the field is missing\)"
    ):
        bestpick.GraspSet.load(str(tmp_path / "noQ.json"))
    with pytest.raises(bestpick.InputError, match="method"):
        bestpick.generate_grasps(
            part=bestpick.make_conrod(),
            wireframe=bestpick.conrod_wireframe(),
            gripper=bestpick.Gripper.default(),
            method="guess",
        )


def test_nominal_grasps_evaluate_like_generated_ones(demo, coarse_set):
    part, _, gripper = demo
    names, poses = bestpick.load_grasp_poses(path=str(bestpick.data_path("conrod/nominal.json")))
    assert len(names) == 12
    nominal = bestpick.evaluate_grasps(part=part, gripper=gripper, poses=poses, names=names, reference=coarse_set)
    assert len(nominal) == 12
    # Opposed approaches give the same contacts (Section 4.2 of the paper): on the z-symmetric demo part, mirror
    # images of each other, point for point. Their q agree to the linearised friction cone's orientation, which
    # the cone edges' fixed tangent basis (t1 = unit(n × x), or n × y where n is near ±x) does not mirror: within
    # 10 % on the filleted part, whose normals are not axis-aligned like the sharp part's (where they agreed
    # exactly). The generator shares one q between twins.
    for i in range(0, 12, 2):
        a, b = np.asarray(nominal.contacts(i)[0]), np.asarray(nominal.contacts(i + 1)[0])
        mirrored = {tuple(p) for p in np.round(a * [1, 1, -1] * 1e7).astype(int)}
        assert mirrored == {tuple(p) for p in np.round(b * 1e7).astype(int)} and len(mirrored) > 2
    assert np.allclose(nominal.q[0::2], nominal.q[1::2], rtol=0.1)
    assert np.all((nominal.Q == -1) | (nominal.q > 0))
    # The best generated grasp, given back as a pose, gets the same q.
    again = bestpick.evaluate_grasps(part=part, gripper=gripper, poses=[coarse_set.poses[0]], reference=coarse_set)
    assert again.q[0] == pytest.approx(coarse_set.q[0], rel=1e-12)


def test_cli_generate_and_evaluate(tmp_path):
    out = tmp_path / "grasps.json"
    part = str(bestpick.data_path("conrod/conrod.ply"))
    result = run_cli(
        "generate",
        "--part",
        part,
        "--wireframe",
        str(bestpick.data_path("conrod/wireframe.json")),
        "--step",
        "6mm",
        "--angle-step",
        "0.25",
        "-o",
        str(out),
    )
    assert result.returncode == 0, result.stderr
    for row in ("grasp samples", "feasible", "stable and feasible", "robust", "us per sample"):
        assert row in result.stdout
    assert bestpick.GraspSet.load(str(out)).funnel["robust"] > 0
    result = run_cli(
        "evaluate",
        "--part",
        part,
        "--grasps",
        str(bestpick.data_path("conrod/nominal.json")),
        "--reference",
        str(out),
        "-o",
        str(tmp_path / "nominal.json"),
    )
    assert result.returncode == 0, result.stderr
    assert "big end across, through the bore centre" in result.stdout  # {N} of the filleted part
    assert len(bestpick.GraspSet.load(str(tmp_path / "nominal.json"))) == 12
    # Without a reference: Q is normalised over the nominal set itself.
    result = run_cli("evaluate", "--part", part, "--grasps", str(bestpick.data_path("conrod/nominal.json")))
    assert result.returncode == 0, result.stderr
    assert "normalised over these grasps" in result.stdout and "shank middle across" in result.stdout
    picture = tmp_path / "grasps.png"
    result = run_cli(
        "show-grasps", str(out), "-o", str(picture), "--wireframe", str(bestpick.data_path("conrod/wireframe.json"))
    )
    assert result.returncode == 0, result.stderr
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    result = run_cli(
        "show-grasps",
        str(out),
        "-o",
        str(tmp_path / "x.png"),
        "--part",
        str(bestpick.data_path("grippers/default.json")),
    )
    assert result.returncode == 2 and "bestpick: error: " in result.stderr


def test_cli_generate_bad_input_exits_2(tmp_path):
    part = str(bestpick.data_path("conrod/conrod.ply"))
    wire = str(bestpick.data_path("conrod/wireframe.json"))
    for args, pattern in [
        (["--step", "three"], "length 'three'"),
        (["--step=-3mm"], "argument --step: expected a length in 0.1mm..1m, got '-3mm'"),
        (["--wireframe", str(tmp_path / "none.json")], "none.json: no such file"),
    ]:
        base = {"--part": part, "--wireframe": wire}
        command = ["generate", "-o", str(tmp_path / "g.json")]
        for key, value in base.items():
            if not any(a.startswith(key) for a in args):
                command += [key, value]
        result = run_cli(*command, *args)
        assert result.returncode == 2, result.stderr
        assert result.stderr.startswith("bestpick: error: ") and pattern in result.stderr
        assert not (tmp_path / "g.json").exists()


def test_cad_conrod_with_skeleton_wireframe(third_party_data, tmp_path):
    """The same commands on the real CAD con-rod, with a wire-frame from `bestpick skeleton`."""
    part = str(third_party_data / "conrod_cad_inch.stl")
    wire = tmp_path / "wire.json"
    result = run_cli("skeleton", part, "--unit", "inch", "--segments", "5", "-o", str(wire))
    assert result.returncode == 0, result.stderr
    assert len(bestpick.Wireframe.load(str(wire))) >= 1
    result = run_cli(
        "generate",
        "--part",
        part,
        "--unit",
        "inch",
        "--wireframe",
        str(wire),
        "--step",
        "6mm",
        "-o",
        str(tmp_path / "g.json"),
    )
    assert result.returncode == 0, result.stderr
    assert bestpick.GraspSet.load(str(tmp_path / "g.json")).funnel["samples"] > 0
