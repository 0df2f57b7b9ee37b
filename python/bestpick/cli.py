"""The ``bestpick`` command line: the parsing of its arguments and the printing of its results; the work is done
by the core and the Python modules beside this one (nominal, demo, parts, picking, synth, plots, experiments). Bad
input prints one line ``bestpick: error: ...`` and exits with 2; an internal error exits with 1 (docs/bad-input.md)."""

import argparse
import json
import logging
import math
import re
import sys
import time
from pathlib import Path

import bestpick
from bestpick._outputs import StagedOutputs
from bestpick._progress import ProgressBar
from bestpick.demo import PICTURES_HINT, run_demo, save_conrod_files
from bestpick.nominal import conrod_nominal_poses  # noqa: F401  (bestpick.cli.conrod_nominal_poses, as before)
from bestpick.parts import load_recorded_part, mesh_info, record_part_file


class _OneLineParser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line, like every other bad input, and that hands a value
    starting with '-' to its option (--step -1mm), whose own check then says what was expected. An option is
    never abbreviated: a typo such as --grasp is refused by name, not taken for --grasps."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)  # sub-parsers too: add_parser passes its keywords here
        super().__init__(*args, **kwargs)
        self._words = []

    def error(self, message):
        if message.startswith("the following arguments are required") and not self._subparsers:
            unknown = self._unknown_options()
            if unknown:  # the typo is why the option is missing: name it, not the option it left out
                message = f"unrecognized arguments: {' '.join(unknown)}{self._did_you_mean(unknown)}"
        raise bestpick.InputError(f"{self.prog}: {message} (see --help)")

    def parse_known_args(self, args=None, namespace=None):
        args = sys.argv[1:] if args is None else list(args)
        self._words = self._join_dash_values(args)
        return super().parse_known_args(self._words, namespace)

    def _unknown_options(self):
        """The words of the last command line that look like options of this parser and are none of them."""
        options = {o for a in self._actions for o in a.option_strings}
        unknown = []
        for word in self._words:
            if word == "--":
                break
            name = word.split("=", 1)[0] if word.startswith("--") else word[:2]
            if (
                word.startswith("-")
                and len(word) > 1
                and name not in options
                and not self._negative_number_matcher.match(word)
            ):
                unknown.append(name)
        return unknown

    def _did_you_mean(self, unknown):
        """'; did you mean --grasps?' for the first unknown option that is close to one of this parser's."""
        import difflib

        options = [o for a in self._actions for o in a.option_strings if o.startswith("--")]
        for name in unknown:
            close = difflib.get_close_matches(name, options, n=1)
            if close:
                return f"; did you mean {close[0]}?"
        return ""

    def _join_dash_values(self, args):
        """`--opt -x` as `--opt=-x` (`-o-x` for a short option) when --opt takes one value and -x is none of this
        parser's options: argparse would take -x for an option and say only "expected one argument"."""
        takes_value = {o for a in self._actions if a.nargs is None and a.option_strings for o in a.option_strings}
        options = [o for a in self._actions for o in a.option_strings]

        def is_option(word):
            name = word.split("=", 1)[0]
            return name in options or (name.startswith("--") and any(o.startswith(name) for o in options))

        out, i = [], 0
        while i < len(args):
            word = args[i]
            if word == "--":
                return out + args[i:]
            value = args[i + 1] if i + 1 < len(args) else None
            if word in takes_value and value is not None and value.startswith("-") and not is_option(value):
                out.append(f"{word}={value}" if word.startswith("--") else word + value)
                i += 2
                continue
            out.append(word)
            i += 1
        return out


def _print_info(info, out=sys.stdout):
    vec = lambda v, scale=1000.0: " x ".join(f"{scale * x:.2f}" for x in v)  # noqa: E731
    print(f"part:           {info['path']} (unit {info['unit']})", file=out)
    print(f"triangles:      {info['triangles']}  (vertices: {info['vertices']})", file=out)
    print(f"closed:         {'yes' if info['closed'] else 'no'}  ({info['topology']})", file=out)
    if info["volume"] is not None:
        print(f"volume:         {info['volume'] * 1e6:.3f} cm^3", file=out)
    else:
        print("volume:         - (the mesh is not closed and oriented)", file=out)
    com = ", ".join(f"{round(1000 * x, 3) + 0.0:.3f}" for x in info["center_of_mass"])
    kind = "volume" if info["volume"] is not None else "area"
    print(f"centre of mass: [{com}] mm ({kind} centroid)", file=out)
    print(f"extents:        {vec(info['extents'])} mm", file=out)
    repair = info["repair"]
    if repair["planned"]:
        found = [
            f"{repair[key]} {what}{'' if repair[key] == 1 else 's'}"
            for key, what in (
                ("holes", "hole"),
                ("boundary_edges", "open edge"),
                ("non_manifold_edges", "non-manifold edge"),
                ("self_intersections", "self-intersecting face pair"),
            )
            if repair[key]
        ]
        found += [f"{repair['shells']} shells"] if repair["shells"] > 1 else []
        found += ["normals point inwards"] if repair["inward"] else []
        print(f"repair:         the offline stage would {'; '.join(repair['planned'])} ({', '.join(found)})", file=out)
    else:
        print("repair:         none needed (a closed, outward, manifold solid)", file=out)


def plausibility_warning(mesh, path):
    """generate's refusal of an implausible part (its size, its place, a few far vertices), in its words, as a
    warning naming `path`; None when the part is plausible."""
    reason = bestpick.implausible_part_reason(mesh)
    return f"{path}: {reason}; generate refuses it" if reason else None


def cmd_info(args):
    mesh = bestpick.Mesh.load(args.part, unit=args.unit)
    info = mesh_info(mesh, args.part, args.unit)
    warning = plausibility_warning(mesh, args.part)
    if warning:
        logging.getLogger("bestpick").warning(warning)  # printed after the report, as the core's warnings are
    if args.json:
        print(json.dumps({**info, "unit_warning": warning}, indent=2))
    else:
        _print_info(info)
    return 0


def cmd_data(args):
    """The data bestpick ships (bestpick.data_dir()): the folder, a file of it, or the list of its files."""
    folder = bestpick.data_dir()
    path = folder
    if args.name is not None:
        path = bestpick.data_path(args.name)  # one line naming NAME when it is missing
        if not path.resolve().is_relative_to(folder.resolve()):
            raise bestpick.InputError(f"data: {args.name}: is not in the bestpick data folder {folder}")
    if not args.list:
        print(path.resolve())
        return 0
    files = [p for p in path.rglob("*") if p.is_file()] if path.is_dir() else [path]
    for name in sorted(file.relative_to(folder).as_posix() for file in files):  # names `bestpick data` takes
        print(name)
    return 0


def cmd_make_conrod(args):
    files = save_conrod_files(args.output, style=args.style)
    print(
        f"wrote {files.part} ({args.style}, {files.mesh.num_faces} triangles), {files.wireframe} and "
        f"{files.nominal} (12 nominal grasps)"
    )
    return 0


_LENGTH = re.compile(r"^\s*([-+0-9.eE]+)\s*(m|cm|mm|inch|in)?\s*$")


def parse_length(text):
    """'3mm', '0.3 cm', '0.003' (metres) -> metres."""
    match = _LENGTH.match(str(text))
    if not match:
        raise bestpick.InputError(f"length '{text}': expected a number with an optional unit m, cm, mm or inch")
    try:
        value = float(match.group(1))
    except ValueError:
        raise bestpick.InputError(f"length '{text}': expected a number with an optional unit m, cm, mm or inch")
    return value * bestpick.unit_scale(match.group(2) or "m")


_ANGLE = re.compile(r"^\s*([-+0-9.eE]+)\s*(deg|°|rad)?\s*$")


def _approach_cone(text):
    """An argparse type: the approach cone's half-angle, '60deg' or radians, in (0°, 180°] -> radians."""
    match = _ANGLE.match(str(text))
    try:
        value = float(match.group(1)) if match else math.nan
    except ValueError:
        value = math.nan
    if match and match.group(2) in ("deg", "°"):
        value = math.radians(value)
    if not 0 < value <= math.pi:
        raise argparse.ArgumentTypeError(
            f"expected a half-angle in (0deg, 180deg] such as 60deg (or radians), got '{text}'"
        )
    return value


def _approach_axis(text):
    """An argparse type: 'view' (the camera's optical axis, into the bin) or a direction x,y,z of the scene's world
    frame."""
    if text == "view":
        return text
    try:
        axis = [float(word) for word in str(text).split(",")]
    except ValueError:
        axis = []
    if len(axis) != 3 or not all(math.isfinite(a) for a in axis) or not any(axis):
        raise argparse.ArgumentTypeError(f"expected 'view' or a non-zero direction x,y,z, got '{text}'")
    return axis


def _lift_axis(scene, along):
    """--lift-along as the core takes it: None (back along each approach) or the world's up in the camera frame."""
    if along == "approach":
        return None
    if not isinstance(scene, bestpick.Scene):
        scene = bestpick.Scene.load(scene)
    if not scene.camera_pose_given:
        raise bestpick.InputError(
            "pick: --lift-along up: the scene gives no camera.world_from_camera, so its up is unknown"
        )
    return _approach_in_camera(scene, [0.0, 0.0, 1.0])


