"""One bin-picking cycle from files: the pile model of a scene, the clear picks of a grasp set on its
candidates, written as ``picks.json`` (format ``bestpick.picks``, version 1)."""

import json
import os
import time

import numpy as np

import bestpick
from bestpick._outputs import write_text_atomic

FORMAT = "bestpick.picks"
VERSION = 1


def _check_candidates(scene, scene_path, max_candidates):
    if max_candidates is not None and len(scene.candidates) > max_candidates:
        raise bestpick.InputError(
            f"{os.fspath(scene_path)}: {len(scene.candidates)} candidates, more than the {max_candidates} a cycle "
            "plans (the sweep checks every pick against every other instance, so its time grows with the square "
            "of the count)"
        )


def plan_cycle(
    scene_path,
    grasps,
    gripper=None,
    eta="auto",
    clearance=(1, 2, 3),
    margin=None,
    pile_options=None,
    max_candidates=None,
    check_hashes=True,
    sweep_budget=None,
):
    """One cycle (the C++ run_cycle): the pile model of `scene_path` and the sweep of `grasps` (a GraspSet or a
    path) over its candidates, `eta` and `sweep_budget` [s] as run_cycle takes them (None: its default budget). A
    scene with more than `max_candidates` candidates (None: the scene file's own limit,
    bestpick.MAX_CANDIDATES) is refused before the pile model.
    Returns (picks dict of plan_picks, the scene, the grasp set, stage times [(name, seconds)]); run_cycle itself
    gives the CycleResult, whose save() writes picks.json."""
    if max_candidates is not None:
        _check_candidates(bestpick.Scene.load(os.fspath(scene_path)), scene_path, max_candidates)
    result = bestpick.run_cycle(
        os.fspath(scene_path),
        grasps if isinstance(grasps, bestpick.GraspSet) else os.fspath(grasps),
        gripper,
        eta=eta,
        clearance=list(clearance),
        margin=margin,
        pile_options=pile_options or bestpick.PileOptions(),
        check_hashes=check_hashes,
        **({} if sweep_budget is None else {"sweep_budget": sweep_budget}),
    )
    return result.picks, result.scene, result.grasps, result.stages


def picks_document(
    picks,
    scene,
    grasps,
    stages,
    scene_path="",
    grasps_path="",
    eta="auto",
    clearance=(1, 2, 3),
    margin=None,
    progress=None,
    sweep_budget=None,
):
    """The picks.json content as a dict (see the README): every clear pick (ranked) with its candidate and grasp
    ids, Q, q, r, cHg, the contacts in the camera frame and the highest clearance level it passed; per-candidate
    counts; stage times. Written by the C++ writer that CycleResult.save() uses, so both give the same file.
    `progress(stage, done, total)`, when given, is told when the document is done."""
    text = bestpick.picks_to_json(
        picks,
        scene,
        grasps,
        [(name, float(seconds)) for name, seconds in stages],
        str(scene_path),
        str(grasps_path),
        eta,
        list(clearance),
        margin,
        **({} if sweep_budget is None else {"sweep_budget": sweep_budget}),
    )
    total = len(picks["Q"])
    if progress is not None:
        progress("picks.json", total, total)
    return json.loads(text)


def write_json_atomic(document, path):
    """Writes `document` as JSON (indent 1) to the file `path` atomically; returns `path` as a Path."""
    return write_text_atomic(path, json.dumps(document, indent=1) + "\n")


def clear_by_level(picks, levels=(1, 2, 3)):
    """Per clearance level, the Table 4.7 cells of one grasp set on one pile: the number of picks clear at that
    level (their highest level passed is at least it) and the Q of the best of them (None without a pick; -1 when
    the best one is unstable, which only a given set such as {N} can hold)."""
    rows = []
    for level in levels:
        clear = np.flatnonzero(np.asarray(picks["clearance_level"]) >= level)
        # Picks are ranked by Q: the first clear one is the best.
        rows.append(
            {
                "level": int(level),
                "clear": int(clear.size),
                "best_Q": float(picks["Q"][clear[0]]) if clear.size else None,
            }
        )
    return rows


def _nominal_set(nominal, part, gripper, reference):
    """{N} as a grasp set: a grasp set file as it is, a grasp pose file (bestpick.grasp_poses) evaluated on the part
    with the generated set's normalisation (docs/concepts.md, "The offline stage: the grasp set")."""
    if isinstance(nominal, bestpick.GraspSet):
        return nominal
    path = os.fspath(nominal)
    try:
        with open(path, encoding="utf-8") as f:
            kind = json.load(f).get("format")
    except (OSError, ValueError, AttributeError, RecursionError):  # not UTF-8, not JSON, not an object, too deep
        kind = None  # the grasp set loader below names the file and what is wrong
    if kind == "bestpick.grasp_poses":
        names, poses = bestpick.load_grasp_poses(path)
        return bestpick.evaluate_grasps(part=part, gripper=gripper, poses=poses, names=names, reference=reference)
    return bestpick.GraspSet.load(path)


def compare_grasp_sets(
    scene_path, grasps, nominal, gripper=None, eta=120, clearance=(1, 2, 3), pile_options=None, max_candidates=None
):
    """The paper's comparison on one pile (a row of Table 4.7): one pile model, the generated set {G} (top `eta`,
    None = all) and the nominal set {N} (all of it) swept over its candidates. `nominal` is a GraspSet, a grasp set
    file or a grasp pose file. Returns {"N": cells, "G": cells, "checks": {...}, "timing": [...]}, the cells as
    clear_by_level gives them."""
    stages = []
    start = time.perf_counter()
    scene_path = os.fspath(scene_path)
    scene = bestpick.Scene.load(scene_path)
    _check_candidates(scene, scene_path, max_candidates)
    if not isinstance(grasps, bestpick.GraspSet):
        grasps = bestpick.GraspSet.load(os.fspath(grasps))
    gripper = gripper or bestpick.Gripper.default()
    part = bestpick.Mesh.load(scene.resolve(scene.part_path), scene.part_unit) if scene.part_path else None
    if part is None:
        raise bestpick.InputError(f"{scene_path}: the scene names no part mesh (part.path)")
    nominal = _nominal_set(nominal, part, gripper, grasps)
    stages.append(("read scene and grasp sets", time.perf_counter() - start))
    pile = bestpick.PileModel.from_scene(scene_path, pile_options or bestpick.PileOptions())
    stages.extend(pile.stage_times)
    result = {"scene": scene_path, "candidates": len(scene.candidates), "levels": list(clearance), "checks": {}}
    for key, grasp_set, top in (("N", nominal, None), ("G", grasps, eta)):
        start = time.perf_counter()
        picks = bestpick.plan_picks(grasp_set, pile, gripper, eta=top, clearance=list(clearance))
        stages.append((f"sweep {{{key}}}", time.perf_counter() - start))
        result[key] = clear_by_level(picks, clearance)
        result["checks"][key] = int(picks["checks"])
    result["timing"] = stages
    return result
