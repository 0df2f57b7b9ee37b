"""The demo on the data bestpick ships (``bestpick make-conrod`` and ``bestpick demo``): the parametric con-rod's
files, and the whole pipeline on them, offline (the ranked robust grasp set and the nominal grasps) and online (one
bin-picking cycle on the demo pile)."""

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional

import bestpick
from bestpick import nominal as _nominal
from bestpick._outputs import StagedOutputs, output_folder
from bestpick.experiments.config import MU as _MU  # the friction the demo part is rated with (README)
from bestpick.parts import record_part_file

__all__ = ["ConrodFiles", "DemoResult", "PICTURES_HINT", "have_matplotlib", "run_demo", "save_conrod_files"]

#: How to get the demo's pictures when matplotlib is missing (the bare wheel has neither matplotlib nor MuJoCo).
PICTURES_HINT = 'pip install "bestpick[plot]"'


def have_matplotlib():
    """Whether matplotlib can be imported (the ``plot`` extra): without it the demo skips its pictures."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return False
    return True


@dataclass
class ConrodFiles:
    """What :func:`save_conrod_files` wrote."""

    mesh: "bestpick.Mesh"
    part: Path  # conrod.ply, metres
    wireframe: Path  # wireframe.json
    nominal: Path  # nominal.json, the 12 nominal grasps (format bestpick.grasp_poses)


def save_conrod_files(folder, style="filleted"):
    """Writes the parametric demo con-rod (conrod.ply), its wire-frame (wireframe.json) and its nominal grasps
    (nominal.json) into `folder`, made when missing: the three files or none. `style` is "filleted" (the default:
    the files data/conrod ships, byte for byte) or "sharp" (the first version's sharp-edged part). Returns
    :class:`ConrodFiles`."""
    params = _nominal.conrod_params(style)
    out = output_folder(folder)
    files = ConrodFiles(bestpick.make_conrod(params), out / "conrod.ply", out / "wireframe.json", out / "nominal.json")
    with StagedOutputs() as outputs:
        files.mesh.save(str(outputs.path(files.part)))
        bestpick.conrod_wireframe(params).save(str(outputs.path(files.wireframe)))
        _nominal.save_grasp_poses(_nominal.conrod_nominal_poses(params, mesh=files.mesh), outputs.path(files.nominal))
    return files


@dataclass
class DemoResult:
    """What :func:`run_demo` did and wrote."""

    part_path: Path  # the shipped con-rod
    part: "bestpick.Mesh"
    wireframe: "bestpick.Wireframe"
    gripper: "bestpick.Gripper"  # the shipped default gripper
    grasps: "bestpick.GraspSet"  # {G_FULL}, the ranked robust grasp set
    grasps_path: Path  # grasps.json in the output folder: the cache of the grasp set
    cached: bool  # the grasp set was read from grasps_path, not generated
    generation_seconds: Optional[float]  # the time generate_grasps took, None when cached
    nominal: "bestpick.GraspSet"  # {N} evaluated with the grasp set's normalisation
    scene_path: Path  # the demo pile's scene.json
    cycle: "bestpick.CycleResult"  # the cycle on the demo pile
    cycle_seconds: float  # its wall time, run_cycle's call
    results: List[Path]  # nominal_evaluated.json, grasps.png, picks.json and best.png in the output folder
    skipped: List[Path] = field(default_factory=list)  # the pictures not drawn (no matplotlib), not in results


def _cached_grasps(path, part, gripper):
    """The grasp set cached at `path` when it was made for this part and gripper (same content hashes), or None
    (also for a damaged file, which is made anew)."""
    if not path.exists():
        return None
    try:
        cached = bestpick.GraspSet.load(str(path))
    except bestpick.InputError:
        return None
    if (
        cached.part_hash == bestpick.content_hash(part)
        and cached.gripper_hash == bestpick.content_hash(gripper)
        and cached.parameters["mu"] == _MU
    ):
        return cached
    return None


def run_demo(output="bestpick-demo"):
    """The whole pipeline on the shipped data, into the folder `output` (made when missing): the demo con-rod and
    its ranked robust grasp set (defaults of generate_grasps but μ = 1.0, GraspIt!'s rubber on metal, as the
    experiments rate it; cached in grasps.json after the first run), the
    nominal grasps evaluated alike (nominal_evaluated.json), the grasp set's picture (grasps.png), and one
    bin-picking cycle on the demo pile (picks.json) with a picture of its best picks (best.png). The results after
    the cached grasp set are renamed into place together: a failure leaves none of them. The pictures need
    matplotlib (the ``plot`` extra): without it they are skipped (:attr:`DemoResult.skipped`) and the rest is the
    same. Returns :class:`DemoResult`."""
    pictures = have_matplotlib()
    if pictures:
        from bestpick.plots import show_grasps, show_picks

    out = output_folder(output)
    part_path = bestpick.data_path("conrod/conrod.ply")
    part = bestpick.Mesh.load(str(part_path))
    wireframe = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    gripper = bestpick.Gripper.load(str(bestpick.data_path("grippers/default.json")))

    grasps_path = out / "grasps.json"
    grasps = _cached_grasps(grasps_path, part, gripper)
    cached, seconds = grasps is not None, None
    if not cached:
        start = time.perf_counter()
        grasps = bestpick.generate_grasps(part=part, wireframe=wireframe, gripper=gripper, mu=_MU)
        seconds = time.perf_counter() - start
        record_part_file(grasps, part_path, "m")
        grasps.save(str(grasps_path))

    names, poses = bestpick.load_grasp_poses(str(bestpick.data_path("conrod/nominal.json")))
    nominal = bestpick.evaluate_grasps(part=part, gripper=gripper, poses=poses, names=names, reference=grasps)
    scene_path = Path(bestpick.data_path("demo_pile")) / "scene.json"
    nominal_path, grasps_png, picks_path, best_png = (
        out / name for name in ("nominal_evaluated.json", "grasps.png", "picks.json", "best.png")
    )
    with StagedOutputs() as staged:
        nominal.save(str(staged.path(nominal_path)))
        if pictures:
            show_grasps(grasps, part, wireframe=wireframe, output=str(staged.path(grasps_png)))
        start = time.perf_counter()
        cycle = bestpick.run_cycle(str(scene_path), grasps, gripper)
        cycle_seconds = time.perf_counter() - start
        cycle.save(str(staged.path(picks_path)), extra_stages=[("total", cycle_seconds)], grasps_path=str(grasps_path))
        if pictures:
            show_picks(cycle.scene, cycle.picks, gripper, output=str(staged.path(best_png)))
    if pictures:
        results, skipped = [nominal_path, grasps_png, picks_path, best_png], []
    else:
        results, skipped = [nominal_path, picks_path], [grasps_png, best_png]
    return DemoResult(
        part_path,
        part,
        wireframe,
        gripper,
        grasps,
        grasps_path,
        cached,
        seconds,
        nominal,
        scene_path,
        cycle,
        cycle_seconds,
        results,
        skipped,
    )
