"""The part catalogue on Ray: `bestpick catalog` gives the same files on a local Ray instance as in one
process, records a bad part and goes on, reruns nothing that is done and only what changed, refuses bad input in
one line; and the experiments' piles as Ray tasks are the piles of the process pool.

The grasp sets are made at a coarse step (8 mm instead of 3 mm, about 15 times fewer samples) and the piles are
small (4 parts, the last 2 candidates), to keep these tests to a minute or two; the code paths are those of a full
catalogue."""

import json
import re
import subprocess
import sys
import time

import numpy as np
import pytest

import bestpick
from bestpick import catalog
from bestpick.catalog import PileSettings, SequentialEngine, run_catalog
from bestpick.cli import main

STEP = {"step": 0.008}  # coarse, for speed (the default is 3 mm)
PILES = PileSettings(count=1, parts=4, candidates=2, seed=2)
ZOO = ["gear", "ring", "two-shells", "shaft", "l-bracket"]  # l-bracket: no robust grasps at this step
WIDE = {
    "format": "bestpick.gripper",
    "version": 1,
    "name": "wide-100mm",
    "type": "parallel",
    "opening": 0.1,
    "finger": {"thickness": 0.012, "width": 0.025, "length": 0.06},
    "tip": 0.005,
    "palm": {"size": [0.14, 0.05, 0.03]},
}


@pytest.fixture(scope="module")
def ray_engine():
    """One local Ray instance limited to 2 CPUs for the module (started once: it takes seconds)."""
    pytest.importorskip("ray")
    engine = catalog.RayEngine(num_cpus=2)
    yield engine.start()
    engine.close()


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    """A folder of zoo parts and one broken mesh, and two gripper files."""
    folder = tmp_path_factory.mktemp("catalogue-inputs")
    parts = folder / "parts"
    parts.mkdir()
    for name in ZOO:
        bestpick.example_part(name).save(str(parts / f"{name}.ply"))
    (parts / "broken.stl").write_bytes(b"solid broken\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n")
    (parts / "notes.txt").write_text("not a mesh: skipped\n")
    narrow = folder / "narrow.json"
    narrow.write_text(bestpick.data_path("grippers/default.json").read_text())
    wide = folder / "wide.json"
    wide.write_text(json.dumps(WIDE))
    return parts, [str(narrow), str(wide)]


def files(folder):
    """The catalogue's files (but its timings and kept task outcomes) -> bytes."""
    return {
        str(p.relative_to(folder)): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file() and p.name != "timings.json" and "tasks" not in p.relative_to(folder).parts
    }


def by_name(document):
    return {(p["name"], r["gripper"]): r for p in document["parts"] for r in p["results"]}


