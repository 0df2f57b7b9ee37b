"""The paper's experiments (Chapter 4 of the thesis, issue 7), rerun with bestpick on the demo con-rod and the
default gripper: ``bestpick experiment {all,grasps,sim-piles,stereo-piles} -o DIR [--quick] [--seed N]``.

1. **Grasp generation** (Section 4.1): the funnel of Table 4.2 and the T shapes of Figure 4.1.
2. **Simulated piles** (Section 4.2.1, Tables 4.3-4.4): piles of 25 con-rods dropped one at a time (MuJoCo); the
   last 15 dropped are the candidates; {G} = the top 10 % of the robust set, {N} = the 12 nominal grasps. A
   candidate is valid when at least one grasp of the set is collision-free against the floor, the bin and every
   other part: exact meshes at the simulated poses, no camera (:meth:`bestpick.PileModel.from_parts`). The
   gripper is the real one, clearance level 1 (unity scale factors): the earlier work this section reproduces had
   no clearance computation, and the poses are exact. Mean valid candidates of {G} and {N} and a paired t-test.
3. **Stereo piles** (Section 4.2.2, Tables 4.5-4.8, Figure 4.4, Figure B.1): piles of 13 con-rods, rendered as an
   active stereo pair, the 3 most visible parts as candidates, the whole online stage (SGBM, cull, fill, surface,
   instances, bin), eta = 120, clearance levels 1-3; the per-pile table, the summary with the gamma fit (alpha = 2),
   the bar chart, the histograms and the paper's four observations checked one by one.
4. **Beyond the paper**: the online cycle time per pile, and the effect of pose-estimation noise on the clear-pick
   counts (and how many of the picks planned on noisy poses would really hit a part).

Dropped piles are cached (``$BESTPICK_CACHE_DIR/piles`` or ``~/.cache/bestpick/piles``), keyed by everything that
decides them, so a rerun only redoes the planning. Outputs (``REPORT.md``, ``summary.json``, PNG figures) are
written to a staging folder inside DIR and moved into place at the end: a failed run leaves no partial file.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import subprocess
import tempfile
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

import bestpick
from bestpick._progress import ProgressBar

PARTS = ("grasps", "sim-piles", "stereo-piles")

#: The paper's figures, for the side-by-side tables.
PAPER = {
    "table_4_2": {"samples": 26650, "feasible": 20501, "stable": 17367, "robust": 5011,
                  "feasible_pct": 76.9, "stable_pct": 65.2, "robust_pct": 18.8, "best_Q": 0.079},
    "table_4_3": {"piles": 100, "parts": 25, "candidates": 15, "top_fraction": 0.10, "grasps": 428},
    "table_4_4": {"valid_G": 8, "valid_N": 5, "p": 7.55e-25},
    "table_4_5": {"piles": 30, "parts": 13, "candidates": 3, "eta": 120, "levels": 3},
    "table_4_8": {  # level: (mean N, mean G, sigma N, sigma G, % of piles where G found more)
        1: (6.1, 56.1, 4.3, 39.7, 97), 2: (3.4, 28.0, 2.4, 19.8, 90), 3: (1.3, 9.8, 0.9, 7.0, 83)},
    "cycle_time": "on the order of minutes",
}

# Table 4.7 of the paper, per pile: clear picks and Q of the best pick for {N} and {G} at levels 1, 2, 3
# (N1 G1 N2 G2 N3 G3; Q -1 = "x", unstable; None = "n/a", no pick). The same checks run on it as on our piles.
_T47_COUNTS = """3 7 2 0 0 0|4 50 2 14 0 1|7 99 6 81 2 20|7 50 1 8 1 2|6 70 5 50 2 29|6 75 4 44 3 25|3 4 2 0 1 0|
2 52 2 43 1 23|5 39 3 20 0 3|6 88 4 80 1 31|13 135 9 84 4 27|4 20 1 8 1 2|6 27 5 5 2 0|6 56 4 20 0 1|3 41 2 18 2 11|
7 32 4 4 1 0|3 1 1 0 1 0|1 6 1 1 0 0|12 102 5 74 3 29|6 25 2 5 1 1|6 44 3 10 0 9|3 11 2 11 1 7|6 24 3 8 1 1|
9 120 5 65 1 2|6 54 3 10 1 2|10 85 5 15 2 0|12 115 5 53 2 8|10 117 6 62 2 9|8 106 5 75 2 52|3 28 2 5 0 0"""
_T47_Q = """x .06 x - - -|.049 .079 .049 .049 - .03|.049 .079 .049 .079 x .07|.049 .079 x .044 x .032|
.049 .079 .049 .079 .044 .07|.049 .079 .044 .079 .044 .076|x .035 x - x -|.044 .079 .044 .079 x .06|
.007 .072 .007 .072 - .035|.049 .079 .049 .079 x .079|.049 .079 .049 .079 .007 .061|.044 .072 .007 .04 .007 .031|
.007 .06 x .035 x -|.049 .079 .049 .049 - .03|.044 .079 .044 .076 .044 .07|.044 .076 x .035 x -|x .036 x - x -|
x .049 x .037 - -|.049 .079 .044 .079 .044 .076|.007 .049 x .034 x .051|.049 .072 x .044 - .044|x .044 x .044 x .044|
.049 .072 .007 .049 .007 .036|.049 .079 .049 .079 x .035|.049 .072 .007 .039 x .03|.049 .079 .007 .056 x -|
.049 .079 .049 .079 .007 .068|.049 .079 .007 .079 x .06|.049 .079 .044 .079 .044 .076|.007 .076 .007 .06 - -"""


def paper_table_4_7():
    """The paper's Table 4.7 in the form of our stereo piles' rows: [{"levels": {"1": {"N": [count, best Q],
    "G": [...]}, ...}}]."""
    piles = []
    for counts, qs in zip(_T47_COUNTS.replace("\n", "").split("|"), _T47_Q.replace("\n", "").split("|")):
        c = [int(v) for v in counts.split()]
        q = [None if v == "-" else -1.0 if v == "x" else float(v) for v in qs.split()]
        piles.append({"levels": {str(L): {"N": [c[2 * (L - 1)], q[2 * (L - 1)]], "G": [c[2 * L - 1], q[2 * L - 1]]}
                                 for L in (1, 2, 3)}})
    return piles


@dataclass(frozen=True)
class Sizes:
    """How big each experiment is: the paper's sizes by default, :data:`QUICK` for the test suite."""

    sim_piles: int = 100
    sim_parts: int = 25
    sim_candidates: int = 15
    top_fraction: float = 0.10
    stereo_piles: int = 30
    stereo_parts: int = 13
    stereo_candidates: int = 3
    eta: int = 120
    clearance: tuple = (1, 2, 3)
    #: Pose-estimation noise (sigma translation [m] per axis, sigma rotation [rad] per rotation-vector component).
    noise: tuple = ((0.0, 0.0), (0.001, math.radians(1)), (0.002, math.radians(2)), (0.004, math.radians(4)))


FULL = Sizes()
QUICK = Sizes(sim_piles=2, sim_parts=8, sim_candidates=5, stereo_piles=2, stereo_parts=6, stereo_candidates=3,
              noise=((0.0, 0.0), (0.002, math.radians(2))))

#: Seeds: simulated pile k is dropped with seed + k, stereo pile k with seed + STEREO_SEED_OFFSET + k (the next
#: seeds when a drop fails; the report lists the failures).
STEREO_SEED_OFFSET = 10000


# ---------------------------------------------------------------------------------------------------------------
# Statistics without scipy


def _betacf(a, b, x):
    """The continued fraction of the incomplete beta function (modified Lentz)."""
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 10000):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-15:
            return h
    raise bestpick.Error("incomplete beta: the continued fraction did not converge")


def betainc(a, b, x):
    """The regularized incomplete beta function I_x(a, b), a, b > 0, x in [0, 1]."""
    if not (a > 0 and b > 0 and 0.0 <= x <= 1.0):
        raise bestpick.InputError(f"betainc: expected a, b > 0 and x in [0, 1], got {a}, {b}, {x}")
    if x == 0.0 or x == 1.0:
        return x
    log_front = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(log_front) * _betacf(a, b, x) / a
    return 1.0 - math.exp(log_front) * _betacf(b, a, 1.0 - x) / b


def student_t_two_sided(t, df):
    """P(|T| >= |t|) for Student's t with df degrees of freedom: I_{df / (df + t^2)}(df / 2, 1 / 2)."""
    if not df > 0:
        raise bestpick.InputError(f"student_t_two_sided: expected df > 0, got {df}")
    if math.isinf(t):
        return 0.0
    return betainc(0.5 * df, 0.5, df / (df + t * t))


