"""bestpick.sim: piles of parts dropped into a bin with MuJoCo."""

import subprocess
import sys

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
coacd = pytest.importorskip("coacd")

import bestpick  # noqa: E402
from bestpick import sim  # noqa: E402

N = 4
SEED = 7


@pytest.fixture(scope="module")
def conrod():
    return bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("convex")


@pytest.fixture(scope="module")
def pile(conrod, cache):
    return sim.drop_pile(conrod, N, SEED, cache_dir=cache)


def _vertices(mesh, pose):
    v = np.asarray(mesh.vertices)
    return v @ pose[:3, :3].T + pose[:3, 3]


def test_pile_shape_and_poses(pile):
    assert pile.world_from_parts.shape == (N, 4, 4)
    assert pile.world_from_parts.dtype == np.float64
    for pose in pile.world_from_parts:
        rotation = pose[:3, :3]
        np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), atol=1e-9)
        assert np.linalg.det(rotation) == pytest.approx(1.0)
        np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])
    assert len(pile.settle_times) == len(pile.final_speeds) == len(pile.attempts) == N
    assert pile.simulation_seconds > 0


def test_parts_at_rest_inside_the_bin(pile, conrod):
    assert pile.at_rest
    assert np.all(pile.final_speeds < 0.01)
    bin_ = pile.bin
    bin_from_world = np.linalg.inv(bin_.world_from_bin)
    for pose in pile.world_from_parts:
        for p in _vertices(conrod, bin_from_world @ pose):
            assert bin_.inner_contains(p, 1e-3)


def test_returned_pose_is_the_part_frame(pile, conrod):
    # MuJoCo re-centres mesh geoms: the pose must still map the original vertices to where the part lies, so the
    # lowest vertex of the pile is on the floor (soft contacts sink a fraction of a millimetre).
    lowest = [_vertices(conrod, pose)[:, 2].min() for pose in pile.world_from_parts]
    assert min(lowest) == pytest.approx(0.0, abs=1e-3)
    assert all(z > -1e-3 for z in lowest)


def test_no_deep_interpenetration(pile):
    assert 0.0 <= pile.max_penetration < 1e-3


def test_same_seed_same_pile_different_seed_different(pile, conrod, cache):
    again = sim.drop_pile(conrod, N, SEED, cache_dir=cache)
    assert again.world_from_parts.tobytes() == pile.world_from_parts.tobytes()
    other = sim.drop_pile(conrod, N, SEED + 1, cache_dir=cache)
    assert not np.allclose(other.world_from_parts, pile.world_from_parts)


def test_same_seed_same_pile_in_a_new_process(pile, cache, tmp_path):
    out = tmp_path / "poses.npy"
    code = (
        "import sys, numpy as np, bestpick; from bestpick import sim;"
        "m = bestpick.Mesh.load(str(bestpick.data_path('conrod/conrod.ply')));"
        f"np.save(sys.argv[1], sim.drop_pile(m, {N}, {SEED}, cache_dir=sys.argv[2]).world_from_parts)"
    )
    subprocess.run([sys.executable, "-c", code, str(out), str(cache)], check=True)
    assert np.load(out).tobytes() == pile.world_from_parts.tobytes()


def test_decomposition_is_cached_where_asked(pile, conrod, cache, monkeypatch):
    files = list(cache.glob("*.npz"))
    assert len(files) == 1 and files[0].name == sim.decomposition_key(conrod) + ".npz"
    assert not list(cache.glob("*.tmp*"))  # no temporary file left

    def no_coacd(*args, **kwargs):
        raise AssertionError("CoACD called although the decomposition is cached")

    monkeypatch.setattr(coacd, "run_coacd", no_coacd)
    warm = sim.convex_decomposition(conrod, cache_dir=cache)
    assert warm.from_cache and warm.cache_path == files[0]
    assert len(warm.pieces) >= 4
    again = sim.drop_pile(conrod, 1, SEED, cache_dir=cache)
    assert again.decomposition_from_cache


def test_cache_dir_from_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("BESTPICK_CACHE_DIR", str(tmp_path))
    assert sim.default_cache_dir() == tmp_path / "convex"


def test_key_depends_on_the_mesh(conrod):
    params = bestpick.ConrodParams()
    params.thickness = 0.02
    assert sim.decomposition_key(bestpick.make_conrod(params)) != sim.decomposition_key(conrod)


@pytest.mark.parametrize("n", [0, -1, 2.0, "3", True, None])
def test_bad_number_of_parts(conrod, cache, n):
    with pytest.raises(bestpick.InputError, match="n "):
        sim.drop_pile(conrod, n, SEED, cache_dir=cache)


@pytest.mark.parametrize("seed", [-1, 1.5, "7", None])
def test_bad_seed(conrod, cache, seed):
    with pytest.raises(bestpick.InputError, match="seed"):
        sim.drop_pile(conrod, 2, seed, cache_dir=cache)


def test_bin_smaller_than_the_part(conrod, cache):
    small = bestpick.Bin(inner_x=0.10, inner_y=0.10, wall_height=0.10)
    with pytest.raises(bestpick.InputError, match="bin"):
        sim.drop_pile(conrod, 1, SEED, small, cache_dir=cache)


def test_bad_part(tmp_path, cache):
    with pytest.raises(bestpick.InputError, match="part"):
        sim.drop_pile(tmp_path / "missing.stl", 1, SEED, cache_dir=cache)
    with pytest.raises(bestpick.InputError, match="part"):
        sim.drop_pile(42, 1, SEED, cache_dir=cache)
    with pytest.raises(bestpick.InputError, match="bin"):
        sim.drop_pile(bestpick.data_path("conrod/conrod.ply"), 1, SEED, bin="big", cache_dir=cache)
