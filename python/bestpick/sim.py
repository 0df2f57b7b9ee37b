"""Physically simulated piles: parts dropped one at a time into a bin, the piles of the synthetic scenes
(:mod:`bestpick.synth`), which test the online stage without a real cell.

MuJoCo simulates the parts as rigid bodies, each a union of convex pieces that CoACD cuts the part mesh into; the
bin is its five boxes (:meth:`bestpick.Bin.box`). Both come from the optional extra: ``pip install "bestpick[sim]"``.

The simulation runs in the bin frame with gravity along the world's −z (expressed in the bin frame), so a tilted bin
is handled too; the poses returned are world_from_part (part frame = the mesh's own coordinates; see
docs/concepts.md, "Frames and poses").

Physical model (the defaults of :func:`drop_pile`):

- density 7850 kg/m³ (steel); the mass, centre of mass and inertia come from the closed part mesh itself, not from
  the convex pieces (which fill its pockets a little);
- Coulomb friction 0.5 (dry steel on steel or on a steel bin), torsional friction 5 mm and rolling friction 1 mm
  (``condim`` 6). A contact between two convex pieces is a few points where the real parts touch along a face; the
  rolling and torsional terms stand in for that contact patch and stop the endless rocking of a part lying on an
  edge that point contacts alone allow;
- the standard model: MuJoCo's default soft contacts (solref 0.02 s, damping ratio 1), implicit-fast integration,
  time step 4 ms;
- the stiff model: a time step of at most 1 ms and at most thickness / (4 m/s), so that a part falling at 2 m/s
  moves at most half its thickness in a step, and contacts whose time constant is two steps (the stiffest that
  MuJoCo integrates stably). The part's thickness is 2 · volume / surface area (:func:`thickness`).

Why two models: the default soft contacts let a landing part sink 3-15 mm into what it hits (the deepest contact,
sampled every 50 ms; it lands at 1-2 m/s, and a 4 ms step moves it 4-8 mm). A con-rod (22 mm thick, 19 convex
pieces) comes out again. A 1.8 mm plate passes into or through another plate or the 10 mm floor: beyond half a
plate's thickness the contact pushes it on through, and plates caught in each other shake for good. A part of two
or three convex pieces (the shaft, the lever) keeps 1-5 mm deep in the floor on one contact point per piece and
rocks. The stiff model keeps landings within 0.3 mm and piles at rest within 0.1 mm, for 4-10 times the steps.
Sheet-metal parts (thinner than ``THIN``) use it from the first drop; any other part uses the standard model until
a drop fails all its attempts, and the stiff model from that drop on (so that the piles the standard model drops,
the shipped demo pile among them, stay exactly as they were).

A part is released at rest from a uniformly random orientation, above the current pile by ``drop_clearance`` and
with its bounding box over the inner floor. The drop has settled when every part's speed stayed below
``speed_threshold`` for ``hold_time``; a part's speed is the largest distance any of its points moved in the last
50 ms, divided by 50 ms (an average, so that MuJoCo's sub-millimetre contact chatter between convex pieces does not
count as motion). A part is inside the bin when it lies within the walls and above the floor; it may stick out
above the walls, as in a full bin. A drop that does not settle within ``max_settle_time``, or after which some part
is not inside the bin, is undone and retried with the next random pose; after ``retries`` retries (and as many
again with the stiff model, for a part that started with the standard one) :class:`UnsettledError` (a
:class:`bestpick.Error`) says which part failed and why. All randomness comes from ``numpy.random.default_rng(seed)``
and MuJoCo is deterministic on one machine, so one seed gives bit-identical poses.
"""

from __future__ import annotations

import hashlib
import json
import numbers
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import List, Optional, Tuple

import numpy as np

from . import Bin, Error, InputError, Mesh, content_hash
from ._outputs import atomic_path

