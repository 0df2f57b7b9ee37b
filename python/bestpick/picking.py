"""One bin-picking cycle from files (issue 6): the pile model of a scene, the clear picks of a grasp set on its
candidates, written as ``picks.json`` (format ``bestpick.picks``, version 1)."""

import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np

import bestpick

FORMAT = "bestpick.picks"
VERSION = 1


def _pose_json(matrix):
    """A 4x4 pose as {"position", "quaternion" (x, y, z, w)} (DESIGN §3), through the core's converter."""
    return json.loads(bestpick.pose_to_json(matrix))


def plan_cycle(scene_path, grasps, gripper=None, eta=120, clearance=(1, 2, 3), margin=None, pile_options=None):
    """Builds the pile model of `scene_path` and sweeps `grasps` (a GraspSet or a path) over its candidates.
    Returns (picks dict of plan_picks, the scene, the grasp set, stage times [(name, seconds)])."""
    stages = []
    start = time.perf_counter()
    if not isinstance(grasps, bestpick.GraspSet):
        grasps = bestpick.GraspSet.load(os.fspath(grasps))
    gripper = gripper or bestpick.Gripper.default()
    scene = bestpick.Scene.load(os.fspath(scene_path))
    stages.append(("read scene and grasps", time.perf_counter() - start))
    pile = bestpick.PileModel.from_scene(os.fspath(scene_path), pile_options or bestpick.PileOptions())
    stages.extend(pile.stage_times)
    start = time.perf_counter()
    picks = bestpick.plan_picks(grasps, pile, gripper, eta=eta, clearance=list(clearance), margin=margin)
    stages.append(("sweep", time.perf_counter() - start))
    return picks, scene, grasps, stages


def picks_document(picks, scene, grasps, stages, scene_path="", grasps_path="", eta=120, clearance=(1, 2, 3),
                   margin=None):
    """The picks.json content: every clear pick (ranked) with its candidate and grasp ids, Q, q, r, cHg, the
    contacts in the camera frame and the highest clearance level it passed; per-candidate counts; stage times."""
    candidates = scene.candidates
    out_picks = []
    for rank in range(len(picks["Q"])):
        c, g = int(picks["candidate"][rank]), int(picks["grasp"][rank])
        camera_from_part = candidates[c].camera_from_part
        points, normals = grasps.contacts(g)
        points_c = (camera_from_part[:3, :3] @ np.asarray(points).T).T + camera_from_part[:3, 3]
        normals_c = (camera_from_part[:3, :3] @ np.asarray(normals).T).T
        out_picks.append({
            "rank": rank,
            "candidate": candidates[c].id,
            "grasp": g,
            "Q": float(picks["Q"][rank]),
            "q": float(picks["q"][rank]),
            "r": float(picks["r"][rank]),
            "clearance_level": int(picks["clearance_level"][rank]),
            "camera_from_gripper": _pose_json(picks["camera_from_gripper"][rank]),
            "contacts": {"points": points_c.tolist(), "normals": normals_c.tolist()},
        })
    return {
        "format": FORMAT,
        "version": VERSION,
        "scene": str(scene_path),
        "grasps": str(grasps_path),
        "part_hash": grasps.part_hash,
        "gripper_hash": grasps.gripper_hash,
        "options": {"eta": eta, "clearance_levels": list(clearance), "margin": margin},
        "checks": int(picks["checks"]),
        "candidates": [{"id": c.id, "clear": int(picks["clear_per_candidate"][i]),
                        "filtered": int(picks["filtered_per_candidate"][i])}
                       for i, c in enumerate(candidates)],
        "timing": {name: seconds for name, seconds in stages},
        "picks": out_picks,
    }


def write_json_atomic(document, path):
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=str(path.parent or "."))
    try:
        with os.fdopen(fd, "w") as f:
            json.dump(document, f, indent=1)
            f.write("\n")
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path