def paired_t_test(a, b):
    """The paired t-test of H0 "a and b have the same mean": (t, two-sided p, degrees of freedom). With no spread
    in the differences, p is 1 for equal means and 0 otherwise; with fewer than 2 pairs t and p are None."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        raise bestpick.InputError(f"paired_t_test: expected as many a as b, got {a.size} and {b.size}")
    n = a.size
    if n < 2:
        return None, None, n - 1
    d = a - b
    mean, sd = d.mean(), d.std(ddof=1)
    if sd == 0:
        return (0.0, 1.0, n - 1) if mean == 0 else (math.copysign(math.inf, mean), 0.0, n - 1)
    t = mean / (sd / math.sqrt(n))
    return float(t), float(student_t_two_sided(t, n - 1)), n - 1


def gamma_sigma(mean, alpha=2.0):
    """sigma of the gamma distribution of shape alpha with this mean (Appendix A: mu = alpha beta,
    sigma^2 = alpha beta^2, so sigma = mu / sqrt(alpha)). With alpha = 2 it reproduces every sigma of Table 4.8
    from its means (6.1 / sqrt 2 = 4.3, 56.1 / sqrt 2 = 39.7, ...)."""
    return float(mean) / math.sqrt(alpha)


def gamma_pdf(y, mean, alpha=2.0):
    """The gamma density of shape alpha and mean `mean` (beta = mean / alpha) at y >= 0."""
    y = np.asarray(y, dtype=float)
    if mean <= 0:
        return np.zeros_like(y)
    beta = mean / alpha
    out = np.where(y >= 0, np.power(np.maximum(y, 0), alpha - 1) * np.exp(-np.maximum(y, 0) / beta), 0.0)
    return out / (beta ** alpha * math.gamma(alpha))


# ---------------------------------------------------------------------------------------------------------------
# Simulated piles, cached


def pile_cache_dir():
    """Where dropped piles are cached: ``$BESTPICK_CACHE_DIR/piles`` or ``~/.cache/bestpick/piles``."""
    from bestpick import sim

    return sim.default_cache_dir().parent / "piles"


def _pile_key(mesh, n, seed, bin):
    """A hash of what decides a dropped pile: the mesh, the number of parts, the seed, the bin, the simulation's
    source and the versions of MuJoCo and CoACD."""
    from importlib import metadata

    from bestpick import sim

    versions = {}
    for name in ("mujoco", "coacd"):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    text = json.dumps({
        "mesh": bestpick.content_hash(mesh), "n": int(n), "seed": int(seed),
        "bin": [bin.inner_x, bin.inner_y, bin.wall_height, bin.wall_thickness, bin.floor_thickness,
                np.asarray(bin.world_from_bin).round(12).tolist()],
        "sim": hashlib.sha256(Path(sim.__file__).read_bytes()).hexdigest(), "versions": versions,
    }, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def _save_npz_atomic(path, **arrays):
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=str(path.parent))
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez(f, **arrays)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def simulated_pile(mesh, n, seed, bin, cache_dir=None):
    """``n`` parts dropped one at a time (:func:`bestpick.sim.drop_pile`, seed ``seed``): (world_from_parts n x 4 x 4
    in drop order, seconds the simulation took, whether it came from the cache). Cached by :func:`_pile_key`, a
    failed drop too (its :class:`bestpick.Error` is raised again from the cache)."""
    from bestpick import sim

    cache = Path(cache_dir) if cache_dir is not None else pile_cache_dir()
    path = cache / f"pile_{n}_{seed}_{_pile_key(mesh, n, seed, bin)}.npz"
    try:
        with np.load(path) as z:
            if "error" in z.files:
                raise bestpick.Error(str(z["error"]))
            return np.array(z["world_from_parts"]), float(z["seconds"]), True
    except (FileNotFoundError, OSError, KeyError, ValueError):
        pass
    start = time.perf_counter()
    try:
        pile = sim.drop_pile(mesh, n, seed, bin=bin)
    except bestpick.InputError:
        raise
    except bestpick.Error as e:
        _save_npz_atomic(path, error=np.array(str(e)), seconds=np.array(time.perf_counter() - start))
        raise
    poses = np.asarray(pile.world_from_parts, dtype=np.float64)
    _save_npz_atomic(path, world_from_parts=poses, seconds=np.array(pile.simulation_seconds))
    return poses, float(pile.simulation_seconds), False


def _piles(ctx, count, parts, base_seed, what):
    """`count` piles that dropped without error: [(seed, world_from_parts, seconds, cached)], failures listed in
    ctx.failures. Yields them one at a time (the caller plans on one while the progress bar moves)."""
    k = 0
    made = 0
    while made < count:
        if k >= 2 * count + 10:
            raise bestpick.Error(f"{what}: only {made} of {count} piles dropped without error in {k} tries")
        seed = base_seed + k
        k += 1
        try:
            poses, seconds, cached = simulated_pile(ctx.part, parts, seed, ctx.bin, ctx.cache_dir)
        except bestpick.InputError:
            raise
        except bestpick.Error as e:
            ctx.failures.append({"experiment": what, "seed": seed, "error": str(e)})
            continue
        made += 1
        yield seed, poses, seconds, cached


# ---------------------------------------------------------------------------------------------------------------
# The run's shared inputs


@dataclass
class Context:
    sizes: Sizes
    seed: int
    staging: Path
    cache_dir: object
    log: object
    part_path: Path = None
    part: object = None
    part_model: object = None
    wireframe: object = None
    gripper: object = None
    bin: object = None
    grasps: object = None          # {G_FULL}
    nominal: object = None         # {N}, evaluated with {G_FULL}'s normalisation
    generation_seconds: float = 0.0
    failures: list = field(default_factory=list)
    figures: list = field(default_factory=list)

    def progress(self, stage):
        bar = ProgressBar()
        return lambda done, total: bar(stage, done, total)


def _prepare(ctx):
    """The demo con-rod, its wire-frame, the default gripper, {G_FULL} at the paper's parameters (Table 4.1) and
    the evaluated {N}."""
    ctx.part_path = bestpick.data_path("conrod/conrod.ply")
    ctx.part = bestpick.Mesh.load(str(ctx.part_path))
    ctx.part_model = bestpick.PartModel(ctx.part)
    ctx.wireframe = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    ctx.gripper = bestpick.Gripper.load(str(bestpick.data_path("grippers/default.json")))
    ctx.bin = bestpick.Bin()
    start = time.perf_counter()
    ctx.grasps = bestpick.generate_grasps(part=ctx.part, wireframe=ctx.wireframe, gripper=ctx.gripper,
                                          step=0.003, epsilon=0.003, gamma=2.0)
    ctx.generation_seconds = time.perf_counter() - start
    names, poses = bestpick.load_grasp_poses(str(bestpick.data_path("conrod/nominal.json")))
    ctx.nominal = bestpick.evaluate_grasps(part=ctx.part, gripper=ctx.gripper, poses=poses, names=names,
                                           reference=ctx.grasps)


def mirror_twins(ctx, grasp_set):
    """Beyond the paper, a diagnosis: the mirror twin of every grasp, its pose turned by pi about its pinch axis
    (gripper x): the same cross-section plane and contacts, approached from the other side, palm on the other side.
    The paper's grid holds both twins of a pinch ("two grasps with diametrically opposed approach directions ...
    share the same Q"); ours holds one only when n_theta is odd (21 for the demo con-rod: theta + pi is never on
    the grid). Evaluated like {N} (feasibility, q, the pose stencil's robustness, {G_FULL}'s normalisation)."""
    flip = np.diag([1.0, -1.0, -1.0, 1.0])
    poses = [np.asarray(pose) @ flip for pose in np.asarray(grasp_set.poses)]
    return bestpick.evaluate_grasps(part=ctx.part, gripper=ctx.gripper, poses=poses,
                                    names=[f"mirror {i}" for i in range(len(poses))], reference=ctx.grasps)


# ---------------------------------------------------------------------------------------------------------------
# 1. Grasp generation (Section 4.1)


def run_grasps(ctx):
    from bestpick.plots import show_grasps

    g = ctx.grasps
    funnel = {k: int(v) for k, v in g.funnel.items()}
    samples = max(funnel["samples"], 1)
    params = g.parameters
    out = {
        "funnel": funnel,
        "percent": {k: 100.0 * funnel[k] / samples for k in ("feasible", "stable", "robust")},
        "best_Q": float(g.Q[0]) if len(g) else None,
        "best_q": float(np.max(g.q)) if len(g) else None,
        "seconds": ctx.generation_seconds,
        "threads": bestpick.get_num_threads(),
        "parameters": {k: params[k] for k in ("step", "epsilon", "gamma", "mu", "cone_edges", "r_avg", "n_theta",
                                               "n_phi") if k in params},
        "wireframe_segments": len(ctx.wireframe),
        "nominal": {
            "count": len(ctx.nominal),
            "stable": int((ctx.nominal.Q >= 0).sum()),
            "names": [str(n) for n in ctx.nominal.names] if hasattr(ctx.nominal, "names") else None,
            "Q": [float(q) for q in ctx.nominal.Q],
            "best_Q": float(np.max(ctx.nominal.Q)),
        },
    }
    path = ctx.staging / "fig4_1_grasps.png"
    show_grasps(g, ctx.part, wireframe=ctx.wireframe, output=str(path), dpi=80)
    ctx.figures.append(path.name)
    ctx.log(f"grasps: {funnel['samples']} samples, {funnel['feasible']} feasible, {funnel['stable']} stable, "
            f"{funnel['robust']} robust ({out['percent']['robust']:.1f} %) in {ctx.generation_seconds:.1f} s; "
            f"best Q {out['best_Q']:.4f}")
    return out


# ---------------------------------------------------------------------------------------------------------------
# 2. Simulated piles (Section 4.2.1)


def run_sim_piles(ctx):
    s = ctx.sizes
    if not 1 <= s.sim_candidates <= s.sim_parts:
        raise bestpick.InputError(f"sim piles: expected 1..{s.sim_parts} candidates, got {s.sim_candidates}")
    top = ctx.grasps.top_fraction(s.top_fraction)
    mirror = mirror_twins(ctx, top)
    sets = {"G": top, "N": ctx.nominal, "M": mirror, "F": ctx.grasps}  # F: all of {G_FULL}, a diagnosis
    candidates = list(range(s.sim_parts - s.sim_candidates, s.sim_parts))  # the last ones dropped
    piles = []
    progress = ctx.progress("simulated piles")
    progress(0, s.sim_piles)
    example = None
    for i, (seed, poses, seconds, cached) in enumerate(_piles(ctx, s.sim_piles, s.sim_parts, ctx.seed, "sim-piles")):
        start = time.perf_counter()
        pile = bestpick.PileModel.from_parts(ctx.part_model, poses, ctx.bin)
        row = {"seed": seed, "simulation_seconds": seconds, "cached": cached}
        for name, grasp_set in sets.items():
            # Clearance level 1 (no buffer): the earlier work had no clearance computation, the poses are exact.
            picks = bestpick.plan_picks(grasp_set, pile, ctx.gripper, eta=None, clearance=[1],
                                        candidates=candidates)
            clear = [int(picks["clear_per_candidate"][c]) for c in candidates]
            row[f"clear_{name}"] = clear
            row[f"valid_{name}"] = int(sum(c > 0 for c in clear))
        # {G} with its mirror twins ({G+M}): valid when a grasp of either is clear.
        row["valid_GM"] = int(sum(g + m > 0 for g, m in zip(row["clear_G"], row["clear_M"])))
        row["planning_seconds"] = time.perf_counter() - start
        piles.append(row)
        if example is None:
            example = (poses, row)
        progress(i + 1, s.sim_piles)
    valid_G = np.array([p["valid_G"] for p in piles])
    valid_N = np.array([p["valid_N"] for p in piles])
    t, p, df = paired_t_test(valid_G, valid_N)
    valid_GM = np.array([p_["valid_GM"] for p_ in piles])
    t_m, p_m, _ = paired_t_test(valid_GM, valid_N)
    out = {
        "full_set": {"grasps": len(ctx.grasps), "mean_valid_F": float(np.mean([p_["valid_F"] for p_ in piles])),
                     "p": paired_t_test([p_["valid_F"] for p_ in piles], valid_N)[1]},
        "mirror": {"grasps": len(mirror), "stable": int((np.asarray(mirror.Q) >= 0).sum()),
                   "mean_valid_GM": float(valid_GM.mean()),
                   "std_valid_GM": float(valid_GM.std(ddof=1)) if len(piles) > 1 else 0.0,
                   "t": t_m, "p": p_m, "piles_GM_more": int((valid_GM > valid_N).sum()),
                   "piles_GM_fewer": int((valid_GM < valid_N).sum())},
        "sizes": {"piles": s.sim_piles, "parts": s.sim_parts, "candidates": s.sim_candidates,
                  "top_fraction": s.top_fraction, "grasps_G": len(top), "grasps_N": len(ctx.nominal),
                  "clearance_level": 1},
        # How one-sided {G} is: grasps approaching within 25 degrees of the part's +z or -z (its thickness axis).
        "approach_plus_z": int((np.asarray(top.poses)[:, 2, 2] > 0.9).sum()),
        "approach_minus_z": int((np.asarray(top.poses)[:, 2, 2] < -0.9).sum()),
        "mean_valid_G": float(valid_G.mean()), "mean_valid_N": float(valid_N.mean()),
        "std_valid_G": float(valid_G.std(ddof=1)) if len(piles) > 1 else 0.0,
        "std_valid_N": float(valid_N.std(ddof=1)) if len(piles) > 1 else 0.0,
        "t": t, "p": p, "df": df,
        "piles_G_more": int((valid_G > valid_N).sum()), "piles_equal": int((valid_G == valid_N).sum()),
        "piles_N_more": int((valid_G < valid_N).sum()),
        "mean_clear_grasps_per_candidate_G": float(np.mean([c for p_ in piles for c in p_["clear_G"]])),
        "mean_clear_grasps_per_candidate_N": float(np.mean([c for p_ in piles for c in p_["clear_N"]])),
        "simulation_seconds": float(sum(p_["simulation_seconds"] for p_ in piles)),
        "planning_seconds_mean": float(np.mean([p_["planning_seconds"] for p_ in piles])),
        "piles": piles,
    }
    path = ctx.staging / "fig4_3_sim_pile.png"
    _plot_sim_pile(ctx, example[0], example[1], candidates, path)
    ctx.figures.append(path.name)
    ctx.log(f"sim piles: {len(piles)} piles of {s.sim_parts}, mean valid candidates {{G}} {out['mean_valid_G']:.2f} "
            f"vs {{N}} {out['mean_valid_N']:.2f}, paired t-test p = {_fmt_p(p)}")
    return out


def _plot_sim_pile(ctx, poses, row, candidates, path):
    """Figure 4.3: the first simulated pile from above, its candidates outlined, the valid ones coloured and
    numbered by their rating (the number of clear grasps), for {G} and {N}."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    from bestpick.plots import _save_atomic

    v, f = np.asarray(ctx.part.vertices), np.asarray(ctx.part.faces)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
    order = np.argsort([pose[2, 3] for pose in poses])  # lowest first: the top ones drawn over them
    hx, hy = ctx.bin.inner_x / 2, ctx.bin.inner_y / 2
    for ax, name in zip(axes, ("G", "N")):
        clear = dict(zip(candidates, row[f"clear_{name}"]))
        valid = sorted((c for c in candidates if clear[c] > 0), key=lambda c: (-clear[c], c))
        rank = {c: r + 1 for r, c in enumerate(valid)}
        cmap = plt.get_cmap("viridis")
        for k in order:
            w = v @ poses[k][:3, :3].T + poses[k][:3, 3]
            tris = w[f][:, :, :2]
            if k in rank:
                colour = cmap(0.15 + 0.7 * (rank[k] - 1) / max(len(valid) - 1, 1))
            elif k in clear:
                colour = (0.55, 0.55, 0.55, 1.0)
            else:
                colour = (0.85, 0.85, 0.85, 1.0)
            ax.add_collection(PolyCollection(tris, facecolors=[colour], edgecolors="none"))
            if k in clear:
                centre = w.mean(axis=0)
                label = str(rank[k]) if k in rank else "-"
                ax.text(centre[0], centre[1], label, ha="center", va="center", fontsize=8, fontweight="bold",
                        color="white" if k in rank else "black")
        ax.plot([-hx, hx, hx, -hx, -hx], [-hy, -hy, hy, hy, -hy], color="black", linewidth=1)
        ax.set_xlim(-hx - 0.01, hx + 0.01)
        ax.set_ylim(-hy - 0.01, hy + 0.01)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"{{{name}}}: {len(valid)} of {len(candidates)} candidates valid (1 = most clear grasps)",
                     fontsize=9, loc="left")
    fig.suptitle(f"simulated pile (seed {row['seed']}) from above: light grey = other parts, grey = candidates "
                 "without a clear grasp", fontsize=9)
    fig.tight_layout()
    try:
        _save_atomic(fig, Path(path), 90)
    finally:
        plt.close(fig)