DENSITY = 7850.0  # kg/m³, steel
FRICTION = 0.5  # sliding friction coefficient, dry steel
TORSIONAL_FRICTION = 0.005  # m, MuJoCo's torsional friction length
ROLLING_FRICTION = 0.001  # m, rolling friction length (stands in for the contact patch, see the module doc)
CHECK_INTERVAL = 0.05  # s of simulated time between the checks of the parts' speeds
GRAVITY = 9.81  # m/s²
STIFF_TIMESTEP = 0.001  # s, the stiff model's largest time step
STIFF_STEP_PER_THICKNESS = 0.25  # s/m, = 1 / (4 m/s): a part falling at 2 m/s moves half its thickness a step
THIN = 0.003  # m: parts thinner than this (2 · volume / area; sheet metal) get the stiff model from the start

# CoACD's parameters, fixed so that a mesh always gives the same pieces (and the cache key can name them). Cheaper
# than CoACD's defaults (4-10 s instead of over a minute for the demo con-rod) with the same kind of result: ~20
# pieces that keep both bores open; decimation caps a piece at 64 vertices, which keeps MuJoCo's collisions fast.
COACD_PARAMS = {
    "threshold": 0.05,
    "max_convex_hull": -1,
    "preprocess_mode": "auto",
    "preprocess_resolution": 50,
    "resolution": 1000,
    "mcts_nodes": 10,
    "mcts_iterations": 60,
    "mcts_max_depth": 2,
    "pca": False,
    "merge": True,
    "decimate": True,
    "max_ch_vertex": 64,
    "extrude": False,
    "extrude_margin": 0.01,
    "apx_mode": "ch",
    "seed": 0,
}

_INSTALL_HINT = 'bestpick.sim needs MuJoCo and CoACD: pip install "bestpick[sim]"'


def _import_mujoco():
    try:
        import mujoco
    except ImportError as e:
        raise ImportError(_INSTALL_HINT) from e
    return mujoco


def _import_coacd():
    try:
        import coacd
    except ImportError as e:
        raise ImportError(_INSTALL_HINT) from e
    return coacd


# ----------------------------------------------------------------------------------------------------------------
# Convex decomposition, cached per mesh


@dataclass
class Decomposition:
    """The convex pieces of a part: ``pieces`` is a list of (vertices k×3 float64, faces m×3 int32), part frame."""

    pieces: List[Tuple[np.ndarray, np.ndarray]]
    cache_path: Path
    from_cache: bool
    seconds: float


def default_cache_dir() -> Path:
    """Where decompositions are cached: ``$BESTPICK_CACHE_DIR/convex`` or ``~/.cache/bestpick/convex``."""
    root = os.environ.get("BESTPICK_CACHE_DIR")
    return (Path(root) if root else Path.home() / ".cache" / "bestpick") / "convex"


def _coacd_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("coacd")
    except PackageNotFoundError:
        return "unknown"


