"""The hole-fill binding: a plane hole, "paper" against "fast" run to convergence, bad input (the C++ tests check
the solvers)."""

import numpy as np
import pytest

import bestpick

fill_invalid = bestpick.fill_invalid


def _plane_with_hole(rows=40, cols=50):
    r, c = np.mgrid[0:rows, 0:cols]
    plane = (90 + 0.3 * r - 0.2 * c).astype(np.float32)
    hole = ((r - rows / 2) / (0.3 * rows)) ** 2 + ((c - cols / 2) / (0.3 * cols)) ** 2 < 1
    return plane, hole


def test_plane_hole_is_filled_with_the_plane():
    plane, hole = _plane_with_hole()
    damaged = plane.copy()
    damaged[hole] = np.nan  # an invalid pixel may hold anything
    filled = fill_invalid(disparity=damaged, invalid_mask=hole, b_init=140.0)
    assert filled.dtype == np.float32 and filled.shape == plane.shape
    assert np.all(filled[0, :] == 140.0) and np.all(filled[:, -1] == 140.0)
    np.testing.assert_allclose(filled[1:-1, 1:-1], plane[1:-1, 1:-1], atol=1e-2)


def test_paper_and_fast_agree_when_the_sweep_runs_to_convergence():
    rng = np.random.default_rng(3)
    d = (100 + 10 * rng.standard_normal((30, 40))).astype(np.float32)
    mask = (rng.random((30, 40)) < 0.4).astype(np.uint8)
    fast = fill_invalid(disparity=d, invalid_mask=mask, b_init=130.0, method="fast")
    paper = fill_invalid(disparity=d, invalid_mask=mask, b_init=130.0, dx=0.5, thres_stop=1e-9, method="paper")
    np.testing.assert_allclose(fast, paper, atol=1e-3)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(disparity=np.zeros((0, 5), np.float32), invalid_mask=np.zeros((0, 5), bool)),
        dict(disparity=np.zeros((5, 6), np.float32), invalid_mask=np.zeros((6, 5), bool)),
        dict(disparity=np.zeros((5, 6), np.float32), invalid_mask=np.zeros((5, 6), np.float64)),
        dict(disparity=np.zeros((5, 6), np.float32), invalid_mask=np.zeros((5, 6), bool), dx=1.0),
        dict(disparity=np.zeros((5, 6), np.float32), invalid_mask=np.zeros((5, 6), bool), thres_stop=0.0),
        dict(disparity=np.zeros((5, 6), np.float32), invalid_mask=np.zeros((5, 6), bool), method="jacobi"),
        dict(disparity=np.full((5, 6), np.nan, np.float32), invalid_mask=np.zeros((5, 6), bool)),
        dict(disparity=np.zeros(30, np.float32), invalid_mask=np.zeros(30, bool)),
    ],
)
def test_bad_input_raises_input_error(kwargs):
    kwargs.setdefault("b_init", 100.0)
    with pytest.raises(bestpick.InputError):
        fill_invalid(**kwargs)


def test_non_finite_b_init_raises_input_error():
    with pytest.raises(bestpick.InputError, match="b_init"):
        fill_invalid(disparity=np.zeros((5, 6), np.float32), invalid_mask=np.zeros((5, 6), bool), b_init=np.inf)