def test_catalogue_on_ray_is_the_sequential_one_and_reruns_only_what_changed(inputs, ray_engine, tmp_path):
    parts, grippers = inputs
    kwargs = dict(grippers=grippers, options=STEP, piles=PILES)
    start = time.perf_counter()
    sequential = run_catalog(parts, tmp_path / "sequential", engine=SequentialEngine(), **kwargs)
    middle = time.perf_counter()
    on_ray = run_catalog(parts, tmp_path / "ray", engine=ray_engine, **kwargs)
    print(f"sequential {middle - start:.1f} s, Ray (2 CPUs) {time.perf_counter() - middle:.1f} s")
    assert on_ray.engine.startswith("ray: ") and sequential.engine.startswith("sequential: ")

    # The same files, byte for byte: catalog.json, CATALOG.md, every grasp set, the thumbnails.
    a, b = files(tmp_path / "sequential"), files(tmp_path / "ray")
    assert sorted(a) == sorted(b)
    assert [name for name in a if a[name] != b[name]] == []
    assert {
        "catalog.json",
        "CATALOG.md",
        "grasps/gear/narrow.json",
        "grasps/gear/wide.json",
        "thumbnails/gear.png",
    } <= set(a)
    assert (tmp_path / "ray" / "timings.json").is_file()

    # The broken mesh is a result; the others came out.
    document = json.loads((tmp_path / "ray" / "catalog.json").read_text())
    results = by_name(document)
    assert on_ray.status == sequential.status == catalog.EXIT_BAD_INPUT == document["summary"]["exit_status"]
    for gripper in ("narrow", "wide"):
        broken = results[("broken", gripper)]
        assert broken["status"] == "failed" and broken["error"]["kind"] == "mesh"
        assert str(parts / "broken.stl") in broken["error"]["message"] and broken["grasps_file"] is None
        assert results[("l-bracket", gripper)]["error"]["kind"] == "no-grasps"
        for name in ("gear", "ring", "two-shells", "shaft"):
            result = results[(name, gripper)]
            assert result["robust_grasps"] > 0 and result["grasps_file"] == f"grasps/{name}/{gripper}.json"
            assert 0 < result["coverage"]["covered_fraction"] <= 1 and result["resting_poses"]
            assert sum(p["probability"] for p in result["resting_poses"]) == pytest.approx(1)
            grasps = bestpick.GraspSet.load(str(tmp_path / "ray" / result["grasps_file"]))
            assert len(grasps) == result["robust_grasps"] and grasps.part_name == name
            assert grasps.part_path == str(parts / f"{name}.ply")
            pile = result["piles"]["per_pile"][0]
            if result["status"] == "ok":
                assert pile["status"] == "ok" and len(pile["clear"]) == 2
                assert result["pickability"] == result["piles"]["valid_share"]
            else:  # a pile that did not come to rest: a failure, and its grasp set is there all the same
                assert result["error"]["kind"] == "pile" and pile["status"] == "failed"
    assert document["summary"]["failures"]["mesh"] == 2
    assert {e["name"] for e in document["parts"] if e["status"] == "ok"} >= {"gear", "ring"}
    table = (tmp_path / "ray" / "CATALOG.md").read_text()
    assert table.index("| gear |") < table.index("| broken |")  # failed parts last
    assert '<img src="thumbnails/gear.png"' in table and "not a readable mesh" in table

    # A rerun runs nothing (it does not even start an engine) and changes nothing.
    class NoEngine:
        kind = "none"

        def start(self):
            raise AssertionError("a rerun with nothing changed started an engine")

    rerun = run_catalog(parts, tmp_path / "ray", engine=NoEngine(), **kwargs)
    assert rerun.ran == [] and rerun.kept == len(on_ray.ran) and files(tmp_path / "ray") == b

    # A changed gripper: only its tasks run again.
    wide = json.loads(open(grippers[1]).read())
    wide["opening"] = 0.095
    changed = tmp_path / "wide.json"
    changed.write_text(json.dumps(wide))
    again = run_catalog(
        parts, tmp_path / "ray", engine=ray_engine, grippers=[grippers[0], str(changed)], options=STEP, piles=PILES
    )
    assert {gripper for _, _, gripper, _ in again.ran} == {"wide"}
    assert sorted(p for kind, p, _, _ in again.ran if kind == "grasps") == sorted(ZOO + ["broken"])
    piles_ok = {name for name in ZOO if results[(name, "narrow")]["status"] == "ok"}
    assert {p for kind, p, _, _ in again.ran if kind == "picks"} == piles_ok
    assert all(kind != "pile" for kind, *_ in again.ran)
    after = by_name(again.document)
    for name in ZOO:
        assert after[(name, "narrow")] == results[(name, "narrow")]
    assert again.document["grippers"][1]["hash"] != document["grippers"][1]["hash"]


def test_an_interrupted_catalogue_keeps_what_was_done(tmp_path):
    parts = tmp_path / "parts"
    parts.mkdir()
    for name in ("ring", "l-bracket"):
        bestpick.example_part(name).save(str(parts / f"{name}.ply"))

    class InterruptAfterOne:
        def __call__(self, done, failed, total, running=0, kept=0):
            if done - kept >= 1:
                raise KeyboardInterrupt

        def close(self):
            pass

    out = tmp_path / "catalogue"
    with pytest.raises(KeyboardInterrupt):
        run_catalog(parts, out, options=STEP, engine=SequentialEngine(), progress=InterruptAfterOne())
    assert not (out / "catalog.json").exists()
    assert len(list((out / "tasks" / "grasps").glob("*.json"))) == 1
    result = run_catalog(parts, out, options=STEP, engine=SequentialEngine())
    assert len(result.ran) == 1 and result.kept == 1
    assert result.status == catalog.EXIT_FAILED  # the l-bracket has no robust grasps at this step
    assert by_name(result.document)[("ring", "default")]["status"] == "ok"