def decomposition_key(part: Mesh) -> str:
    """The cache key: a hash of the mesh (vertices and faces), CoACD's parameters and CoACD's version."""
    text = json.dumps({"mesh": content_hash(part), "coacd": _coacd_version(), "params": COACD_PARAMS}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _load_pieces(path: Path) -> Optional[List[Tuple[np.ndarray, np.ndarray]]]:
    try:
        with np.load(path) as z:
            count = int(z["count"])
            return [(z[f"v{i}"], z[f"f{i}"]) for i in range(count)]
    except FileNotFoundError:
        return None
    except Exception:  # a damaged or foreign file: decompose again and replace it
        return None


def _save_pieces(path: Path, pieces) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = {"count": np.array(len(pieces))}
    for i, (v, f) in enumerate(pieces):
        arrays[f"v{i}"], arrays[f"f{i}"] = v, f
    # Written to a temporary file in the same folder and renamed, so a reader never sees half a file.
    with atomic_path(path) as temporary, open(temporary, "wb") as out:
        np.savez(out, **arrays)


def convex_decomposition(part, *, cache_dir=None) -> Decomposition:
    """The convex pieces of ``part`` (a :class:`bestpick.Mesh` or a path), from the cache or computed by CoACD.

    The cache (one ``.npz`` per mesh and parameter set, see :func:`decomposition_key`) is in ``cache_dir`` or else
    :func:`default_cache_dir`. Pieces are always used as stored, so a cold and a warm cache give identical piles.
    """
    part = _as_mesh(part)
    folder = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    path = folder / f"{decomposition_key(part)}.npz"
    start = time.perf_counter()
    pieces = _load_pieces(path)
    if pieces is not None:
        return Decomposition(pieces, path, True, time.perf_counter() - start)

    coacd = _import_coacd()
    coacd.set_log_level("error")
    try:
        result = coacd.run_coacd(coacd.Mesh(np.asarray(part.vertices), np.asarray(part.faces)), **COACD_PARAMS)
    except Exception as e:
        raise Error(f"convex decomposition (CoACD) of the part failed: {e}") from e
    pieces = [
        (np.ascontiguousarray(v, dtype=np.float64), np.ascontiguousarray(f, dtype=np.int32))
        for v, f in result
        if len(v) >= 4
    ]
    if not pieces:
        raise Error("convex decomposition (CoACD) of the part gave no piece")
    _save_pieces(path, pieces)
    pieces = _load_pieces(path)  # exactly what a warm cache will give
    if pieces is None:
        raise Error(f"{path}: cannot read back the convex decomposition just written")
    return Decomposition(pieces, path, False, time.perf_counter() - start)


# ----------------------------------------------------------------------------------------------------------------
# The pile


@dataclass
class Pile:
    """A simulated pile. Poses are 4×4 float64 world_from_part, in drop order."""

    world_from_parts: np.ndarray  # n × 4 × 4
    bin: object  # bestpick.Bin
    seed: int
    settle_times: np.ndarray  # n, simulated seconds from the release of each part until all parts had settled
    final_speeds: np.ndarray  # n, the largest part speed [m/s] when that drop had settled
    attempts: np.ndarray  # n, how many releases each part needed (1 = no retry)
    timesteps: np.ndarray  # n, the time step [s] of each drop: 4 ms by default, less with the stiff model
    at_rest: bool  # every part below the speed threshold at the end
    max_penetration: float  # deepest contact penetration [m] at the end
    decomposition_seconds: float
    decomposition_from_cache: bool
    simulation_seconds: float

    def __len__(self) -> int:
        return len(self.world_from_parts)


def _as_mesh(part) -> Mesh:
    if isinstance(part, Mesh):
        return part
    if isinstance(part, (str, os.PathLike)):
        if not Path(part).is_file():
            raise InputError(f"part: no such file {os.fspath(part)}")
        return Mesh.load(os.fspath(part), unit="m")
    raise InputError(f"part: expected a bestpick.Mesh or a mesh file path, got {type(part).__name__}")


def _check_int(value, name: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(f"{name}: expected an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise InputError(f"{name}: expected an integer >= {minimum}, got {value}")
    return int(value)


def _check_positive(value, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not np.isfinite(value) or value <= 0:
        raise InputError(f"{name}: expected a positive number, got {value!r}")
    return float(value)


def _random_rotation(rng) -> np.ndarray:
    """A uniformly random rotation: a normalised 4-D Gaussian is a uniform unit quaternion (w, x, y, z)."""
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


class UnsettledError(Error):
    """A drop of :func:`drop_pile` that did not come to rest inside the bin in all its attempts. Besides the message,
    ``part`` (its index) and ``reason`` (what went wrong in its last attempt)."""


def thickness(mesh: Mesh) -> float:
    """The part's thickness [m]: 2 · volume / surface area, the thickness of a plate (a sphere's: 2/3 of its radius)."""
    return 2.0 * mesh.volume / mesh.surface_area


def _mat_to_quat(rotation: np.ndarray, mujoco) -> np.ndarray:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rotation).ravel())
    return quat


def _build_model(mujoco, pieces, n, bin_, mass, com, inertia, gravity, timestep, friction):
    spec = mujoco.MjSpec()
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.gravity = gravity
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.default.geom.condim = 6
    spec.default.geom.friction = [friction, TORSIONAL_FRICTION, ROLLING_FRICTION]
    for i, (v, f) in enumerate(pieces):
        spec.add_mesh(name=f"piece{i}", uservert=v.ravel().tolist(), userface=f.ravel().tolist())
    for i in range(5):  # floor, walls -x, +x, -y, +y
        center, half = bin_.box(i)
        spec.worldbody.add_geom(name=f"bin{i}", type=mujoco.mjtGeom.mjGEOM_BOX, pos=center, size=half)
    full_inertia = [inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]]
    for k in range(n):
        body = spec.worldbody.add_body(name=f"part{k}", pos=_parking_spot(k, bin_))
        body.add_freejoint()
        # The body frame is the part frame; its mass properties are the part mesh's own (MuJoCo would otherwise
        # take them from the convex pieces, which overlap and fill the pockets).
        body.explicitinertial = True
        body.mass = mass
        body.ipos = com
        body.fullinertia = full_inertia
        for i in range(len(pieces)):
            # MuJoCo re-centres a mesh at its centroid and compensates in the geom's pose, so the body frame stays
            # the mesh's frame (checked by the tests: a part on the floor has its lowest vertex at z = 0).
            body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"piece{i}", contype=0, conaffinity=0)
    try:
        return spec.compile()
    except Exception as e:
        raise Error(f"MuJoCo could not build the pile model: {e}") from e


