"""Grasps given by their poses: the nominal set {N} of the demo con-rod (DESIGN §4) and the grasp pose file
(format ``bestpick.grasp_poses``, version 1) they are shipped in, ``data/conrod/nominal.json``. The reader of that
file is the core's :func:`bestpick.load_grasp_poses`; :func:`bestpick.evaluate_grasps` evaluates such grasps like
generated ones."""

import json

import numpy as np

import bestpick
from bestpick._outputs import write_text_atomic

__all__ = ["conrod_nominal_poses", "save_grasp_poses"]


def conrod_nominal_poses(params=None):
    """The 12 nominal "intuitive" grasps {N} of the demo con-rod (Figure 4.2 of the paper): 6 pinch positions and
    directions, each with 2 opposed approach directions. Returns [(name, 4x4 pHg)]."""
    p = params or bestpick.ConrodParams()
    shank_x = 0.5 * (p.big_outer_radius + p.center_distance - p.small_outer_radius)
    ring_back = -0.5 * (p.big_bore_radius + p.big_outer_radius)
    ring_tip = p.center_distance + 0.5 * (p.small_bore_radius + p.small_outer_radius)
    x, y, z = np.eye(3)
    positions = [  # (name, centre, pinch direction, the two approach directions and their names)
        ("shank across width", (shank_x, 0, 0), y, ((-z, "from +z"), (z, "from -z"))),
        ("big end across width", (0, 0, 0), y, ((-z, "from +z"), (z, "from -z"))),
        ("small end across width", (p.center_distance, 0, 0), y, ((-z, "from +z"), (z, "from -z"))),
        ("shank across thickness", (shank_x, 0, 0), z, ((-y, "from +y"), (y, "from -y"))),
        ("big-end ring across thickness", (ring_back, 0, 0), z, ((-y, "from +y"), (y, "from -y"))),
        ("small-end ring across thickness", (ring_tip, 0, 0), z, ((-y, "from +y"), (y, "from -y"))),
    ]
    poses = []
    for name, centre, pinch, approaches in positions:
        for approach, side in approaches:
            pose = np.eye(4)
            pose[:3, 0] = pinch
            pose[:3, 1] = np.cross(approach, pinch)
            pose[:3, 2] = approach
            pose[:3, 3] = centre
            poses.append((f"{name}, {side}", pose))
    return poses


def save_grasp_poses(poses, path):
    """Writes `poses`, [(name, 4x4 pHg)] (part frame, metres), as a grasp pose file (format bestpick.grasp_poses,
    version 1), atomically: a failure leaves no file and an older one as it was. Raises InputError, before writing
    anything, on a pose that is not a rigid transform. :func:`bestpick.load_grasp_poses` reads the file back."""
    entries = [{"name": str(name), "pose": json.loads(bestpick.pose_to_json(matrix=np.asarray(pose, dtype=float)))}
               for name, pose in poses]
    text = json.dumps({"format": "bestpick.grasp_poses", "version": 1, "poses": entries}, indent=2) + "\n"
    write_text_atomic(path, text)