def _approach_in_camera(scene, axis):
    """The approach axis in the camera frame: the optical axis for 'view', else a world direction turned by the
    scene's camera pose (camera.world_from_camera). `scene` is a Scene or the path of a scene file."""
    import numpy as np

    if axis == "view":
        return [0.0, 0.0, 1.0]
    if not isinstance(scene, bestpick.Scene):
        scene = bestpick.Scene.load(scene)
    world_from_camera = np.asarray(scene.camera.world_from_left)
    return list(world_from_camera[:3, :3].T @ np.asarray(axis, dtype=float))


# Option values. Every number the command line takes is checked against a documented range as argparse reads it,
# so that a bad one is named as its option with what was expected (argparse prefixes "argument --flag: "), before
# any work and before the core sees a value it cannot hold (an int beyond 32 bits, a thread count that crashes).


def _allowed(low, high, zero):
    """'in 1..8', or '0 (automatic) or 1..8' when 0 has a meaning of its own."""
    return f"0 ({zero}) or {low}..{high}" if zero else f"in {low}..{high}"


def _integer(low, high, zero=None):
    """An argparse type: an integer in low..high; `zero` says what 0 means when it is allowed below `low`."""

    def parse(text):
        try:
            value = int(text)
        except ValueError:
            value = None
        if value is None or not (low <= value <= high or (zero and value == 0)):
            raise argparse.ArgumentTypeError(f"expected an integer {_allowed(low, high, zero)}, got '{text}'")
        return value

    return parse


def _real(low, high, zero=None):
    """An argparse type: a finite number in low..high; `zero` says what 0 means when it is allowed below `low`."""

    def parse(text):
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not (low <= value <= high or (zero and value == 0)):
            raise argparse.ArgumentTypeError(
                f"expected a number {_allowed(f'{low:g}', f'{high:g}', zero)}, got '{text}'"
            )
        return value

    return parse


def _length(low, high, zero=None):
    """An argparse type: a length like 3mm (metres without a unit) in low..high, themselves lengths like 0.1mm."""
    lo, hi = parse_length(low), parse_length(high)

    def parse(text):
        try:
            value = parse_length(text)
        except bestpick.InputError as e:  # not a length: say what one looks like
            raise argparse.ArgumentTypeError(str(e)) from None
        if not (lo <= value <= hi or (zero and value == 0)):
            raise argparse.ArgumentTypeError(f"expected a length {_allowed(low, high, zero)}, got '{text}'")
        return value

    return parse


def _length_or_auto(low, high):
    """An argparse type: "auto" or a length in low..high."""
    length = _length(low, high)

    def parse(text):
        return "auto" if text == "auto" else length(text)

    return parse


def _lengths(count, low, high):
    """An argparse type: `count` comma-separated lengths, each in low..high."""
    one = _length(low, high)

    def parse(text):
        words = str(text).split(",")
        if len(words) != count:
            raise argparse.ArgumentTypeError(f"expected {count} comma-separated lengths, got '{text}'")
        return tuple(one(word) for word in words)

    return parse


def _unit(text):
    """An argparse type: a length unit the core knows (m, cm, mm, inch)."""
    try:
        bestpick.unit_scale(text)
    except bestpick.InputError:
        raise argparse.ArgumentTypeError(f"expected one of m, cm, mm, inch, got '{text}'") from None
    return text


def _levels(text):
    """An argparse type: clearance levels 1, 2 or 3, ascending, comma-separated."""
    try:
        levels = tuple(int(x) for x in str(text).split(","))
    except ValueError:
        levels = ()
    if not levels or any(not 1 <= x <= 3 for x in levels) or list(levels) != sorted(set(levels)):
        raise argparse.ArgumentTypeError(f"expected ascending levels of 1, 2 and 3 like 1,2,3, got '{text}'")
    return levels


#: The most threads a command may ask for (--threads): far beyond any machine's cores, far below what crashes.
MAX_THREADS = 1024
#: The largest grasp grid generate runs (samples): the core refuses a larger one before its sweep.
SAMPLE_BUDGET = bestpick.MAX_GRID_SAMPLES
#: The most of anything counted that a command takes (--eta, --top, --max).
MAX_COUNT = 1_000_000
#: The most candidates a scene may have (the scene reader's limit): the sweep's time grows with the square of the
#: count (the demo pile's part, eta 120: 0.4 s for 100 candidates, 11 s for 500, 41 s for 1000).
MAX_CANDIDATES = bestpick.MAX_CANDIDATES
#: The largest random seed (synth): what every random generator of the pile takes.
MAX_SEED = 2**32 - 1

# The types of the options several commands share.
_THREADS = _integer(1, MAX_THREADS, zero="all cores")
_THREADS_HELP = f"threads, 1..{MAX_THREADS} (default 0: all cores)"
_STEP = _length("0.1mm", "1m")
_ETA_COUNT = _integer(1, MAX_COUNT, zero="all")


def _ETA(text):
    """An argparse type for --eta: 'auto' (by the sweep budget), 0 (all) or a count; the core's eta ('auto',
    None for all, or the count)."""
    if str(text).strip().lower() == "auto":
        return "auto"
    try:
        return _ETA_COUNT(text) or None
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(
            f"expected auto, 0 (all) or an integer in 1..{MAX_COUNT}, got '{text}'"
        ) from None


#: The largest --sweep-budget [s] (the core's PickOptions::kMaxSweepBudget, which refuses more).
MAX_SWEEP_BUDGET = 10.0


def _duration(text):
    """An argparse type for --sweep-budget: a time like 20ms, 0.5s or 0.02 (seconds), in (0, 10 s]."""
    words = str(text).strip().lower()
    scale = 1e-3 if words.endswith("ms") else 1.0
    number = words[:-2] if words.endswith("ms") else words[:-1] if words.endswith("s") else words
    try:
        value = float(number) * scale
    except ValueError:
        value = math.nan
    if not 0 < value <= MAX_SWEEP_BUDGET:
        raise argparse.ArgumentTypeError(f"expected a time in (0, 10s] like 20ms or 0.5s, got '{text}'")
    return value


_SEED = _integer(0, MAX_SEED)


# The options several commands share, each declared once.


def _add_unit(parser, of="the part file"):
    parser.add_argument("--unit", type=_unit, default="m", help=f"unit of {of}: m, cm, mm or inch (default m)")


def _add_gripper(parser):
    parser.add_argument("--gripper", help="gripper JSON (default: the built-in default gripper)")


def _load_gripper(args):
    """The gripper of --gripper, or None for the built-in default one."""
    return bestpick.Gripper.load(args.gripper) if args.gripper else None


def _add_threads(parser):
    """--threads; main() sets the core's thread count from it before the command runs."""
    parser.add_argument("--threads", type=_THREADS, default=0, help=_THREADS_HELP)


def _add_sweep(parser, grasps="top grasps", eta="auto"):
    """The clear-pick sweep's --eta ('auto', None for 0 = all, or a count), --sweep-budget and --clearance."""
    if eta == "auto":
        parser.add_argument(
            "--eta",
            type=_ETA,
            default="auto",
            help=f"{grasps} per candidate: auto (default: every grasp when the sweep fits --sweep-budget, else the "
            f"best that fit it), 0 (all) or 1..{MAX_COUNT:,}",
        )
        parser.add_argument(
            "--sweep-budget",
            type=_duration,
            default=bestpick.DEFAULT_SWEEP_BUDGET,
            help="with --eta auto: the sweep's budget, counted in pick checks (not a clock, so the picks are the "
            f"same on any machine) at {bestpick.SWEEP_CHECKS_PER_SECOND:,.0f} a second (default "
            f"{1000 * bestpick.DEFAULT_SWEEP_BUDGET:g}ms, at most 10s)",
        )
    else:
        parser.add_argument(
            "--eta", type=_ETA, default=eta, help=f"{grasps} per candidate, 0 (all) or 1..{MAX_COUNT:,} (default {eta})"
        )
    parser.add_argument(
        "--clearance", type=_levels, default="1,2,3", help="clearance levels of 1, 2 and 3, ascending (default 1,2,3)"
    )


def _print_funnel(funnel, out=sys.stdout):
    """The funnel of Table 4.2 of the paper."""
    total = max(funnel["samples"], 1)
    rows = [
        ("grasp samples", funnel["samples"]),
        ("feasible", funnel["feasible"]),
        ("stable and feasible", funnel["stable"]),
        ("robust", funnel["robust"]),
    ]
    print(f"{'':22}{'count':>10}{'%':>9}", file=out)
    for name, count in rows:
        print(f"{name:22}{count:>10}{100.0 * count / total:>8.1f}%", file=out)


def _print_wireframe_report(lines, out=sys.stdout):
    for line in lines:
        print(f"wire-frame: {line}", file=out)


def _print_coverage(coverage, out=sys.stdout):
    """How much of the part the robust set reaches, and the regions it does not."""
    if coverage is None:
        return
    print(
        f"coverage: {100 * coverage['covered_fraction']:.0f}% of the surface lies within "
        f"{1000 * coverage['distance']:.1f} mm of a robust grasp's grip ({coverage['grasps']} grasps)",
        file=out,
    )
    for region in coverage["uncovered"][:5]:
        lo, hi = region["bounds"]
        box = " x ".join(f"[{1000 * a:.0f}, {1000 * b:.0f}]" for a, b in zip(lo, hi))
        centre = ", ".join(f"{1000 * c:.0f}" for c in region["center"])
        print(
            f"  no grasp: {100 * region['area_fraction']:.0f}% of the surface around [{centre}] mm "
            f"(x, y, z within {box} mm)",
            file=out,
        )