# ---------------------------------------------------------------------------------------------------------------
# 3. Stereo piles (Section 4.2.2) and the beyond-the-paper studies on them


def _render_scene(ctx, poses, seed, folder):
    """What ``bestpick synth`` writes (:func:`bestpick.synth.synthesize`) for a pile already dropped: the default
    stereo head 1 m above the bin, the rendered active-stereo pair, the most visible parts as candidates (exact
    poses), calib.yml and scene.json. Returns (scene path, visible fractions, camera_from_parts of every part)."""
    from bestpick import synth

    s = ctx.sizes
    camera = bestpick.StereoCamera.looking_down(ctx.bin.world_from_bin[:3, 3], 1.0)
    render_scene = bestpick.RenderScene.from_parts(ctx.part, poses, ctx.bin)
    table = render_scene.add_mesh(synth.table_mesh(ctx.bin))
    render_scene.add_instance(table, ctx.bin.world_from_bin, bestpick.BIN_ID)
    stereo = bestpick.render(render_scene, camera, mode="stereo")
    fractions = np.asarray(bestpick.visible_fractions(render_scene, camera, list(range(len(poses)))))
    camera_from_world = np.linalg.inv(camera.world_from_left)
    camera_from_parts = np.array([camera_from_world @ pose for pose in poses])
    chosen = synth.choose_candidates(fractions, s.stereo_candidates, list(camera_from_parts), seed)
    scene = bestpick.Scene()
    scene.part_path = str(Path(ctx.part_path).resolve())
    scene.part_unit = "m"
    scene.camera = camera
    scene.left_path, scene.right_path, scene.calibration_path = "left.png", "right.png", "calib.yml"
    scene.bin = ctx.bin
    scene.world_from_parts = list(poses)
    scene.candidates = chosen
    scene.generator_json = json.dumps({"command": "bestpick experiment stereo-piles", "seed": int(seed),
                                       "parts": len(poses), "candidates": s.stereo_candidates})
    bestpick.write_png(stereo["left"], str(folder / "left.png"))
    bestpick.write_png(stereo["right"], str(folder / "right.png"))
    bestpick.save_stereo_calibration(camera, str(folder / "calib.yml"))
    scene.save(str(folder / "scene.json"))
    return folder / "scene.json", fractions, camera_from_parts


