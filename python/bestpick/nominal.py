"""Grasps given by their poses: the nominal set {N} of the demo con-rod (docs/any-part.md, "The nominal grasps";
Figure 4.2 of the thesis) and the grasp pose file (format ``bestpick.grasp_poses``, version 1) they are shipped in,
``data/conrod/nominal.json``. The reader of that file is the core's :func:`bestpick.load_grasp_poses`;
:func:`bestpick.evaluate_grasps` evaluates such grasps like generated ones.

{N} of the filleted demo con-rod is Figure 4.2's shape: six pinches drawn in the top view (pinch
directions in the part's xy-plane), each with the two opposed approaches along the part's thickness axis (from +z,
down onto the top face, and from −z), twelve grasps in all. Every one of them is a sample of the sampling grid at
the paper's Δd = 3 mm: its pinch is θ = 0 or π and its approach φ = π/2 on the wire-frame's rod-axis segment, angles
that every grid closed under the mirror twin holds (docs/any-part.md, "The sampling grid and its mirror twins"),
and its centre is the grid position m nearest the station it was chosen for. So the two approaches of a pinch are mirror
twins, with the same contacts and q, and each nominal grasp is rated exactly as the generator rates that sample. Why
these six: on this wire-frame the pinches the top view can show are across the rod (the rod-axis segment, pinch ⊥ axis)
or radial through a ring (the chords); a radial pinch needs one open finger inside the bore, and with the default
gripper's 80 mm opening that finger lands on the far side of the ring, so every radial grasp is infeasible. The six are
therefore across the rod, at the stations an engineer would pick (:func:`conrod_nominal_stations`).
"""

import json

import numpy as np

import bestpick
from bestpick._outputs import write_text_atomic

__all__ = ["GRID_STEP", "conrod_nominal_poses", "conrod_nominal_stations", "conrod_params", "save_grasp_poses"]

#: The grid step Δd the nominal grasps are placed on: the paper's 3 mm (Table 4.1), the demo's and the experiments'.
GRID_STEP = 0.003


def conrod_params(style="filleted"):
    """The demo con-rod's parameters in `style`: "filleted" (:meth:`bestpick.ConrodParams.demo`, what data/conrod
    ships) or "sharp" (``ConrodParams()``, the first version)."""
    if style == "filleted":
        return bestpick.ConrodParams.demo()
    if style == "sharp":
        return bestpick.ConrodParams()
    raise bestpick.InputError(f"style: expected 'filleted' or 'sharp', got {style!r}")


def conrod_nominal_stations(params, mesh):
    """The six stations of {N} on the filleted con-rod: [(name, x intended [m], why)], x along the rod axis (the
    part's x; the pinch is across, along y). `mesh` is the part (for its centre of mass)."""
    r_big = 0.5 * (params.big_bore_radius + params.big_outer_radius)
    r_small = 0.5 * (params.small_bore_radius + params.small_outer_radius)
    shank_middle = 0.5 * (params.big_outer_radius + params.center_distance - params.small_outer_radius)
    com_x = float(np.asarray(mesh.center_of_mass)[0])
    lc = params.center_distance
    return [
        (
            "big end across, behind the bore centre",
            -0.5 * r_big,
            "across the back of the big-end ring, halfway between the bore centre and the ring's mid-line, where the "
            "rim's normals lean about 30° from the pinch",
        ),
        ("big end across, through the bore centre", 0.0, "across the whole big end (its 62 mm width)"),
        ("centre of mass across", com_x, "across the rod at its centre of mass, where disturbance torques are least"),
        ("shank middle across", shank_middle, "across the I-beam shank halfway between the bosses"),
        ("small end across, through the bore centre", lc, "across the whole small end (its 30 mm width)"),
        (
            "small end across, in front of the bore centre",
            lc + 0.5 * r_small,
            "across the front of the small-end ring, where the rim's normals lean about 25° from the pinch",
        ),
    ]


def _axis_grid_pose(params, m, pinch_sign):
    """The grid sample at position m of the filleted wire-frame's rod-axis segment (A = (−big_bore_radius, 0, 0),
    e = +x, d = m·GRID_STEP) with θ = 0 (pinch_sign −1: pinch −y, approach +z, i.e. from −z) or θ = π (pinch +y,
    approach −z, from +z), φ = π/2: the grid's formulas (docs/any-part.md, "The sampling grid and its mirror
    twins") with u0 = e × z = −y and e × u0 = −z."""
    e = np.array([1.0, 0.0, 0.0])
    u0 = np.cross(e, [0.0, 0.0, 1.0])
    theta = 0.0 if pinch_sign < 0 else np.pi
    pinch = np.cos(theta) * u0 + np.sin(theta) * np.cross(e, u0)
    approach = np.cross(pinch, e)  # cos(φ) e + sin(φ) (p × e) at φ = π/2
    pose = np.eye(4)
    pose[:3, 0] = pinch
    pose[:3, 1] = np.cross(approach, pinch)
    pose[:3, 2] = approach
    pose[:3, 3] = [-params.big_bore_radius + m * GRID_STEP, 0.0, 0.0]
    return pose


def conrod_nominal_poses(params=None, mesh=None, details=False):
    """The 12 nominal "intuitive" grasps {N} of the demo con-rod: 6 pinch positions, each with 2 opposed approach
    directions. Returns [(name, 4x4 pHg)], or with `details` [(name, pHg, {"station", "intended_x", "x", "m",
    "snapped_mm", "why"})].

    For the filleted style (the default, ``ConrodParams.demo()``) the grasps of the module doc, on the grid; `mesh`
    is the part (made from `params` when None). For the sharp style (``ConrodParams()``) the first version's set,
    kept for comparison: across the width at the shank, big end and small end, across the thickness at the shank
    and both rings, three of them off the grid."""
    p = params or bestpick.ConrodParams.demo()
    if p.style == bestpick.ConrodStyle.sharp:
        return _sharp_nominal_poses(p)
    mesh = mesh if mesh is not None else bestpick.make_conrod(p)
    last = int(np.floor((p.big_bore_radius + p.center_distance + p.small_bore_radius) / GRID_STEP + 1e-9))
    out = []
    for station, x, why in conrod_nominal_stations(p, mesh):
        m = int(np.clip(np.rint((x + p.big_bore_radius) / GRID_STEP), 1, last - 1))  # an interior position
        for pinch_sign, side in ((1, "from +z"), (-1, "from -z")):
            pose = _axis_grid_pose(p, m, pinch_sign)
            name = f"{station}, {side}"
            info = {
                "station": station,
                "intended_x": float(x),
                "x": float(pose[0, 3]),
                "m": m,
                "snapped_mm": 1000.0 * abs(float(pose[0, 3]) - x),
                "why": why,
            }
            out.append((name, pose, info) if details else (name, pose))
    return out


def _sharp_nominal_poses(p):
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
    entries = [
        {"name": str(name), "pose": json.loads(bestpick.pose_to_json(matrix=np.asarray(pose, dtype=float)))}
        for name, pose in poses
    ]
    text = json.dumps({"format": "bestpick.grasp_poses", "version": 1, "poses": entries}, indent=2) + "\n"
    write_text_atomic(path, text)