def _print_resting_poses(poses, out=sys.stdout, limit=8):
    """The resting poses on a plane and what a gripper from above can pick in each."""
    if not poses:
        return
    print(
        "resting poses on a plane (quasi-static), and the robust grasps usable from above (approach within 45° "
        "of vertical, clear of the plane):",
        file=out,
    )
    print(f"  {'pose':>4} {'probability':>12}  {'lies on (part frame)':<24}{'pickable':>9}{'best Q':>9}", file=out)
    shown = poses[:limit]
    for i, pose in enumerate(shown):
        down = "[" + ", ".join(f"{x:+.2f}" for x in pose["down"]) + "]"
        best = f"{pose['best_Q']:.4f}" if pose["pickable"] else "-"
        print(f"  {i:>4} {100 * pose['probability']:>11.1f}%  {down:<24}{pose['pickable']:>9}{best:>9}", file=out)
    rest = poses[limit:]
    if rest:
        print(f"  ({len(rest)} more poses, {100 * sum(p['probability'] for p in rest):.1f}% in all)", file=out)


def _explain_no_robust_grasps(grasps, out=sys.stdout):
    f = grasps.funnel
    if f["robust"]:
        return
    if f["stable"] == 0:
        reason = "no feasible grasp is stable (force-closed): try a larger --epsilon or --mu, or --contact-model pad"
    else:
        reason = (
            "no stable grasp has all 26 grid neighbours feasible and stable: try a finer --step or "
            "--angle-step, or --contact-model pad"
        )
    print(f"0 robust grasps: {reason}", file=out)


def _format_length(metres):
    """A range end as the CLI writes lengths: 0, 0.1mm, 100mm, 1m."""
    if metres == 0:
        return "0"
    return f"{metres:g}m" if metres >= 1 else f"{1000 * metres:g}mm"


def _parameter_type(parameter):
    """The argparse type of a generation parameter (bestpick.GenerateOptions.parameters()): its kind and range."""
    zero = parameter["zero_means"] or None
    low, high = parameter["low"], parameter["high"]
    if parameter["kind"] == "length":
        return _length(_format_length(low), _format_length(high), zero)
    if parameter["kind"] == "integer":
        return _integer(int(low), int(high), zero)
    return _real(low, high, zero)


def _add_generation_options(parser, defaults=None, title=None, notes=None):
    """Every generation parameter as an option (--step, --edges, ...), made from the one description of the core
    (bestpick.GenerateOptions.parameters()): its range, its default (unless `defaults` overrides it) and its help,
    with `notes` appended by name."""
    group = parser.add_argument_group(title) if title else parser
    for parameter in bestpick.GenerateOptions.parameters():
        name = parameter["name"]
        default = (defaults or {}).get(name, parameter["default"])
        flag = "--" + parameter["keyword"].replace("_", "-")
        note = f"; {notes[name]}" if notes and name in notes else ""
        if parameter["kind"] == "choice":
            group.add_argument(
                flag,
                default=default,
                choices=parameter["choices"],
                help=f"{parameter['help']} (default {default}){note}",
            )
            continue
        if parameter["kind"] == "length":
            low, high, shown = (_format_length(x) for x in (parameter["low"], parameter["high"], default))
        else:
            low, high, shown = (f"{x:g}" for x in (parameter["low"], parameter["high"], default))
        if default == 0 and parameter["zero_means"]:
            shown += f": {parameter['zero_means']}"
        group.add_argument(
            flag,
            type=_parameter_type(parameter),
            default=default,
            help=f"{parameter['help']}, {low}..{high} (default {shown}){note}",
        )


def _generation_options(args):
    """The GenerateOptions of the command line (each parameter range-checked as argparse read it)."""
    return bestpick.GenerateOptions(
        **{p["name"]: getattr(args, p["keyword"]) for p in bestpick.GenerateOptions.parameters()}
    )


def cmd_generate(args):
    options = _generation_options(args)
    part = bestpick.Mesh.load(args.part, unit=args.unit)
    wireframe = bestpick.Wireframe.load(args.wireframe) if args.wireframe else None
    gripper = _load_gripper(args) or bestpick.Gripper.default()
    start = time.perf_counter()
    try:
        grasps = bestpick.generate_grasps(part=part, wireframe=wireframe, gripper=gripper, options=options)
    except bestpick.InputError as e:  # what is left is about the part and its grasps: name the part's file
        grid = " (--step, --angle-step)" if str(e).startswith("the grid would have") else ""
        raise bestpick.InputError(f"{args.part}: {e}{grid}") from None
    seconds = time.perf_counter() - start
    record_part_file(grasps, args.part, args.unit)
    grasps.save(args.output)
    analysis = grasps.analysis
    for action in analysis["preparation"]:
        print(f"repaired: {action}")
    _print_wireframe_report(analysis["wireframe"])
    p = grasps.parameters
    print(
        f"part {args.part}: r_avg {1000 * p['r_avg']:.2f} mm, grid n_theta {p['n_theta']} x n_phi {p['n_phi']}, "
        f"step {1000 * p['step']:g} mm, {p['contact_model']} contacts"
    )
    _print_funnel(grasps.funnel)
    _explain_no_robust_grasps(grasps)
    samples = max(grasps.funnel["samples"], 1)
    print(f"time: {seconds:.2f} s ({1e6 * seconds / samples:.0f} us per sample, {bestpick.get_num_threads()} threads)")
    _print_coverage(analysis["coverage"])
    _print_resting_poses(analysis["resting_poses"])
    print(f"wrote {args.output} ({len(grasps)} robust grasps)")
    return 0


def cmd_evaluate(args):
    part = bestpick.Mesh.load(args.part, unit=args.unit)
    gripper = _load_gripper(args) or bestpick.Gripper.default()
    names, poses = bestpick.load_grasp_poses(args.grasps)
    if args.reference:
        reference = bestpick.GraspSet.load(args.reference)
        result = bestpick.evaluate_grasps(part=part, gripper=gripper, poses=poses, names=names, reference=reference)
    else:
        result = bestpick.evaluate_grasps(
            part=part, gripper=gripper, poses=poses, names=names, options=_generation_options(args)
        )
        print("(no --reference: Q is normalised over these grasps only)")
    record_part_file(result, args.part, args.unit)
    print(f"{'grasp':42}{'feasible':>9}{'q':>11}{'r':>11}{'Q':>9}")
    for name, feasible, q, r, Q in zip(result.names, result.feasible, result.q, result.r, result.Q):
        q_text = f"{q:.5f}" if q > 0 else "x"
        Q_text = f"{Q:.4f}" if Q >= 0 else "x"
        print(f"{name:42}{'yes' if feasible else 'no':>9}{q_text:>11}{r:>11.1f}{Q_text:>9}")
    if args.output:
        result.save(args.output)
        print(f"wrote {args.output}")
    return 0


def cmd_skeleton(args):
    step = args.step
    part = bestpick.Mesh.load(args.part, unit=args.unit)
    try:
        wireframe, _, description = bestpick.auto_wireframe(
            mesh=part, method=args.method, step=step, segments=args.segments
        )
    except bestpick.InputError as e:
        raise bestpick.InputError(f"{args.part}: {e}") from None
    wireframe.save(args.output)
    for line in description:
        print(f"wire-frame: {line}")
    print(f"wrote {args.output}: {len(wireframe)} segments, {1000 * wireframe.total_length:.1f} mm in all")
    for i, (a, b) in enumerate(zip(wireframe.a, wireframe.b)):
        fa = ", ".join(f"{1000 * x:.1f}" for x in a)
        fb = ", ".join(f"{1000 * x:.1f}" for x in b)
        print(f"  {i}: [{fa}] -> [{fb}] mm")
    return 0


def cmd_example_part(args):
    """A typical bin-picking part generated in code, written as a mesh."""
    if args.list:
        for name in bestpick.example_part_names():
            print(f"{name:12} {bestpick.example_part_description(name)}")
        return 0
    if not args.name or not args.output:
        raise bestpick.InputError("example-part: give a NAME and -o FILE, or --list")
    mesh = bestpick.example_part(args.name)
    mesh.save(args.output)
    print(f"wrote {args.output}: {bestpick.example_part_description(args.name)} ({mesh.num_faces} triangles, metres)")
    return 0


def cmd_show_grasps(args):
    from bestpick.plots import show_grasps

    grasps = bestpick.GraspSet.load(args.grasps)
    part = load_recorded_part(grasps, args.part, args.unit, source=args.grasps)
    wireframe = bestpick.Wireframe.load(args.wireframe) if args.wireframe else None
    out = show_grasps(
        grasps,
        part,
        wireframe=wireframe,
        output=args.output,
        max_grasps=args.max,
        progress=getattr(args, "progress", None),
    )
    print(f"wrote {out} ({len(grasps) if args.max is None else min(args.max, len(grasps))} grasps)")
    return 0


