#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora to tests/fuzz/corpus/<target>/ (the output is checked in).

Seeds are small valid files of every shape a loader accepts: the shipped data (data/) where it is small, and tiny
meshes, images and files written here for the variants the data lacks (ASCII and big-endian PLY, both STLs,
polygons, comments, a Q-only calibration, both BOP camera layouts). Python's standard library only.
Run: python3 tests/fuzz/make_seeds.py
"""

import json
import shutil
import struct
import zlib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CORPUS = ROOT / "tests" / "fuzz" / "corpus"

# A unit cube: 8 corners, 6 quads (outward, counter-clockwise).
CUBE_V = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
CUBE_QUADS = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
CUBE_TRIS = [t for a, b, c, d in CUBE_QUADS for t in ((a, b, c), (a, c, d))]


def write(target, name, data):
    folder = CORPUS / target
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def ply_seeds():
    shutil.copy(ROOT / "data/conrod/conrod.ply", CORPUS / "mesh_ply" / "conrod.ply")
    lines = [
        "ply",
        "format ascii 1.0",
        "comment a cube of quads",
        f"element vertex {len(CUBE_V)}",
        "property float x",
        "property float y",
        "property float z",
        f"element face {len(CUBE_QUADS)}",
        "property list uchar int vertex_indices",
        "end_header",
    ]
    lines += [" ".join(map(str, v)) for v in CUBE_V] + [f"4 {' '.join(map(str, q))}" for q in CUBE_QUADS]
    write("mesh_ply", "cube_ascii.ply", "\n".join(lines) + "\n")
    # Big-endian, double coordinates, a normal and a colour per vertex, uint indices, and an element after faces.
    header = (
        "ply\nformat binary_big_endian 1.0\nobj_info made for the fuzzer\n"
        f"element vertex {len(CUBE_V)}\nproperty double x\nproperty double y\nproperty double z\n"
        "property float nx\nproperty uchar red\n"
        f"element face {len(CUBE_TRIS)}\nproperty list uchar uint vertex_indices\n"
        "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
    )
    body = b"".join(struct.pack(">dddfB", *v, 0.5, 200) for v in CUBE_V)
    body += b"".join(struct.pack(">BIII", 3, *t) for t in CUBE_TRIS) + struct.pack(">ii", 0, 1)
    write("mesh_ply", "cube_big_endian.ply", header.encode() + body)
    # Little-endian float32 with the other index spelling and CRLF lines.
    header = (
        "ply\r\nformat binary_little_endian 1.0\r\n"
        f"element vertex {len(CUBE_V)}\r\nproperty float32 x\r\nproperty float32 y\r\nproperty float32 z\r\n"
        f"element face {len(CUBE_QUADS)}\r\nproperty list uint8 int32 vertex_index\r\nend_header\r\n"
    )
    body = b"".join(struct.pack("<fff", *v) for v in CUBE_V)
    body += b"".join(struct.pack("<Biiii", 4, *q) for q in CUBE_QUADS)
    write("mesh_ply", "cube_little_endian.ply", header.encode() + body)


def stl_seeds():
    def facets():
        for t in CUBE_TRIS:
            yield [CUBE_V[i] for i in t]

    text = "solid cube\n"
    for corners in facets():
        text += "  facet normal 0 0 0\n    outer loop\n"
        text += "".join(f"      vertex {x} {y} {z}\n" for x, y, z in corners)
        text += "    endloop\n  endfacet\n"
    write("mesh_stl", "cube_ascii.stl", text + "endsolid cube\n")
    write("mesh_stl", "two_solids.stl", text + "endsolid cube\n" + text.replace("cube", "again") + "endsolid\n")
    data = b"binary STL for the fuzzer".ljust(80, b" ") + struct.pack("<I", len(CUBE_TRIS))
    for corners in facets():
        data += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *c) for c in corners) + b"\0\0"
    write("mesh_stl", "cube_binary.stl", data)


def obj_seeds():
    text = "# a cube\nmtllib cube.mtl\no cube\n" + "".join(f"v {x} {y} {z}\n" for x, y, z in CUBE_V)
    text += "vt 0 0\nvn 0 0 1\ng sides\nusemtl grey\n"
    text += "".join(f"f {a + 1}/1/1 {b + 1}/1/1 {c + 1}//1 {d + 1}\n" for a, b, c, d in CUBE_QUADS)
    write("mesh_obj", "cube.obj", text + "l 1 2\np 3\n")
    # Negative (relative) indices, faces before a vertex they use, CRLF.
    text = "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf -3 -2 -1\r\nf 1 2 4\r\nv 0 0 1.5e-1\r\nf 1 3 4\r\nf 2 3 4\r\n"
    write("mesh_obj", "tetra_relative.obj", text)


def off_seeds():
    text = "OFF\n# a cube\n8 6 12\n" + "".join(f"{x} {y} {z}\n" for x, y, z in CUBE_V)
    text += "".join(f"4 {a} {b} {c} {d}\n" for a, b, c, d in CUBE_QUADS)
    write("mesh_off", "cube.off", text)
    text = "COFF\n4 4 0\n\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n0 0 1 9 9 9 255\n"
    text += "3 0 2 1 10 20 30\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
    write("mesh_off", "tetra_colours.off", text)


def dae_seeds():
    positions = " ".join(str(c) for v in CUBE_V for c in v)
    indices = " ".join(str(i) for t in CUBE_TRIS for i in t)
    text = f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="cube" name="cube">
      <mesh>
        <source id="cube-positions">
          <float_array id="cube-positions-array" count="{3 * len(CUBE_V)}">{positions}</float_array>
          <technique_common>
            <accessor source="#cube-positions-array" count="{len(CUBE_V)}" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="cube-vertices"><input semantic="POSITION" source="#cube-positions"/></vertices>
        <triangles count="{len(CUBE_TRIS)}">
          <input semantic="VERTEX" source="#cube-vertices" offset="0"/>
          <p>{indices}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="part"><matrix>1 0 0 0.5 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
        <instance_geometry url="#cube"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"""
    write("mesh_dae", "cube.dae", text)


