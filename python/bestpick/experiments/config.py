"""The sizes of a run and its shared inputs: the demo con-rod, the default gripper and bin, the ground plane,
{G_FULL} and {N}, and the friction coefficient μ they are rated with."""

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import bestpick
from bestpick._progress import ProgressBar


PARTS = ("grasps", "sim-piles", "stereo-piles", "oracle")

#: The Coulomb friction coefficient of the experiments' grasp ratings. The thesis rated its grasps in
#: GraspIt!, whose friction cones take μ from a table by the materials of the two bodies in contact. Its table
#: (GraspIt! 2.x, ``material.cpp``, "from CRC handbook of chemistry and physics"; static values) gives metal-metal
#: 0.2, wood-metal 0.3, plastic-metal 0.2 and rubber-metal 1.0 (rubber on any solid 1.0); a body without a material
#: is wood. A con-rod is forged steel, so the thesis's μ was 0.2 (bare steel fingers), 0.3 (an untagged gripper) or
#: 1.0 (rubber-padded fingers, the usual industrial fingers for a steel part). Its funnel decides between them:
#: 17,367 of its 20,501 feasible samples (85 %) are stable, and on the filleted demo con-rod only μ = 1.0 comes near
#: (docs/any-part.md, "Friction": the stable share of the feasible samples at μ 0.2, 0.3, 0.5 and 1.0). So the
#: experiments rate at μ = 1.0, rubber on metal, and report the funnel at 0.3, 0.5 and 1.0 beside it
#: (:data:`MU_SENSITIVITY`): μ is the most influential parameter of the offline stage.
MU = 1.0

#: The μ values of the funnel's sensitivity table (Table 4.2 at each): GraspIt!'s metal-metal 0.2 and wood-metal
#: 0.3, bestpick's default 0.5, rubber-metal 1.0.
MU_SENSITIVITY = (0.2, 0.3, 0.5, 1.0)

#: The ground plane of Section 4.2.1 ("we checked for collisions with the ground plane and all other parts in the
#: pile"): a bin so large that no part comes near its walls, 1.6 x 1.6 m inside, the parts released over the
#: default bin's 0.40 x 0.30 m footprint at its centre (:data:`GROUND_DROP_AREA`), so they pile up as in a bin but
#: slide and roll off freely. Every pile is checked to keep GROUND_MARGIN from the walls (the run fails otherwise),
#: so the walls never enter a collision test: only the floor (the plane) and the other parts do.
GROUND = bestpick.Bin(inner_x=1.6, inner_y=1.6)
GROUND_DROP_AREA = (0.40, 0.30)
GROUND_MARGIN = 0.30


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
    #: The oracle benchmark (beyond the paper, :mod:`.oracle`): piles per part, parts per pile, and its parts.
    oracle_piles: int = 20
    oracle_parts: int = 13
    oracle_part_names: tuple = ("t-bracket", "l-bracket", "con-rod")
    #: Pose-estimation noise (sigma translation [m] per axis, sigma rotation [rad] per rotation-vector component).
    noise: tuple = (
        (0.0, 0.0),
        (0.001, math.radians(1)),
        (0.002, math.radians(2)),
        (0.004, math.radians(4)),
        (0.008, math.radians(8)),
    )


FULL = Sizes()


QUICK = Sizes(
    sim_piles=2,
    sim_parts=8,
    sim_candidates=5,
    stereo_piles=2,
    stereo_parts=6,
    stereo_candidates=3,
    noise=((0.0, 0.0), (0.002, math.radians(2))),
    oracle_piles=1,
    oracle_parts=6,
)


#: Seeds: simulated pile k is dropped with seed + k, stereo pile k with seed + STEREO_SEED_OFFSET + k (the next
#: seeds when a drop fails; the report lists the failures).
STEREO_SEED_OFFSET = 10000