def _parking_spot(k: int, bin_) -> list:
    # Parts not yet dropped wait below the bin, apart from each other, with collisions off.
    return [0.0, 0.0, -bin_.floor_thickness - 1.0 - 0.5 * k]


def drop_pile(
    part,
    n,
    seed,
    bin=None,
    *,
    cache_dir=None,
    density: float = DENSITY,
    friction: float = FRICTION,
    timestep: float = 0.004,
    drop_clearance: float = 0.05,
    speed_threshold: float = 0.01,
    hold_time: float = 0.2,
    max_settle_time: float = 5.0,
    retries: int = 3,
    tolerance: float = 1e-3,
    drop_area: Optional[Tuple[float, float]] = None,
    progress=None,
) -> Pile:
    """Drops ``n`` instances of ``part`` one at a time into ``bin`` and returns the pile at rest (module doc).

    ``part``: a :class:`bestpick.Mesh` (metres, part frame) or the path of a mesh file in metres; it must be closed.
    ``seed``: an integer >= 0; the same seed gives the same pile. ``bin``: a :class:`bestpick.Bin`, default
    ``bestpick.Bin()`` (0.40 × 0.30 × 0.12 m, which holds 25 demo con-rods). ``tolerance`` [m]: how far a vertex may
    lie outside the bin's inner volume (contacts are soft). ``drop_area`` (x, y) [m]: release the parts over this
    rectangle about the bin's centre instead of over its whole inner floor; with a bin much larger than the area it
    drops a pile onto what is in effect a ground plane (the paper's Section 4.2.1). ``timestep``: the standard
    model's; the stiff model's is at most this too. Raises :class:`bestpick.InputError` on bad arguments and
    :class:`UnsettledError` (a :class:`bestpick.Error`) when a part does not come to rest inside the bin.
    ``progress``: a handler like that of :func:`bestpick.set_progress_handler` (the CLI's progress bar), told of the
    convex decomposition and of each part dropped.
    """
    n = _check_int(n, "n (number of parts; no parts to drop)", 1)
    seed = _check_int(seed, "seed", 0)
    retries = _check_int(retries, "retries", 0)
    for value, name in [
        (density, "density"),
        (friction, "friction"),
        (timestep, "timestep"),
        (drop_clearance, "drop_clearance"),
        (speed_threshold, "speed_threshold"),
        (hold_time, "hold_time"),
        (max_settle_time, "max_settle_time"),
        (tolerance, "tolerance"),
    ]:
        _check_positive(value, name)
    bin_ = Bin() if bin is None else bin
    if not isinstance(bin_, Bin):
        raise InputError(f"bin: expected a bestpick.Bin, got {type(bin_).__name__}")
    bin_.validate("bin")
    if drop_area is None:
        area = (bin_.inner_x, bin_.inner_y)
    else:
        try:
            area = tuple(float(v) for v in drop_area)
        except (TypeError, ValueError):
            raise InputError(f"drop_area: expected (x, y) in metres, got {drop_area!r}") from None
        if (
            len(area) != 2
            or not all(np.isfinite(v) and 0 < v for v in area)
            or area[0] > bin_.inner_x
            or area[1] > bin_.inner_y
        ):
            raise InputError(
                f"drop_area: expected (x, y) > 0 within the bin's inner {bin_.inner_x:g} x "
                f"{bin_.inner_y:g} m, got {drop_area!r}"
            )
    mesh = _as_mesh(part)
    volume = mesh.volume  # raises InputError for an open mesh
    if not volume > 0:
        raise InputError("part: the mesh encloses no volume (inside out?)")
    extents = np.sort(np.asarray(mesh.extents))
    inner = np.sort([bin_.inner_x, bin_.inner_y, bin_.wall_height])
    if np.any(extents > inner):
        raise InputError(
            f"bin: its inner volume {bin_.inner_x:g} x {bin_.inner_y:g} x {bin_.wall_height:g} m is smaller than the "
            f"part ({' x '.join(f'{e:g}' for e in np.asarray(mesh.extents))} m) in every axis-aligned orientation"
        )

    mujoco = _import_mujoco()
    report = progress or (lambda stage, done, total: None)
    report("convex decomposition", 0, 1)  # seconds when not cached
    decomposition = convex_decomposition(mesh, cache_dir=cache_dir)
    report("convex decomposition", 1, 1)

    start = time.perf_counter()
    world_from_bin = np.asarray(bin_.world_from_bin, dtype=np.float64)
    gravity = world_from_bin[:3, :3].T @ np.array([0.0, 0.0, -GRAVITY])
    mass = density * volume
    model = _build_model(
        mujoco,
        decomposition.pieces,
        n,
        bin_,
        mass,
        np.asarray(mesh.center_of_mass),
        density * np.asarray(mesh.inertia),
        gravity,
        timestep,
        friction,
    )
    data = mujoco.MjData(model)
    sim = _Simulation(mujoco, model, data, np.array(mesh.vertices), bin_, tolerance, area)
    stiff_timestep = min(timestep, STIFF_TIMESTEP, STIFF_STEP_PER_THICKNESS * thickness(mesh))
    if thickness(mesh) < THIN:
        sim.stiffen(stiff_timestep)

    rng = np.random.default_rng(seed)
    settle_times = np.zeros(n)
    final_speeds = np.zeros(n)
    attempts = np.zeros(n, dtype=int)
    timesteps = np.zeros(n)
    state = np.zeros(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_INTEGRATION))
    report("simulate pile", 0, n)
    for k in range(n):
        mujoco.mj_getState(model, data, state, mujoco.mjtState.mjSTATE_INTEGRATION)
        reasons = []
        attempt, last = 0, retries
        while True:
            if attempt:
                mujoco.mj_setState(model, data, state, mujoco.mjtState.mjSTATE_INTEGRATION)
                sim.park(k)
            sim.release(k, rng, drop_clearance)
            settled, seconds, speed = sim.settle(k + 1, speed_threshold, hold_time, max_settle_time)
            problem = sim.outside(k + 1) if settled else f"still moving at {speed:.3g} m/s after {seconds:.3g} s"
            if problem is None:
                break
            reasons.append(problem)
            if attempt == last:
                if sim.stiff:
                    error = UnsettledError(
                        f"drop_pile: part {k} of {n} did not come to rest inside the bin in {attempt + 1} attempts: "
                        + "; ".join(reasons)
                    )
                    error.part, error.reason = k, problem
                    raise error
                # The standard model could not drop this part (see the module doc): this drop and the later ones
                # get the stiff model, and as many attempts again.
                sim.stiffen(stiff_timestep)
                last += retries + 1
            attempt += 1
        settle_times[k], final_speeds[k], attempts[k] = seconds, speed, attempt + 1
        timesteps[k] = model.opt.timestep
        report("simulate pile", k + 1, n)

    poses = np.array([world_from_bin @ sim.bin_from_part(k) for k in range(n)])
    return Pile(
        world_from_parts=poses,
        bin=bin_,
        seed=seed,
        settle_times=settle_times,
        final_speeds=final_speeds,
        attempts=attempts,
        timesteps=timesteps,
        at_rest=bool(sim.speeds(n).max() < speed_threshold),
        max_penetration=sim.max_penetration(),
        decomposition_seconds=decomposition.seconds,
        decomposition_from_cache=decomposition.from_cache,
        simulation_seconds=time.perf_counter() - start,
    )


