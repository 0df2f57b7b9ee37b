"""What a first user of the command line expects: a mistyped option refused by name, a progress bar on every slow
step (with the time left), the example parts in --help, a warning when a part's size says its unit is wrong, a
failed write that names the file asked for and the system's reason, and `bestpick data` for the shipped files."""

import argparse
import json
import os
import pty
import resource
import select
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest

import bestpick
from bestpick import _progress
from bestpick._progress import ProgressBar
from bestpick.cli import build_parser, plausibility_warning

CONROD = bestpick.data_path("conrod/conrod.ply")
WIREFRAME = bestpick.data_path("conrod/wireframe.json")
DEMO_SCENE = bestpick.data_path("demo_pile/scene.json")


def command():
    exe = Path(sys.executable).with_name("bestpick")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "bestpick"]


def run_cli(*args, env=None, **kwargs):
    """The installed console script, as a user runs it; `env` adds to the environment."""
    return subprocess.run(
        command() + [str(a) for a in args], capture_output=True, text=True, env={**os.environ, **(env or {})}, **kwargs
    )


def one_error_line(result):
    assert result.returncode == 2, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("bestpick: error: "), result.stderr
    return lines[0]


@pytest.fixture(scope="module")
def grasps_file(tmp_path_factory):
    """A coarse grasp set of the demo con-rod that records its part file (for show-grasps and pick)."""
    out = tmp_path_factory.mktemp("grasps") / "grasps.json"
    made = run_cli(
        "generate", "--part", CONROD, "--wireframe", WIREFRAME, "--step", "9mm", "--angle-step", "0.3", "-o", out
    )
    assert made.returncode == 0, made.stderr
    return out


# 1. No abbreviated options.


def test_a_mistyped_option_is_refused_by_name(tmp_path):
    line = one_error_line(run_cli("pick", "--grasp", "x.json", "--scene", DEMO_SCENE, "-o", tmp_path / "p.json"))
    assert "unrecognized arguments: --grasp" in line and "did you mean --grasps?" in line
    assert "the following arguments are required" not in line
    # With every required option given, the abbreviation is still no option.
    line = one_error_line(run_cli("info", CONROD, "--js"))
    assert "unrecognized arguments: --js" in line
    assert not (tmp_path / "p.json").exists()


def test_no_parser_takes_abbreviations():
    def walk(parser):
        yield parser
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for sub in action.choices.values():
                    yield from walk(sub)

    parsers = list(walk(build_parser()))
    assert len(parsers) > 15  # the commands, scene from-bop and experiment
    assert [p.prog for p in parsers if p.allow_abbrev] == []


# 2. Progress.


class Sink:
    def __init__(self):
        self.text = ""

    def write(self, s):
        self.text += s

    def flush(self):
        pass


def test_progress_bar_estimates_the_time_left():
    now = [0.0]
    sink = Sink()
    bar = ProgressBar(stream=sink, delay=1.0, interactive=True, clock=lambda: now[0])
    bar("sweep", 0, 10)
    assert sink.text == ""
    now[0] = 2.0
    bar("sweep", 5, 10)
    assert sink.text.endswith(" 50.0%     2.0 s, ~2 s left")
    now[0] = 4.0
    bar("sweep", 10, 10)
    last = sink.text.rsplit("\r", 1)[1]
    assert last.startswith("sweep: [" + "#" * 30 + "] 100.0%     4.0 s") and "left" not in last
    assert last.endswith("\n")
    # The line is padded over the longer one before it.
    assert len(last.rstrip("\n")) == len(sink.text.split("\r")[1])
    long = Sink()
    bar = ProgressBar(stream=long, delay=0.0, interactive=True, clock=lambda: now[0])
    now[0] = 0.0
    bar("piles", 0, 100)
    now[0] = 3.0
    bar("piles", 1, 100)
    assert long.text.endswith("~5 min left")


