"""The fuzz corpora through the Python loaders: every seed of tests/fuzz/corpus/<target>/ and
every saved regression of tests/fuzz/regressions/<target>/, and variants of each seed (truncations and bit flips,
with fixed seeds), is loaded the way a user would. Each load must succeed or raise bestpick.InputError
whose message is one line and names the file.

Each target runs in a child process (this file run as a script), so that a crash fails that target's test instead
of killing pytest, a hang is cut off by a timeout, and a file that makes a reader allocate without bound meets a
2 GiB address-space limit (as libFuzzer's) instead of the machine's memory. Fast: about 1 s a target, 20 s in all.
"""

import json
import random
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

FUZZ = Path(__file__).resolve().parents[2] / "tests" / "fuzz"

# The public loader of each fuzz target (tests/fuzz/fuzz_loaders.cpp calls their C++ counterparts).
LOADERS = {
    "mesh_ply": "Mesh.load",
    "mesh_stl": "Mesh.load",
    "mesh_obj": "Mesh.load",
    "mesh_off": "Mesh.load",
    "mesh_dae": "Mesh.load",
    "wireframe": "Wireframe.load",
    "gripper": "Gripper.load",
    "grasp_set": "GraspSet.load",
    "grasp_poses": "load_grasp_poses",
    "scene": "Scene.load",
    "bop_camera": "load_bop_camera",
    "bop_ground_truth": "load_bop_ground_truth",
    "bop_gt_info": "load_bop_visible_fractions",
    "bop_results": "load_bop_results",
    "calibration": "load_stereo_calibration",
    "depth_png": "read_depth_png",
    "gray_image": "read_gray_image",
}


def _targets():
    """{name: extension} of tests/fuzz/targets.txt."""
    targets = {}
    for line in (FUZZ / "targets.txt").read_text().splitlines():
        if line[:1].isalpha():
            name, extension = line.split()[:2]
            targets[name] = extension
    return targets


def _files(folder):
    return sorted(p for p in folder.iterdir() if p.is_file() and p.suffix != ".md") if folder.is_dir() else []


def _inputs(target):
    """(file, whether to load variants of it too) for the seeds and the regressions of a target."""
    return [(p, True) for p in _files(FUZZ / "corpus" / target)] + [
        (p, False) for p in _files(FUZZ / "regressions" / target)
    ]


def variants(data, key):
    """`data` itself, then deterministic damage: cuts (empty, one byte, a third, a half, all but the last byte) and
    eight copies with one to three bits flipped, the random positions seeded by `key`."""
    out = [data]
    out += [data[:n] for n in sorted({0, 1, len(data) // 3, len(data) // 2, max(len(data) - 1, 0)})]
    rng = random.Random(key)
    for _ in range(8 if data else 0):
        damaged = bytearray(data)
        for _ in range(rng.randint(1, 3)):
            damaged[rng.randrange(len(damaged))] ^= 1 << rng.randrange(8)
        out.append(bytes(damaged))
    return out


def walk(target, extension):
    """Loads every input and variant of `target`; returns (loads, refusals, problems)."""
    import bestpick

    load = bestpick
    for part in LOADERS[target].split("."):
        load = getattr(load, part)
    loads, refusals, problems = 0, 0, []
    with tempfile.TemporaryDirectory() as folder:
        for source, with_variants in _inputs(target):
            data = source.read_bytes()
            for i, data in enumerate(variants(data, f"{target}/{source.name}") if with_variants else [data]):
                path = Path(folder) / f"{source.stem}-{i}{extension}"
                path.write_bytes(data)
                loads += 1
                what = f"{source.relative_to(FUZZ)} variant {i}"
                try:
                    load(str(path))
                except bestpick.InputError as e:
                    refusals += 1
                    message = str(e)
                    if "\n" in message:
                        problems.append(f"{what}: a message of {message.count(chr(10)) + 1} lines: {message!r}")
                    elif path.name not in message:
                        problems.append(f"{what}: the message does not name the file: {message!r}")
                except Exception as e:  # noqa: BLE001  (anything else is what this test looks for)
                    problems.append(f"{what}: {type(e).__name__}, not InputError: {e}")
                path.unlink()
    return loads, refusals, problems


# The whole-pipeline target runs generate, not a loader; its seeds are made at run time, and its two regressions
# run through the command line in test_damaged_meshes.py.
PIPELINE_TARGETS = {"generate"}


def test_every_target_has_a_python_loader():
    assert set(_targets()) - PIPELINE_TARGETS == set(LOADERS)


@pytest.mark.parametrize("target", sorted(LOADERS))
def test_corpus_loads_or_is_refused_in_one_line_naming_the_file(target):
    extension = _targets()[target]
    assert _inputs(target), f"no seeds in tests/fuzz/corpus/{target}"
    child = subprocess.run([sys.executable, __file__, target, extension], capture_output=True, text=True, timeout=90)
    assert child.returncode == 0, f"{target}: the loader crashed (exit {child.returncode}):\n{child.stderr[-2000:]}"
    loads, refusals, problems = json.loads(child.stdout.splitlines()[-1])
    assert loads > 0 and refusals > 0, (loads, refusals)  # the variants include refusals (the empty file)
    assert not problems, f"{len(problems)} of {loads} loads:\n" + "\n".join(problems[:15])


if __name__ == "__main__":
    resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
    print(json.dumps(walk(sys.argv[1], sys.argv[2])))
