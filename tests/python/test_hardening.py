"""Hostile mesh files from the command line (issue 13, its first point): a truncated, bit-flipped or mis-counted
PLY, a PLY cut inside its header, counts of 10^9, an OBJ vertex written "1,5" give one line and exit 2, at once."""

import random

import bestpick
from test_cli import run_cli


def _demo_ply():
    return bestpick.data_path("conrod/conrod.ply").read_bytes()


def _refused(result):
    lines = result.stderr.strip().splitlines()
    return result.returncode == 2 and len(lines) == 1 and lines[0].startswith("bestpick: error: ")


def test_truncated_and_bit_flipped_ply_give_one_line_and_exit_2(tmp_path):
    ply = _demo_ply()
    header = ply.index(b"end_header") + 11
    cuts = [10, 60, header - 3, header + 1, header + 1000, len(ply) // 2, len(ply) - 1]
    rng = random.Random(3)
    flips = []
    for _ in range(6):
        data = bytearray(ply)
        at = rng.randrange(header) if len(flips) % 2 == 0 else rng.randrange(header, len(ply))
        data[at] ^= 1 << rng.randrange(8)
        flips.append(bytes(data))
    for i, data in enumerate([ply[:cut] for cut in cuts] + flips):
        path = tmp_path / f"part{i}.ply"
        path.write_bytes(data)
        result = run_cli("info", str(path))
        # A flipped coordinate bit may still be a mesh; nothing may crash (a signal) or print more than one line.
        assert result.returncode in (0, 2), (i, result.returncode, result.stderr)
        if i < len(cuts):
            assert _refused(result) and f"part{i}.ply" in result.stderr, (i, result.stderr)
    out = tmp_path / "grasps.json"
    result = run_cli("generate", "--part", str(tmp_path / "part5.ply"), "-o", str(out))
    assert _refused(result) and "not a readable mesh" in result.stderr and not out.exists()


def test_counts_and_numbers_that_used_to_hang_are_refused_at_once(tmp_path):
    ply = _demo_ply()
    cases = {
        "cut-header.ply": ply[:ply.index(b"end_header") - 1],
        "billion.ply": ply.replace(b"element vertex 948", b"element vertex 1000000000", 1),
        "comma.obj": b"v 0 0 0\nv 1,5 0 0\nv 0 1 0\nf 1 2 3\n",
        "billion.off": b"OFF\n1000000000 1000000000 0\n0 0 0\n",
    }
    for name, data in cases.items():
        path = tmp_path / name
        path.write_bytes(data)
        result = run_cli("info", str(path))
        assert _refused(result) and name in result.stderr, (name, result.stderr)


def test_outputs_are_checked_before_any_work(tmp_path):
    """An output that cannot be written is refused first: no work done, no partial file (generate -o '' used to
    print ': cannot write: Success' after the whole run; pick --png into a missing folder left picks.json)."""
    part = str(bestpick.data_path("conrod/conrod.ply"))
    wire = str(bestpick.data_path("conrod/wireframe.json"))
    afile = tmp_path / "afile"
    afile.write_text("x")
    for output, pattern in (("", "expected a file path"), (str(afile / "g.json"), "is not a folder"),
                            (str(tmp_path / "missing" / "g.json"), "does not exist"),
                            (str(tmp_path), "is a folder, expected a file path")):
        result = run_cli("generate", "--part", part, "--wireframe", wire, "-o", output)
        assert _refused(result) and pattern in result.stderr, (output, result.stderr)
        assert "generate grasps" not in result.stderr  # refused before the sweep's progress bar
    scene = str(bestpick.data_path("demo_pile") / "scene.json")
    picks = tmp_path / "picks.json"
    result = run_cli("pick", "--grasps", "unused.json", "--scene", scene, "-o", str(picks),
                     "--png", str(tmp_path / "nowhere" / "best.png"))
    assert _refused(result) and "nowhere" in result.stderr and not picks.exists()
    result = run_cli("synth", "--part", part, "-o", str(afile / "pile"))
    assert _refused(result) and "is not a folder" in result.stderr