def _level_counts(picks, levels):
    """Per clearance level L: (clear picks at L, Q of the best of them or None). A pick clear up to level l is
    clear at every level <= l."""
    level = np.asarray(picks["clearance_level"])
    Q = np.asarray(picks["Q"])
    out = {}
    for L in levels:
        mask = level >= L
        out[L] = (int(mask.sum()), float(Q[mask].max()) if mask.any() else None)
    return out


def _true_collisions(ctx, picks, truth):
    """For every pick: whether the real (level 1) gripper at its cHg hits the true pile (every part at its true
    pose, the bin)."""
    n = len(picks["Q"])
    if n == 0:
        return np.zeros(0, dtype=bool)
    hit = np.zeros(n, dtype=bool)
    poses = np.asarray(picks["camera_from_gripper"])
    for _, size, gHb in ctx.gripper.bodies():
        hit |= np.asarray(truth.collides(np.asarray(size), poses @ np.asarray(gHb)), dtype=bool).reshape(n)
    return hit


def run_stereo_piles(ctx):
    from bestpick import synth
    from bestpick.plots import show_picks

    s = ctx.sizes
    levels = list(s.clearance)
    G = ctx.grasps
    N = ctx.nominal
    M = mirror_twins(ctx, G.top(s.eta))
    options = bestpick.PileOptions()
    piles, noise_rows = [], []
    example_index = min(9, s.stereo_piles - 1)  # the paper's Figure 4.5 shows pile 10
    progress = ctx.progress("stereo piles")
    progress(0, s.stereo_piles)
    scratch = Path(tempfile.mkdtemp(prefix="bestpick-experiment-"))
    try:
        generator = _piles(ctx, s.stereo_piles, s.stereo_parts, ctx.seed + STEREO_SEED_OFFSET, "stereo-piles")
        for i, (seed, poses, seconds, cached) in enumerate(generator):
            folder = scratch / f"pile_{i:03d}"
            folder.mkdir()
            start = time.perf_counter()
            scene_path, fractions, camera_from_parts = _render_scene(ctx, poses, seed, folder)
            render_seconds = time.perf_counter() - start

            # The online cycle as production runs it: the part model built once, the pile model from the stereo
            # pair, the sweep of {G} (top eta); {N} swept on the same pile model.
            start = time.perf_counter()
            pile = bestpick.PileModel.from_scene(str(scene_path), options, part=ctx.part_model)
            pile_seconds = time.perf_counter() - start
            start = time.perf_counter()
            picks_G = bestpick.plan_picks(G, pile, ctx.gripper, eta=s.eta, clearance=levels)
            sweep_G = time.perf_counter() - start
            start = time.perf_counter()
            picks_N = bestpick.plan_picks(N, pile, ctx.gripper, eta=None, clearance=levels)
            sweep_N = time.perf_counter() - start
            picks_M = bestpick.plan_picks(M, pile, ctx.gripper, eta=None, clearance=levels)
            counts_G, counts_N = _level_counts(picks_G, levels), _level_counts(picks_N, levels)
            counts_M = _level_counts(picks_M, levels)
            piles.append({
                "seed": seed, "simulation_seconds": seconds, "cached": cached, "render_seconds": render_seconds,
                "candidates": [int(c.part_index) for c in bestpick.Scene.load(str(scene_path)).candidates],
                "filled_fraction": float(pile.filled_fraction),
                "stages": [[name, float(sec)] for name, sec in pile.stage_times],
                "pile_model_seconds": pile_seconds, "sweep_G_seconds": sweep_G, "sweep_N_seconds": sweep_N,
                "cycle_seconds": pile_seconds + sweep_G,
                "checks_G": int(picks_G["checks"]), "checks_N": int(picks_N["checks"]),
                "levels": {str(L): {"N": list(counts_N[L]), "G": list(counts_G[L])} for L in levels},
                "mirror": {str(L): list(counts_M[L]) for L in levels},
            })
            if i == example_index:
                scene = bestpick.Scene.load(str(scene_path))
                top = max(levels)
                for name, picks in (("N", picks_N), ("G", picks_G)):
                    mask = np.asarray(picks["clearance_level"]) >= top
                    chosen = {k: (np.asarray(v)[mask] if isinstance(v, np.ndarray) else v) for k, v in picks.items()}
                    path = ctx.staging / f"fig4_5_pile{i + 1}_{name}.png"
                    show_picks(scene, chosen, ctx.gripper, output=str(path), top=1, dpi=55)
                    ctx.figures.append(path.name)
            noise_rows.append(_noise_study(ctx, scene_path, fractions, camera_from_parts, seed, levels))
            progress(i + 1, s.stereo_piles)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)

    out = {"sizes": {"piles": s.stereo_piles, "parts": s.stereo_parts, "candidates": s.stereo_candidates,
                     "eta": s.eta, "levels": levels, "grasps_G": min(s.eta, len(G)), "grasps_N": len(N)},
           "piles": piles}
    out["summary"] = _stereo_summary(piles, levels)
    out["observations"] = _observations(piles, levels, out["summary"])
    paper_levels = [L for L in levels if L in (1, 2, 3)]
    out["paper_recomputed"] = _stereo_summary(paper_table_4_7(), paper_levels)
    out["paper_observations"] = _observations(paper_table_4_7(), paper_levels, out["paper_recomputed"])
    out["cycle_time"] = _cycle_time(piles)
    out["mirror"] = {"grasps": len(M), "stable": int((np.asarray(M.Q) >= 0).sum())}
    for L in levels:
        g = np.array([p["levels"][str(L)]["G"][0] for p in piles], dtype=float)
        m = np.array([p["mirror"][str(L)][0] for p in piles], dtype=float)
        n = np.array([p["levels"][str(L)]["N"][0] for p in piles], dtype=float)
        out["mirror"][str(L)] = {"mean_M": float(m.mean()), "mean_GM": float((g + m).mean()),
                                 "percent_GM_more": 100.0 * float((g + m > n).mean())}
    out["noise"] = _noise_summary(noise_rows, s.noise, levels)
    for name, plot in (("fig4_4_clear_picks.png", _plot_fig4_4), ("figB_1_histograms.png", _plot_figB_1)):
        plot(out["summary"], piles, levels, ctx.staging / name)
        ctx.figures.append(name)
    _plot_noise(out["noise"], levels, ctx.staging / "noise_clear_picks.png")
    ctx.figures.append("noise_clear_picks.png")
    summary = out["summary"]
    ctx.log("stereo piles: " + "; ".join(
        f"level {L}: {{N}} {summary[str(L)]['mean_N']:.1f} vs {{G}} {summary[str(L)]['mean_G']:.1f} clear picks"
        for L in levels) + f"; cycle {out['cycle_time']['total']['mean'] * 1000:.0f} ms on average")
    return out


def _noise_study(ctx, scene_path, fractions, camera_from_parts, seed, levels):
    """The same stereo pair and candidates with pose-estimation noise on the candidates' poses (the noise model of
    ``bestpick synth --pose-noise-*``; the same random directions at every level, scaled), and for each level of
    noise the clear picks of {G} and {N} and how many of them the real gripper would collide with in truth."""
    from bestpick import synth

    s = ctx.sizes
    scene = bestpick.Scene.load(str(scene_path))
    left = bestpick.read_gray_image(scene.resolve(scene.left_path))
    right = bestpick.read_gray_image(scene.resolve(scene.right_path))
    disparity = bestpick.compute_disparity(left, right, scene.stereo)
    camera_from_world = np.linalg.inv(scene.camera.world_from_left)
    true_bin = bestpick.Bin(ctx.bin.inner_x, ctx.bin.inner_y, ctx.bin.wall_height, ctx.bin.wall_thickness,
                            ctx.bin.floor_thickness, camera_from_world @ np.asarray(ctx.bin.world_from_bin))
    truth = bestpick.PileModel.from_parts(ctx.part_model, camera_from_parts, true_bin)
    rows = []
    for sigma_t, sigma_r in s.noise:
        chosen = synth.choose_candidates(fractions, s.stereo_candidates, list(camera_from_parts), seed,
                                         sigma_t, sigma_r)
        poses = np.array([c.camera_from_part for c in chosen])
        pile = bestpick.PileModel.from_disparity(disparity, scene.camera, scene.stereo.min_disparity,
                                                 candidates=poses, part=ctx.part_model, bin=scene.bin)
        row = {"sigma_translation": sigma_t, "sigma_rotation": sigma_r}
        for name, grasp_set, eta in (("G", ctx.grasps, s.eta), ("N", ctx.nominal, None)):
            picks = bestpick.plan_picks(grasp_set, pile, ctx.gripper, eta=eta, clearance=levels)
            hit = _true_collisions(ctx, picks, truth)
            level = np.asarray(picks["clearance_level"])
            row[name] = {str(L): {"clear": int((level >= L).sum()), "hit": int(((level >= L) & hit).sum()),
                                  "best_hits": bool(hit[np.flatnonzero(level >= L)[0]]) if (level >= L).any()
                                  else None}
                         for L in levels}
        rows.append(row)
    return rows


