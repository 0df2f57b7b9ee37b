"""The one description of the generation parameters: every parameter can be set from Python and the CLI,
with the same range, and the recorded ones round-trip through the grasp file."""

import math

import pytest

import bestpick
from bestpick import cli

PARAMETERS = bestpick.GenerateOptions.parameters()


def other_value(parameter):
    """A valid value other than the default."""
    if parameter["kind"] == "choice":
        return next(c for c in parameter["choices"] if c != parameter["default"])
    low, high = parameter["low"], parameter["high"]
    if parameter["kind"] == "integer":
        return int(low) + 1 if parameter["default"] != int(low) + 1 else int(low) + 2
    value = low + 0.37 * (min(high, 10 * max(low, 1e-3)) - low)
    return value if value != parameter["default"] else (value + high) / 2


def test_the_description_lists_every_member_with_the_cpp_defaults():
    names = [p["name"] for p in PARAMETERS]
    assert names == [
        "step",
        "epsilon",
        "contact_spacing",
        "contact_model",
        "gamma",
        "mu",
        "cone_edges",
        "s_min_factor",
        "angle_step",
        "wireframe_method",
        "method",
    ]
    defaults = bestpick.GenerateOptions()
    for p in PARAMETERS:
        assert getattr(defaults, p["name"]) == p["default"], p["name"]
    assert defaults.step == 0.003 and defaults.cone_edges == 8 and defaults.contact_model == "plane"
    assert [p["name"] for p in PARAMETERS if p["recorded"]] == names[:8]


@pytest.mark.parametrize("parameter", PARAMETERS, ids=[p["name"] for p in PARAMETERS])
def test_every_parameter_is_set_alike_from_python_and_the_cli(parameter):
    value = other_value(parameter)
    by_name = bestpick.GenerateOptions(**{parameter["name"]: value})
    by_keyword = bestpick.GenerateOptions(**{parameter["keyword"]: value})
    assigned = bestpick.GenerateOptions()
    setattr(assigned, parameter["name"], value)
    for options in (by_name, by_keyword, assigned):
        assert (
            getattr(options, parameter["name"]) == pytest.approx(value)
            if not isinstance(value, str)
            else getattr(options, parameter["name"]) == value
        )
    flag = "--" + parameter["keyword"].replace("_", "-")
    for command in (["generate", "--part", "p.ply", "-o", "g.json"], ["evaluate", "--part", "p.ply", "--grasps", "g"]):
        args = cli.build_parser().parse_args(command + [flag, str(value)])
        from_cli = cli._generation_options(args)
        assert getattr(from_cli, parameter["name"]) == getattr(by_name, parameter["name"]), command[0]


@pytest.mark.parametrize(
    "parameter",
    [p for p in PARAMETERS if p["kind"] != "choice"],
    ids=[p["name"] for p in PARAMETERS if p["kind"] != "choice"],
)
def test_the_same_range_is_refused_everywhere(parameter, capsys):
    too_big = parameter["high"] * 2 + 1
    with pytest.raises(bestpick.InputError, match=f"{parameter['keyword']}: expected"):
        bestpick.GenerateOptions(**{parameter["keyword"]: int(too_big) if parameter["kind"] == "integer" else too_big})
    flag = "--" + parameter["keyword"].replace("_", "-")
    assert cli.main(["generate", "--part", "p.ply", "-o", "g.json", flag, str(too_big)]) == 2
    assert f"argument {flag}: expected" in capsys.readouterr().err


def test_a_bad_choice_or_name_is_refused():
    with pytest.raises(bestpick.InputError, match='contact_model: expected "plane" or "pad", got "finger"'):
        bestpick.GenerateOptions(contact_model="finger")
    with pytest.raises(bestpick.InputError, match="no such generation parameter"):
        bestpick.GenerateOptions(stepp=0.003)
    with pytest.raises(bestpick.InputError, match="edges: expected an integer in 3..32, got a float"):
        bestpick.GenerateOptions(edges=8.0)


def test_the_recorded_parameters_round_trip_through_the_grasp_file(tmp_path):
    part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    wireframe = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    changed = dict(
        contact_model="pad",
        step=0.006,
        epsilon=0.002,
        contact_spacing=0.002,
        gamma=3.0,
        mu=0.8,
        cone_edges=6,
        s_min_factor=0.01,
    )
    options = bestpick.GenerateOptions(angle_step=0.4, **changed)
    grasps = bestpick.generate_grasps(
        part=part, wireframe=wireframe, gripper=bestpick.Gripper.default(), options=options
    )
    assert set(changed) == {p["name"] for p in PARAMETERS if p["recorded"]}
    path = tmp_path / "grasps.json"
    grasps.save(str(path))
    loaded = bestpick.GraspSet.load(str(path)).parameters
    for name, value in changed.items():
        assert loaded[name] == value, name
    # The angle step is recorded as the grid's Δθ, Δφ (an integer number of steps around the circle).
    assert math.isclose(loaded["delta_theta"], 0.4, rel_tol=0.1) and loaded["delta_phi"] > 0