def cmd_demo(args):
    """The whole pipeline on the shipped data (bestpick.demo.run_demo), printed once it has run."""
    demo = run_demo(args.output)
    _print_info(mesh_info(demo.part, demo.part_path, "m"))
    print(f"wire-frame:     {len(demo.wireframe)} segments, {1000 * demo.wireframe.total_length:.1f} mm in all")
    print(f"gripper:        {demo.gripper!r}")

    grasps = demo.grasps
    print("\noffline: the ranked robust grasp set (step 3 mm, epsilon 3 mm, 3x3x3 stencil, gamma 2)")
    if demo.cached:
        print(f"cached:         {demo.grasps_path} ({len(grasps)} robust grasps, same part and gripper)")
    else:
        _print_funnel(grasps.funnel)
        print(
            f"time: {demo.generation_seconds:.2f} s on {bestpick.get_num_threads()} threads; best Q {grasps.Q[0]:.4f}"
        )
    nominal = demo.nominal
    stable = int(((nominal.q > 0) & nominal.feasible).sum())
    print(
        f"nominal grasps: {stable} of {len(nominal)} stable, {int(nominal.robust.sum())} robust (Q -1 if not), "
        f"best Q {max(nominal.Q):.4f} (generated set: {len(grasps)} robust grasps, best Q {grasps.Q[0]:.4f})"
    )

    picks, scene = demo.cycle.picks, demo.cycle.scene
    print(
        f"\nonline: one cycle on the demo pile ({demo.scene_path.parent.name}: 13 con-rods, 3 candidates, "
        f"eta auto: {_swept(picks)}, clearance levels 1-3)"
    )
    print(
        f"{len(picks['Q'])} clear picks ({picks['checks']} pick checks); per candidate: "
        + ", ".join(f"{c.id}: {picks['clear_per_candidate'][i]}" for i, c in enumerate(scene.candidates))
    )
    for rank in range(min(3, len(picks["Q"]))):
        print(
            f"  #{rank + 1}: candidate {scene.candidates[picks['candidate'][rank]].id}, grasp "
            f"{picks['grasp'][rank]}, Q {picks['Q'][rank]:.4f}, clear up to level "
            f"{picks['clearance_level'][rank]}"
        )
    _print_stages(demo.cycle.stages, demo.cycle_seconds)
    *written, last = [demo.grasps_path] + demo.results
    print(f"\nwrote {', '.join(map(str, written))} and {last}")
    if demo.skipped:
        print(
            f"pictures skipped ({' and '.join(p.name for p in demo.skipped)}): no matplotlib; "
            f"{PICTURES_HINT} to draw them"
        )
    return 0


def cmd_synth(args):
    """A simulated pile, its rendered views and candidates: the online stage's input (scene.json)."""
    import math
    import shlex

    from bestpick.synth import synthesize

    bin_ = bestpick.Bin()
    if args.bin:
        inner_x, inner_y, height = args.bin
        bin_ = bestpick.Bin(inner_x=inner_x, inner_y=inner_y, wall_height=height)
    out = Path(args.output)
    # The command that made the files, without the output folder: the same command gives the same files anywhere.
    words, skip = [], False
    for word in args.argv:
        if skip or word in ("-o", "--output") or word.startswith(("-o=", "--output=")):
            skip = word in ("-o", "--output") and not skip
            continue
        words.append(word)
    command = "bestpick " + " ".join(shlex.quote(w) for w in words)
    start = time.perf_counter()
    result = synthesize(
        args.part,
        out,
        parts=args.parts,
        candidates=args.candidates,
        seed=args.seed,
        unit=args.unit,
        bin=bin_,
        height=args.height,
        sigma_translation=args.pose_noise_translation,
        sigma_rotation=math.radians(args.pose_noise_rotation),
        command=command,
        log=print,
        progress=getattr(args, "progress", None),
    )
    total = time.perf_counter() - start
    for candidate in result.scene.candidates:
        print(f"candidate {candidate.id}: part {candidate.part_index}, {100 * candidate.visible_fraction:.0f}% visible")
    print(f"total: {total:.1f} s; wrote {out / 'scene.json'} and the files it names")
    return 0


def _pile_options(args):
    return bestpick.PileOptions(
        downsample=args.downsample,
        fill_method=args.fill,
        b_init_depth=args.b_init_depth,
        stereo_level=args.stereo_level,
        stereo_refine=args.stereo_refine == "on",
    )


def _choice_or_integer(words, low, high, what):
    """An argparse type: one of `words` (a dict word -> value) or an integer in low..high."""

    def parse(text):
        if str(text) in words:
            return words[str(text)]
        try:
            value = int(text)
        except ValueError:
            value = None
        if value is None or not low <= value <= high:
            names = ", ".join(words)
            raise argparse.ArgumentTypeError(f"expected {names} or {what} {low}..{high}, got '{text}'")
        return value

    return parse


def _add_grid_options(p, fill=True):
    """The pile model's grid: its step and the stereo pyramid level (and the fill's options)."""
    p.add_argument(
        "--downsample",
        type=_choice_or_integer({"auto": 0}, 1, 64, "a grid step"),
        default="auto",
        help="grid step in pixels, auto or 1..64 (default auto: cells of about 5 mm at the map's typical "
        "depth, 4 on a 640 x 480 map 1 m away)",
    )
    p.add_argument(
        "--stereo-level",
        type=_choice_or_integer({"full": 0, "auto": -1}, 0, 4, "a pyramid level"),
        default="full",
        help="image pyramid level SGBM runs on: full (default), auto (the grid's: 320 x 240 for a 640 x "
        "480 pair at step 4; 5x faster SGBM) or 0..4",
    )
    p.add_argument(
        "--stereo-refine",
        choices=["on", "off"],
        default="on",
        help="on a pyramid level, refine its disparity at full resolution (default on; off: the level's "
        "own disparity, whose rims bleed)",
    )
    if fill:
        p.add_argument("--fill", default="fast", choices=["fast", "paper"], help="hole fill solver (default fast)")
        p.add_argument(
            "--b-init-depth",
            type=_length("1cm", "100m", zero="the nearest valid depth"),
            default="0",
            help="depth the fill assumes at the border, 1cm..100m (default 0: the nearest valid depth)",
        )


def _print_stages(stages, total, out=sys.stdout):
    print("stage                      time", file=out)
    for stage, seconds in stages:
        print(f"  {stage:<24} {1000 * seconds:8.1f} ms", file=out)
    print(f"  {'total':<24} {1000 * total:8.1f} ms", file=out)


def cmd_pile(args):
    """The pile model of one cycle (Procedure 2), written as a mesh for a viewer."""
    if bool(args.scene) == bool(args.depth):
        raise bestpick.InputError("pile: give --scene, or --depth with --camera")
    if not args.output and not args.png:
        raise bestpick.InputError("pile: give -o/--output (the mesh), --png (its picture) or both")
    options = _pile_options(args)
    start = time.perf_counter()
    if args.scene:
        pile = bestpick.PileModel.from_scene(args.scene, options)
        source = args.scene
    else:
        if not args.camera:
            raise bestpick.InputError("pile: --depth needs --camera (a BOP camera file)")
        K, metres_per_count = bestpick.load_bop_camera(args.camera, args.image_id or "")
        pile = bestpick.PileModel.from_depth_counts(
            bestpick.read_depth_png(args.depth), metres_per_count, K, options=options
        )
        source = args.depth
    total = time.perf_counter() - start
    depth = pile.surface_depth
    print(
        f"pile model of {source}: {depth.shape[1]} x {depth.shape[0]} grid, "
        f"{100 * pile.filled_fraction:.0f}% filled, {pile.num_instances} part instances, "
        f"bin: {'yes' if pile.has_bin else 'no'}"
    )
    _print_stages(pile.stage_times, total)
    wrote = []
    # Every file asked for or none.
    with StagedOutputs() as outputs:
        if args.output:
            mesh = pile.mesh()
            mesh.save(str(outputs.path(args.output)))
            wrote.append(f"{args.output} ({mesh.num_faces} triangles, camera frame)")
        if args.png:
            from bestpick.plots import show_pile

            show_pile(pile, output=outputs.path(args.png))
            wrote.append(f"{args.png} (the grid's depth, filled holes tinted magenta)")
    print("wrote " + " and ".join(wrote))
    return 0


#: The BOP ids of scenes and images: 6 digits in the folder and file names.
_BOP_ID = _integer(0, 999999)
#: The options of a BOP view that only mean something with a dataset (pick takes them with --bop).
_BOP_OPTIONS = ("view", "obj_id", "part", "sensor", "estimates", "ground_truth", "min_score", "min_visible")


