"""The sizes of a run and its shared inputs: the demo con-rod, the default gripper and bin, {G_FULL} and {N}."""

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import bestpick
from bestpick._progress import ProgressBar


PARTS = ("grasps", "sim-piles", "stereo-piles")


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
    noise: tuple = ((0.0, 0.0), (0.001, math.radians(1)), (0.002, math.radians(2)), (0.004, math.radians(4)),
                    (0.008, math.radians(8)))


FULL = Sizes()


QUICK = Sizes(sim_piles=2, sim_parts=8, sim_candidates=5, stereo_piles=2, stereo_parts=6, stereo_candidates=3,
              noise=((0.0, 0.0), (0.002, math.radians(2))))


#: Seeds: simulated pile k is dropped with seed + k, stereo pile k with seed + STEREO_SEED_OFFSET + k (the next
#: seeds when a drop fails; the report lists the failures).
STEREO_SEED_OFFSET = 10000


@dataclass
class Context:
    sizes: Sizes
    seed: int
    output: Path                   # the folder of REPORT.md, summary.json and the figures
    outputs: object                # their StagedOutputs: renamed into the folder together at the end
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

    def figure(self, name):
        """The path to draw the figure `name` at: a temporary name in the output folder, renamed to `name` with the
        report at the end of the run (and listed in summary.json)."""
        self.figures.append(name)
        return self.outputs.path(self.output / name)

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
