import numpy as np
import pytest

import bestpick


def test_conrod_skeleton_has_the_segments_asked_for_inside_the_part():
    mesh = bestpick.make_conrod()
    wireframe = bestpick.skeleton(mesh=mesh, segments=5)
    assert isinstance(wireframe, bestpick.Wireframe)
    assert len(wireframe) == 5
    low, high = mesh.bounds
    for points in (wireframe.a, wireframe.b):
        assert points.shape == (5, 3)
        assert np.all(points >= low - 1e-9) and np.all(points <= high + 1e-9)
    again = bestpick.skeleton(mesh=mesh, segments=5, spur_ratio=1.5)
    assert np.array_equal(again.a, wireframe.a) and np.array_equal(again.b, wireframe.b)


def test_open_mesh_and_bad_segments_raise_input_error():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    open_tet = bestpick.Mesh(vertices=v, faces=np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2]], dtype=np.int32))
    with pytest.raises(bestpick.InputError, match="skeleton needs a closed mesh; this one is open") as info:
        bestpick.skeleton(mesh=open_tet, segments=2)
    assert isinstance(info.value, ValueError)
    with pytest.raises(bestpick.InputError, match="segments must be >= 1"):
        bestpick.skeleton(mesh=bestpick.make_conrod(), segments=0)
