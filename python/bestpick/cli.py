"""The ``bestpick`` command line. Bad input prints one line ``bestpick: error: ...`` and exits with 2; an
internal error exits with 1 (DESIGN §6)."""

import argparse
import json
import sys
from pathlib import Path

import bestpick
from bestpick._progress import ProgressBar


class _OneLineParser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line, like every other bad input."""

    def error(self, message):
        raise bestpick.InputError(f"{self.prog}: {message} (see --help)")


def _mesh_info(mesh, path, unit):
    topology = mesh.topology()
    lo, hi = mesh.bounds
    info = {
        "path": str(path),
        "unit": unit,
        "triangles": mesh.num_faces,
        "vertices": mesh.num_vertices,
        "closed": topology["closed"],
        "oriented": topology["oriented"],
        "topology": topology["summary"],
        "extents": [float(x) for x in (hi - lo)],
        "bounds_min": [float(x) for x in lo],
        "bounds_max": [float(x) for x in hi],
        "surface_area": mesh.surface_area,
        "center_of_mass": [float(x) for x in mesh.center_of_mass],
        "volume": mesh.volume if topology["closed"] and topology["oriented"] else None,
    }
    return info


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


def cmd_info(args):
    mesh = bestpick.Mesh.load(args.part, unit=args.unit)
    info = _mesh_info(mesh, args.part, args.unit)
    if args.json:
        print(json.dumps(info, indent=2))
    else:
        _print_info(info)
    return 0


def cmd_make_conrod(args):
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise bestpick.InputError(f"{out}: exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    mesh = bestpick.make_conrod()
    mesh.save(str(out / "conrod.ply"))
    bestpick.conrod_wireframe().save(str(out / "wireframe.json"))
    print(f"wrote {out / 'conrod.ply'} ({mesh.num_faces} triangles) and {out / 'wireframe.json'}")
    return 0


def cmd_demo(args):
    part = bestpick.data_path("conrod/conrod.ply")
    mesh = bestpick.Mesh.load(str(part))
    _print_info(_mesh_info(mesh, part, "m"))
    wireframe = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    gripper = bestpick.Gripper.load(str(bestpick.data_path("grippers/default.json")))
    print(f"wire-frame:     {len(wireframe)} segments, {1000 * wireframe.total_length:.1f} mm in all")
    print(f"gripper:        {gripper!r}")
    return 0


def build_parser():
    parser = _OneLineParser(prog="bestpick", description="Grasp planning for randomized bin-picking.")
    parser.add_argument("--version", action="version", version=f"bestpick {bestpick.__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_OneLineParser)

    p = sub.add_parser("info", help="triangles, closedness, volume, centre of mass and extents of a mesh")
    p.add_argument("part", help="mesh file (STL, OBJ, PLY, OFF, ...)")
    p.add_argument("--unit", default="m", help="unit of the file: m, cm, mm or inch (default m)")
    p.add_argument("--json", action="store_true", help="print the figures as JSON (SI units)")
    p.set_defaults(run=cmd_info)

    p = sub.add_parser("make-conrod", help="write the parametric demo con-rod and its wire-frame")
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.set_defaults(run=cmd_make_conrod)

    p = sub.add_parser("demo", help="run the demo on the data bestpick ships")
    p.set_defaults(run=cmd_demo)
    return parser


def main(argv=None):
    bestpick.set_progress_handler(ProgressBar())
    try:
        args = build_parser().parse_args(argv)
        return args.run(args)
    except bestpick.InputError as e:
        print(f"bestpick: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("bestpick: interrupted", file=sys.stderr)
        return 130
    except Exception as e:  # a bug: say so in one line, exit 1
        print(f"bestpick: internal error: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    finally:
        bestpick.set_progress_handler(None)


if __name__ == "__main__":
    sys.exit(main())