def _add_bop_view(parser, top_flag):
    """The options of one view of a BOP dataset and of its candidates (scene from-bop, pick --bop); --scene and the
    dataset's own option are the command's."""
    parser.add_argument("--view", type=_BOP_ID, metavar="V", help="the image id V of the view, 0..999999")
    parser.add_argument(
        "--obj-id",
        type=_integer(0, 2**31 - 1),
        metavar="K",
        help="the BOP object id K, 0..2147483647, whose instances are the candidates",
    )
    parser.add_argument("--part", metavar="MESH", help="the object's mesh (BOP: models/obj_<K, 6 digits>.ply)")
    parser.add_argument(
        "--unit", type=_unit, default="mm", help="unit of --part: m, cm, mm or inch (default mm, as BOP's models)"
    )
    parser.add_argument(
        "--sensor",
        metavar="NAME",
        help="the sensor of a multi-sensor dataset: scene_camera_NAME.json, depth_NAME/, ... (e.g. "
        "photoneo; default: the single-sensor names)",
    )
    source = parser.add_mutually_exclusive_group()
    source.add_argument(
        "--estimates",
        metavar="CSV",
        help="a BOP results CSV (scene_id,im_id,obj_id,score,R,t,time): its estimates of K in this "
        "view are the candidates, best score first",
    )
    source.add_argument(
        "--ground-truth",
        action="store_true",
        help="the candidates are the ground truth's instances of K (scene_gt.json), most visible first (the default)",
    )
    parser.add_argument(
        "--min-score",
        type=_real(-1e300, 1e300),
        metavar="S",
        help="with --estimates: keep the estimates of at least this score (default: all)",
    )
    parser.add_argument(
        "--min-visible",
        type=_real(0, 1),
        metavar="F",
        help=f"with the ground truth: keep the instances with visib_fract (scene_gt_info.json) at "
        f"least this, 0..1 (default {bestpick.io.BOP_MIN_VISIBLE:g})",
    )
    parser.add_argument(
        top_flag,
        dest="top_candidates",
        type=_integer(1, MAX_CANDIDATES, zero="all"),
        default=0,
        metavar="C",
        help=f"keep the best C candidates, 1..{MAX_CANDIDATES} (default 0: all that pass)",
    )


def _bop_scene(args, dataset):
    """The Scene of the BOP view the arguments name (scene from-bop, pick --bop), and a line that says what was
    taken."""
    command = "pick --bop" if args.command == "pick" else "scene from-bop"
    missing = [
        flag
        for flag, value in (("--view", args.view), ("--obj-id", args.obj_id), ("--part", args.part))
        if value is None
    ]
    if missing:
        raise bestpick.InputError(f"{command}: give {', '.join(missing)} (the view, the object and its mesh)")
    scene_id = args.scene
    if isinstance(scene_id, str):  # pick's --scene, a file path without --bop
        scene_id = _BOP_ID(scene_id) if re.fullmatch(r"\d+", scene_id) else None
        if scene_id is None:
            raise bestpick.InputError(f"{command}: --scene {args.scene}: expected the BOP scene id, 0..999999")
    if args.estimates is None and args.min_score is not None:
        raise bestpick.InputError(f"{command}: --min-score needs --estimates (a results CSV)")
    if args.estimates is not None and args.min_visible is not None:
        raise bestpick.InputError(f"{command}: --min-visible is for the ground truth, not --estimates")
    min_visible = bestpick.io.BOP_MIN_VISIBLE if args.min_visible is None else args.min_visible
    scene = bestpick.scene_from_bop(
        dataset,
        scene_id,
        args.view,
        args.obj_id,
        args.part,
        sensor=args.sensor or "",
        unit=args.unit,
        estimates=args.estimates,
        min_score=args.min_score,
        min_visible=min_visible,
        top=args.top_candidates,
    )
    record = json.loads(scene.generator_json)["bop"]
    if record["source"] == "estimates":
        source = f"estimates of {args.estimates}"
        passed = f"{record['passed']} with score >= {args.min_score:g}" if args.min_score is not None else None
    else:
        source = "the ground truth"
        passed = f"{record['passed']} with visib_fract >= {min_visible:g}" if min_visible > 0 else None
    counts = ", ".join(
        text for text in (f"{record['instances']} of obj_id {args.obj_id}", passed, f"{record['kept']} kept") if text
    )
    sensor = f" ({args.sensor})" if args.sensor else ""
    camera = scene.camera.intrinsics
    colour = f"colour image {Path(scene.color_path).parent.name}/" if scene.color_path else "no colour image"
    summary = (
        f"BOP scene {scene_id}, view {args.view}{sensor} of {record['dataset']}: {source}, {counts}; "
        f"{camera.width} x {camera.height} depth map, {1000 * scene.depth_metres_per_count:g} mm per count, "
        f"{colour}"
    )
    return scene, summary


def _print_bop_candidates(scene, out=sys.stdout, limit=20):
    """The candidates of a BOP scene: id, visib_fract (ground truth) and position."""
    print("   id  visib_fract  position in the camera frame [mm]", file=out)
    for c in scene.candidates[:limit]:
        visible = "" if math.isnan(c.visible_fraction) else f"{c.visible_fraction:.3f}"
        x, y, z = (1000 * c.camera_from_part[:3, 3]).tolist()
        print(f" {c.id:4d}  {visible:>11}  ({x:.1f}, {y:.1f}, {z:.1f})", file=out)
    if len(scene.candidates) > limit:
        print(f" and {len(scene.candidates) - limit} more", file=out)


def _command_line(args):
    """The command as typed, for the scene's provenance."""
    import shlex

    return "bestpick " + " ".join(shlex.quote(word) for word in args.argv)


def cmd_scene_from_bop(args):
    """A scene file of one view of a BOP dataset, its candidates from the ground truth or a pose estimator."""
    scene, summary = _bop_scene(args, args.dataset)
    generator = json.loads(scene.generator_json)
    scene.generator_json = json.dumps({"command": _command_line(args), **generator})
    print(summary)
    _print_bop_candidates(scene)
    scene.save(args.output)
    print(f"wrote {args.output} (image and part paths absolute)")
    return 0


def cmd_pick(args):
    """One cycle: the pile model of a scene and the clear picks of a grasp set on its candidates."""
    out = Path(args.output)
    gripper = _load_gripper(args)
    start = time.perf_counter()
    scene_source, recorded = args.scene, None
    if args.bop is not None:
        scene_source, summary = _bop_scene(args, args.bop)
        record = json.loads(scene_source.generator_json)["bop"]
        folder = Path(record["dataset"]) / f"{record['scene']:06d}"
        recorded = f"BOP {folder}, view {record['view']}, obj_id {record['obj_id']}, {record['source']}"
        print(summary)
    else:
        given = [name for name in _BOP_OPTIONS if getattr(args, name) is not None and getattr(args, name) is not False]
        if given or args.top_candidates:
            flag = "--" + (given[0] if given else "top_candidates").replace("_", "-")
            raise bestpick.InputError(f"pick: {flag} is an option of a BOP dataset: give --bop DIR too")
    cone = {}
    if args.approach_cone is not None:
        cone = {
            "approach_axis": _approach_in_camera(scene_source, args.approach_axis),
            "approach_half_angle": args.approach_cone,
        }
    cycle = bestpick.run_cycle(
        scene_source,
        args.grasps,
        gripper,
        eta=args.eta,
        sweep_budget=args.sweep_budget,
        clearance=args.clearance,
        check_hashes=not args.no_hash_check,
        pregrasp=args.pregrasp,
        lift=args.lift,
        lift_axis=_lift_axis(scene_source, args.lift_along) if args.lift else None,
        opening_margin=args.opening_margin,
        stop_short=args.stop_short,
        scene_path=recorded,
        pile_options=_pile_options(args),
        max_burial=args.max_burial,
        burial_tolerance=args.burial_tolerance,
        **cone,
    )
    total = time.perf_counter() - start
    picks, scene = cycle.picks, cycle.scene
    candidates = [{"id": c.id, "clear": int(picks["clear_per_candidate"][i])} for i, c in enumerate(scene.candidates)]
    if cone:
        reachable = ", ".join(
            f"{c.id}: {picks['reachable_per_candidate'][i]}" for i, c in enumerate(scene.candidates[:20])
        )
        print(
            f"approach within {math.degrees(args.approach_cone):g}deg of {args.approach_axis}: reachable grasps per "
            f"candidate {reachable} (eta counts the best reachable ones)"
        )
    for note in cycle.notes:
        print(f"note: {note}")
    n = len(picks["Q"])
    print(
        f"{n} clear picks on {len(scene.candidates)} candidates ({picks['checks']} pick checks); per candidate: "
        + _per_candidate(candidates)
    )
    burial = picks["burial_per_candidate"]
    print(
        "burial per candidate (covered share of the measured silhouette): "
        + _per_candidate([{"id": c.id, "clear": _share(burial[i])} for i, c in enumerate(scene.candidates)])
    )
    print(f"swept: {_swept(picks)} (eta {args.eta or 'all'})")
    for i, c in enumerate(scene.candidates):
        if picks["reason_per_candidate"][i]:
            print(f"candidate {c.id}: no pick: {picks['reason_per_candidate'][i]}")
    print(" rank  candidate  grasp        Q        q        r  level  burial  opening    stop")
    for rank in range(min(args.top, n)):
        print(
            f" {rank:4d}  {scene.candidates[picks['candidate'][rank]].id:9d}  {picks['grasp'][rank]:5d}  "
            f"{picks['Q'][rank]:7.4f}  {picks['q'][rank]:7.4f}  {picks['r'][rank]:7.1f}"
            f"  {picks['clearance_level'][rank]:5d}  {_share(burial[picks['candidate'][rank]]):>6}"
            f"  {1000 * picks['opening'][rank]:5.1f}mm  {1000 * picks['stop_short'][rank]:4.1f}mm"
        )
    _print_stages(cycle.stages, total)
    # Both files or neither: picks.json is renamed into place only once the picture is drawn.
    with StagedOutputs() as outputs:
        cycle.save(str(outputs.path(out)), extra_stages=[("total", total)])
        if args.png:
            from bestpick.plots import show_picks

            show_picks(scene, picks, gripper or bestpick.Gripper.default(), output=outputs.path(args.png))
    print(f"wrote {out}" + (f" and {args.png}" if args.png else ""))
    return 0