def test_an_outer_stage_keeps_its_clock_across_an_inner_one():
    now = [0.0]
    sink = Sink()
    bar = ProgressBar(stream=sink, delay=1.0, interactive=False, clock=lambda: now[0])
    bar("piles", 0, 2)
    now[0] = 0.5
    bar("load part.ply", 0, 3)
    now[0] = 0.7
    bar("load part.ply", 3, 3)  # short: shows nothing
    now[0] = 2.0
    bar("piles", 1, 2)
    now[0] = 3.0
    bar("piles", 2, 2)
    assert sink.text == "piles: done in 3.0 s\n"


def test_close_ends_a_bar_cut_short():
    sink = Sink()
    bar = ProgressBar(stream=sink, delay=0.0, interactive=True)
    bar("step", 1, 4)
    bar.close()
    bar.close()
    assert sink.text.endswith("\n") and sink.text.count("\n") == 1


@pytest.mark.parametrize("value, delay", [("0", 0.0), ("2.5", 2.5), ("soon", 1.0), ("-1", 1.0), ("nan", 1.0)])
def test_progress_delay_from_the_environment(monkeypatch, value, delay):
    monkeypatch.setenv(_progress.DELAY_VARIABLE, value)
    assert ProgressBar(stream=Sink()).delay == delay
    assert ProgressBar(stream=Sink(), delay=3.0).delay == 3.0


def test_show_grasps_reports_its_drawing(tmp_path, grasps_file):
    pytest.importorskip("matplotlib")
    result = run_cli("show-grasps", grasps_file, "-o", tmp_path / "g.png", env={_progress.DELAY_VARIABLE: "0"})
    assert result.returncode == 0, result.stderr
    assert "draw grasps: done in " in result.stderr
    assert result.stdout.startswith(f"wrote {tmp_path / 'g.png'}")  # stdout as before
    quiet = run_cli("show-grasps", grasps_file, "-o", tmp_path / "h.png", env={_progress.DELAY_VARIABLE: "60"})
    assert quiet.returncode == 0 and quiet.stderr == ""


def run_on_a_terminal(*args, env=None):
    """(stdout, what a terminal on stderr shows) of the CLI."""
    master, slave = pty.openpty()
    process = subprocess.Popen(
        command() + [str(a) for a in args], stdout=subprocess.PIPE, stderr=slave, env={**os.environ, **(env or {})}
    )
    os.close(slave)
    shown = b""
    while True:
        ready, _, _ = select.select([master], [], [], 0.1)
        if ready:
            try:
                chunk = os.read(master, 4096)
            except OSError:  # the child closed its end
                chunk = b""
            if not chunk and process.poll() is not None:
                break
            shown += chunk
        elif process.poll() is not None:
            break
    os.close(master)
    stdout = process.stdout.read().decode()
    assert process.wait() == 0, shown
    return stdout, shown.decode()


def test_show_grasps_draws_a_bar_on_a_terminal(tmp_path, grasps_file):
    pytest.importorskip("matplotlib")
    _, shown = run_on_a_terminal(
        "show-grasps", grasps_file, "-o", tmp_path / "g.png", env={_progress.DELAY_VARIABLE: "0"}
    )
    assert "\rdraw grasps: [" in shown and "100.0%" in shown
    assert " s left" in shown  # drawn before the last panel


def test_synth_reports_the_simulation_part_by_part(tmp_path):
    pytest.importorskip("mujoco")
    pytest.importorskip("coacd")
    result = run_cli(
        "synth",
        "--part",
        CONROD,
        "--parts",
        3,
        "--candidates",
        1,
        "--seed",
        3,
        "-o",
        tmp_path / "s",
        env={_progress.DELAY_VARIABLE: "0"},
    )
    assert result.returncode == 0, result.stderr
    for stage in ("convex decomposition", "simulate pile", "render"):
        assert f"{stage}: done in " in result.stderr, result.stderr
    assert "simulate: 3 parts dropped and at rest in " in result.stdout  # stdout as before
    from bestpick.synth import synthesize

    handler = []
    synthesize(
        CONROD,
        tmp_path / "lib",
        parts=2,
        candidates=1,
        seed=3,
        progress=lambda stage, done, total: handler.append((stage, done, total)),
    )
    assert [r for r in handler if r[0] == "simulate pile"] == [("simulate pile", k, 2) for k in range(3)]