def test_a_csv_of_parts_with_their_units_and_names(tmp_path, third_party_data):
    csv = tmp_path / "parts.csv"
    bestpick.example_part("ring").save(str(tmp_path / "ring.ply"))
    csv.write_text(
        "path,unit,name\n"
        "# a comment, then a blank row\n\n"
        f"{third_party_data / 'hexnut_tn06_mm.obj'},mm,hexnut\n"
        f"{third_party_data / 'conrod_cad_inch.stl'},inch,\n"
        "ring.ply,,small-ring\n"
    )
    parts = catalog.read_parts(csv, unit="m")
    assert [(p.name, p.unit) for p in parts] == [("conrod_cad_inch", "inch"), ("hexnut", "mm"), ("small-ring", "m")]
    assert parts[2].path == tmp_path / "ring.ply" and parts[1].source == f"{csv}:4"
    # The hash is of what decides the results: the bytes, the unit and the format, not the name or the path.
    copy = tmp_path / "copy.ply"
    copy.write_bytes((tmp_path / "ring.ply").read_bytes())
    csv.write_text(f"{copy},m,other\n{copy},mm,other-mm\n")
    moved, in_mm = catalog.read_parts(csv)
    assert moved.hash == parts[2].hash and in_mm.hash != moved.hash


@pytest.mark.parametrize(
    "rows, pattern",
    [
        ("ring.ply,furlong,ring\n", "parts.csv:1: unit 'furlong': expected one of m, cm, mm, inch"),
        ("ring.ply,mm,ring\nmissing.stl,mm,gone\n", "parts.csv:2: missing.stl: no such file"),
        ("ring.ply,,a\nring.ply,,a\n", "parts.csv:2: the name 'a' is also on line 1"),
        ("ring.ply,,../up\n", "parts.csv:1: name '../up': expected letters"),
        ("ring.ply,m,a,extra\n", "parts.csv:1: 4 fields"),
    ],
)
def test_bad_csv_rows_exit_2_naming_the_row(tmp_path, capsys, rows, pattern):
    bestpick.example_part("ring").save(str(tmp_path / "ring.ply"))
    (tmp_path / "parts.csv").write_text(rows)
    out = tmp_path / "catalogue"
    assert main(["catalog", str(tmp_path / "parts.csv"), "-o", str(out), "--sequential"]) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and error[0].startswith("bestpick: error: ") and pattern in error[0], error
    assert not out.exists()


def test_bad_input_exits_2_in_one_line_before_any_work(tmp_path, capsys, inputs):
    parts, grippers = inputs
    out = tmp_path / "catalogue"
    free = _free_port()
    (tmp_path / "empty").mkdir()
    cases = [
        ([str(tmp_path / "missing"), "-o", str(out)], f"{tmp_path / 'missing'}: no such folder or CSV file"),
        ([str(tmp_path / "empty"), "-o", str(out)], f"{tmp_path / 'empty'}: no mesh files"),
        (
            [str(parts), "-o", str(out), "--address", f"ray://127.0.0.1:{free}"],
            f"--address ray://127.0.0.1:{free}: cannot reach 127.0.0.1:{free}",
        ),
        ([str(parts), "-o", str(out), "--address", "head"], "--address head: expected ray://HOST:PORT"),
        ([str(parts), "-o", str(out), "--gripper", str(parts / "notes.txt")], "notes.txt"),
        ([str(parts), "-o", str(out), "--gripper", grippers[0], "--gripper", grippers[0]], "also named 'narrow'"),
        (
            [str(parts), "-o", str(out), "--evaluate-piles", "1", "--pile-parts", "3", "--pile-candidates", "4"],
            "4 candidates of 3 parts",
        ),
        ([str(parts), "-o", str(out), "--step", "-1mm"], "--step"),
    ]
    for args, pattern in cases:
        start = time.perf_counter()
        status = main(["catalog", *args])
        seconds = time.perf_counter() - start
        error = capsys.readouterr().err.strip().splitlines()
        assert status == 2, (args, error)
        assert len(error) == 1 and error[0].startswith("bestpick: error: ") and pattern in error[0], (args, error)
        assert seconds < 10, (args, seconds)  # an unreachable cluster fails in seconds
        assert not out.exists(), args


