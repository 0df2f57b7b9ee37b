"""The catalogue's tasks, as they run on a worker (a Ray worker process, or the driver itself on the sequential
path): everything they need comes in as arguments (the part mesh as the bytes of its file, the gripper as its
file's text, the grasp set as its compressed file) and everything they make goes back in their return value, so
that a worker needs no shared file system. A task never raises for its input: a failure is an outcome
``{"status": "failed", "error": {"kind": ..., "message": ...}}``, recorded like a result.

The source of this module is part of the code fingerprint (:func:`code_version`) that keys every result: a change
here redoes the tasks, a change to the report (the rest of the package) does not.

Kinds: ``grasps`` (one per part and gripper: the grasp set with its funnel, coverage and resting-pose table),
``pile`` (one per part and seed: a simulated pile, MuJoCo) and ``picks`` (one per part, gripper and pile: how many
of the pile's candidates have a clear grasp)."""

import functools
import gzip
import hashlib
import io
import logging
import os
import socket
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

import bestpick

#: Stands for the part's file in messages: a worker reads a temporary copy, whose name the driver replaces by the
#: real file's path when it reports the message.
PART_TOKEN = "<part>"

#: The clearance level a pile candidate's grasp must be clear at (the exact meshes and poses need no buffer, as in
#: the experiments' simulated piles).
PILE_CLEARANCE = 1


# --- what decides the results -------------------------------------------------------------------------------------


