import os

import numpy as np
import pytest

import bestpick

pytest.importorskip("matplotlib")
from matplotlib import image as mpimg  # noqa: E402

from bestpick import plots  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
DPI = 40  # small pictures: quick to render and to read back


@pytest.fixture(scope="module")
def demo():
    """The demo con-rod, its wire-frame and a coarse grasp set of it (about a second)."""
    part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    wireframe = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    # step 0.006 with the default angle step leaves no robust grasp; a finer angle step leaves some.
    grasps = bestpick.generate_grasps(
        part=part, wireframe=wireframe, gripper=bestpick.Gripper.default(), step=0.006, angle_step=0.25
    )
    assert len(grasps) > 0
    return grasps, part, wireframe


def read_png(path):
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE
    return mpimg.imread(str(path))


def distinct_colours(image):
    return len(np.unique(image.reshape(-1, image.shape[-1]), axis=0))


def test_writes_a_png_of_the_expected_size(demo, tmp_path):
    grasps, part, wireframe = demo
    output = tmp_path / "grasps.png"
    result = plots.show_grasps(grasps=grasps, part=part, wireframe=wireframe, output=output, dpi=DPI)
    assert os.fspath(result) == os.fspath(output)
    image = read_png(output)
    assert image.ndim == 3
    assert image.shape[1] == round(plots.FIGURE_WIDTH * DPI)
    assert 2 * DPI <= image.shape[0] <= 14 * DPI + 1
    assert distinct_colours(image) > 1
    assert sorted(os.listdir(tmp_path)) == ["grasps.png"]  # no temporary file left behind


def test_one_view_without_wireframe_best_few(demo, tmp_path):
    grasps, part, _ = demo
    output = tmp_path / "top.png"
    plots.show_grasps(
        grasps=grasps, part=part, output=str(output), views=("top",), max_grasps=5, title="best 5", dpi=DPI
    )
    image = read_png(output)
    assert image.shape[1] == round(plots.FIGURE_WIDTH * DPI)
    assert distinct_colours(image) > 1


def test_t_shapes_follow_the_pose(demo):
    grasps, _, _ = demo
    lengths = plots._t_lengths(grasps.Q, 0.15)
    assert lengths.max() == pytest.approx(0.1 * 0.15)
    assert lengths.min() >= plots.T_MIN_FRACTION * lengths.max() - 1e-12
    best = int(np.argmax(grasps.Q))
    assert lengths[best] == lengths.max()


def test_unknown_view_leaves_no_file(demo, tmp_path):
    grasps, part, wireframe = demo
    output = tmp_path / "grasps.png"
    with pytest.raises(bestpick.InputError, match="unknown view 'back'"):
        plots.show_grasps(grasps=grasps, part=part, wireframe=wireframe, output=output, views=("top", "back"))
    assert os.listdir(tmp_path) == []


def test_a_failed_render_keeps_the_old_picture(demo, tmp_path, monkeypatch):
    grasps, part, wireframe = demo
    output = tmp_path / "grasps.png"
    output.write_bytes(b"old picture")

    def broken_savefig(self, *args, **kwargs):
        raise RuntimeError("disk full")

    from matplotlib.figure import Figure

    monkeypatch.setattr(Figure, "savefig", broken_savefig)
    with pytest.raises(RuntimeError, match="disk full"):
        plots.show_grasps(grasps=grasps, part=part, wireframe=wireframe, output=output, dpi=DPI)
    assert output.read_bytes() == b"old picture"
    assert os.listdir(tmp_path) == ["grasps.png"]


def test_empty_grasp_set(demo, tmp_path):
    grasps, part, wireframe = demo
    with pytest.raises(bestpick.InputError, match="no grasps to draw"):
        plots.show_grasps(grasps=grasps.top(0), part=part, wireframe=wireframe, output=tmp_path / "grasps.png")
    assert os.listdir(tmp_path) == []


def test_missing_output_folder(demo, tmp_path):
    grasps, part, wireframe = demo
    with pytest.raises(bestpick.InputError, match="does not exist"):
        plots.show_grasps(grasps=grasps, part=part, wireframe=wireframe, output=tmp_path / "nowhere" / "grasps.png")
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("kwargs", [{"max_grasps": 0}, {"views": ()}, {"dpi": 0}])
def test_other_bad_arguments(demo, tmp_path, kwargs):
    grasps, part, wireframe = demo
    with pytest.raises(bestpick.InputError):
        plots.show_grasps(grasps=grasps, part=part, wireframe=wireframe, output=tmp_path / "grasps.png", **kwargs)
    assert os.listdir(tmp_path) == []
