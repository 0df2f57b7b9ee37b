import math

import numpy as np
import pytest

import bestpick


def test_conrod_cad_inch_is_closed_with_known_volume(third_party_data):
    mesh = bestpick.Mesh.load(path=str(third_party_data / "conrod_cad_inch.stl"), unit="inch")
    assert mesh.is_closed
    assert mesh.volume * 1e6 == pytest.approx(38.5, rel=0.01)
    assert mesh.extents * 1000 == pytest.approx([142.5, 20.0, 50.0], abs=0.5)
    assert len(mesh) == mesh.num_faces == 1044


def test_hex_nut_obj_in_millimetres(third_party_data):
    mesh = bestpick.Mesh.load(str(third_party_data / "hexnut_tn06_mm.obj"), unit="mm")
    assert mesh.num_faces == 4400
    assert mesh.extents * 1000 == pytest.approx([24.0, 20.8, 7.8], abs=0.5)


def test_arrays_are_read_only_views_without_copy(box_stl):
    mesh = bestpick.Mesh.load(str(box_stl), unit="mm")
    v, f = mesh.vertices, mesh.faces
    assert v.shape == (8, 3) and v.dtype == np.float64
    assert f.shape == (12, 3) and f.dtype == np.int32
    assert not v.flags.writeable and not f.flags.writeable
    assert v.base is not None  # a view on the mesh's own buffer
    assert np.shares_memory(mesh.vertices, v)
    with pytest.raises(ValueError):
        v[0, 0] = 1.0


def test_box_properties_and_units(box_stl):
    mm = bestpick.Mesh.load(str(box_stl), unit="mm")
    assert mm.volume == pytest.approx(0.01 * 0.02 * 0.03, rel=1e-12)
    assert mm.center_of_mass == pytest.approx([0.005, 0.01, 0.015])
    assert mm.extents == pytest.approx([0.01, 0.02, 0.03])
    scaled = bestpick.Mesh.load(str(box_stl), scale=0.5)
    assert scaled.extents == pytest.approx([5, 10, 15])
    a, b, c = 0.01, 0.02, 0.03
    assert np.diag(mm.inertia) == pytest.approx(
        np.array([b * b + c * c, a * a + c * c, a * a + b * b]) * a * b * c / 12
    )
    assert mm.max_radius(center=mm.center_of_mass) == pytest.approx(0.5 * math.sqrt(a * a + b * b + c * c))


def test_mesh_from_arrays_save_and_reload(tmp_path):
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    f = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int32)
    tet = bestpick.Mesh(vertices=v, faces=f)
    assert tet.volume == pytest.approx(1 / 6)
    for name in ("tet.ply", "tet.stl", "tet.obj"):
        tet.save(path=str(tmp_path / name))
        back = bestpick.Mesh.load(str(tmp_path / name))
        assert back.num_faces == 4 and back.volume == pytest.approx(1 / 6)


def test_open_mesh_volume_raises_and_repair_closes_it(caplog):
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    open_tet = bestpick.Mesh(v, np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2]], dtype=np.int32))
    assert not open_tet.is_closed
    with pytest.raises(bestpick.InputError, match="closed"):
        open_tet.volume
    with caplog.at_level("WARNING", logger="bestpick"):
        centroid = open_tet.center_of_mass
    assert "area centroid" in caplog.text
    assert centroid.shape == (3,)
    fixed, summary = open_tet.repaired(max_hole_edges=8)
    assert fixed.is_closed and "filled holes: 1" in summary
    assert fixed.volume == pytest.approx(1 / 6)


@pytest.mark.parametrize(
    "name, content, pattern",
    [
        ("missing.stl", None, "missing.stl: no such file"),
        ("empty.stl", b"", "empty.stl: file is empty"),
        (
            "notes.stl",
            b"Just some words.\nNothing else.\n",
            "notes.stl: (not a readable mesh|the file holds no triangles)",
        ),
        ("nan.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "nan.obj: (vertex 1 has a non-finite|not a readable)"),
        ("points.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\n", "points.obj: (the file holds no triangles|not a readable)"),
    ],
)
def test_bad_files_raise_input_error(tmp_path, name, content, pattern):
    path = tmp_path / name
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(bestpick.InputError, match=pattern) as info:
        bestpick.Mesh.load(str(path))
    assert isinstance(info.value, ValueError) and isinstance(info.value, bestpick.Error)


def test_unknown_unit_and_bad_arrays(box_stl):
    with pytest.raises(bestpick.InputError, match="unit: expected one of m, cm, mm, inch; got 'furlong'"):
        bestpick.Mesh.load(str(box_stl), unit="furlong")
    with pytest.raises(bestpick.InputError, match="either unit or scale"):
        bestpick.Mesh.load(str(box_stl), unit="mm", scale=0.001)
    with pytest.raises(bestpick.InputError, match="non-finite"):
        bestpick.Mesh(np.array([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]], dtype=np.int32))
    with pytest.raises(bestpick.InputError, match="refers to vertex 5"):
        bestpick.Mesh(np.eye(3), np.array([[0, 1, 5]], dtype=np.int32))


def test_pose_helpers_check_rotations():
    pose = np.eye(4)
    pose[:3, 3] = [0.1, 0.2, 0.3]
    text = bestpick.pose_to_json(matrix=pose)
    assert np.allclose(bestpick.pose_from_json(text=text), pose)
    bad = np.eye(4)
    bad[0, 1] = 0.1
    with pytest.raises(bestpick.InputError, match="not orthonormal"):
        bestpick.pose_from_matrix(matrix=bad)