def _stereo_summary(piles, levels):
    out = {}
    for L in levels:
        n = np.array([p["levels"][str(L)]["N"][0] for p in piles], dtype=float)
        g = np.array([p["levels"][str(L)]["G"][0] for p in piles], dtype=float)
        t, p, df = paired_t_test(g, n)
        out[str(L)] = {
            "mean_N": float(n.mean()), "mean_G": float(g.mean()),
            "sigma_gamma_N": gamma_sigma(n.mean()), "sigma_gamma_G": gamma_sigma(g.mean()),
            "std_N": float(n.std(ddof=1)) if len(piles) > 1 else 0.0,
            "std_G": float(g.std(ddof=1)) if len(piles) > 1 else 0.0,
            "percent_G_more": 100.0 * float((g > n).mean()),
            # The paper's "% of trials where more picks found using {G}" (97, 90, 83) is this one: its Table 4.7
            # gives 97, 83 and 73 % for strictly more, 97, 90 and 83 % for at least as many.
            "percent_G_at_least": 100.0 * float((g >= n).mean()),
            "t": t, "p": p, "df": df,
            "piles_without_pick_N": int((n == 0).sum()), "piles_without_pick_G": int((g == 0).sum()),
        }
    return out


def _observations(piles, levels, summary):
    """The paper's four observations (Section 4.2.2), checked one by one, and the trend it states after them."""
    obs = []
    more = all(summary[str(L)]["mean_G"] > summary[str(L)]["mean_N"] for L in levels)
    significant = all(summary[str(L)]["p"] is not None and summary[str(L)]["p"] < 0.05 for L in levels)
    obs.append({
        "number": 1, "claim": "Using {G} generated significantly more picks, on average, than using {N}, for all "
                              "three clearance levels.",
        "holds": bool(more and significant),
        "detail": "; ".join(f"level {L}: {summary[str(L)]['mean_G']:.1f} vs {summary[str(L)]['mean_N']:.1f}, "
                            f"paired t-test p = {_fmt_p(summary[str(L)]['p'])}" for L in levels)})
    obs.append({
        "number": 2, "claim": "In the majority of trials, more picks were found using {G} than using {N}, for all "
                              "three clearance levels (paper: 97 %, 90 %, 83 %).",
        "holds": all(summary[str(L)]["percent_G_more"] > 50 for L in levels),
        "detail": ", ".join(f"level {L}: {summary[str(L)]['percent_G_more']:.0f} % more "
                            f"({summary[str(L)]['percent_G_at_least']:.0f} % at least as many)" for L in levels)})
    both, exceptions = 0, []
    for i, p in enumerate(piles):
        for L in levels:
            (cn, qn), (cg, qg) = p["levels"][str(L)]["N"], p["levels"][str(L)]["G"]
            if cn > 0 and cg > 0:
                both += 1
                if not qg > qn:
                    exceptions.append(f"pile {i + 1} level {L} ({{G}} {qg:.3f}, {{N}} {qn:.3f})")
    obs.append({
        "number": 3, "claim": "In all trials where both grasp sets found at least one pick, the quality of the best "
                              "pick found using {G} was higher than that using {N}.",
        "holds": not exceptions,
        "detail": f"{both - len(exceptions)} of {both} (pile, level) cases where both found a pick"
                  + (": exceptions " + ", ".join(exceptions[:8]) + (" ..." if len(exceptions) > 8 else "")
                     if exceptions else "")})
    n_more, exceptions = 0, []
    for i, p in enumerate(piles):
        for L in levels:
            (cn, qn), (cg, qg) = p["levels"][str(L)]["N"], p["levels"][str(L)]["G"]
            if cn > cg:
                n_more += 1
                if qn is not None and qn >= 0:
                    exceptions.append(f"pile {i + 1} level {L} ({{N}} {cn} picks, best Q {qn:.3f})")
    obs.append({
        "number": 4, "claim": "In all trials where using {N} generated more picks, the best pick found using {N} "
                              "was unstable.",
        "holds": not exceptions,
        "detail": (f"{n_more} (pile, level) cases where {{N}} found more picks"
                   + (f", {n_more - len(exceptions)} of them with an unstable best {{N}} pick" if n_more else "")
                   + (": exceptions " + ", ".join(exceptions[:8]) + (" ..." if len(exceptions) > 8 else "")
                      if exceptions else "")),
        "vacuous": n_more == 0})
    monotone = all(p["levels"][str(a)][name][0] >= p["levels"][str(b)][name][0]
                   for p in piles for name in ("N", "G") for a, b in zip(levels, levels[1:]))
    obs.append({
        "number": 5, "claim": "For all piles and both grasp sets, the number of clear picks decreases as the "
                              "minimum required clearance increases.",
        "holds": monotone, "detail": "never increases from one level to the next (it is non-increasing by "
                                     "construction: a level's fingers contain the lower levels')"})
    return obs


def _stats(values):
    values = np.asarray(values, dtype=float)
    return {"mean": float(values.mean()), "median": float(np.median(values)), "max": float(values.max()),
            "min": float(values.min())}


def _cycle_time(piles):
    stages = {}
    for p in piles:
        for name, seconds in p["stages"]:
            stages.setdefault(name, []).append(seconds)
    out = {"stages": {name: _stats(v) for name, v in stages.items()}}
    out["pile_model"] = _stats([p["pile_model_seconds"] for p in piles])
    out["sweep_G"] = _stats([p["sweep_G_seconds"] for p in piles])
    out["sweep_N"] = _stats([p["sweep_N_seconds"] for p in piles])
    out["total"] = _stats([p["cycle_seconds"] for p in piles])
    out["checks_G"] = _stats([p["checks_G"] for p in piles])
    return out


def _noise_summary(rows, noise, levels):
    out = []
    for k, (sigma_t, sigma_r) in enumerate(noise):
        entry = {"sigma_translation": sigma_t, "sigma_rotation": sigma_r}
        for name in ("G", "N"):
            entry[name] = {}
            for L in levels:
                cells = [r[k][name][str(L)] for r in rows]
                clear = np.array([c["clear"] for c in cells], dtype=float)
                hit = np.array([c["hit"] for c in cells], dtype=float)
                best = [c["best_hits"] for c in cells if c["best_hits"] is not None]
                entry[name][str(L)] = {
                    "mean_clear": float(clear.mean()), "mean_hit": float(hit.mean()),
                    "percent_hit": 100.0 * float(hit.sum() / clear.sum()) if clear.sum() else 0.0,
                    "piles_with_pick": len(best), "best_pick_hits": int(sum(best)),
                }
        out.append(entry)
    return out


# ---------------------------------------------------------------------------------------------------------------
# Figures of Section 4.2.2


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _plot_fig4_4(summary, piles, levels, path):
    """Figure 4.4: mean clear picks of {N} and {G} per level, error bars +-sigma of the gamma fit (alpha = 2);
    beside it the paper's figure redrawn from Table 4.8."""
    from bestpick.plots import _save_atomic

    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=False)
    x = np.arange(len(levels))
    ours = ([summary[str(L)]["mean_N"] for L in levels], [summary[str(L)]["mean_G"] for L in levels],
            [summary[str(L)]["sigma_gamma_N"] for L in levels], [summary[str(L)]["sigma_gamma_G"] for L in levels])
    paper = tuple([PAPER["table_4_8"][L][j] for L in levels] for j in range(4))
    for ax, (mn, mg, sn, sg), title in ((axes[0], ours, f"bestpick ({len(piles)} simulated stereo piles)"),
                                        (axes[1], paper, "the paper (30 real piles, Table 4.8)")):
        ax.bar(x - 0.18, mn, 0.36, yerr=sn, capsize=4, label="{N} nominal", color="#999999")
        ax.bar(x + 0.18, mg, 0.36, yerr=sg, capsize=4, label="{G} generated", color="#1f77b4")
        ax.set_xticks(x)
        ax.set_xticklabels([f"level {L}" for L in levels])
        ax.set_ylabel("clear picks per pile (mean, ±σ gamma α=2)")
        ax.set_title(title, fontsize=10, loc="left")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=8)
    fig.tight_layout()
    try:
        _save_atomic(fig, Path(path), 90)
    finally:
        plt.close(fig)


def _plot_figB_1(summary, piles, levels, path):
    """Figure B.1: histograms of the clear picks per pile, {N} and {G} at each level, 4 bins as in the paper, with
    the gamma density (alpha = 2, the sample mean) scaled to the counts; the paper's, from its Table 4.7, above
    ours."""
    from bestpick.plots import _save_atomic

    plt = _pyplot()
    paper = paper_table_4_7()
    rows = [(name, source, data) for name in ("N", "G")
            for source, data in (("paper, Table 4.7", paper), ("bestpick", piles))]
    fig, axes = plt.subplots(len(rows), len(levels), figsize=(3.4 * len(levels), 2.5 * len(rows)), squeeze=False)
    for row, (name, source, data) in enumerate(rows):
        for col, L in enumerate(levels):
            ax = axes[row][col]
            if str(L) not in data[0]["levels"]:
                ax.axis("off")
                continue
            values = np.array([p["levels"][str(L)][name][0] for p in data], dtype=float)
            top = max(values.max(), 1.0)
            edges = np.linspace(0, top * 1.0001, 5)
            colour = ("#1f77b4" if name == "G" else "#999999") if source == "bestpick" else "#d9a441"
            ax.hist(values, bins=edges, color=colour, edgecolor="white")
            mean = values.mean()
            y = np.linspace(0, top, 200)
            ax.plot(y, gamma_pdf(y, mean) * len(values) * (edges[1] - edges[0]), color="black", linewidth=1,
                    label=f"gamma α=2, mean {mean:.1f}")
            ax.set_title(f"{source}: {{{name}}}, level {L}", fontsize=8)
            ax.set_xlabel("clear picks", fontsize=8)
            ax.set_ylabel("piles", fontsize=8)
            ax.legend(fontsize=7)
    fig.tight_layout()
    try:
        _save_atomic(fig, Path(path), 80)
    finally:
        plt.close(fig)