# 3. The example parts in --help.


def test_example_part_help_lists_the_parts():
    result = run_cli("example-part", "--help")
    assert result.returncode == 0
    for name in bestpick.example_part_names():
        description = bestpick.example_part_description(name).removeprefix(f"{name}: ")
        assert any(line.split() == [name] + description.split() for line in result.stdout.splitlines()), name


# 4. info warns when the extents say the unit is wrong.


def test_info_warns_of_an_implausible_size_like_generate(box_stl, tmp_path):
    result = run_cli("info", box_stl, "--unit", "m")  # a 10 x 20 x 30 mm box read as metres
    assert result.returncode == 0
    assert "extents:        10000.00 x 20000.00 x 30000.00 mm" in result.stdout
    warning = result.stderr.strip()
    assert warning == (
        f"bestpick: warning: {box_stl}: the part is 30 m across, outside the plausible 0.1 mm to "
        "10 m (is its unit right? a mesh in millimetres needs unit mm); generate refuses it"
    )
    refused = one_error_line(run_cli("generate", "--part", box_stl, "--unit", "m", "-o", tmp_path / "g.json"))
    assert (
        "the part is 30 m across, outside the plausible 0.1 mm to 10 m (is its unit right? a mesh in "
        "millimetres needs unit mm)" in refused
    )  # the same limits and words
    as_json = run_cli("info", box_stl, "--unit", "m", "--json")
    assert json.loads(as_json.stdout)["unit_warning"] == warning.removeprefix("bestpick: warning: ")
    assert as_json.stderr.strip() == warning


def test_info_is_quiet_on_a_plausible_part(box_stl):
    result = run_cli("info", box_stl, "--unit", "mm")
    assert result.returncode == 0 and result.stderr == ""
    as_json = run_cli("info", box_stl, "--unit", "mm", "--json")
    assert json.loads(as_json.stdout)["unit_warning"] is None and as_json.stderr == ""


@pytest.mark.parametrize("size, plausible", [(5e-5, False), (1e-4, True), (10.0, True), (10.5, False)])
def test_unit_warning_has_generates_limits(size, plausible):
    """At both ends of the range generate's check and info's agree."""
    corners = [(x, y, z) for z in (0, size) for y in (0, size) for x in (0, size)]
    faces = [
        (0, 2, 3),
        (0, 3, 1),
        (4, 5, 7),
        (4, 7, 6),
        (0, 1, 5),
        (0, 5, 4),
        (2, 6, 7),
        (2, 7, 3),
        (0, 4, 6),
        (0, 6, 2),
        (1, 3, 7),
        (1, 7, 5),
    ]
    cube = bestpick.Mesh(corners, faces)
    warning = plausibility_warning(cube, "cube.stl")
    assert (warning is None) == plausible
    if not plausible:
        with pytest.raises(bestpick.InputError) as refused:
            bestpick.generate_grasps(part=cube, wireframe=None, gripper=bestpick.Gripper.default())
        assert warning.removeprefix("cube.stl: ").removesuffix("; generate refuses it") in str(refused.value)


# 5. A failed write names the file asked for and the reason.