@dataclass
class Context:
    sizes: Sizes
    seed: int
    output: Path  # the folder of REPORT.md, summary.json and the figures
    outputs: object  # their StagedOutputs: renamed into the folder together at the end
    cache_dir: object
    log: object
    workers: int = 1  # processes the piles are dropped in
    engine: object = None  # or the Ray engine they are dropped on (--cluster)
    part_path: Path = None
    part: object = None
    part_model: object = None
    wireframe: object = None
    gripper: object = None
    bin: object = None
    grasps: object = None  # {G_FULL}
    nominal: object = None  # {N}, evaluated with {G_FULL}'s normalisation (not robust: Q = -1)
    mu: float = MU
    memo: dict = field(default_factory=dict)  # what the sweeps derive from the context once (sweeps.py)
    generation_seconds: float = 0.0
    failures: list = field(default_factory=list)
    figures: list = field(default_factory=list)
    progress_handler: object = None  # the CLI's bar (a bestpick.set_progress_handler handler), else one of its own

    def figure(self, name):
        """The path to draw the figure `name` at: a temporary name in the output folder, renamed to `name` with the
        report at the end of the run (and listed in summary.json)."""
        self.figures.append(name)
        return self.outputs.path(self.output / name)

    def progress(self, stage):
        """A reporter of `stage`, called with (done, total), through the run's one bar (under the CLI its bar, which
        the core's steps report to as well), so that a stage and the steps inside it share one style."""
        if self.progress_handler is None:
            self.progress_handler = ProgressBar()
        bar = self.progress_handler
        return lambda done, total: bar(stage, done, total)


def _prepare(ctx, sets=True):
    """The demo con-rod, its wire-frame, the default gripper, and with `sets` {G_FULL} at the paper's parameters
    (Table 4.1) and μ = :data:`MU`, and the evaluated {N} (a nominal grasp that is not robust has Q = −1 and
    robust = False)."""
    ctx.part_path = bestpick.data_path("conrod/conrod.ply")
    ctx.part = bestpick.Mesh.load(str(ctx.part_path))
    ctx.part_model = bestpick.PartModel(ctx.part)
    ctx.wireframe = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
    ctx.gripper = bestpick.Gripper.load(str(bestpick.data_path("grippers/default.json")))
    ctx.bin = bestpick.Bin()
    if sets:
        prepare_sets(ctx)


def prepare_sets(ctx):
    """{G_FULL} at ctx.mu and the evaluated {N} (the part of :func:`_prepare` that takes seconds)."""
    start = time.perf_counter()
    ctx.grasps = generate_at(ctx, ctx.mu)
    ctx.generation_seconds = time.perf_counter() - start
    names, poses = bestpick.load_grasp_poses(str(bestpick.data_path("conrod/nominal.json")))
    ctx.nominal = bestpick.evaluate_grasps(
        part=ctx.part, gripper=ctx.gripper, poses=poses, names=names, reference=ctx.grasps
    )


def generate_at(ctx, mu):
    """{G_FULL} of the context's part, wire-frame and gripper at the paper's parameters (Table 4.1) and friction
    coefficient `mu`."""
    return bestpick.generate_grasps(
        part=ctx.part, wireframe=ctx.wireframe, gripper=ctx.gripper, step=0.003, epsilon=0.003, gamma=2.0, mu=float(mu)
    )


def mirror_twins(ctx, grasp_set):
    """Beyond the paper, a diagnosis: the mirror twin of every grasp, its pose turned by pi about its pinch axis
    (gripper x): the same cross-section plane and contacts, approached from the other side, palm on the other side.
    The thesis says that such "two grasps with diametrically opposed approach directions ... share the same Q"; its
    own grid did not hold both, though: its 26,650 samples are 82 x 25 x 13, the loops of Figure 3.4 at
    Δθ = Δφ = 0.25 rad, n_θ = 25, an odd number, so θ + π was never sampled. Ours is closed under the twin
    (n_θ = 4K), so a twin of a generated grasp is another generated sample; this set evaluates them by pose
    like {N} (feasibility, q, the pose stencil's robustness, {G_FULL}'s normalisation)."""
    flip = np.diag([1.0, -1.0, -1.0, 1.0])
    poses = [np.asarray(pose) @ flip for pose in np.asarray(grasp_set.poses)]
    return bestpick.evaluate_grasps(
        part=ctx.part,
        gripper=ctx.gripper,
        poses=poses,
        names=[f"mirror {i}" for i in range(len(poses))],
        reference=ctx.grasps,
    )