def dump(document):
    return json.dumps(document, indent=1) + "\n"


def pose(position=(0.0, 0.0, 0.0), quaternion=(1.0, 0.0, 0.0, 0.0)):
    return {"position": list(position), "quaternion": list(quaternion)}


def json_seeds():
    shutil.copy(ROOT / "data/conrod/wireframe.json", CORPUS / "wireframe" / "conrod.json")
    write(
        "wireframe",
        "two_segments_mm.json",
        dump(
            {
                "format": "bestpick.wireframe",
                "version": 1,
                "unit": "mm",
                "segments": [{"a": [0, 0, 0], "b": [10, 0, 0]}, {"a": [10, 0, 0], "b": [10, 5.5, -1e-1]}],
            }
        ),
    )

    shutil.copy(ROOT / "data/grippers/default.json", CORPUS / "gripper" / "default.json")
    write(
        "gripper",
        "small.json",
        dump(
            {
                "format": "bestpick.gripper",
                "version": 1,
                "name": "small",
                "type": "parallel",
                "opening": 0.03,
                "finger": {"thickness": 0.004, "width": 0.008, "length": 0.02},
                "tip": 0,
                "palm": {"size": [0.05, 0.02, 0.01]},
            }
        ),
    )

    shutil.copy(ROOT / "data/conrod/nominal.json", CORPUS / "grasp_poses" / "conrod_nominal.json")
    write(
        "grasp_poses",
        "one.json",
        dump(
            {
                "format": "bestpick.grasp_poses",
                "version": 1,
                "poses": [{"name": "top", "pose": pose((0.01, 0, 0.02), (0, 0, 0, 1))}],
            }
        ),
    )

    grasp = {
        "id": 0,
        "name": "s0 m1 k2 j3",
        "grid": [0, 1, 2, 3],
        "pose": pose((0.06, 0, 0)),
        "feasible": True,
        "q": 0.12,
        "r": 0.8,
        "Q": 0.5,
        "contacts": {"points": [[0.06, 0.01, 0], [0.06, -0.01, 0]], "normals": [[0, 1, 0], [0, -1, 0]]},
    }
    given = dict(
        grasp, id=1, name="nominal", grid=None, feasible=False, q=-1, r=0, Q=-1, contacts={"points": [], "normals": []}
    )
    parameters = {
        "step": 0.003,
        "epsilon": 0.003,
        "contact_spacing": 0.001,
        "contact_model": "pad",
        "gamma": 2.0,
        "mu": 0.5,
        "cone_edges": 8,
        "s_min_factor": 0.5,
        "r_avg": 0.004,
        "delta_theta": 0.3,
        "delta_phi": 0.3,
        "n_theta": 2,
        "n_phi": 2,
        "center_of_mass": [0.04, 0, 0],
        "rho": 0.05,
        "s_min": 0.002,
        "q_max": 0.2,
        "r_max": 1.0,
    }
    analysis = {
        "preparation": ["welded 12 vertices"],
        "wireframe": ["auto: 3 segments"],
        "coverage": {
            "distance": 0.01,
            "covered_fraction": 0.9,
            "grasps": 1,
            "uncovered": [
                {
                    "area_fraction": 0.1,
                    "center": [0.1, 0, 0],
                    "bounds": {"min": [0.09, -0.01, 0], "max": [0.11, 0.01, 0.01]},
                }
            ],
        },
        "resting_poses": [
            {
                "probability": 0.6,
                "down": [0, 0, -1],
                "height": 0.01,
                "margin": 0.002,
                "table_from_part": pose(),
                "pickable": 1,
                "best_Q": 0.5,
                "best_grasp": 0,
            }
        ],
    }
    write(
        "grasp_set",
        "two_grasps.json",
        dump(
            {
                "format": "bestpick.grasps",
                "version": 1,
                "part": {"name": "conrod", "hash": "0123456789abcdef", "path": "conrod.ply", "unit": "m"},
                "gripper": {"name": "default-parallel-80mm", "hash": "fedcba9876543210"},
                "parameters": parameters,
                "funnel": {"samples": 10, "feasible": 4, "stable": 2, "robust": 1},
                "analysis": analysis,
                "grasps": [grasp, given],
            }
        ),
    )
    # The oldest layout: no contact model, no analysis, no part path.
    old = {k: v for k, v in parameters.items() if k != "contact_model"}
    write(
        "grasp_set",
        "old_layout.json",
        dump(
            {
                "format": "bestpick.grasps",
                "version": 1,
                "part": {"name": "p", "hash": "01"},
                "gripper": {"name": "g", "hash": "02"},
                "parameters": old,
                "funnel": {"samples": 0, "feasible": 0, "stable": 0, "robust": 0},
                "grasps": [],
            }
        ),
    )

    shutil.copy(ROOT / "data/demo_pile/scene.json", CORPUS / "scene" / "demo_pile.json")
    write(
        "scene",
        "ground_truth.json",
        dump(
            {
                "format": "bestpick.scene",
                "version": 1,
                "part": {"path": "part.stl", "unit": "mm"},
                "camera": {
                    "width": 64,
                    "height": 48,
                    "K": [[80, 0, 31.5], [0, 80, 23.5], [0, 0, 1]],
                    "baseline": 0.05,
                    "world_from_camera": pose((0, 0, 1), (0, 1, 0, 0)),
                },
                "images": {"depth": "depth.png", "depth_metres_per_count": 0.001},
                "ground_truth": {"world_from_parts": [pose((0.01, 0, 0.02))]},
                "candidates": [
                    {"id": 7, "camera_from_part": pose((0, 0, 0.9)), "part_index": 0, "visible_fraction": 0.8}
                ],
                "generator": {"seed": 1},
            }
        ),
    )

    write(
        "bop_camera",
        "scene_camera.json",
        json.dumps(
            {
                str(i): {
                    "cam_K": [572.4, 0.0, 325.3, 0.0, 573.6, 242.0, 0.0, 0.0, 1.0],
                    "depth_scale": 0.1,
                    "cam_R_w2c": [1, 0, 0, 0, 1, 0, 0, 0, 1],
                    "cam_t_w2c": [0, 0, 0],
                }
                for i in (0, 3, 10)
            }
        ),
    )
    write(
        "bop_camera",
        "camera.json",
        dump({"cx": 325.3, "cy": 242.0, "depth_scale": 1.0, "fx": 572.4, "fy": 573.6, "height": 480, "width": 640}),
    )
    write(
        "bop_camera",
        "one_entry.json",
        dump({"cam_K": [600, 0, 320, 0, 600, 240, 0, 0, 1], "width": 640, "height": 480}),
    )


