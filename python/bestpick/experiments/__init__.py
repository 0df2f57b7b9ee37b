"""The paper's experiments (Chapter 4 of the thesis), rerun with bestpick on the demo con-rod and the default
gripper to set its results beside ours: ``bestpick experiment {all,grasps,sim-piles,stereo-piles} -o DIR [--quick]
[--seed N]``.

1. **Grasp generation** (Section 4.1): the funnel of Table 4.2 at the chosen μ (:data:`MU`, GraspIt!'s
   rubber on metal) and at μ = 0.2, 0.3, 0.5 and 1.0 beside the paper's, the T shapes of Figure 4.1, and {N}
   (Figure 4.2: on the grid; a nominal grasp that is not robust is flagged and has Q = −1).
2. **Simulated piles** (Section 4.2.1, Tables 4.3-4.4): piles of 25 con-rods dropped one at a time (MuJoCo); the
   last 15 dropped are the candidates; {G} = the top 10 % of the robust set, {N} = the 12 nominal grasps. A
   candidate is valid when at least one grasp of the set is collision-free against the ground and every other
   part: exact meshes at the simulated poses, no camera (:meth:`bestpick.PileModel.from_parts`). Run on a ground
   plane as the thesis did (a bin so large that no part comes near its walls, :data:`GROUND`) and, the realistic
   variant, in the default walled bin. The gripper is the real one, clearance level 1 (unity scale factors): the
   earlier work this section reproduces had no clearance computation, and the poses are exact. Mean valid
   candidates of {G} and {N} and a paired t-test, for each variant.
3. **Stereo piles** (Section 4.2.2, Tables 4.5-4.8, Figure 4.4, Figure B.1): piles of 13 con-rods, rendered as an
   active stereo pair, the 3 most visible parts as candidates, the whole online stage (SGBM, cull, fill, surface,
   instances, bin), eta = 120, clearance levels 1-3; the per-pile table, the summary with the gamma fit (alpha = 2),
   the bar chart, the histograms and the paper's four observations checked one by one.
4. **Beyond the paper**: the online cycle time per pile, and the effect of pose-estimation noise on the clear-pick
   counts (and how many of the picks planned on noisy poses would really hit a part).

Dropped piles are cached (``$BESTPICK_CACHE_DIR/piles`` or ``~/.cache/bestpick/piles``), keyed by everything that
decides them, so a rerun only redoes the planning. They are dropped in parallel, one process per core
(``--workers``), each pile written to the cache as soon as it is done: an interrupted run loses only the piles in
flight, and the next run drops only the missing ones. A pile depends on its seed alone, so the piles, and every
number of the report, are the same for any number of workers. Outputs (``REPORT.md``, ``summary.json``, PNG figures) are
written under temporary names inside DIR and renamed into place together at the end (:class:`StagedOutputs`): a
failed run leaves no partial file.
"""

import json
import subprocess
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

import bestpick
from bestpick._outputs import StagedOutputs, output_folder

from .config import (
    FULL,
    GROUND,
    MU,
    MU_SENSITIVITY,
    PARTS,
    QUICK,
    STEREO_SEED_OFFSET,
    Context,
    Sizes,  # noqa: F401
    _prepare,
    mirror_twins,
)
from .figures import _pyplot
from .grasps import run_grasps
from .oracle import check_parts as check_oracle_parts
from .oracle import run_oracle
from .paper import PAPER, paper_table_4_7  # noqa: F401
from .piles import default_workers, dropped_piles, pile_cache_dir, simulate_piles, simulated_pile  # noqa: F401
from .report import _report
from .sim_piles import run_sim_piles
from .stats import betainc, format_p, gamma_pdf, gamma_sigma, paired_t_test, student_t_two_sided  # noqa: F401
from .stereo_piles import check_observations, run_stereo_piles, stereo_summary  # noqa: F401

__all__ = [
    "FULL",
    "GROUND",
    "MU",
    "MU_SENSITIVITY",
    "PAPER",
    "PARTS",
    "QUICK",
    "STEREO_SEED_OFFSET",
    "Sizes",
    "betainc",
    "check_observations",
    "default_workers",
    "dropped_piles",
    "format_p",
    "gamma_pdf",
    "gamma_sigma",
    "mirror_twins",
    "paired_t_test",
    "paper_table_4_7",
    "pile_cache_dir",
    "register",
    "run",
    "run_grasps",
    "run_sim_piles",
    "run_stereo_piles",
    "simulate_piles",
    "simulated_pile",
    "stereo_summary",
    "student_t_two_sided",
]


def _git_commit():
    try:
        root = Path(__file__).resolve().parents[2]
        out = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True, text=True, timeout=5
        )
        return out.stdout.strip() or None if out.returncode == 0 else None
    except (OSError, subprocess.SubprocessError):
        return None