def _swept(picks):
    """What the sweep covered: 'every reachable grasp of each candidate' or 'the best 120 grasps of each candidate'."""
    if picks["whole_set"]:
        return "every reachable grasp of each candidate"
    return f"the best {picks['eta']} grasps of each candidate"


def _per_candidate(candidates, limit=20):
    """'0: 12, 1: 30, ...' for the first `limit` candidates, then how many more."""
    text = ", ".join(f"{c['id']}: {c['clear']}" for c in candidates[:limit])
    more = len(candidates) - limit
    return text + (f" and {more} more (all in the output file)" if more > 0 else "")


def _share(x):
    """A burial share as '0.12', or '-' when it cannot be judged (NaN: no measured pixel in the silhouette)."""
    return "-" if math.isnan(x) else f"{x:.2f}"


def _q_cell(best_q):
    """A best-Q cell of Table 4.7: n/a without a clear pick, x when the best one is unstable (Q = -1)."""
    if best_q is None:
        return "n/a"
    return "x" if best_q < 0 else f"{best_q:.3f}"


def cmd_compare(args):
    """The paper's comparison of the nominal set {N} and the generated set {G} on one pile (a row of Table 4.7)."""
    from bestpick.picking import compare_grasp_sets, write_json_atomic

    start = time.perf_counter()
    row = compare_grasp_sets(
        args.scene,
        args.grasps,
        args.nominal,
        _load_gripper(args),
        eta=args.eta,
        clearance=args.clearance,
        max_candidates=MAX_CANDIDATES,
    )
    total = time.perf_counter() - start
    print(
        f"{args.scene}: {row['candidates']} candidates; {{N}} all nominal grasps, {{G}} top "
        f"{args.eta if args.eta else 'all'} ({row['checks']['N']} + {row['checks']['G']} pick checks)"
    )
    print("clearance level    {N} clear picks  {N} best Q    {G} clear picks  {G} best Q")
    for n, g in zip(row["N"], row["G"]):
        print(
            f"{n['level']:15d}  {n['clear']:16d}  {_q_cell(n['best_Q']):>10}  {g['clear']:16d}  "
            f"{_q_cell(g['best_Q']):>10}"
        )
    cells = [f"{c['clear']} {_q_cell(c['best_Q'])}" for n, g in zip(row["N"], row["G"]) for c in (n, g)]
    print("Table 4.7 row (per level: {N} picks, Q; {G} picks, Q): " + " | ".join(cells))
    _print_stages(row["timing"], total)
    if args.output:
        row["timing"] = dict(row["timing"], total=total)
        print(f"wrote {write_json_atomic(row, args.output)}")
    return 0


def _catalog_row(part, result):
    """A line of the catalogue's summary: one part and gripper."""
    if result["status"] != "ok":
        error = result["error"]
        return f"{part['name']:<20} {result['gripper']:<12} failed ({error['kind']}): {error['message']}"
    coverage = (result["coverage"] or {}).get("covered_fraction")
    piles = result["piles"]
    pile_text = f"{piles['valid']}/{piles['candidates']}" if piles else "-"
    return (
        f"{part['name']:<20} {result['gripper']:<12} {'ok':<8}{result['robust_grasps']:>7}"
        f"{'-' if coverage is None else f'{100 * coverage:.0f} %':>9}{100 * result['resting_pickable']:>7.0f} %"
        f"{pile_text:>8}{result['pickability']:>13.2f}"
    )


def cmd_catalog(args):
    """Grasp sets and pickability of a catalogue of parts and grippers (bestpick.catalog), on Ray or in this
    process; the exit status says whether some failed (bestpick.catalog.report.EXIT_*)."""
    from bestpick import catalog

    engine = catalog.make_engine(address=args.address, num_cpus=args.cpus, sequential=args.sequential)
    if engine.kind == "sequential" and not args.sequential:
        print(
            f"Ray is not installed: the tasks run one after the other in this process ({catalog.INSTALL_HINT} "
            "to run them in parallel)"
        )
    piles = catalog.PileSettings(
        count=args.evaluate_piles, parts=args.pile_parts, candidates=args.pile_candidates, seed=args.pile_seed
    )
    bestpick.set_progress_handler(None)  # one bar over all the tasks, not one per step of each
    try:
        result = catalog.run_catalog(
            args.parts,
            args.output,
            grippers=args.gripper,
            unit=args.unit,
            options={p["name"]: getattr(args, p["keyword"]) for p in bestpick.GenerateOptions.parameters()},
            piles=piles,
            engine=engine,
            log=print,
        )
    finally:
        engine.close()
    document = result.document
    print(
        f"{'part':<20} {'gripper':<12} {'status':<8}{'grasps':>7}{'covered':>9}{'rests':>9}{'piles':>8}"
        f"{'pickability':>13}"
    )
    for part in document["parts"]:
        for row in part["results"]:
            print(_catalog_row(part, row))
    summary = document["summary"]
    out = result.output
    grasp_files = sum(r["grasps_file"] is not None for p in document["parts"] for r in p["results"])
    print(f"tasks: {len(result.ran)} run now, {result.kept} done before; {result.seconds:.1f} s")
    print(
        f"wrote {out / 'catalog.json'}, {out / 'CATALOG.md'}, {grasp_files} grasp sets in {out / 'grasps'} and "
        f"{len(result.thumbnails)} thumbnails"
    )
    for note in result.notes:
        print(note)
    failures = ", ".join(f"{n} {kind}" for kind, n in summary["failures"].items())
    print(
        f"{summary['ok']} of {summary['results']} results ok"
        + (f"; failed: {failures}" if failures else "")
        + f"; exit status {result.status}"
    )
    return result.status


