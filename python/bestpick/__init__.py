"""bestpick: grasp planning for vision-guided randomized bin-picking with a two-fingered gripper.

The C++ core is ``bestpick._core``, one submodule per C++ module; this package re-exports them as
``bestpick.mesh``, ``bestpick.quality``, ``bestpick.pile``, ... and their names at its top level. Units are SI
(metres, radians); poses are 4x4 float64 arrays. Bad input raises :class:`InputError` (a :class:`ValueError`).
"""

import atexit as _atexit
import logging as _logging
from pathlib import Path as _Path

import sys as _sys

from . import _core

# The public API: the core's names by module (bestpick.mesh, bestpick.quality, ... hold them too).
from ._core.core import (  # noqa: F401
    Error,
    InputError,
    LogLevel,
    get_num_threads,
    pose_from_json,
    pose_from_matrix,
    pose_to_json,
    set_log_threshold,
    set_num_threads,
    set_progress_handler,
    unit_scale,
)
from ._core.mesh import (  # noqa: F401
    ConrodParams,
    ConrodStyle,
    Mesh,
    PartModel,
    Topology,
    Wireframe,
    auto_wireframe,
    conrod_wireframe,
    diagnose_solid,
    example_part,
    example_part_description,
    example_part_names,
    extrude,
    implausible_part_reason,
    make_conrod,
    prepare_solid,
    resting_poses,
    revolve,
    skeleton,
)
from ._core.gripper import Gripper  # noqa: F401
from ._core.grasp import MAX_GRID_SAMPLES, SamplingGrid  # noqa: F401
from ._core.quality import (  # noqa: F401
    Funnel,
    GenerateOptions,
    GraspParameters,
    GraspSet,
    content_hash,
    epsilon_quality,
    evaluate_grasps,
    generate_grasps,
)
from ._core.perception import (  # noqa: F401
    PinholeCamera,
    SgbmParameters,
    StereoCamera,
    compute_disparity,
    downsample_depth,
    downsample_for_cell,
    fill_invalid,
    pyramid_camera,
    pyramid_level,
    refine_disparity,
    sgbm_at_level,
)
from ._core.pile import Bin, Burial, PileModel, PileOptions, measure_burial  # noqa: F401
from ._core.picks import BUDGET_SPREAD, DEFAULT_SWEEP_BUDGET, SWEEP_CHECKS_PER_SECOND, Picks, plan_picks  # noqa: F401
from ._core.io import (  # noqa: F401
    BOP_MIN_VISIBLE,
    MAX_CANDIDATES,
    Scene,
    SceneCandidate,
    counts_to_depth,
    depth_to_counts,
    load_bop_camera,
    load_bop_ground_truth,
    load_bop_results,
    load_bop_visible_fractions,
    load_grasp_poses,
    load_stereo_calibration,
    picks_to_json,
    read_depth_png,
    read_gray_image,
    save_stereo_calibration,
    scene_from_bop,
    write_png,
)
from ._core.cycle import CycleResult, run_cycle  # noqa: F401
from ._core.synth import (  # noqa: F401
    BIN_ID,
    NOTHING_ID,
    DepthSensorOptions,
    RenderScene,
    Rendering,
    StereoRenderOptions,
    render,
    visible_fractions,
)

# The core's modules as modules of the package: `import bestpick.mesh`, `from bestpick.pile import PileModel`.
# (bestpick.synth is the Python module of synthetic bins, which re-exports the core's rendering.)
for _name in ("core", "mesh", "gripper", "grasp", "quality", "perception", "pile", "picks", "io", "cycle"):
    _sys.modules[f"{__name__}.{_name}"] = globals()[_name] = getattr(_core, _name)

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
_core.core.set_log_handler(_forward_log)
# Hand the handlers back to C++ before the interpreter goes away.
_atexit.register(_core.core.set_log_handler, None)
_atexit.register(_core.core.set_progress_handler, None)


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