def _plot_noise(noise, levels, path):
    from bestpick.plots import _save_atomic

    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    x = [1000 * e["sigma_translation"] for e in noise]
    for ax, name in zip(axes, ("G", "N")):
        for L in levels:
            clear = [e[name][str(L)]["mean_clear"] for e in noise]
            hit = [e[name][str(L)]["mean_hit"] for e in noise]
            line, = ax.plot(x, clear, marker="o", label=f"level {L}: planned clear")
            ax.plot(x, hit, marker="x", linestyle="--", color=line.get_color(), label=f"level {L}: hit in truth")
        ax.set_xlabel("pose noise σ: translation [mm] per axis (rotation the same in degrees)")
        ax.set_ylabel("picks per pile (mean)")
        ax.set_title(f"{{{name}}}", fontsize=10, loc="left")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7)
    fig.tight_layout()
    try:
        _save_atomic(fig, Path(path), 80)
    finally:
        plt.close(fig)


# ---------------------------------------------------------------------------------------------------------------
# The report


def _verdict(o):
    if o.get("vacuous"):
        return "holds vacuously"
    return "holds" if o["holds"] else "does not hold"


def _fmt_p(p):
    if p is None:
        return "n/a"
    return "0" if p == 0 else f"{p:.3g}"


def _q(value):
    if value is None:
        return "n/a"
    return "x" if value < 0 else f"{value:.3f}"


def _report(summary):
    lines = ["# bestpick: the paper's experiments, reproduced", ""]
    run = summary["run"]
    lines += [
        f"`{run['command']}` — bestpick {run['versions']['bestpick']}"
        + (f" (commit {run['commit']})" if run.get("commit") else "")
        + f", {run['threads']} threads, {run['started']} UTC, {run['seconds'] / 60:.1f} min"
        + (" — **quick sizes** (the test suite's), not the paper's" if run["quick"] else "") + ".",
        "",
        "Inputs: the demo con-rod (`data/conrod/conrod.ply`, 151 × 62 × 22 mm, 1900 triangles) and its 5-segment "
        "wire-frame, the default gripper (`data/grippers/default.json`: 80 mm opening, 10 × 20 × 45 mm fingers, "
        "120 × 40 × 30 mm palm), the default bin (400 × 300 × 120 mm), piles dropped in MuJoCo, stereo pairs "
        "rendered by bestpick's active-stereo ray caster (640 × 480, fx 811 px, baseline 0.12 m, 1 m above the "
        "floor). The paper used a laser-scanned con-rod, its own gripper, a Bumblebee2 and real piles.",
        ""]
    if "grasps" in summary:
        lines += _report_grasps(summary["grasps"])
    if "sim_piles" in summary:
        lines += _report_sim(summary["sim_piles"])
    if "stereo_piles" in summary:
        lines += _report_stereo(summary["stereo_piles"], summary.get("figures", []))
    lines += _discussion(summary)
    if summary.get("failures"):
        lines += ["## Drops that failed", "",
                  "These seeds did not come to rest inside the bin (`bestpick.sim.drop_pile` refused them); the next "
                  "seeds were used instead.", ""]
        lines += [f"- {f['experiment']}, seed {f['seed']}: {f['error']}" for f in summary["failures"]]
        lines.append("")
    return "\n".join(lines) + "\n"


def _discussion(summary):
    """What differs from the paper and why: the inputs' differences, and what this run's numbers say about them
    (every sentence that depends on the numbers is conditioned on them)."""
    lines = ["## 5. What differs from the paper, and why", ""]
    g = summary.get("grasps")
    if g:
        lines.append(
            f"- **Another con-rod, gripper and grid (Table 4.2).** {g['funnel']['robust']} robust grasps "
            f"({g['percent']['robust']:.1f} %) against the paper's 5011 (18.8 %): our con-rod is a CAD-like 2.5-D "
            "solid with sharp 90° edges and coarse triangles, where a pinch tilted off a flat face puts its contacts "
            "on an edge whose normals leave the friction cones, and robustness needs all 26 neighbours stable; the "
            "paper's was a finely tessellated laser scan with rounded edges. Our gripper's 120 × 40 mm palm also "
            "makes fewer samples feasible (README, \"Offline\"). Q is normalised per set, so best-Q values compare "
            "only within one part.")
        nominal = g["nominal"]
        if nominal["best_Q"] > (g["best_Q"] or 0):
            lines.append(
                f"- **Our {{N}} is better than the paper's.** {nominal['stable']} of 12 nominal grasps are stable and "
                f"the best has Q = {nominal['best_Q']:.3f}, above {{G_FULL}}'s best {g['best_Q']:.3f}: it pinches "
                "across the whole 62 mm big end through the bore's centre, a pose the 5-segment wire-frame never "
                "samples (its big-end segments are chords of the ring). The paper's {N} held unstable grasps and "
                "its best Q (0.049) was below {G}'s (0.079). So observations 3 and 4, which compare the quality of "
                "the best picks, test our nominal set rather than the method.")
    sim = summary.get("sim_piles")
    if sim:
        z = sim["sizes"]
        verdict = ("more" if sim["mean_valid_G"] > sim["mean_valid_N"] else
                   "fewer" if sim["mean_valid_G"] < sim["mean_valid_N"] else "as many")
        full, gm = sim["full_set"]["mean_valid_F"], sim["mirror"]["mean_valid_GM"]
        n = sim["mean_valid_N"]
        if full > n and sim["full_set"]["p"] is not None and sim["full_set"]["p"] < 0.05:
            closing = "With the whole robust set the paper's hypothesis holds: more grasps, more valid candidates."
        elif full >= n:
            closing = ("The whole robust set only draws level with {N}: on these piles twelve well-chosen grasps are "
                       "as good as our 308 generated ones.")
        else:
            closing = "Even the whole robust set finds fewer valid candidates than {N}."
        lines.append(
            f"- **Simulated piles (Table 4.4): {{G}} found {verdict} valid candidates than {{N}} "
            f"({sim['mean_valid_G']:.2f} against {sim['mean_valid_N']:.2f} of {z['candidates']}; the paper: 8 "
            f"against 5).** Three causes, measured: (1) our top {100 * z['top_fraction']:g} % is {z['grasps_G']} "
            "grasps against the paper's 428, because our robust set is 16 times smaller (Table 4.2); (2) it is "
            "one-sided: the grid of the demo con-rod has n_θ = 21, an odd number, so θ + π is never sampled and no "
            "pinch has its mirror twin (the same contacts approached from the other side; the paper notes that such "
            "\"two grasps with diametrically opposed approach directions\" share one Q): "
            f"{sim['approach_plus_z']} of the {z['grasps_G']} approach within 25° of the part's +z, "
            f"{sim['approach_minus_z']} of its −z, so a con-rod lying on its −z face (about half of them) offers "
            "those grasps only from below, while {N} has both approach directions; with the twins "
            f"({{G+M}}, {2 * z['grasps_G']} grasps) {gm:.2f} candidates are valid, with the whole set {{G_FULL}} "
            f"({sim['full_set']['grasps']} grasps) {full:.2f}. {closing} (3) Few candidates are valid at all (the "
            "paper: 5 to 8 of 15): 25 con-rods fill our 400 × 300 mm bin densely, and the default gripper's "
            "120 × 40 × 30 mm palm, wider than its 80 mm opening, must clear the neighbours too. Proposed fix for "
            "(2), outside this experiment: an even n_θ, or the twin of every grasp in {G_FULL}.")
    st = summary.get("stereo_piles")
    if st:
        levels = st["sizes"]["levels"]
        ratios = [st["summary"][str(L)]["mean_G"] / max(st["summary"][str(L)]["mean_N"], 1e-9) for L in levels]
        lines.append(
            "- **Stereo piles (Tables 4.7–4.8): simulated, not real.** The pair is rendered by our ray caster with a "
            "projected speckle pattern (active stereo), so SGBM sees texture everywhere; the candidates are the 3 "
            "most visible parts with their exact poses (the paper's came from eVisionFactory, with its pose errors); "
            "the bin is known; the camera is a 640 × 480 model of a Bumblebee2. Ratios {G} : {N} of the mean "
            "clear picks: " + ", ".join(f"level {L} ×{r:.1f}" for L, r in zip(levels, ratios)) +
            " (the paper: ×9.2, ×8.2, ×7.5). η = 120 is 39 % of our robust set (the paper's: 2.4 %), so our {G} "
            "reaches further down the ranking.")
        c = st["cycle_time"]["total"]
        lines.append(
            f"- **Cycle time.** {1000 * c['mean']:.0f} ms per cycle on average (max {1000 * c['max']:.0f} ms) on a "
            "shared 2-core machine, against the paper's minutes: the map is down-sampled before the cull and the "
            "fill, the fill solves the fixed point by multigrid-preconditioned CG, and the sweep tests boxes "
            "against the height field directly.")
    lines.append("")
    return lines