def test_address_auto_is_checked_as_fast(inputs, tmp_path, capsys, monkeypatch):
    # auto is the cluster Ray would join (RAY_ADDRESS, or the one last started here), which may have gone: Ray
    # itself waits over a minute for it.
    pytest.importorskip("ray")
    parts, _ = inputs
    port = _free_port()
    monkeypatch.setenv("RAY_ADDRESS", f"127.0.0.1:{port}")
    start = time.perf_counter()
    assert main(["catalog", str(parts), "-o", str(tmp_path / "out"), "--address", "auto"]) == 2
    error = capsys.readouterr().err.strip().splitlines()
    pattern = rf"--address auto \(the cluster at .+:{port}\): cannot reach"
    assert len(error) == 1 and re.search(pattern, error[0]), error
    assert time.perf_counter() - start < 10 and not (tmp_path / "out").exists()


def test_the_api_refuses_an_unreachable_cluster_fast(inputs, tmp_path):
    parts, _ = inputs
    start = time.perf_counter()
    with pytest.raises(bestpick.InputError, match="--address ray://127.0.0.1:"):
        run_catalog(parts, tmp_path / "out", engine=catalog.RayEngine(address=f"ray://127.0.0.1:{_free_port()}"))
    assert time.perf_counter() - start < 10 and not (tmp_path / "out").exists()


def _free_port():
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# Without Ray (the bare wheel, or a user without the extra), in a fresh interpreter where `import ray` fails.
NO_RAY_CLI = "import sys\nsys.modules['ray'] = None\nfrom bestpick.cli import main\nsys.exit(main(sys.argv[1:]))\n"


def test_without_ray_the_catalogue_runs_in_this_process(tmp_path):
    parts = tmp_path / "parts"
    parts.mkdir()
    bestpick.example_part("ring").save(str(parts / "ring.ply"))
    out = tmp_path / "catalogue"
    result = subprocess.run(
        [sys.executable, "-c", NO_RAY_CLI, "catalog", str(parts), "-o", str(out), "--step", "8mm"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stderr
    assert "Ray is not installed" in result.stdout and 'pip install "bestpick[cluster]"' in result.stdout
    assert "engine: sequential" in result.stdout and "exit status 0" in result.stdout
    document = json.loads((out / "catalog.json").read_text())
    assert document["parts"][0]["status"] == "ok" and (out / "grasps/ring/default.json").is_file()
    # Asking for a cluster without Ray says what to install.
    result = subprocess.run(
        [sys.executable, "-c", NO_RAY_CLI, "catalog", str(parts), "-o", str(out), "--address", "auto"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 1 and 'pip install "bestpick[cluster]"' in result.stderr


def test_the_experiments_piles_on_ray_are_those_of_the_process_pool(tmp_path, ray_engine):
    """The quick sizes' simulated piles (the bin variant: QUICK.sim_piles piles of QUICK.sim_parts con-rods, seeds
    from 1) as Ray tasks: the same poses, bit for bit, as dropped in this process, and cached the same way."""
    pytest.importorskip("mujoco")
    pytest.importorskip("coacd")
    from bestpick.experiments import QUICK, piles

    part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    bin = bestpick.Bin()
    local = list(
        piles.dropped_piles(part, bin, QUICK.sim_piles, QUICK.sim_parts, 1, "test", tmp_path / "pool", workers=1)
    )
    on_ray = list(
        piles.dropped_piles(part, bin, QUICK.sim_piles, QUICK.sim_parts, 1, "test", tmp_path / "ray", engine=ray_engine)
    )
    assert [row[0] for row in on_ray] == [row[0] for row in local] and len(on_ray) == QUICK.sim_piles
    for (_, a, _, cached_a), (_, b, _, cached_b) in zip(local, on_ray):
        np.testing.assert_array_equal(a, b)
        assert not cached_a and not cached_b
    # Both caches hold the same piles: a rerun on either engine drops nothing.
    assert piles.simulate_piles(part, bin, [1, 2], QUICK.sim_parts, cache_dir=tmp_path / "ray", engine=ray_engine) == []
    assert sorted(p.name for p in (tmp_path / "pool").iterdir()) == sorted(p.name for p in (tmp_path / "ray").iterdir())


def test_experiment_cluster_refuses_an_unreachable_address_fast(tmp_path, capsys):
    pytest.importorskip("ray")
    start = time.perf_counter()
    status = main(
        [
            "experiment",
            "sim-piles",
            "--quick",
            "--cluster",
            "--address",
            f"127.0.0.1:{_free_port()}",
            "-o",
            str(tmp_path / "out"),
        ]
    )
    error = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(error) == 1 and "cannot reach 127.0.0.1" in error[0], error
    assert time.perf_counter() - start < 10 and not (tmp_path / "out").exists()
