"""The part's file: the figures of its mesh (what ``bestpick info`` prints) and the record of it a grasp set keeps,
so that a later command (``bestpick show-grasps``) finds the part again."""

from pathlib import Path

import bestpick

__all__ = ["load_recorded_part", "mesh_info", "record_part_file"]


def mesh_info(mesh, path, unit):
    """The figures of `mesh`, loaded from `path` in `unit`, as a JSON-ready dict (SI units): triangles, vertices,
    closed, oriented, topology (its summary), extents, bounds_min, bounds_max, surface_area, center_of_mass, volume
    (None unless the mesh is closed and oriented) and repair (:func:`bestpick.diagnose_solid`)."""
    topology = mesh.topology()
    lo, hi = mesh.bounds
    return {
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
        "repair": bestpick.diagnose_solid(mesh=mesh),
    }


def record_part_file(grasps, path, unit):
    """Records in `grasps` (a GraspSet) the part file it was made from: its name (the file's stem), its absolute
    path and the unit it was loaded in."""
    path = Path(path)
    grasps.part_name = path.stem
    grasps.part_path = str(path.resolve())
    grasps.part_unit = unit


def load_recorded_part(grasps, path=None, unit=None, source="the grasp set"):
    """The part mesh of `grasps` (a GraspSet): the file `path` in `unit` (default m), or without `path` the file
    the grasp set records (:func:`record_part_file`) in its unit, or `unit` when given. Raises InputError, naming
    `source` (the grasp set's file), when the grasp set records no file, or when the mesh is not the part the grasp
    set was made for (their content hashes differ)."""
    part_path = path or grasps.part_path
    if not part_path:
        raise bestpick.InputError(f"{source}: records no part file; give it with --part")
    unit = unit or (grasps.part_unit if not path else "m")
    part = bestpick.Mesh.load(str(part_path), unit=unit)
    if bestpick.content_hash(mesh=part) != grasps.part_hash:
        raise bestpick.InputError(f"{part_path}: is not the part of {source} (its content hash differs)")
    return part