def build_parser():
    parser = _OneLineParser(prog="bestpick", description="Grasp planning for randomized bin-picking.")
    parser.add_argument("--version", action="version", version=f"bestpick {bestpick.__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_OneLineParser)

    p = sub.add_parser("info", help="triangles, closedness, volume, centre of mass and extents of a mesh")
    p.add_argument("part", help="mesh file (STL, OBJ, PLY, OFF, ...)")
    _add_unit(p, of="the file")
    p.add_argument("--json", action="store_true", help="print the figures as JSON (SI units)")
    p.set_defaults(run=cmd_info)

    p = sub.add_parser("make-conrod", help="write the parametric demo con-rod and its wire-frame")
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.add_argument(
        "--style",
        choices=("filleted", "sharp"),
        default="filleted",
        help="filleted (default: rounded edges, blended bosses, draft; what data/conrod ships) or sharp "
        "(the first version's sharp-edged 2.5-D solid)",
    )
    p.set_defaults(run=cmd_make_conrod)

    p = sub.add_parser("generate", help="the ranked robust grasp set of a part (offline)")
    p.add_argument("--part", required=True, help="closed part mesh")
    _add_unit(p)
    p.add_argument("--wireframe", help="wire-frame JSON (default: chosen from the part's shape, as bestpick skeleton)")
    _add_gripper(p)
    # The CLI's one default of its own: pad contacts, as a real gripper touches (the library's is the paper's plane).
    _add_generation_options(
        p,
        defaults={"contact_model": "pad"},
        title="generation parameters",
        notes={"angle_step": f"with --step, the grid may hold at most {SAMPLE_BUDGET:,} samples"},
    )
    _add_threads(p)
    p.add_argument("-o", "--output", required=True, help="grasp set JSON to write")
    p.set_defaults(run=cmd_generate)

    p = sub.add_parser("evaluate", help="evaluate given grasps (e.g. the nominal set) like generated ones")
    p.add_argument("--part", required=True)
    _add_unit(p)
    _add_gripper(p)
    p.add_argument("--grasps", required=True, help="grasp pose file (format bestpick.grasp_poses)")
    p.add_argument(
        "--reference",
        help="generated grasp set of the same part and gripper: its parameters and normalisation are "
        "used, so Q compares with it (default: normalise over the given grasps)",
    )
    _add_generation_options(p, title="generation parameters (without --reference; with one, its own are used)")
    p.add_argument("-o", "--output", help="grasp set JSON to write")
    p.set_defaults(run=cmd_evaluate)

    p = sub.add_parser("skeleton", help="a wire-frame chosen from the part's shape (curve skeleton, plate, rings)")
    p.add_argument("part", help="part mesh (repaired first when it is not a closed solid)")
    _add_unit(p)
    p.add_argument(
        "--method",
        default="auto",
        choices=["auto", "curve", "plate", "ring"],
        help="auto (default: per solid from its shape), curve (mean curvature flow skeleton), plate (medial "
        "axis of a sheet's outline) or ring (chords around a rotational part)",
    )
    p.add_argument(
        "--segments",
        type=_integer(1, 200, zero="as the shape needs"),
        default=0,
        help="curve method: about this many segments per solid, 1..200 (default 0: as the shape needs)",
    )
    p.add_argument(
        "--step", type=_STEP, default="3mm", help="the grid step Δd: no segment is shorter, 0.1mm..1m (default 3mm)"
    )
    p.add_argument("-o", "--output", required=True, help="wire-frame JSON to write")
    p.set_defaults(run=cmd_skeleton)

    parts = "\n".join(
        f"  {name:12} {bestpick.example_part_description(name).removeprefix(name + ': ')}"
        for name in bestpick.example_part_names()
    )  # the name once, as its column says it
    p = sub.add_parser(
        "example-part",
        help="write a typical bin-picking part generated in code (brackets, gear, ...)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="parts:\n" + parts,
    )
    p.add_argument("name", nargs="?", help="part name (listed below, or by --list)")
    p.add_argument("--list", action="store_true", help="list the parts")
    p.add_argument("-o", "--output", help="mesh to write (.ply, .stl, .obj), in metres")
    p.set_defaults(run=cmd_example_part)

    p = sub.add_parser("show-grasps", help="draw a grasp set as T shapes on the part (Figure 4.1 of the paper)")
    p.add_argument("grasps", help="grasp set JSON")
    p.add_argument("-o", "--output", required=True, help="PNG to write")
    p.add_argument("--part", help="the part mesh (default: the file the grasp set records)")
    p.add_argument(
        "--unit", type=_unit, help="unit of --part: m, cm, mm or inch (default m, or the unit the grasp set records)"
    )
    p.add_argument("--wireframe", help="wire-frame JSON to draw too")
    p.add_argument("--max", type=_integer(1, MAX_COUNT), help=f"draw only the best MAX grasps, 1..{MAX_COUNT:,}")
    p.set_defaults(run=cmd_show_grasps)

    p = sub.add_parser("synth", help="a simulated pile of parts, its stereo pair, depth and candidates")
    p.add_argument("--part", required=True, help="closed part mesh")
    _add_unit(p)
    p.add_argument("--parts", type=_integer(1, 100), default=13, help="parts dropped into the bin, 1..100 (default 13)")
    p.add_argument(
        "--candidates",
        type=_integer(0, 100),
        default=3,
        help="most visible parts reported, 0..100 and at most --parts (default 3)",
    )
    p.add_argument(
        "--seed",
        type=_SEED,
        default=7,
        help=f"random seed, 0..{MAX_SEED}: the same seed gives the same files (default 7)",
    )
    p.add_argument(
        "--bin",
        type=_lengths(3, "1cm", "10m"),
        help="inner length, width and wall height, each 1cm..10m, e.g. 400mm,300mm,120mm (default)",
    )
    p.add_argument(
        "--height",
        type=_length("10cm", "10m"),
        default="1m",
        help="camera height above the bin floor, 10cm..10m (default 1m)",
    )
    p.add_argument(
        "--pose-noise-translation",
        type=_length("0", "100mm"),
        default="0",
        help="σ of the candidates' position noise per axis, 0..100mm (default 0)",
    )
    p.add_argument(
        "--pose-noise-rotation",
        type=_real(0, 180),
        default=0.0,
        help="σ of the candidates' rotation noise in degrees, 0..180 (default 0)",
    )
    _add_threads(p)
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.set_defaults(run=cmd_synth)

    p = sub.add_parser("pile", help="the pile model of one cycle from a scene, or from a depth PNG + camera file")
    p.add_argument("--scene", help="scene file (bestpick synth writes one)")
    p.add_argument("--depth", help="uint16 depth PNG (BOP style), instead of --scene")
    p.add_argument("--camera", help="BOP camera file of --depth (scene_camera.json or camera.json)")
    p.add_argument("--image-id", help="the entry of a per-image camera file (default: the lowest id)")
    _add_grid_options(p)
    _add_threads(p)
    p.add_argument("-o", "--output", help="mesh to write (.ply, .stl, .obj)")
    p.add_argument("--png", help="picture of the model's depth on its grid, the holes the fill made up tinted magenta")
    p.set_defaults(run=cmd_pile)

    p = sub.add_parser("scene", help="make a scene file from other formats")
    scene_sub = p.add_subparsers(dest="scene_command", metavar="from-bop", required=True, parser_class=_OneLineParser)
    p = scene_sub.add_parser(
        "from-bop",
        help="the scene of one view of a BOP dataset, its candidates from the "
        "ground truth or a pose estimator's results CSV",
    )
    p.add_argument(
        "--dataset", required=True, metavar="DIR", help="the BOP split folder holding the scene folders (e.g. ipd/test)"
    )
    p.add_argument(
        "--scene", required=True, type=_BOP_ID, metavar="N", help="the scene id N, 0..999999 (folder DIR/<N, 6 digits>)"
    )
    _add_bop_view(p, "--top")
    p.add_argument("-o", "--output", required=True, help="scene.json to write")
    p.set_defaults(run=cmd_scene_from_bop)

    p = sub.add_parser("pick", help="the clear picks of a grasp set on a scene's candidates, ranked")
    p.add_argument("--grasps", required=True, help="grasp set JSON of the scene's part (bestpick generate)")
    p.add_argument(
        "--scene",
        required=True,
        help=f"scene file (bestpick synth writes one), at most {MAX_CANDIDATES} candidates; with --bop, "
        "the BOP scene id N",
    )
    bop = p.add_argument_group("a view of a BOP dataset instead of a scene file (as scene from-bop)")
    bop.add_argument("--bop", metavar="DIR", help="the BOP split folder holding the scene folders (e.g. ipd/test)")
    _add_bop_view(bop, "--top-candidates")
    _add_gripper(p)
    _add_sweep(p)
    p.add_argument(
        "--top", type=_integer(0, MAX_COUNT), default=10, help=f"picks printed, 0..{MAX_COUNT:,} (default 10)"
    )
    p.add_argument(
        "--no-hash-check",
        action="store_true",
        help="use a grasp set made for another part or gripper (their content hashes differ): only when "
        "you know they have the same geometry",
    )
    p.add_argument(
        "--approach-cone",
        type=_approach_cone,
        default=None,
        help="keep only grasps approaching within this half-angle of --approach-axis, e.g. 60deg; eta "
        "then counts the best of those per candidate (default: no filter, the paper's top eta)",
    )
    p.add_argument(
        "--pregrasp",
        type=_length("0", "1m"),
        default="0",
        help="check a pre-grasp this far back along each grasp's approach like the grasp itself, and "
        "write it (camera_from_pregrasp), 0..1m (default 0: none)",
    )
    p.add_argument(
        "--lift",
        type=_length("0", "1m"),
        default="0",
        help="check a lift pose this far from each grasp (see --lift-along) like the grasp itself, and write it "
        "(camera_from_lift), 0..1m (default 0: none)",
    )
    p.add_argument(
        "--lift-along",
        choices=("approach", "up"),
        default="approach",
        help="the lift's direction: approach (default: back along the approach) or up (the world's +z; the scene "
        "must give world_from_camera)",
    )
    p.add_argument(
        "--opening-margin",
        type=_length("0", "100mm"),
        default="10mm",
        help="the opening written per pick is the width at the contacts plus this, at most the gripper's "
        "opening, 0..100mm (default 10mm)",
    )
    p.add_argument(
        "--stop-short",
        type=_length_or_auto("0", "50mm"),
        default="auto",
        help="how far the gripper may stop short of a grasp whose fingertips meet something at its pose, backed "
        "off along the approach while the contacts stay on the pads, 0..50mm or auto (default: the gripper's tip "
        "for a set of pad contacts, 0 for the plane's)",
    )
    p.add_argument(
        "--approach-axis",
        type=_approach_axis,
        default="view",
        help="the cone's axis: view (default: the camera's optical axis, into the bin) or x,y,z in the "
        "scene's world frame",
    )
    p.add_argument(
        "--max-burial",
        type=_real(0, 1),
        default=1.0,
        help="skip candidates whose burial (the share of their measured silhouette that something nearer "
        "the camera covers) exceeds this, 0..1 (default 1: none)",
    )
    p.add_argument(
        "--burial-tolerance",
        type=_length("0", "100mm"),
        default="5mm",
        help="how much nearer than the candidate a measurement must be to cover it, 0..100mm (default 5mm)",
    )
    p.add_argument(
        "--png",
        help="picture of the best picks over the left image (else images.color, else the depth map, colour-mapped)",
    )
    _add_grid_options(p)
    _add_threads(p)
    p.add_argument("-o", "--output", required=True, help="picks.json to write")
    p.set_defaults(run=cmd_pick)

    p = sub.add_parser("compare", help="nominal {N} against generated {G} grasps on one pile (a Table 4.7 row)")
    p.add_argument("--scene", required=True, help=f"scene file, at most {MAX_CANDIDATES} candidates")
    p.add_argument("--grasps", required=True, help="the generated grasp set {G} (bestpick generate)")
    p.add_argument(
        "--nominal",
        required=True,
        help="the nominal set {N}: a grasp set (bestpick evaluate) or a grasp pose file, evaluated here",
    )
    _add_gripper(p)
    _add_sweep(p, grasps="top grasps of {G}", eta=120)  # the paper's comparison: its top 120
    _add_threads(p)
    p.add_argument("-o", "--output", help="the row as JSON (optional)")
    p.set_defaults(run=cmd_compare)

    p = sub.add_parser(
        "catalog", help="grasp sets and pickability of many parts and grippers, as tasks on Ray or one after the other"
    )
    p.add_argument("parts", help="a folder of part meshes (.stl, .obj, .ply, ...), or a CSV of path,unit,name rows")
    p.add_argument(
        "-o",
        "--output",
        required=True,
        help="catalogue folder: catalog.json, CATALOG.md, grasps/, thumbnails/, timings.json and tasks/ "
        "(the kept results: a rerun does only what changed)",
    )
    p.add_argument(
        "--gripper",
        action="append",
        metavar="G",
        help="gripper JSON; repeat it for several (default: the built-in default gripper)",
    )
    _add_unit(p, of="the meshes (a CSV row may give its own)")
    _add_generation_options(p, defaults={"contact_model": "pad"}, title="generation parameters (as generate)")
    piles = p.add_argument_group("simulated piles (needs bestpick[sim])")
    piles.add_argument(
        "--evaluate-piles",
        type=_integer(0, 1000),
        default=0,
        metavar="N",
        help="simulated piles per part, 0..1000 (default 0: none); a pile's candidates are valid "
        "with a grasp clear of the bin and the other parts",
    )
    piles.add_argument(
        "--pile-parts", type=_integer(1, 200), default=25, help="parts dropped per pile, 1..200 (default 25)"
    )
    piles.add_argument(
        "--pile-candidates",
        type=_integer(1, 200),
        default=15,
        help="the last parts dropped that are candidates, 1..200 and at most --pile-parts (default 15)",
    )
    piles.add_argument("--pile-seed", type=_SEED, default=1, help="seed of the first pile (default 1)")
    engine = p.add_argument_group("where the tasks run (Ray: bestpick[cluster])")
    engine.add_argument(
        "--address",
        metavar="ADDR",
        help="join the Ray cluster at ray://HEAD:10001 (Ray Client), HEAD:6379 (from a node of the "
        "cluster) or auto (the one this machine is a node of); default: a local Ray instance",
    )
    engine.add_argument(
        "--cpus",
        type=_integer(1, MAX_THREADS),
        default=None,
        help="CPUs of the local Ray instance, one task each (default: all cores)",
    )
    engine.add_argument(
        "--sequential",
        action="store_true",
        help="run the tasks one after the other in this process, as without Ray (the same results)",
    )
    _add_threads(p)
    p.set_defaults(run=cmd_catalog)

    p = sub.add_parser(
        "data",
        help="the path of the data folder bestpick ships, or of a file in it (e.g. "
        '--scene "$(bestpick data demo_pile/scene.json)")',
    )
    p.add_argument(
        "name",
        nargs="?",
        metavar="NAME",
        help="a file of the folder, e.g. demo_pile/scene.json (default: the folder itself)",
    )
    p.add_argument("--list", action="store_true", help="list the folder's files (under NAME when given)")
    p.set_defaults(run=cmd_data)

    p = sub.add_parser("demo", help="run the demo on the data bestpick ships")
    p.add_argument("-o", "--output", default="bestpick-demo", help="folder for the results (default ./bestpick-demo)")
    p.set_defaults(run=cmd_demo)

    from bestpick import experiments  # bestpick experiment {all,grasps,sim-piles,stereo-piles}: the paper's Chapter 4

    experiments.register(sub)
    return parser


# Commands whose -o names a folder; every other -o (and pick's --png) names a file.
_FOLDER_OUTPUTS = {"make-conrod", "synth", "demo", "experiment", "catalog"}
# Commands whose -o is a mesh, saved in the format its extension names.
_MESH_OUTPUTS = {"pile", "example-part"}
# The options that name files a command reads: an output may not overwrite one of them.
_INPUTS = ("part", "wireframe", "gripper", "grasps", "reference", "scene", "nominal", "depth", "camera", "estimates")


def _check_outputs(args):
    """Refuses an output that cannot be written before any work is done, so that a failure never comes after the
    work nor leaves a partial file: an empty path, a folder where a file is expected, a missing or read-only
    folder, a path under a file, a mesh format that cannot be saved, and an output that is one of the command's
    inputs or another of its outputs."""
    import os

    def option(flag):
        return "-o/--output" if flag == "output" else f"--{flag}"

    def writable_folder(folder, flag, text):
        if not folder.is_dir():
            raise bestpick.InputError(f"{option(flag)} {text}: {folder} is not a folder")
        if not os.access(folder, os.W_OK | os.X_OK):
            raise bestpick.InputError(
                f"{option(flag)} {text}: cannot write into the folder {folder} "
                "(permission denied or a read-only file system)"
            )

    seen = {}
    for flag in ("output", "png"):
        value = getattr(args, flag, None)
        if value is None:
            continue
        text = str(value)
        path = Path(text)
        folder = flag == "output" and args.command in _FOLDER_OUTPUTS
        if not text.strip():
            raise bestpick.InputError(f"{option(flag)} '': expected a {'folder' if folder else 'file'} path")
        if folder:
            if path.exists():
                writable_folder(path, flag, text)
                continue
            ancestor = path.parent
            while not ancestor.exists() and ancestor != ancestor.parent:
                ancestor = ancestor.parent
            writable_folder(ancestor, flag, text)
            continue
        if path.is_dir() or text.endswith(("/", os.sep)):
            raise bestpick.InputError(f"{option(flag)} {text}: is a folder, expected a file path")
        if flag == "output" and args.command in _MESH_OUTPUTS and path.suffix.lower() not in (".ply", ".stl", ".obj"):
            raise bestpick.InputError(f"{option(flag)} {text}: expected a mesh file name ending in .ply, .stl or .obj")
        parent = path.parent
        if not parent.exists():
            raise bestpick.InputError(f"{option(flag)} {text}: the folder {parent} does not exist")
        writable_folder(parent, flag, text)
        target = os.path.realpath(path)
        if target in seen:
            raise bestpick.InputError(f"{option(flag)} {text}: is also the file of {option(seen[target])}")
        seen[target] = flag
        for name in _INPUTS:
            source = getattr(args, name, None)
            if name == "scene" and getattr(args, "bop", None) is not None:
                continue  # a BOP scene id, not a file
            if isinstance(source, str) and source and os.path.realpath(source) == target:
                raise bestpick.InputError(
                    f"{option(flag)} {text}: is the input file of --{name}; choose another output"
                )


class _WarningBuffer(logging.Handler):
    """Holds the core's warnings (a repaired mesh) until the command has run: printed after its output when it
    succeeds, dropped when it fails, so that a failure is one line."""

    def __init__(self):
        super().__init__(logging.WARNING)
        self.messages = []

    def emit(self, record):
        self.messages.append(record.getMessage())


def _one_line(text):
    """A message as one line: its lines joined (FileStorage, libpng and a few others write several)."""
    return " ".join(line.strip() for line in str(text).splitlines() if line.strip())


def _command_of(argv):
    """The sub-command of a command line, for messages that come before or without parsed arguments."""
    return next((word for word in argv if not word.startswith("-")), "bestpick")


def main(argv=None):
    progress = ProgressBar()
    bestpick.set_progress_handler(progress)
    warnings = _WarningBuffer()
    logger = logging.getLogger("bestpick")
    logger.addHandler(warnings)
    logger.propagate = False
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        args = build_parser().parse_args(argv)
        args.argv = argv
        args.progress = progress  # for the command's own long loops
        _check_outputs(args)
        if getattr(args, "threads", 0):
            bestpick.set_num_threads(args.threads)
        try:
            status = args.run(args)
        finally:
            progress.close()  # a bar cut short by an error: its message starts on a line of its own
        for message in dict.fromkeys(warnings.messages):  # once each, in order
            print(f"bestpick: warning: {_one_line(message)}", file=sys.stderr)
        return status
    except bestpick.InputError as e:
        print(f"bestpick: error: {_one_line(e)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("bestpick: interrupted", file=sys.stderr)
        return 130
    except MemoryError:  # the core's std::bad_alloc: the input asks for more than the machine has
        print(
            f"bestpick: error: {_command_of(argv)}: the input needs more memory than this machine has (see the "
            "limits in --help)",
            file=sys.stderr,
        )
        return 2
    except OverflowError as e:  # a number too large for the core
        print(f"bestpick: error: {_command_of(argv)}: a number is too large ({_one_line(e)})", file=sys.stderr)
        return 2
    except UnicodeDecodeError as e:  # text of an input file that is not UTF-8 (quoted by the core in a message)
        print(
            f"bestpick: error: {_command_of(argv)}: a file holds text that is not UTF-8 ({e.reason})", file=sys.stderr
        )
        return 2
    except OSError as e:  # a file the system refuses (permissions, a full disk, a read-only folder)
        if e.filename is None:
            print(f"bestpick: internal error: {type(e).__name__}: {_one_line(e)}", file=sys.stderr)
            return 1
        print(f"bestpick: error: {e.filename}: {_one_line(e.strerror or e)}", file=sys.stderr)
        return 2
    except ImportError as e:
        # An optional extra that is not installed (the bare wheel has no matplotlib or MuJoCo): not a bug, and its
        # message says what to install. Any other import failure is one.
        if "pip install" in str(e):
            print(f"bestpick: error: {_command_of(argv)}: {_one_line(e)}", file=sys.stderr)
        else:
            print(f"bestpick: internal error: {type(e).__name__}: {_one_line(e)}", file=sys.stderr)
        return 1
    except Exception as e:  # a bug: say so in one line, exit 1
        print(f"bestpick: internal error: {type(e).__name__}: {_one_line(e)}", file=sys.stderr)
        return 1
    finally:
        bestpick.set_progress_handler(None)
        logger.removeHandler(warnings)
        logger.propagate = True


if __name__ == "__main__":
    sys.exit(main())
