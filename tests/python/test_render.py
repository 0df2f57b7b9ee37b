"""The rendering bindings: shapes and dtypes, instance ids, determinism, bad input (the C++ tests check the physics)."""

import numpy as np
import pytest

import bestpick

# The scene classes (cameras, bin) come from the scene module's bindings.
StereoCamera = bestpick.StereoCamera
PinholeCamera = bestpick.PinholeCamera
Bin = bestpick.Bin


def _translation(x, y, z):
    pose = np.eye(4)
    pose[:3, 3] = (x, y, z)
    return pose


@pytest.fixture(scope="module")
def box_mesh():
    v = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)], float)
    f = np.array(
        [
            (0, 2, 1),
            (0, 3, 2),
            (4, 5, 6),
            (4, 6, 7),
            (0, 1, 5),
            (0, 5, 4),
            (1, 2, 6),
            (1, 6, 5),
            (2, 3, 7),
            (2, 7, 6),
            (3, 0, 4),
            (3, 4, 7),
        ],
        np.int32,
    )
    return bestpick.Mesh(vertices=v * 0.05, faces=f)


@pytest.fixture(scope="module")
def camera():
    # A small head so that the tests run fast: 160 x 120, the same field of view as the default.
    head = StereoCamera.looking_down(world_point=np.zeros(3), height=1.0)
    head.intrinsics = PinholeCamera(width=160, height=120, fx=202.75, fy=202.75, cx=79.5, cy=59.5)
    return head


@pytest.fixture(scope="module")
def scene(box_mesh):
    poses = np.stack([_translation(-0.1, -0.025, 0.0), _translation(0.05, -0.025, 0.0)])
    return bestpick.RenderScene.from_parts(part=box_mesh, world_from_parts=poses, bin=Bin())


def test_from_parts_accepts_an_array_or_a_list(box_mesh):
    as_list = bestpick.RenderScene.from_parts(part=box_mesh, world_from_parts=[np.eye(4), _translation(0.2, 0, 0)])
    assert as_list.num_instances == 2 and as_list.num_meshes == 1
    empty = bestpick.RenderScene.from_parts(part=box_mesh, world_from_parts=[], bin=Bin())
    assert empty.num_instances == 1
    assert "2 instances" in repr(as_list)


def test_stereo_shapes_dtypes_and_ids(scene, camera):
    out = bestpick.render(scene=scene, camera=camera)
    assert set(out) == {"left", "right", "depth", "instance"}
    assert out["left"].shape == out["right"].shape == (120, 160) and out["left"].dtype == np.uint8
    assert out["right"].dtype == np.uint8
    assert out["depth"].shape == (120, 160) and out["depth"].dtype == np.float32
    assert out["instance"].shape == (120, 160) and out["instance"].dtype == np.int32
    ids = set(np.unique(out["instance"]).tolist())
    assert ids == {bestpick.NOTHING_ID, bestpick.BIN_ID, 0, 1}
    assert bestpick.BIN_ID == -2 and bestpick.NOTHING_ID == -1
    # The box tops are 0.05 m above the floor, 1 m below the camera.
    assert np.allclose(out["depth"][out["instance"] == 0], 0.95, atol=1e-6)
    assert np.all(out["depth"][out["instance"] == bestpick.NOTHING_ID] == 0)


def test_depth_and_depth_sensor_modes(scene, camera):
    truth = bestpick.render(scene=scene, camera=camera, mode="depth")
    assert set(truth) == {"depth", "instance"}
    sensor = bestpick.render(scene=scene, camera=camera, mode="depth_sensor", sigma_1m=0.0)
    assert set(sensor) == {"depth"} and sensor["depth"].dtype == np.float32
    kept = sensor["depth"] > 0
    assert kept.sum() > 0.5 * (truth["depth"] > 0).sum()  # 160 x 120: the edge bands are wide
    assert np.array_equal(sensor["depth"][kept], truth["depth"][kept])  # no noise: dropouts only
    assert np.any(truth["depth"][~kept] > 0)  # edges of the boxes and walls


def test_rendering_is_deterministic(scene, camera):
    a = bestpick.render(scene=scene, camera=camera, supersampling=2)
    bestpick.set_num_threads(1)
    try:
        b = bestpick.render(scene=scene, camera=camera, options=bestpick.StereoRenderOptions(supersampling=2))
    finally:
        bestpick.set_num_threads(0)
    for key in a:
        assert np.array_equal(a[key], b[key]), key
    c = bestpick.render(scene=scene, camera=camera, supersampling=2, noise_seed=9)
    assert not np.array_equal(a["left"], c["left"])


def test_options_round_trip_through_repr():
    options = bestpick.StereoRenderOptions(supersampling=2, noise_sigma=0.5)
    assert eval(repr(options), {"StereoRenderOptions": bestpick.StereoRenderOptions}).noise_sigma == 0.5
    sensor = bestpick.DepthSensorOptions(edge_dilation=2)
    assert eval(repr(sensor), {"DepthSensorOptions": bestpick.DepthSensorOptions}).edge_dilation == 2


def test_visible_fractions(scene, camera):
    fractions = bestpick.visible_fractions(scene=scene, camera=camera, ids=[0, 1, 5])
    assert fractions[0] == pytest.approx(1.0) and fractions[1] == pytest.approx(1.0)
    assert fractions[2] == 0.0


def test_raycast(scene):
    hit = scene.raycast(origin=np.array([0.0, 0.0, 1.0]), direction=np.array([0.0, 0.0, -1.0]))
    assert hit["id"] == bestpick.BIN_ID and hit["t"] == pytest.approx(1.0)
    assert scene.raycast(origin=np.array([0.0, 0.0, 1.0]), direction=np.array([0.0, 0.0, 1.0])) is None


def test_bad_input_raises_input_error(scene, camera, box_mesh):
    with pytest.raises(bestpick.InputError, match="noise_sigma"):
        bestpick.render(scene=scene, camera=camera, noise_sigma=-1.0)
    with pytest.raises(bestpick.InputError, match="supersampling"):
        bestpick.StereoRenderOptions(supersampling=0)
    with pytest.raises(bestpick.InputError, match="max_incidence"):
        bestpick.DepthSensorOptions(max_incidence=3.0)
    with pytest.raises(bestpick.InputError, match="unknown option 'blur'"):
        bestpick.render(scene=scene, camera=camera, blur=1)
    with pytest.raises(bestpick.InputError, match="takes no options"):
        bestpick.render(scene=scene, camera=camera, mode="depth", supersampling=2)
    with pytest.raises(bestpick.InputError, match="mode"):
        bestpick.render(scene=scene, camera=camera, mode="lidar")
    with pytest.raises(bestpick.InputError, match="sees nothing"):
        away = StereoCamera(intrinsics=camera.intrinsics, world_from_left=np.eye(4))  # looking up, away from the bin
        bestpick.render(scene=scene, camera=away, mode="depth")
    with pytest.raises(bestpick.InputError, match="world_from_parts"):
        bestpick.RenderScene.from_parts(part=box_mesh, world_from_parts=np.eye(4))
    bad = np.eye(4)
    bad[0, 1] = 0.3
    with pytest.raises(bestpick.InputError, match=r"world_from_parts\[1\]"):
        bestpick.RenderScene.from_parts(part=box_mesh, world_from_parts=[np.eye(4), bad])
    empty = bestpick.RenderScene()
    with pytest.raises(bestpick.InputError, match="id: expected a part index >= 0"):
        empty.add_instance(mesh=empty.add_mesh(mesh=box_mesh), world_from_mesh=np.eye(4), id=-1)
