"""The bare wheel: `pip install bestpick` brings numpy only, no matplotlib and no MuJoCo. The command
line and the demo must work there; the demo's pictures are skipped with a one-line note. These tests hide the
optional packages from the interpreter (``sys.modules[name] = None`` makes ``import name`` fail as if it were not
installed); scripts/test-wheel.sh runs the real wheel in a clean Debian root."""

import json
import subprocess
import sys

import numpy as np

import bestpick
from bestpick import demo

OPTIONAL = ("matplotlib", "mujoco", "coacd")

# A fresh interpreter in which the optional packages cannot be imported, running bestpick's command line.
BARE_CLI = (
    "import sys\n"
    f"for name in {OPTIONAL!r}:\n"
    "    sys.modules[name] = None\n"
    "from bestpick.cli import main\n"
    "sys.exit(main(sys.argv[1:]))\n"
)


def bare(*args, cwd=None):
    return subprocess.run([sys.executable, "-c", BARE_CLI, *args], capture_output=True, text=True, cwd=cwd, timeout=600)


def hide_optional(monkeypatch):
    for name in OPTIONAL:
        monkeypatch.setitem(sys.modules, name, None)
    # bestpick.plots imports matplotlib lazily, but drop any imported copy all the same.
    monkeypatch.delitem(sys.modules, "bestpick.plots", raising=False)


def ranked(picks):
    return [(p["rank"], p["candidate"], p["grasp"], p["Q"], p["clearance_level"]) for p in picks["picks"]]


def test_have_matplotlib_follows_the_import(monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert not demo.have_matplotlib()


def test_run_demo_without_matplotlib_skips_the_pictures_only(tmp_path, monkeypatch):
    hide_optional(monkeypatch)
    out = tmp_path / "bare"
    result = demo.run_demo(out)
    assert [p.name for p in result.results] == ["nominal_evaluated.json", "picks.json"]
    assert result.skipped == [out / "grasps.png", out / "best.png"]
    assert sorted(p.name for p in out.iterdir()) == ["grasps.json", "nominal_evaluated.json", "picks.json"]
    assert len(result.cycle.picks["Q"]) > 0 and len(result.nominal) == 12

    # The same picks as a run that draws the pictures (when matplotlib is there) or a second bare run.
    monkeypatch.undo()
    full = demo.run_demo(tmp_path / "full")
    assert np.array_equal(full.grasps.Q, result.grasps.Q)
    for key in ("candidate", "grasp", "Q", "clearance_level"):
        assert np.array_equal(full.cycle.picks[key], result.cycle.picks[key]), key
    assert ranked(json.loads((tmp_path / "full/picks.json").read_text())) == ranked(
        json.loads((out / "picks.json").read_text())
    )
    assert [p.name for p in full.skipped] == ([] if demo.have_matplotlib() else ["grasps.png", "best.png"])


def test_bestpick_demo_without_matplotlib_and_mujoco(tmp_path):
    run = bare("demo", "-o", str(tmp_path / "demo"), cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "error" not in run.stderr and "warning" not in run.stderr and "Traceback" not in run.stderr, run.stderr
    notes = [line for line in run.stdout.splitlines() if "pictures" in line]
    assert notes == [
        'pictures skipped (grasps.png and best.png): no matplotlib; pip install "bestpick[plot]" to draw them'
    ]
    assert run.stdout.splitlines()[-1] == notes[0]
    assert "clear picks" in run.stdout and "#1: candidate" in run.stdout
    written = sorted(p.name for p in (tmp_path / "demo").iterdir())
    assert written == ["grasps.json", "nominal_evaluated.json", "picks.json"]
    picks = json.loads((tmp_path / "demo/picks.json").read_text())
    assert picks["format"] == "bestpick.picks" and len(picks["picks"]) > 0
    assert picks["scene"] == str(bestpick.data_path("demo_pile/scene.json"))


def test_the_command_line_loads_without_the_optional_packages():
    run = bare("--help")
    assert run.returncode == 0, run.stderr
    assert "demo" in run.stdout and "experiment" in run.stdout
    run = bare("experiment", "--help")
    assert run.returncode == 0, run.stderr


def test_a_picture_command_without_matplotlib_says_what_to_install(tmp_path, box_stl):
    """show-grasps draws with matplotlib: without it, one line naming the extra to install, not an internal error."""
    made = bare("generate", "--part", str(box_stl), "--unit", "mm", "-o", str(tmp_path / "g.json"))
    assert made.returncode == 0, made.stderr
    result = bare("show-grasps", str(tmp_path / "g.json"), "-o", str(tmp_path / "g.png"))
    assert result.returncode == 1, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("bestpick: error: show-grasps:"), result.stderr
    assert "bestpick[plot]" in lines[0] and "internal error" not in lines[0]
    assert not (tmp_path / "g.png").exists()