def bop_pose_seeds():
    """BOP's ground truth, its visible fractions and a results CSV, as the toolkit writes them (R row-major, t in
    mm)."""
    r90 = [0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    tilted = [0.9961947, 0.0, 0.0871557, 0.0, 1.0, 0.0, -0.0871557, 0.0, 0.9961947]  # 5 deg about y, 7 digits
    write(
        "bop_ground_truth",
        "scene_gt.json",
        "{\n"
        + ",\n".join(
            f'  "{i}": '
            + json.dumps(
                [
                    {"cam_R_m2c": r90, "cam_t_m2c": [-41.5, 12.25, 903.0], "obj_id": 1},
                    {"cam_R_m2c": tilted, "cam_t_m2c": [60.0, -8.0, 1120.5], "obj_id": 7},
                ]
            )
            for i in (0, 3, 12)
        )
        + "\n}",
    )
    write(
        "bop_ground_truth",
        "empty_image.json",
        dump({"0": [], "5": [{"cam_R_m2c": r90, "cam_t_m2c": [0, 0, 800], "obj_id": 2, "inst_id": 4}]}),
    )
    write(
        "bop_gt_info",
        "scene_gt_info.json",
        dump(
            {
                str(i): [
                    {
                        "bbox_obj": [10, 20, 30, 40],
                        "bbox_visib": [12, 20, 28, 40],
                        "px_count_all": 1200,
                        "px_count_valid": 1100,
                        "px_count_visib": 900,
                        "visib_fract": 0.75,
                    },
                    {
                        "bbox_obj": [-1, -1, -1, -1],
                        "bbox_visib": [-1, -1, -1, -1],
                        "px_count_all": 0,
                        "px_count_valid": 0,
                        "px_count_visib": 0,
                        "visib_fract": 0.0,
                    },
                ]
                for i in (0, 3)
            }
        ),
    )
    rows = [
        "scene_id,im_id,obj_id,score,R,t,time",
        "1,0,1,0.93," + " ".join(map(str, r90)) + ",-41.5 12.25 903.0,0.412",
        "1,0,7,0.5," + " ".join(map(str, tilted)) + ",60.0 -8.0 1120.5,0.412",
        "2,15,1,-3.5e-1,1 0 0 0 1 0 0 0 1,0 0 1e3,-1",
    ]
    write("bop_results", "results.csv", "\n".join(rows))
    write("bop_results", "crlf_no_header.csv", "\r\n".join(rows[1:]) + "\r\n")


def calibration_seeds():
    shutil.copy(ROOT / "data/demo_pile/calib.yml", CORPUS / "calibration" / "calib.yml")
    write(
        "calibration",
        "q_only.yml",
        """%YAML:1.0
---
image_width: 64
image_height: 48
Q: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., -31.5, 0., 1., 0., -23.5, 0., 0., 0., 80., 0., 0., 20., 0. ]
""",
    )
    # FileStorage reads XML too, whatever the extension.
    write(
        "calibration",
        "xml_content.yml",
        """<?xml version="1.0"?>
<opencv_storage>
<K1 type_id="opencv-matrix"><rows>3</rows><cols>3</cols><dt>f</dt>
  <data>80. 0. 31.5 0. 80. 23.5 0. 0. 1.</data></K1>
<K2 type_id="opencv-matrix"><rows>3</rows><cols>3</cols><dt>f</dt>
  <data>80. 0. 31.5 0. 80. 23.5 0. 0. 1.</data></K2>
<D1 type_id="opencv-matrix"><rows>5</rows><cols>1</cols><dt>d</dt><data>0. 0. 0. 0. 0.</data></D1>
<D2 type_id="opencv-matrix"><rows>1</rows><cols>4</cols><dt>d</dt><data>0. 0. 0. 0.</data></D2>
<R type_id="opencv-matrix"><rows>3</rows><cols>3</cols><dt>d</dt><data>1 0 0 0 1 0 0 0 1</data></R>
<T type_id="opencv-matrix"><rows>3</rows><cols>1</cols><dt>d</dt><data>-0.05 0 0</data></T>
</opencv_storage>
""",
    )


def png(width, height, bit_depth, colour_type, rows, palette=None, split=False):
    """A PNG of raw scanlines (filter byte 0 each); `split` spreads the data over two IDAT chunks."""

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    raw = b"".join(b"\0" + row for row in rows)
    data = zlib.compress(raw, 9)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0))
    if palette:
        out += chunk(b"PLTE", palette)
    if split:
        out += chunk(b"IDAT", data[: len(data) // 2]) + chunk(b"IDAT", data[len(data) // 2 :])
    else:
        out += chunk(b"IDAT", data)
    return out + chunk(b"IEND", b"")


def image_seeds():
    w, h = 8, 6
    depth = [
        b"".join(struct.pack(">H", 0 if (u + v) % 5 == 0 else 9000 + 37 * u + 11 * v) for u in range(w))
        for v in range(h)
    ]
    write("depth_png", "depth16.png", png(w, h, 16, 0, depth))
    write("depth_png", "depth16_two_idat.png", png(w, h, 16, 0, depth, split=True))
    write("depth_png", "grey8.png", png(w, h, 8, 0, [bytes(range(v * w, v * w + w)) for v in range(h)]))
    grey = [bytes((17 * u + 29 * v) % 256 for u in range(w)) for v in range(h)]
    write("gray_image", "grey8.png", png(w, h, 8, 0, grey))
    write(
        "gray_image",
        "rgb8.png",
        png(w, h, 8, 2, [bytes(c for u in range(w) for c in (u * 30, v * 40, 99)) for v in range(h)]),
    )
    write(
        "gray_image",
        "palette4.png",
        png(
            w,
            h,
            4,
            3,
            [bytes((u * 16 + u + 1) % 256 for u in range(w // 2)) for v in range(h)],
            palette=bytes(range(48)),
        ),
    )
    write("gray_image", "depth16.png", png(w, h, 16, 0, depth))
    # OpenCV picks the decoder by the content: a PGM opens another one.
    write(
        "gray_image",
        "grey.pgm.png",
        f"P2\n# grey\n{w} {h}\n255\n" + "\n".join(" ".join(map(str, r)) for r in grey) + "\n",
    )


def main():
    if CORPUS.exists():
        shutil.rmtree(CORPUS)
    for target in (
        "mesh_ply",
        "mesh_stl",
        "mesh_obj",
        "mesh_off",
        "mesh_dae",
        "wireframe",
        "gripper",
        "grasp_set",
        "grasp_poses",
        "scene",
        "bop_camera",
        "bop_ground_truth",
        "bop_gt_info",
        "bop_results",
        "calibration",
        "depth_png",
        "gray_image",
    ):
        (CORPUS / target).mkdir(parents=True)
    ply_seeds()
    stl_seeds()
    obj_seeds()
    off_seeds()
    dae_seeds()
    json_seeds()
    bop_pose_seeds()
    calibration_seeds()
    image_seeds()
    total = sum(f.stat().st_size for f in CORPUS.rglob("*") if f.is_file())
    print(f"make_seeds: {sum(1 for f in CORPUS.rglob('*') if f.is_file())} seeds, {total} bytes in {CORPUS}")


if __name__ == "__main__":
    main()
