"""bestpick: grasp planning for vision-guided randomized bin-picking with a two-fingered gripper.

The C++ core is ``bestpick._core``; this package re-exports it. Units are SI (metres, radians); poses are 4x4
float64 arrays. Bad input raises :class:`InputError` (a :class:`ValueError`).
"""

import atexit as _atexit
import logging as _logging
from pathlib import Path as _Path

from . import _core
from ._core import (  # noqa: F401  (the public API)
    BIN_ID,
    MAX_CANDIDATES,
    MAX_GRID_SAMPLES,
    NOTHING_ID,
    Bin,
    ConrodParams,
    CycleResult,
    DepthSensorOptions,
    Error,
    GenerateOptions,
    GraspSet,
    Gripper,
    InputError,
    LogLevel,
    Mesh,
    PartModel,
    PileModel,
    PileOptions,
    PinholeCamera,
    RenderScene,
    Scene,
    SceneCandidate,
    SgbmParameters,
    StereoCamera,
    StereoRenderOptions,
    Wireframe,
    auto_wireframe,
    compute_disparity,
    conrod_wireframe,
    content_hash,
    counts_to_depth,
    depth_to_counts,
    diagnose_solid,
    epsilon_quality,
    example_part,
    example_part_description,
    example_part_names,
    extrude,
    evaluate_grasps,
    fill_invalid,
    generate_grasps,
    get_num_threads,
    load_bop_camera,
    load_grasp_poses,
    load_stereo_calibration,
    make_conrod,
    picks_to_json,
    plan_picks,
    prepare_solid,
    pose_from_json,
    pose_from_matrix,
    pose_to_json,
    read_depth_png,
    read_gray_image,
    render,
    resting_poses,
    revolve,
    run_cycle,
    save_stereo_calibration,
    set_log_threshold,
    set_num_threads,
    set_progress_handler,
    skeleton,
    unit_scale,
    visible_fractions,
    write_png,
)

__version__ = _core.__version__

_log = _logging.getLogger("bestpick")
_LEVELS = {
    LogLevel.DEBUG: _logging.DEBUG,
    LogLevel.INFO: _logging.INFO,
    LogLevel.WARNING: _logging.WARNING,
    LogLevel.ERROR: _logging.ERROR,
}


def _forward_log(level, message):
    _log.log(_LEVELS.get(level, _logging.WARNING), message)


# The core's warnings (an open mesh, a repaired one) go to the "bestpick" logger.
_core.set_log_handler(_forward_log)
# Hand the handlers back to C++ before the interpreter goes away.
_atexit.register(_core.set_log_handler, None)
_atexit.register(_core.set_progress_handler, None)


def data_dir() -> _Path:
    """The folder of the data bestpick ships (the demo con-rod, its wire-frame, the default gripper)."""
    installed = _Path(__file__).resolve().parent / "data"
    if installed.is_dir():
        return installed
    # Running from a source tree (PYTHONPATH=python): the repository's data/.
    return _Path(__file__).resolve().parents[2] / "data"


def data_path(name: str) -> _Path:
    """A file of :func:`data_dir`, e.g. ``data_path("conrod/conrod.ply")``."""
    path = data_dir() / name
    if not path.exists():
        raise InputError(f"{name}: no such file in the bestpick data folder {data_dir()}")
    return path