def _versions():
    from importlib import metadata

    versions = {"bestpick": bestpick.__version__}
    for name in ("mujoco", "coacd", "numpy", "matplotlib"):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def load_previous(path):
    """An earlier run's summary.json, for the report's section on what changed since it; InputError naming the
    file when it cannot be read or is not such a summary."""
    try:
        previous = json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise bestpick.InputError(f"--previous {path}: no such file") from None
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise bestpick.InputError(f"--previous {path}: expected an earlier run's summary.json ({e})") from None
    if (
        not isinstance(previous, dict)
        or not isinstance(previous.get("run"), dict)
        or not any(isinstance(previous.get(k), dict) for k in ("grasps", "sim_piles", "stereo_piles"))
    ):
        raise bestpick.InputError(
            f"--previous {path}: expected an earlier run's summary.json (with 'run' and at "
            "least one of 'grasps', 'sim_piles', 'stereo_piles')"
        )
    return previous


def run(
    which,
    output,
    quick=False,
    seed=1,
    sizes=None,
    cache_dir=None,
    log=None,
    command=None,
    workers=None,
    cluster=False,
    address=None,
    engine=None,
    previous=None,
    progress=None,
):
    """Runs `which` ("all", "grasps", "sim-piles" or "stereo-piles") and writes REPORT.md, summary.json and the
    PNG figures into the folder `output`, all at the end (a failed run writes nothing). `sizes` overrides the
    sizes (:data:`FULL`, or :data:`QUICK` with `quick`); `workers` is the number of processes the piles are dropped
    in (default one per core). With `cluster` the piles are Ray tasks instead, one per pile, and so are the sweeps
    (the μ funnel's grasp sets, the planning on every simulated and stereo pile: :mod:`.sweeps`), on a local Ray
    instance or on the cluster at `address` (``ray://HEAD:10001``, ``HEAD:6379`` or ``auto``), or on `engine` (a
    :class:`bestpick.catalog.RayEngine`, left running); the piles and every number but the timings are the same.
    `previous`, the path of an earlier run's summary.json, adds a section on what changed since it to the report.
    `progress`, a handler like that of :func:`bestpick.set_progress_handler` (the CLI's bar), is told of the run's
    parts and of each part's piles (default: a bar of the run's own on stderr). Returns the summary (what
    summary.json holds)."""
    if which not in ("all",) + PARTS:
        raise bestpick.InputError(f"experiment: expected one of all, {', '.join(PARTS)}; got {which!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise bestpick.InputError(f"--seed: expected an integer >= 0, got {seed!r}")
    sizes = sizes or (QUICK if quick else FULL)
    workers = default_workers() if workers is None else workers
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise bestpick.InputError(f"--workers: expected an integer >= 1, got {workers!r}")
    for name in ("sim_piles", "sim_parts", "stereo_piles", "stereo_parts", "eta", "oracle_piles", "oracle_parts"):
        value = getattr(sizes, name)
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise bestpick.InputError(f"experiment sizes: {name} must be an integer >= 1, got {value!r}")
    if not 0 < sizes.top_fraction <= 1:
        raise bestpick.InputError(f"experiment sizes: top_fraction must be in (0, 1], got {sizes.top_fraction}")
    if not 1 <= sizes.stereo_candidates <= sizes.stereo_parts:
        raise bestpick.InputError(f"experiment sizes: expected 1..{sizes.stereo_parts} stereo candidates")
    if which in ("all", "oracle"):
        check_oracle_parts(sizes.oracle_part_names)  # before any work: a part the renderer cannot drop
    previous = load_previous(previous) if previous is not None else None
    out = output_folder(output, create=False)  # made once the dependencies are there
    own_engine = engine is None and (cluster or address is not None)
    if own_engine:
        from bestpick.catalog.engine import RayEngine, check_address, import_ray

        import_ray()  # ImportError naming the extra
        if address is not None:
            check_address(address)  # an unreachable cluster fails in seconds, not after the grasp sets
        engine = RayEngine(address=address)
    log = log or (lambda message: None)
    # Fail fast on a missing optional dependency, not after an hour of piles: matplotlib for every part's figures,
    # MuJoCo and CoACD for the piles (ImportError naming the extra to install).
    try:
        _pyplot()
    except ImportError as e:
        raise ImportError('bestpick experiment draws figures with matplotlib: pip install "bestpick[plot]"') from e
    if which != "grasps":
        from bestpick import sim

        sim._import_mujoco()
        sim._import_coacd()
    output_folder(out)
    try:
        return _run(
            which,
            out,
            quick,
            seed,
            sizes,
            cache_dir,
            log,
            command,
            workers,
            engine,
            "ray" + (f" at {address}" if address else "") if engine is not None else None,
            previous,
            progress,
        )
    finally:
        if own_engine:
            engine.close()


def _run(
    which, out, quick, seed, sizes, cache_dir, log, command, workers, engine, cluster, previous=None, progress=None
):
    started = time.gmtime()
    start = time.perf_counter()
    with StagedOutputs() as outputs:
        ctx = Context(
            sizes=sizes,
            seed=int(seed),
            output=out,
            outputs=outputs,
            cache_dir=cache_dir,
            log=log,
            workers=int(workers),
            engine=engine,
            progress_handler=progress,
        )
        parts = PARTS if which == "all" else (which,)
        stages = ctx.progress(f"experiment {which}")  # the grasp sets, then each part
        stages(0, len(parts) + 1)
        _prepare(ctx)
        stages(1, len(parts) + 1)
        summary = {
            "run": {
                "command": command or f"bestpick experiment {which}",
                "which": which,
                "quick": bool(quick),
                "seed": int(seed),
                "sizes": asdict(sizes),
                "versions": _versions(),
                "commit": _git_commit(),
                "threads": bestpick.get_num_threads(),
                "workers": int(workers),
                "cluster": cluster,
                "mu": ctx.mu,
                "started": time.strftime("%Y-%m-%d %H:%M", started),
            }
        }
        runners = {
            "grasps": run_grasps,
            "sim-piles": run_sim_piles,
            "stereo-piles": run_stereo_piles,
            "oracle": run_oracle,
        }
        for i, part in enumerate(parts):
            summary[part.replace("-", "_")] = runners[part](ctx)
            stages(i + 2, len(parts) + 1)
        summary["failures"] = ctx.failures
        summary["run"]["seconds"] = time.perf_counter() - start
        summary["figures"] = list(ctx.figures)
        outputs.path(out / "summary.json").write_text(
            json.dumps(summary, indent=1, default=_json_default) + "\n", encoding="utf-8"
        )
        outputs.path(out / "REPORT.md").write_text(_report(summary, previous), encoding="utf-8")
    log(
        f"wrote {out / 'REPORT.md'}, {out / 'summary.json'} and {len(ctx.figures)} figures "
        f"in {summary['run']['seconds'] / 60:.1f} min"
    )
    return summary


def _json_default(value):
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON: {type(value).__name__}")


def cmd_experiment(args):
    sizes = QUICK if args.quick else FULL
    overrides = {}
    if args.sim_piles is not None:
        overrides["sim_piles"] = args.sim_piles
    if args.stereo_piles is not None:
        overrides["stereo_piles"] = args.stereo_piles
    if args.oracle_piles is not None:
        overrides["oracle_piles"] = args.oracle_piles
    if args.oracle_parts is not None:
        overrides["oracle_part_names"] = tuple(args.oracle_parts)
    if overrides:
        sizes = replace(sizes, **overrides)
    run(
        args.which,
        args.output,
        quick=args.quick,
        seed=args.seed,
        sizes=sizes,
        cache_dir=args.cache,
        log=print,
        command="bestpick " + " ".join(getattr(args, "argv", []) or ["experiment", args.which]),
        workers=args.workers,
        cluster=args.cluster,
        address=args.address,
        previous=args.previous,
        progress=getattr(args, "progress", None),
    )
    return 0


def register(subparsers):
    """Adds ``bestpick experiment`` to the CLI's sub-commands."""
    from bestpick.cli import _integer  # the CLI's checked integers, with its messages

    p = subparsers.add_parser("experiment", help="rerun the paper's experiments (Chapter 4) and write a report")
    p.add_argument("which", choices=("all",) + PARTS, help="all, or one part: grasps, sim-piles, stereo-piles, oracle")
    p.add_argument("-o", "--output", required=True, help="folder for REPORT.md, summary.json and the figures")
    p.add_argument("--quick", action="store_true", help="the test suite's small sizes instead of the paper's")
    p.add_argument(
        "--seed", type=_integer(0, 2**32 - 1), default=1, help=f"first seed of the piles, 0..{2**32 - 1} (default 1)"
    )
    p.add_argument(
        "--sim-piles", type=_integer(1, 10000), default=None, help="number of simulated piles, 1..10000 (default 100)"
    )
    p.add_argument(
        "--stereo-piles", type=_integer(1, 10000), default=None, help="number of stereo piles, 1..10000 (default 30)"
    )
    p.add_argument(
        "--oracle-piles", type=_integer(1, 10000), default=None, help="oracle piles per part, 1..10000 (default 20)"
    )
    p.add_argument(
        "--oracle-parts",
        type=lambda text: [name.strip() for name in text.split(",") if name.strip()],
        default=None,
        metavar="NAMES",
        help="the oracle's parts, comma-separated zoo parts (bestpick example-part --list) or con-rod "
        "(default t-bracket,l-bracket,con-rod)",
    )
    p.add_argument("--cache", default=None, help="cache folder of dropped piles (default ~/.cache/bestpick/piles)")
    p.add_argument(
        "--workers",
        type=_integer(1, 1024),
        default=None,
        help="processes the piles are dropped in, 1..1024 (default: one per core); the piles do not depend on it",
    )
    p.add_argument(
        "--previous",
        default=None,
        metavar="SUMMARY",
        help="an earlier run's summary.json: the report gets a section on what changed since it",
    )
    p.add_argument(
        "--cluster",
        action="store_true",
        help="run the piles' simulations and the sweeps (the mu funnel's grasp sets, the planning on "
        "every pile) as Ray tasks on a local Ray instance (bestpick[cluster]), instead of --workers "
        "processes and this process; the results do not depend on it",
    )
    p.add_argument(
        "--address",
        metavar="ADDR",
        help="with --cluster (implied): the Ray cluster at ray://HEAD:10001, HEAD:6379 or auto",
    )
    p.set_defaults(run=cmd_experiment)
    return p
