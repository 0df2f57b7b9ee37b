#!/usr/bin/env python3
"""Writes the whole-pipeline target's seeds and regressions (fuzz target `generate`, tests/fuzz/fuzz_generate.cpp).

Seeds, in OUT/corpus/: every example part of the zoo and the sharp con-rod, each as binary PLY, binary STL, OBJ and
OFF, in metres. Regressions, in OUT/regressions/: the two damaged demo con-rods that once failed generate, made from
data/conrod/conrod.ply as the Python tests make them (tests/python/test_damaged_meshes.py): a binary STL in
millimetres with bits flipped (seed 1) until a vertex lies beyond 10^30 mm, and the PLY with face 38618's third
index set to vertex 6564. Made at run time rather than checked in (megabytes of meshes that bestpick makes itself).
Needs the bestpick package: .venv/bin/python tests/fuzz/make_generate_corpus.py OUT
"""

import random
import struct
import sys
from pathlib import Path

import numpy as np

import bestpick


def write_off(mesh, path):
    v, f = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    lines = ["OFF", f"{len(v)} {len(f)} 0"] + [f"{x:.9g} {y:.9g} {z:.9g}" for x, y, z in v]
    lines += [f"3 {a} {b} {c}" for a, b, c in f]
    path.write_text("\n".join(lines) + "\n")


def seeds(folder):
    folder.mkdir(parents=True, exist_ok=True)
    parts = {name: bestpick.example_part(name) for name in bestpick.example_part_names()}
    parts["conrod-sharp"] = bestpick.make_conrod(bestpick.ConrodParams())  # the sharp style by default
    for name, mesh in parts.items():
        for extension in (".ply", ".stl", ".obj"):
            mesh.save(str(folder / f"{name}{extension}"))
        write_off(mesh, folder / f"{name}.off")


def binary_stl_mm(mesh):
    v, f = np.asarray(mesh.vertices) * 1000, np.asarray(mesh.faces)
    record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
    triangles = np.zeros(len(f), dtype=record)
    triangles["corners"] = np.stack([v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]], axis=1)
    return bytes(80) + struct.pack("<I", len(f)) + triangles.tobytes(), record


def regressions(folder):
    folder.mkdir(parents=True, exist_ok=True)
    ply_path = bestpick.data_path("conrod/conrod.ply")
    stl, record = binary_stl_mm(bestpick.Mesh.load(str(ply_path)))
    data, rng = bytearray(stl), random.Random(1)
    count = struct.unpack_from("<I", data, 80)[0]
    while True:
        at = rng.randrange(84, len(data))
        data[at] ^= 1 << rng.randrange(8)
        corners = np.frombuffer(bytes(data[84 : 84 + 50 * count]), dtype=record)["corners"]
        finite = corners[np.isfinite(corners)]
        if finite.size and np.abs(finite).max() > 1e30:
            break
    (folder / "conrod-bit-flipped-mm.stl").write_bytes(bytes(data))
    ply = bytearray(ply_path.read_bytes())
    header = ply.index(b"end_header\n") + len(b"end_header\n")
    num_vertices = int(ply[:header].split(b"element vertex ")[1].split()[0])
    at = header + 24 * num_vertices + 13 * 38618 + 1 + 4 * 2
    ply[at : at + 4] = struct.pack("<i", 6564)
    (folder / "conrod-one-face-index.ply").write_bytes(bytes(ply))


if __name__ == "__main__":
    out = Path(sys.argv[1])
    seeds(out / "corpus")
    regressions(out / "regressions")