def no_bigger_files():
    """In the child: files may not grow (writes fail with EFBIG instead of a signal), as on a full disk."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (0, 0))


def test_a_failed_write_names_the_target_and_the_reason(tmp_path, grasps_file):
    out = tmp_path / "out"
    out.mkdir()
    result = run_cli(
        "pick",
        "--grasps",
        grasps_file,
        "--scene",
        DEMO_SCENE,
        "-o",
        out / "picks.json",
        preexec_fn=no_bigger_files,
        env={"PYTHONDONTWRITEBYTECODE": "1"},
    )
    line = one_error_line(result)
    assert line == f"bestpick: error: {out / 'picks.json'}: write failed: File too large"
    assert list(out.iterdir()) == []  # no picks.json, no temporary


def test_a_failed_picture_names_the_target_and_the_reason(tmp_path, grasps_file):
    pytest.importorskip("matplotlib")
    out = tmp_path / "out"
    out.mkdir()
    config = tmp_path / "mpl"
    warm = run_cli("show-grasps", grasps_file, "-o", tmp_path / "warm.png", env={"MPLCONFIGDIR": str(config)})
    assert warm.returncode == 0, warm.stderr  # matplotlib's font cache made before files may not grow
    result = run_cli(
        "show-grasps",
        grasps_file,
        "-o",
        out / "grasps.png",
        preexec_fn=no_bigger_files,
        env={"PYTHONDONTWRITEBYTECODE": "1", "MPLCONFIGDIR": str(config)},
    )
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip().splitlines()[-1] == f"bestpick: error: {out / 'grasps.png'}: File too large"
    assert list(out.iterdir()) == []


def full_disk_available():
    if shutil.which("unshare") is None:
        return False
    probe = subprocess.run(["unshare", "-rm", "sh", "-c", "mount -t tmpfs -o size=64k tmpfs /mnt"], capture_output=True)
    return probe.returncode == 0


@pytest.mark.skipif(not full_disk_available(), reason="needs a user namespace to mount a small tmpfs")
def test_a_full_disk_is_named_as_such(tmp_path, grasps_file):
    folder = tmp_path / "full"
    folder.mkdir()
    # In a mount namespace of its own: a 64 kB tmpfs over the folder, filled, then pick writes into it.
    script = (
        'mount -t tmpfs -o size=64k tmpfs "$1" && { head -c 1000000 /dev/zero > "$1/fill"; shift; '
        '"$@"; echo "rc=$?"; ls -A "$0"; }'
    )
    result = subprocess.run(
        [
            "unshare",
            "-rm",
            "sh",
            "-c",
            script,
            str(folder),
            str(folder),
            *command(),
            "pick",
            "--grasps",
            str(grasps_file),
            "--scene",
            str(DEMO_SCENE),
            "-o",
            str(folder / "picks.json"),
        ],
        capture_output=True,
        text=True,
    )
    errors = [line for line in result.stderr.splitlines() if line.startswith("bestpick:")]
    assert errors == [f"bestpick: error: {folder / 'picks.json'}: write failed: No space left on device"], result.stderr
    assert result.stdout.splitlines()[-2:] == ["rc=2", "fill"]  # nothing left beside the filler


# 6. bestpick data.


def test_data_prints_the_shipped_folder_and_its_files():
    folder = run_cli("data")
    assert folder.returncode == 0 and folder.stderr == ""
    path = Path(folder.stdout.strip())
    assert path.is_absolute() and path == bestpick.data_dir().resolve() and path.is_dir()
    scene = run_cli("data", "demo_pile/scene.json")
    assert scene.returncode == 0
    assert Path(scene.stdout.strip()) == DEMO_SCENE.resolve()
    listing = run_cli("data", "--list").stdout.splitlines()
    assert {"demo_pile/scene.json", "conrod/conrod.ply", "grippers/default.json"} <= set(listing)
    assert listing == sorted(listing)
    assert run_cli("data", "--list", "conrod").stdout.splitlines() == [n for n in listing if n.startswith("conrod/")]


def test_data_path_works_as_an_argument(tmp_path):
    scene = run_cli("data", "demo_pile/scene.json").stdout.strip()
    result = run_cli("pile", "--scene", scene, "-o", tmp_path / "pile.ply")
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize("name", ["demo_pile/scne.json", "../pyproject.toml"])
def test_data_refuses_a_name_it_does_not_ship(name):
    line = one_error_line(run_cli("data", name))
    assert name in line
