import math

import numpy as np
import pytest

import bestpick

HALF = np.array([0.03, 0.02, 0.05])


def box_pinch():
    """Three contacts on each of the box's +x and -x faces, outward normals."""
    yz = [(-0.01, -0.01), (0.01, -0.01), (0.0, 0.012)]
    points = [(HALF[0], y, z) for y, z in yz] + [(-HALF[0], y, z) for y, z in yz]
    normals = [(1.0, 0.0, 0.0)] * 3 + [(-1.0, 0.0, 0.0)] * 3
    return np.array(points, dtype=np.float64), np.array(normals, dtype=np.float64)


def test_box_pinch_fast_equals_qhull():
    points, normals = box_pinch()
    center = np.zeros(3)
    radius = float(np.linalg.norm(HALF))
    fast = bestpick.epsilon_quality(
        points=points, normals=normals, center=center, radius=radius, mu=0.5, edges=8, method="fast"
    )
    qhull = bestpick.epsilon_quality(
        points=points, normals=normals, center=center, radius=radius, mu=0.5, edges=8, method="qhull"
    )
    assert isinstance(fast, float)
    assert 0 < fast < 0.5
    assert fast == pytest.approx(qhull, rel=1e-9)


def test_two_point_contacts_and_no_friction_are_not_closed():
    points, normals = box_pinch()
    radius = float(np.linalg.norm(HALF))
    assert (
        bestpick.epsilon_quality(points=points[[0, 3]], normals=normals[[0, 3]], center=np.zeros(3), radius=radius)
        == -1.0
    )
    assert bestpick.epsilon_quality(points=points, normals=normals, center=np.zeros(3), radius=radius, mu=0.0) == -1.0


def test_bad_method_and_bad_arrays_raise_input_error():
    points, normals = box_pinch()
    with pytest.raises(bestpick.InputError, match="method must be 'fast' or 'qhull'"):
        bestpick.epsilon_quality(points=points, normals=normals, center=np.zeros(3), radius=0.1, method="exact")
    with pytest.raises(bestpick.InputError, match="same number of rows"):
        bestpick.epsilon_quality(points=points, normals=normals[:2], center=np.zeros(3), radius=0.1)
    with pytest.raises(bestpick.InputError, match="rho"):
        bestpick.epsilon_quality(points=points, normals=normals, center=np.zeros(3), radius=-1.0)
    with pytest.raises(ValueError):  # InputError is a ValueError
        bestpick.epsilon_quality(points=points, normals=normals, center=np.zeros(3), radius=0.1, edges=2)
    bad = normals.copy()
    bad[1] = math.nan
    with pytest.raises(bestpick.InputError, match="normals row 1 is not finite"):
        bestpick.epsilon_quality(points=points, normals=bad, center=np.zeros(3), radius=0.1)
