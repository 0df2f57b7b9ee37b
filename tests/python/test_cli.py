import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

import bestpick
from bestpick._progress import ProgressBar
from bestpick.cli import main

ROOT = Path(__file__).resolve().parents[2]


def run_cli(*args):
    """The installed console script, as a user runs it."""
    exe = Path(sys.executable).with_name("bestpick")
    command = [str(exe)] if exe.exists() else [sys.executable, "-m", "bestpick"]
    return subprocess.run(command + list(args), capture_output=True, text=True)


def test_info_on_the_cad_conrod(third_party_data):
    result = run_cli("info", str(third_party_data / "conrod_cad_inch.stl"), "--unit", "inch")
    assert result.returncode == 0, result.stderr
    assert "triangles:      1044" in result.stdout
    assert "closed:         yes" in result.stdout
    volume = float(re.search(r"volume: +([0-9.]+) cm\^3", result.stdout).group(1))
    assert volume == pytest.approx(38.5, rel=0.01)
    assert re.search(r"extents: +142\.\d\d x 20\.00 x 50\.00 mm", result.stdout)


def test_info_json(third_party_data, capsys):
    assert main(["info", str(third_party_data / "hexnut_tn06_mm.obj"), "--unit", "mm", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["triangles"] == 4400
    assert len(info["extents"]) == 3


@pytest.mark.parametrize(
    "args, pattern",
    [
        (["info", "no/such/file.stl"], "no/such/file.stl: no such file"),
        (["info", "{part}", "--unit", "furlong"], "unit: expected one of m, cm, mm, inch"),
        (["info"], "the following arguments are required: part"),
        (["frobnicate"], "invalid choice"),
    ],
)
def test_bad_input_prints_one_line_and_exits_2(args, pattern, third_party_data):
    args = [a.replace("{part}", str(third_party_data / "hexnut_tn06_mm.obj")) for a in args]
    result = run_cli(*args)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("bestpick: error: ")
    assert pattern in lines[0]


def test_bad_mesh_file_exits_2(tmp_path):
    (tmp_path / "junk.stl").write_text("not a mesh at all\n")
    result = run_cli("info", str(tmp_path / "junk.stl"))
    assert result.returncode == 2
    assert result.stderr.startswith("bestpick: error: ") and "junk.stl" in result.stderr


def test_make_conrod_reproduces_shipped_data_exactly(tmp_path):
    assert main(["make-conrod", "-o", str(tmp_path)]) == 0
    for name in ("conrod.ply", "wireframe.json", "nominal.json"):
        assert (tmp_path / name).read_bytes() == (ROOT / "data/conrod" / name).read_bytes(), name
        assert (tmp_path / name).read_bytes() == bestpick.data_path("conrod/" + name).read_bytes(), name


def test_demo_runs_on_shipped_data(tmp_path):
    result = run_cli("demo", "-o", str(tmp_path / "demo"))
    assert result.returncode == 0, result.stderr
    assert "closed:         yes" in result.stdout
    assert "wire-frame:     5 segments" in result.stdout
    assert "robust" in result.stdout and "nominal grasps:" in result.stdout
    assert "online: one cycle on the demo pile" in result.stdout and "clear picks" in result.stdout
    for name in ("grasps.json", "nominal_evaluated.json", "grasps.png", "picks.json", "best.png"):
        assert (tmp_path / "demo" / name).is_file(), name
    assert len(bestpick.GraspSet.load(str(tmp_path / "demo" / "grasps.json"))) > 0
    assert json.loads((tmp_path / "demo" / "picks.json").read_text())["picks"]
    # The second run reuses the grasp set it made.
    again = run_cli("demo", "-o", str(tmp_path / "demo"))
    assert again.returncode == 0 and "cached:" in again.stdout


def test_progress_bar_draws_only_slow_steps():
    class Sink:
        text = ""

        def write(self, s):
            self.text += s

        def flush(self):
            pass

    sink = Sink()
    fast = ProgressBar(stream=sink, delay=1.0, interactive=True)
    fast("quick", 0, 10)
    fast("quick", 10, 10)
    assert sink.text == ""
    slow = ProgressBar(stream=sink, delay=0.0, interactive=True)
    slow("slow", 0, 4)
    slow("slow", 2, 4)
    slow("slow", 4, 4)
    assert "slow: [" in sink.text and "100.0%" in sink.text and sink.text.endswith("\n")
    quiet = Sink()
    piped = ProgressBar(stream=quiet, delay=0.0, interactive=False)
    piped("slow", 0, 4)
    piped("slow", 2, 4)
    piped("slow", 4, 4)
    assert quiet.text.startswith("slow: done in ") and quiet.text.count("\n") == 1


def test_progress_handler_receives_core_reports(third_party_data):
    seen = []
    bestpick.set_progress_handler(handler=lambda stage, done, total: seen.append((stage, done, total)))
    try:
        bestpick.Mesh.load(str(third_party_data / "hexnut_tn06_mm.obj"), unit="mm")
    finally:
        bestpick.set_progress_handler(None)
    assert seen and seen[0][1] == 0 and seen[-1][1] == seen[-1][2]
    assert seen[-1][0] == "load hexnut_tn06_mm.obj"
