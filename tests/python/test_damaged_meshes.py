"""Damaged meshes through the whole of generate, past the loaders: the shipped con-rod with bits flipped until a
vertex lies beyond 10^30 mm (refused at once, naming the file, how many vertices and how far), and with one face
index changed (repaired and wrapped, then every analysis copes: a grasp set and a warning, no internal error).
Each run is bounded by an address-space limit of 4 GB and a time limit, so that a regression fails instead of
taking the machine down."""

import json
import random
import resource
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np

import bestpick

MEMORY_LIMIT = 4 << 30  # bytes of address space for the command under test
TIME_LIMIT = 300  # seconds


def _run_bounded(*args):
    """The console script under the memory limit (the kernel refuses the allocation beyond it) and a time-out."""
    exe = Path(sys.executable).with_name("bestpick")
    command = [str(exe)] if exe.exists() else [sys.executable, "-m", "bestpick"]

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))

    return subprocess.run(
        command + [str(a) for a in args], capture_output=True, text=True, preexec_fn=limit, timeout=TIME_LIMIT
    )


def _binary_stl_mm(mesh):
    """The mesh as a binary STL in millimetres (float32 coordinates, as CAD tools export it)."""
    v = np.asarray(mesh.vertices) * 1000
    f = np.asarray(mesh.faces)
    record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
    triangles = np.zeros(len(f), dtype=record)
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    n = np.cross(b - a, c - a)
    triangles["normal"] = n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
    triangles["corners"] = np.stack([a, b, c], axis=1)
    return bytes(80) + struct.pack("<I", len(f)) + triangles.tobytes()


def _flip_bits_until_far(stl, seed=1, beyond=1e30):
    """Bits of the triangle records flipped one at a time (fixed seed) until some corner lies beyond `beyond`."""
    data = bytearray(stl)
    rng = random.Random(seed)
    count = struct.unpack_from("<I", data, 80)[0]
    corners = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
    flips = 0
    while True:
        at = rng.randrange(84, len(data))
        data[at] ^= 1 << rng.randrange(8)
        flips += 1
        records = np.frombuffer(bytes(data[84 : 84 + 50 * count]), dtype=corners)["corners"]
        finite = records[np.isfinite(records)]
        if finite.size and np.abs(finite).max() > beyond:
            return bytes(data), flips


def test_a_bit_flipped_stl_is_refused_at_once_naming_the_far_vertices(tmp_path):
    conrod = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    damaged, flips = _flip_bits_until_far(_binary_stl_mm(conrod))
    part = tmp_path / "flipped.stl"
    part.write_bytes(damaged)
    out = tmp_path / "grasps.json"
    wireframe = bestpick.data_path("conrod/wireframe.json")
    result = _run_bounded(
        "generate", "--contact-model", "plane", "--part", part, "--unit", "mm", "--wireframe", wireframe, "-o", out
    )
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 2 and len(lines) == 1, (flips, result.returncode, result.stderr[-2000:])
    assert lines[0].startswith(f"bestpick: error: {part}: ") and "vertices lie up to" in lines[0], lines[0]
    assert "a damaged file" in lines[0] and not out.exists()
    # info reads the file and says the same as a warning.
    info = _run_bounded("info", part, "--unit", "mm", "--json")
    assert info.returncode == 0, info.stderr
    warning = json.loads(info.stdout)["unit_warning"]
    assert warning == lines[0].removeprefix("bestpick: error: ") + "; generate refuses it"


def _with_one_face_index_changed(ply, face, corner, vertex):
    """The shipped binary PLY (float64 vertices, uchar count + int32 indices per face) with one index replaced."""
    header = ply.index(b"end_header\n") + len(b"end_header\n")
    num_vertices = int(ply[:header].split(b"element vertex ")[1].split()[0])
    at = header + 24 * num_vertices + 13 * face + 1 + 4 * corner
    data = bytearray(ply)
    data[at : at + 4] = struct.pack("<i", vertex)
    return bytes(data)


def test_a_changed_face_index_ends_in_a_grasp_set_with_a_warning(tmp_path):
    # This face and vertex opened a hole and crossed faces; the solid wrapped around them has a hull on which the
    # toppling rule used to loop (an internal error).
    ply = bestpick.data_path("conrod/conrod.ply").read_bytes()
    part = tmp_path / "one-index.ply"
    part.write_bytes(_with_one_face_index_changed(ply, face=38618, corner=2, vertex=6564))
    out = tmp_path / "grasps.json"
    wireframe = bestpick.data_path("conrod/wireframe.json")
    result = _run_bounded(
        "generate", "--contact-model", "plane", "--step", "8mm", "--part", part, "--wireframe", wireframe, "-o", out
    )
    assert result.returncode == 0, result.stderr[-2000:]
    assert "internal error" not in result.stderr
    assert "bestpick: warning: part mesh: filled 1 hole of 4 edges; wrapped at" in result.stderr
    grasps = bestpick.GraspSet.load(str(out))
    assert len(grasps) > 0
    analysis = grasps.analysis
    assert analysis["resting_poses"] and analysis["skipped"] == []
    assert abs(sum(p["probability"] for p in analysis["resting_poses"]) - 1) < 1e-9