def _report_grasps(g):
    p = PAPER["table_4_2"]
    f = g["funnel"]
    pct = g["percent"]
    nominal = g["nominal"]
    return [
        "## 1. Grasp generation (Section 4.1, Table 4.2, Figure 4.1)", "",
        f"Parameters of Table 4.1: step {g['parameters'].get('step', 0) * 1000:g} mm, ε "
        f"{g['parameters'].get('epsilon', 0) * 1000:g} mm, 3 × 3 × 3 stencil, γ = {g['parameters'].get('gamma')}; "
        f"r_avg {g['parameters'].get('r_avg', 0) * 1000:.2f} mm, n_θ {g['parameters'].get('n_theta')} × n_φ "
        f"{g['parameters'].get('n_phi')}. Generated in {g['seconds']:.1f} s on {g['threads']} threads.", "",
        "| Table 4.2 | samples | feasible | % | stable and feasible | % | robust | % | best Q |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
        f"| paper | {p['samples']} | {p['feasible']} | {p['feasible_pct']} | {p['stable']} | {p['stable_pct']} | "
        f"{p['robust']} | {p['robust_pct']} | {p['best_Q']} |",
        f"| bestpick | {f['samples']} | {f['feasible']} | {pct['feasible']:.1f} | {f['stable']} | "
        f"{pct['stable']:.1f} | {f['robust']} | {pct['robust']:.1f} | {g['best_Q']:.3f} |", "",
        f"The 12 nominal grasps {{N}}: {nominal['stable']} of {nominal['count']} stable, best Q "
        f"{nominal['best_Q']:.3f} with {{G_FULL}}'s normalisation, against {{G_FULL}}'s best {g['best_Q']:.3f}. "
        "(The paper's {N} held unstable grasps, Q = −1, and its best, 0.049, was below {G}'s 0.079.)", "",
        "![Figure 4.1: the robust grasps as T shapes](fig4_1_grasps.png)", ""]


def _report_sim(s):
    p3, p4 = PAPER["table_4_3"], PAPER["table_4_4"]
    z = s["sizes"]
    return [
        "## 2. Simulated piles (Section 4.2.1, Tables 4.3–4.4, Figure 4.3)", "",
        "Exact meshes at the simulated poses, no camera: `PileModel.from_parts` holds every part of the pile and "
        f"the bin (floor and walls); `plan_picks(..., candidates=<the last {z['candidates']} dropped>, "
        "clearance=[1])` sweeps the candidates; a "
        "candidate is valid when at least one grasp is collision-free. Clearance level 1 (no buffer) because the "
        "earlier work this section reproduces had no clearance computation and the poses are exact.", "",
        "| Table 4.3 | piles | parts per pile | candidates per pile | top robust grasps | grasps used {G} / {N} |",
        "| --- | --- | --- | --- | --- | --- |",
        f"| paper | {p3['piles']} | {p3['parts']} | {p3['candidates']} | 10 % | {p3['grasps']} / 12 |",
        f"| bestpick | {z['piles']} | {z['parts']} | {z['candidates']} | {100 * z['top_fraction']:g} % | "
        f"{z['grasps_G']} / {z['grasps_N']} |", "",
        "| Table 4.4 | mean valid candidates {G} | mean valid candidates {N} | paired t-test p |",
        "| --- | --- | --- | --- |",
        f"| paper | {p4['valid_G']} | {p4['valid_N']} | {p4['p']:.3g} |",
        f"| bestpick | {s['mean_valid_G']:.2f} (σ {s['std_valid_G']:.2f}) | {s['mean_valid_N']:.2f} "
        f"(σ {s['std_valid_N']:.2f}) | {_fmt_p(s['p'])} (t = {s['t'] if s['t'] is None else round(s['t'], 2)}, "
        f"{s['df']} dof) |", "",
        f"{{G}} found more valid candidates than {{N}} in {s['piles_G_more']} piles, as many in {s['piles_equal']}, "
        f"fewer in {s['piles_N_more']}. A candidate had {s['mean_clear_grasps_per_candidate_G']:.1f} clear grasps "
        f"of {{G}} on average and {s['mean_clear_grasps_per_candidate_N']:.1f} of {{N}} (the earlier work's rating). "
        f"Dropping the piles took {s['simulation_seconds'] / 60:.1f} min of simulation (cached for reruns); "
        f"planning one pile {1000 * s['planning_seconds_mean']:.0f} ms.", "",
        "![Figure 4.3: valid candidates of a simulated pile](fig4_3_sim_pile.png)", "",
        f"Diagnosis beyond the paper — {{G}} with its mirror twins ({{G+M}}: each of the {z['grasps_G']} grasps also "
        "turned by π about its pinch axis, the same contacts approached from the other side; "
        f"{s['mirror']['stable']} of {s['mirror']['grasps']} twins are stable): mean valid candidates "
        f"{s['mirror']['mean_valid_GM']:.2f} (σ {s['mirror']['std_valid_GM']:.2f}) against {{N}}'s "
        f"{s['mean_valid_N']:.2f}, paired t-test p = {_fmt_p(s['mirror']['p'])}; more than {{N}} in "
        f"{s['mirror']['piles_GM_more']} piles, fewer in {s['mirror']['piles_GM_fewer']}. With the whole robust set "
        f"{{G_FULL}} ({s['full_set']['grasps']} grasps) instead of its top {100 * z['top_fraction']:g} %: "
        f"{s['full_set']['mean_valid_F']:.2f} valid candidates (paired t-test against {{N}}: p = "
        f"{_fmt_p(s['full_set']['p'])}).", ""]