def _file_digest(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()[:16]


def _version(module):
    from importlib import metadata

    try:
        return metadata.version(module)
    except metadata.PackageNotFoundError:
        return None


@functools.lru_cache(maxsize=None)
def code_version(kind):
    """The code that decides a task's results, as a dict: bestpick's version, the hashes of the compiled core and
    of this module, and for piles the simulation's source and the versions of MuJoCo and CoACD. Part of every
    task's key; a worker reports its own, and the driver refuses a worker whose code differs from its own."""
    from bestpick import _core

    version = {"bestpick": bestpick.__version__, "core": _file_digest(_core.__file__), "tasks": _file_digest(__file__)}
    if kind == "pile":
        from bestpick import sim

        version.update(sim=_file_digest(sim.__file__), mujoco=_version("mujoco"), coacd=_version("coacd"))
    return version


# --- running one task ---------------------------------------------------------------------------------------------


class TaskFailure(Exception):
    """A task's failure that is a result (its kind: mesh, generation, no-grasps, pile)."""

    def __init__(self, kind, message, result=None):
        super().__init__(message)
        self.kind = kind
        self.result = result


@contextmanager
def _captured_warnings(messages):
    """The core's warnings (a repaired mesh) during a task, into `messages` instead of the handlers of the
    "bestpick" logger (the command line's, which prints them at the end of a command)."""
    logger = logging.getLogger("bestpick")
    saved, propagate = logger.handlers[:], logger.propagate

    class Capture(logging.Handler):
        def emit(self, record):
            messages.append(record.getMessage())

    logger.handlers = [Capture(logging.WARNING)]
    logger.propagate = False
    try:
        yield
    finally:
        logger.handlers, logger.propagate = saved, propagate


def run_task(kind, spec, mesh, blob=None, threads=0):
    """Runs one task and returns its outcome (a dict): ``status`` (ok or failed), ``result`` (JSON-ready), ``error``
    ({kind, message} or None), ``payload`` (bytes or None: the compressed grasp set file), ``warnings``, and what
    the driver checks or times but does not record with the results: ``code`` (:func:`code_version`), ``host``,
    ``seconds``. `spec`: the task's small inputs (dict); `mesh`: the bytes of the part's file; `blob`: the grasp
    set's compressed file (picks); `threads`: the core's thread count for the task (0: leave it)."""
    start = time.perf_counter()
    if threads:
        bestpick.set_num_threads(int(threads))
    warnings = []
    outcome = {"status": "ok", "result": None, "error": None, "payload": None}
    with _captured_warnings(warnings), tempfile.TemporaryDirectory(prefix="bestpick-task-") as folder:
        try:
            outcome["result"], outcome["payload"] = _KINDS[kind](spec, mesh, blob, Path(folder))
        except TaskFailure as e:
            outcome.update(
                status="failed", result=e.result, error={"kind": e.kind, "message": _one_line(e).replace(folder, "")}
            )
        except Exception as e:  # noqa: BLE001 - a bug is recorded too, and the catalogue goes on
            outcome.update(
                status="failed", error={"kind": "internal", "message": f"{type(e).__name__}: {_one_line(e)}"}
            )
    outcome.update(
        warnings=list(dict.fromkeys(warnings)),
        code=code_version(kind),
        host=socket.gethostname(),
        pid=os.getpid(),
        seconds=time.perf_counter() - start,
    )
    return outcome


def _one_line(error):
    return " ".join(line.strip() for line in str(error).splitlines() if line.strip())


def _load_part(spec, mesh, folder):
    """The part mesh from its file's bytes (a temporary copy named after the real file's format)."""
    path = folder / f"part{spec['suffix']}"
    path.write_bytes(mesh)
    try:
        return bestpick.Mesh.load(str(path), unit=spec["unit"])
    except bestpick.InputError as e:
        raise TaskFailure("mesh", str(e).replace(str(path), PART_TOKEN)) from None


def _solid(part):
    """The closed solid of the part (repaired as the offline stage repairs it, see docs/any-part.md,
    "Mesh preparation"), for the simulation and the pile's instances, which need a closed mesh."""
    try:
        _, solid, _ = bestpick.prepare_solid(mesh=part)
    except bestpick.InputError as e:
        raise TaskFailure("mesh", f"{PART_TOKEN}: {e}") from None
    return solid


def _plain(value):
    """A JSON-ready copy: numpy arrays and numbers as lists and Python numbers, result classes as dicts."""
    if isinstance(value, dict) or hasattr(value, "to_dict"):
        items = value.items() if isinstance(value, dict) else value.to_dict().items()
        return {str(k): _plain(v) for k, v in items}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def _grasps(spec, mesh, blob, folder):
    from bestpick.cli import _explain_no_robust_grasps
    from bestpick.parts import mesh_info

    from .inputs import load_gripper_text

    part = _load_part(spec, mesh, folder)
    try:
        info = mesh_info(part, PART_TOKEN, spec["unit"])
    except bestpick.InputError as e:
        raise TaskFailure("mesh", f"{PART_TOKEN}: {e}") from None
    gripper = load_gripper_text(spec["gripper"])
    if bestpick.content_hash(gripper=gripper) != spec["gripper_hash"]:
        raise RuntimeError("the gripper's content hash differs between the driver and the worker")
    options = bestpick.GenerateOptions(**spec["options"])
    try:
        grasps = bestpick.generate_grasps(part=part, wireframe=None, gripper=gripper, options=options)
    except bestpick.InputError as e:
        raise TaskFailure("generation", f"{PART_TOKEN}: {e}") from None
    analysis = grasps.analysis
    coverage = analysis["coverage"]
    result = {
        "part": {key: info[key] for key in ("triangles", "vertices", "closed", "extents", "volume")},
        "robust_grasps": len(grasps),
        "best_Q": float(grasps.Q[0]) if len(grasps) else None,
        "best_q": float(np.max(grasps.q)) if len(grasps) else None,
        "funnel": {k: int(v) for k, v in grasps.funnel.items()},
        "grid": {k: _plain(grasps.parameters[k]) for k in ("r_avg", "n_theta", "n_phi")},
        "preparation": _plain(analysis["preparation"]),
        "wireframe": _plain(analysis["wireframe"]),
        "coverage": None
        if coverage is None
        else {
            "covered_fraction": float(coverage["covered_fraction"]),
            "distance": float(coverage["distance"]),
            "uncovered_regions": len(coverage["uncovered"]),
        },
        "resting_poses": [
            {key: _plain(pose[key]) for key in ("probability", "down", "height", "margin", "pickable", "best_Q")}
            for pose in analysis["resting_poses"]
        ],
    }
    result["resting_pickable"] = float(sum(p["probability"] for p in result["resting_poses"] if p["pickable"] > 0))
    if not len(grasps):
        reason = io.StringIO()
        _explain_no_robust_grasps(grasps, out=reason)
        raise TaskFailure("no-grasps", reason.getvalue().strip(), result)
    # The file without the part's name and path, which are not part of the key: the driver writes them in.
    grasps.part_name, grasps.part_path, grasps.part_unit = "", "", spec["unit"]
    path = folder / "grasps.json"
    grasps.save(str(path))
    return result, gzip.compress(path.read_bytes(), compresslevel=6, mtime=0)


# CoACD stops the process on some meshes (a failed assertion is an abort, not an exception): it runs in a child
# process, which caches the pieces where drop_pile then finds them.
_DECOMPOSE = (
    "import sys\n"
    "import numpy as np\n"
    "import bestpick\n"
    "from bestpick import sim\n"
    "part = bestpick.Mesh(vertices=np.load(sys.argv[1]), faces=np.load(sys.argv[2]))\n"
    "try:\n"
    "    sim.convex_decomposition(part)\n"
    "except bestpick.Error as e:\n"
    "    sys.exit(' '.join(str(e).split()))\n"
)


def _decompose_apart(solid, folder):
    """The part's convex pieces into the simulation's cache, made in a child process unless they are there: a
    crash of CoACD is then the pile's failure, not the end of the catalogue."""
    import signal
    import subprocess
    import sys

    from bestpick import sim

    if (sim.default_cache_dir() / f"{sim.decomposition_key(solid)}.npz").is_file():
        return
    vertices, faces = folder / "vertices.npy", folder / "faces.npy"
    np.save(vertices, np.asarray(solid.vertices))
    np.save(faces, np.asarray(solid.faces))
    child = subprocess.run(
        [sys.executable, "-c", _DECOMPOSE, str(vertices), str(faces)], capture_output=True, text=True
    )
    if child.returncode < 0:
        try:
            name = signal.Signals(-child.returncode).name
        except ValueError:
            name = f"signal {-child.returncode}"
        raise TaskFailure(
            "pile",
            f"{PART_TOKEN}: the convex decomposition (CoACD) of the part crashed ({name}): "
            "its piles cannot be simulated",
        )
    if child.returncode != 0:
        lines = [line for line in child.stderr.splitlines() if line.strip()]
        raise TaskFailure("pile", f"{PART_TOKEN}: {lines[-1] if lines else 'the convex decomposition failed'}")


def _pile(spec, mesh, blob, folder):
    from bestpick import sim

    solid = _solid(_load_part(spec, mesh, folder))
    _decompose_apart(solid, folder)
    try:
        pile = sim.drop_pile(solid, spec["parts"], spec["seed"], bin=bestpick.Bin())
    except bestpick.InputError as e:
        raise TaskFailure("pile", f"{PART_TOKEN}: {e}") from None
    except bestpick.Error as e:  # a part that does not come to rest inside the bin
        raise TaskFailure("pile", str(e)) from None
    poses = np.asarray(pile.world_from_parts, dtype=np.float64)
    return {"world_from_parts": poses.tolist(), "simulation_seconds": float(pile.simulation_seconds)}, None


def _picks(spec, mesh, blob, folder):
    from .inputs import load_gripper_text

    solid = _solid(_load_part(spec, mesh, folder))
    path = folder / "grasps.json"
    path.write_bytes(gzip.decompress(blob))
    grasps = bestpick.GraspSet.load(str(path))
    gripper = load_gripper_text(spec["gripper"])
    pile = bestpick.PileModel.from_parts(
        bestpick.PartModel(solid), np.asarray(spec["poses"], dtype=np.float64), bestpick.Bin()
    )
    # The grasp set records the hash of the part as given; the pile's instances are its solid (the same part, or
    # its repair), hence no hash check.
    picks = bestpick.plan_picks(
        grasps, pile, gripper, eta=None, clearance=[PILE_CLEARANCE], candidates=spec["candidates"], check_hashes=False
    )
    clear = [int(picks["clear_per_candidate"][c]) for c in spec["candidates"]]
    return {"clear": clear, "valid": int(sum(c > 0 for c in clear))}, None


_KINDS = {"grasps": _grasps, "pile": _pile, "picks": _picks}
KINDS = tuple(_KINDS)