class _Simulation:
    """The MuJoCo model and data of one pile, in the bin frame; body k + 1 is part k (body 0 is the world)."""

    def __init__(self, mujoco, model, data, vertices, bin_, tolerance, area=None):
        self.mj, self.model, self.data = mujoco, model, data
        self.vertices = vertices
        # A rigid motion moves each point by an affine function of the point, so the largest displacement of any
        # vertex is that of a corner of the part's bounding box.
        low, high = vertices.min(axis=0), vertices.max(axis=0)
        self.corners = np.array(
            [[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])]
        )
        self.bin, self.tolerance = bin_, tolerance
        self.area = area if area is not None else (bin_.inner_x, bin_.inner_y)
        self.n = model.nbody - 1
        self.chunk = max(1, int(round(CHECK_INTERVAL / model.opt.timestep)))
        self.stiff = False
        mujoco.mj_forward(model, data)
        self.last = self._corner_positions()

    def stiffen(self, timestep: float) -> None:
        """The stiff model from now on (module doc): a shorter time step and contacts with a time constant of two
        steps, set in the compiled model so that the standard one stays exactly as it was built."""
        self.model.opt.timestep = timestep
        self.model.geom_solref[:] = [2 * timestep, 1.0]
        self.chunk = max(1, int(round(CHECK_INTERVAL / timestep)))
        self.stiff = True

    def _collide(self, k: int, on: bool) -> None:
        body = k + 1
        first, count = self.model.body_geomadr[body], self.model.body_geomnum[body]
        self.model.geom_contype[first : first + count] = int(on)
        self.model.geom_conaffinity[first : first + count] = int(on)
        # The broad phase filters whole bodies by these first.
        self.model.body_contype[body] = int(on)
        self.model.body_conaffinity[body] = int(on)

    def park(self, k: int) -> None:
        """Part k (and the later ones) back below the bin, at rest, without collisions."""
        self._collide(k, False)
        self._hold_parked(k)

    def _hold_parked(self, first: int) -> None:
        for j in range(first, self.n):
            qpos, qvel = self.model.jnt_qposadr[j], self.model.jnt_dofadr[j]
            self.data.qpos[qpos : qpos + 7] = _parking_spot(j, self.bin) + [1.0, 0.0, 0.0, 0.0]
            self.data.qvel[qvel : qvel + 6] = 0.0

    def bin_from_part(self, k: int) -> np.ndarray:
        pose = np.eye(4)
        pose[:3, :3] = self.data.xmat[k + 1].reshape(3, 3)
        pose[:3, 3] = self.data.xpos[k + 1]
        return pose

    def _part_vertices(self, k: int) -> np.ndarray:
        pose = self.bin_from_part(k)
        return self.vertices @ pose[:3, :3].T + pose[:3, 3]

    def release(self, k: int, rng, clearance: float) -> None:
        """Part k at a random orientation, its bounding box over the inner floor, `clearance` above the pile."""
        top = max([self._part_vertices(j)[:, 2].max() for j in range(k)], default=0.0)
        rotation = _random_rotation(rng)
        rotated = self.vertices @ rotation.T
        low, high = rotated.min(axis=0), rotated.max(axis=0)
        position = np.zeros(3)
        for axis, half in ((0, self.area[0] / 2), (1, self.area[1] / 2)):
            lo, hi = -half - low[axis] + self.tolerance, half - high[axis] - self.tolerance
            u = rng.uniform()  # drawn even when the range is empty, so that the stream does not depend on it
            position[axis] = lo + u * (hi - lo) if hi > lo else -(low[axis] + high[axis]) / 2
        position[2] = top + clearance - low[2]
        qpos, qvel = self.model.jnt_qposadr[k], self.model.jnt_dofadr[k]
        self.data.qpos[qpos : qpos + 3] = position
        self.data.qpos[qpos + 3 : qpos + 7] = _mat_to_quat(rotation, self.mj)
        self.data.qvel[qvel : qvel + 6] = 0.0
        self._collide(k, True)
        self.mj.mj_forward(self.model, self.data)
        self.last = self._corner_positions()

    def _corner_positions(self) -> np.ndarray:
        rotations = self.data.xmat[1:].reshape(-1, 3, 3)
        return np.einsum("bij,cj->bci", rotations, self.corners) + self.data.xpos[1:, None, :]

    def _update_speeds(self, seconds: float) -> None:
        now = self._corner_positions()
        self._speeds = np.linalg.norm(now - self.last, axis=2).max(axis=1) / seconds
        self.last = now

    def speeds(self, count: int) -> np.ndarray:
        """Each of the first `count` parts' speed [m/s] over the last check interval (see the module doc)."""
        return self._speeds[:count]

    def settle(self, count: int, threshold: float, hold: float, limit: float):
        """Steps until the first `count` parts stayed slower than `threshold` for `hold` seconds, or `limit`.

        Returns (settled, seconds simulated, largest speed at the end)."""
        start = self.data.time
        calm_since = None
        while True:
            self.mj.mj_step(self.model, self.data, nstep=self.chunk)
            self._hold_parked(count)
            self.mj.mj_kinematics(self.model, self.data)
            self._update_speeds(self.chunk * self.model.opt.timestep)
            speed = float(self.speeds(count).max())
            elapsed = self.data.time - start
            if speed < threshold:
                calm_since = self.data.time if calm_since is None else calm_since
                if self.data.time - calm_since >= hold - 1e-9:
                    return True, elapsed, speed
            else:
                calm_since = None
            if elapsed >= limit:
                return False, elapsed, speed

    def outside(self, count: int) -> Optional[str]:
        """None when the first `count` parts lie inside the bin, else what is wrong."""
        self.mj.mj_forward(self.model, self.data)
        for j in range(count):
            points = self._part_vertices(j)
            # The inner volume is an axis-aligned box in the bin frame: the extreme vertices along its axes decide.
            extremes = points[np.concatenate([points.argmin(axis=0), points.argmax(axis=0)])]
            for p in extremes:
                # Above the walls counts as inside (a full bin: 13 pulleys of 140 mm stack higher than 120 mm walls),
                # over them does not.
                if not self.bin.inner_contains([p[0], p[1], min(p[2], self.bin.wall_height)], self.tolerance):
                    return f"part {j} is not inside the bin (a vertex at {np.round(p, 4).tolist()} m, bin frame)"
        return None

    def max_penetration(self) -> float:
        self.mj.mj_forward(self.model, self.data)
        dist = self.data.contact.dist[: self.data.ncon]
        return float(max(0.0, -dist.min())) if len(dist) else 0.0