def _report_stereo(s, figures):
    z = s["sizes"]
    levels = z["levels"]
    p5 = PAPER["table_4_5"]
    lines = [
        "## 3. Stereo piles (Section 4.2.2, Tables 4.5–4.8, Figure 4.4, Figure B.1)", "",
        "The whole online stage on every pile: rendered stereo pair → SGBM → cull → fill → surface + the 3 candidate "
        "instances (the most visible parts, exact poses) + the bin → the clear-pick sweep at clearance levels 1–3.",
        "",
        "| Table 4.5 | piles | parts per pile | candidates per pile | η | clearance levels |",
        "| --- | --- | --- | --- | --- | --- |",
        f"| paper | {p5['piles']} | {p5['parts']} | {p5['candidates']} | {p5['eta']} | {p5['levels']} |",
        f"| bestpick | {z['piles']} | {z['parts']} | {z['candidates']} | {z['eta']} | {len(levels)} |", "",
        "Table 4.7: clear picks and Q of the best pick per pile (x = the best pick is unstable, Q = −1; n/a = no "
        "clear pick).", "",
        "| pile | " + " | ".join(f"L{L} {{N}} # | L{L} {{N}} Q | L{L} {{G}} # | L{L} {{G}} Q" for L in levels) + " |",
        "| --- " * (1 + 4 * len(levels)) + "|"]
    for i, p in enumerate(s["piles"]):
        cells = []
        for L in levels:
            (cn, qn), (cg, qg) = p["levels"][str(L)]["N"], p["levels"][str(L)]["G"]
            cells += [str(cn), _q(qn), str(cg), _q(qg)]
        lines.append(f"| {i + 1} | " + " | ".join(cells) + " |")
    paper = s["paper_recomputed"]
    lines += ["", "Table 4.8. σ is the gamma fit's (α = 2), as the paper's are: every σ it prints is its mean / √2; "
                  "the sample standard deviation is in brackets. The paper's own Table 4.7 is put through the same "
                  "code (\"recomputed\"): its level-2 means (3.5, 29.1) differ from the printed 3.4 and 28.0, and its "
                  "\"% of trials where more picks found using {G}\" matches *at least as many* (≥), not *more* (>).",
              "",
              "| level | source | mean {N} | mean {G} | σ {N} | σ {G} | % piles {G} > {N} | % piles {G} ≥ {N} | "
              "paired t-test p |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for L in levels:
        m = s["summary"][str(L)]
        pn, pg, sn, sg, pct = PAPER["table_4_8"].get(L, ("",) * 5)
        r = paper.get(str(L))
        lines.append(f"| {L} | paper, Table 4.8 | {pn} | {pg} | {sn} | {sg} | | {pct} % | |")
        if r:
            lines.append(f"| {L} | paper, recomputed from Table 4.7 | {r['mean_N']:.2f} | {r['mean_G']:.2f} | "
                         f"{r['sigma_gamma_N']:.2f} ({r['std_N']:.1f}) | {r['sigma_gamma_G']:.2f} ({r['std_G']:.1f}) | "
                         f"{r['percent_G_more']:.0f} % | {r['percent_G_at_least']:.0f} % | {_fmt_p(r['p'])} |")
        lines.append(f"| {L} | **bestpick** | {m['mean_N']:.2f} | {m['mean_G']:.2f} | {m['sigma_gamma_N']:.2f} "
                     f"({m['std_N']:.1f}) | {m['sigma_gamma_G']:.2f} ({m['std_G']:.1f}) | {m['percent_G_more']:.0f} % | "
                     f"{m['percent_G_at_least']:.0f} % | {_fmt_p(m['p'])} |")
    lines += ["", "![Figure 4.4: clear picks per level, ours beside the paper's](fig4_4_clear_picks.png)", "",
              "![Figure B.1: histograms of the clear picks per pile](figB_1_histograms.png)", "",
              "The paper's observations, checked one by one on our piles, and on the paper's own Table 4.7 with the "
              "same code:", ""]
    paper_obs = {o["number"]: o for o in s["paper_observations"]}
    for o in s["observations"]:
        lines.append(f"{o['number']}. *{o['claim']}*")
        lines.append(f"   - bestpick: **{_verdict(o)}** — {o['detail']}.")
        if o["number"] in paper_obs:
            lines.append(f"   - the paper's Table 4.7: {_verdict(paper_obs[o['number']])} — "
                         f"{paper_obs[o['number']]['detail']}.")
    lines += [""]
    pictures = [f for f in figures if f.startswith("fig4_5")]
    if pictures:
        lines += ["Figure 4.5: the best pick of {N} (left) and of {G} (right) at clearance level 3 on pile "
                  f"{pictures[0].split('_')[2][4:]} (the paper shows its pile 10), over the left image:", "",
                  " ".join(f"![{f}]({f})" for f in pictures), ""]
    mirror = s.get("mirror")
    if mirror:
        lines += [f"Diagnosis beyond the paper — {{G}} with the mirror twins of its top {z['eta']} "
                  f"({mirror['stable']} of {mirror['grasps']} twins stable), mean clear picks: " + "; ".join(
                      f"level {L}: {{G}} {s['summary'][str(L)]['mean_G']:.1f}, twins {mirror[str(L)]['mean_M']:.1f}, "
                      f"{{G+M}} {mirror[str(L)]['mean_GM']:.1f} (more than {{N}} in "
                      f"{mirror[str(L)]['percent_GM_more']:.0f} % of piles)" for L in levels) + ".", ""]
    c = s["cycle_time"]
    lines += ["## 4. Beyond the paper", "", "### Online cycle time per pile", "",
              f"The paper's online stage took {PAPER['cycle_time']}. bestpick's, per stereo pile (part model built "
              "once; {G} at η = 120, 3 levels):", "",
              "| stage | mean | median | max |", "| --- | --- | --- | --- |"]
    for name, st in c["stages"].items():
        lines.append(f"| {name} | {1000 * st['mean']:.1f} ms | {1000 * st['median']:.1f} ms | "
                     f"{1000 * st['max']:.1f} ms |")
    for name, key in (("sweep {G}", "sweep_G"), ("**cycle (pile model + sweep {G})**", "total"),
                      ("sweep {N} (for comparison)", "sweep_N")):
        st = c[key]
        lines.append(f"| {name} | {1000 * st['mean']:.1f} ms | {1000 * st['median']:.1f} ms | "
                     f"{1000 * st['max']:.1f} ms |")
    lines += ["", f"{c['checks_G']['mean']:.0f} gripper placements checked per cycle on average.", "",
              "### Pose-estimation noise", "",
              "The candidates' poses perturbed as `bestpick synth --pose-noise-*` does (σ per axis in the part frame; "
              "the same random directions at every σ), the same stereo surface. *Clear* = planned clear at that "
              "level; *hit* = of those, picks whose real (level 1) gripper at the planned pose intersects a part at "
              "its true pose or the bin; *best hits* = piles whose best pick at that level would hit.", "",
              "| σ translation / rotation | set | " + " | ".join(
                  f"L{L} clear | L{L} hit | L{L} best hits" for L in levels) + " |",
              "| --- | --- | " + "--- | " * (3 * len(levels))]
    for e in s["noise"]:
        for name in ("G", "N"):
            cells = []
            for L in levels:
                v = e[name][str(L)]
                cells += [f"{v['mean_clear']:.1f}", f"{v['mean_hit']:.1f} ({v['percent_hit']:.0f} %)",
                          f"{v['best_pick_hits']} / {v['piles_with_pick']}"]
            lines.append(f"| {1000 * e['sigma_translation']:g} mm / {math.degrees(e['sigma_rotation']):g}° | "
                         f"{{{name}}} | " + " | ".join(cells) + " |")
    lines += ["", "![Clear picks and true collisions against pose noise](noise_clear_picks.png)", ""]
    return lines


# ---------------------------------------------------------------------------------------------------------------
# Entry points


def _git_commit():
    try:
        root = Path(__file__).resolve().parents[2]
        out = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, timeout=5)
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


def run(which, output, quick=False, seed=1, sizes=None, cache_dir=None, log=None, command=None):
    """Runs `which` ("all", "grasps", "sim-piles" or "stereo-piles") and writes REPORT.md, summary.json and the
    PNG figures into the folder `output`, all at the end (a failed run writes nothing). `sizes` overrides the
    sizes (:data:`FULL`, or :data:`QUICK` with `quick`). Returns the summary (what summary.json holds)."""
    if which not in ("all",) + PARTS:
        raise bestpick.InputError(f"experiment: expected one of all, {', '.join(PARTS)}; got {which!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise bestpick.InputError(f"--seed: expected an integer >= 0, got {seed!r}")
    sizes = sizes or (QUICK if quick else FULL)
    for name in ("sim_piles", "sim_parts", "stereo_piles", "stereo_parts", "eta"):
        value = getattr(sizes, name)
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise bestpick.InputError(f"experiment sizes: {name} must be an integer >= 1, got {value!r}")
    if not 0 < sizes.top_fraction <= 1:
        raise bestpick.InputError(f"experiment sizes: top_fraction must be in (0, 1], got {sizes.top_fraction}")
    if not 1 <= sizes.stereo_candidates <= sizes.stereo_parts:
        raise bestpick.InputError(f"experiment sizes: expected 1..{sizes.stereo_parts} stereo candidates")
    out = Path(output)
    if out.exists() and not out.is_dir():
        raise bestpick.InputError(f"{out}: exists and is not a folder")
    log = log or (lambda message: None)
    out.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".experiment-", suffix=".tmp", dir=str(out)))
    started = time.gmtime()
    start = time.perf_counter()
    try:
        ctx = Context(sizes=sizes, seed=int(seed), staging=staging, cache_dir=cache_dir, log=log)
        _prepare(ctx)
        summary = {"run": {"command": command or f"bestpick experiment {which}", "which": which,
                           "quick": bool(quick), "seed": int(seed), "sizes": asdict(sizes),
                           "versions": _versions(), "commit": _git_commit(),
                           "threads": bestpick.get_num_threads(),
                           "started": time.strftime("%Y-%m-%d %H:%M", started)}}
        parts = PARTS if which == "all" else (which,)
        if "grasps" in parts:
            summary["grasps"] = run_grasps(ctx)
        if "sim-piles" in parts:
            summary["sim_piles"] = run_sim_piles(ctx)
        if "stereo-piles" in parts:
            summary["stereo_piles"] = run_stereo_piles(ctx)
        summary["failures"] = ctx.failures
        summary["run"]["seconds"] = time.perf_counter() - start
        summary["figures"] = list(ctx.figures)
        (staging / "summary.json").write_text(json.dumps(summary, indent=1, default=_json_default) + "\n")
        (staging / "REPORT.md").write_text(_report(summary))
        for name in ["summary.json", "REPORT.md"] + list(ctx.figures):
            os.chmod(staging / name, 0o644)  # the figures' temporary files are private (mkstemp)
            os.replace(staging / name, out / name)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    log(f"wrote {out / 'REPORT.md'}, {out / 'summary.json'} and {len(ctx.figures)} figures "
        f"in {summary['run']['seconds'] / 60:.1f} min")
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
    if overrides:
        sizes = replace(sizes, **overrides)
    run(args.which, args.output, quick=args.quick, seed=args.seed, sizes=sizes, cache_dir=args.cache,
        log=print, command="bestpick " + " ".join(getattr(args, "argv", []) or ["experiment", args.which]))
    return 0


def _count(text):
    try:
        value = int(text)
    except ValueError:
        raise bestpick.InputError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise bestpick.InputError(f"expected a number >= 1, got {value}")
    return value


def _seed(text):
    try:
        value = int(text)
    except ValueError:
        raise bestpick.InputError(f"--seed: expected an integer >= 0, got {text!r}") from None
    if value < 0:
        raise bestpick.InputError(f"--seed: expected an integer >= 0, got {value}")
    return value


def register(subparsers):
    """Adds ``bestpick experiment`` to the CLI's sub-commands."""
    p = subparsers.add_parser("experiment", help="rerun the paper's experiments (Chapter 4) and write a report")
    p.add_argument("which", choices=("all",) + PARTS, help="all, or one part: grasps, sim-piles, stereo-piles")
    p.add_argument("-o", "--output", required=True, help="folder for REPORT.md, summary.json and the figures")
    p.add_argument("--quick", action="store_true", help="the test suite's small sizes instead of the paper's")
    p.add_argument("--seed", type=_seed, default=1, help="first seed of the piles (default 1)")
    p.add_argument("--sim-piles", type=_count, default=None, help="number of simulated piles (default 100)")
    p.add_argument("--stereo-piles", type=_count, default=None, help="number of stereo piles (default 30)")
    p.add_argument("--cache", default=None, help="cache folder of dropped piles (default ~/.cache/bestpick/piles)")
    p.set_defaults(run=cmd_experiment)
    return p
