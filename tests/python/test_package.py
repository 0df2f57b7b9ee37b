"""The Python package mirrors the library: one submodule per C++ module, the top-level names as aliases,
result classes with a repr that keep the dict-style access of the dicts they replaced."""

import importlib

import numpy as np
import pytest

import bestpick
import bestpick.synth
from bestpick import _core

MODULES = ["core", "mesh", "gripper", "grasp", "quality", "perception", "pile", "picks", "io", "cycle", "synth"]


# The log handler is the package's own business (it forwards the core's warnings to the "bestpick" logger).
INTERNAL = {"set_log_handler"}


def public(module):
    return [n for n in dir(module) if not n.startswith("_") and n not in INTERNAL]


def test_every_core_module_is_a_submodule_of_the_package():
    for name in MODULES:
        core_module = getattr(_core, name)
        package_module = importlib.import_module(f"bestpick.{name}")
        for attribute in public(core_module):
            assert getattr(package_module, attribute) is getattr(core_module, attribute), (name, attribute)


def test_the_top_level_names_are_aliases_of_the_modules_names():
    for name in MODULES:
        for attribute in public(getattr(_core, name)):
            assert getattr(bestpick, attribute) is getattr(getattr(_core, name), attribute), (name, attribute)
    assert bestpick.Mesh is bestpick.mesh.Mesh and bestpick.PileModel is bestpick.pile.PileModel
    assert bestpick.GenerateOptions is bestpick.quality.GenerateOptions and bestpick.render is bestpick.synth.render


def test_the_core_is_no_longer_flat():
    assert not hasattr(_core, "Mesh") and not hasattr(_core, "plan_picks")
    # Each class says where it lives.
    assert bestpick.Mesh.__module__ == "bestpick._core.mesh"
    assert bestpick.Scene.__module__ == "bestpick._core.io"


def test_result_classes_keep_dict_access_and_say_what_they_hold():
    mesh = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    topology = mesh.topology()
    assert type(topology).__name__ == "Topology"
    assert topology.closed is True and topology["closed"] is True and "edges" in topology
    assert dict(topology) == topology.to_dict() and list(topology.keys())[0] == "closed"
    assert repr(topology).startswith("Topology(closed=True, oriented=True")
    assert topology.get("nothing", 7) == 7
    with pytest.raises(KeyError):
        topology["nothing"]
    with pytest.raises(AttributeError, match="Topology has no field 'nothing'"):
        topology.nothing


def test_picks_funnel_and_parameters_are_result_classes(demo_cycle):
    cycle = demo_cycle
    picks = cycle.picks
    assert type(picks).__name__ == "Picks"
    assert np.array_equal(picks.Q, picks["Q"]) and len(picks["Q"]) == len(picks.candidate)
    assert "array(" in repr(picks) and repr(picks).startswith("Picks(")
    grasps = cycle.grasps
    assert type(grasps.funnel).__name__ == "Funnel" and grasps.funnel.robust == grasps.funnel["robust"] == len(grasps)
    assert type(grasps.parameters).__name__ == "GraspParameters" and grasps.parameters.step == grasps.parameters["step"]
    # picks_to_json takes the result class as it took the dict
    text = bestpick.picks_to_json(picks, cycle.scene, grasps, cycle.stages)
    assert '"format": "bestpick.picks"' in text


@pytest.fixture(scope="module")
def demo_cycle():
    part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    wireframe = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    gripper = bestpick.Gripper.default()
    grasps = bestpick.generate_grasps(part=part, wireframe=wireframe, gripper=gripper, step=0.006, angle_step=0.25)
    return bestpick.run_cycle(str(bestpick.data_path("demo_pile") / "scene.json"), grasps, gripper, part=part)


def test_rendering_is_a_result_class():
    camera = bestpick.StereoCamera.looking_down([0, 0, 0], 1.0)
    scene = bestpick.RenderScene.from_parts(
        part=bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply"))),
        world_from_parts=np.eye(4)[None],
        bin=bestpick.Bin(),
    )
    view = bestpick.render(scene=scene, camera=camera, mode="depth")
    assert type(view).__name__ == "Rendering" and view.depth.shape == view["depth"].shape == (480, 640)
