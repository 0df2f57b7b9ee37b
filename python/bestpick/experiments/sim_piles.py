"""Part 2: simulated piles (Section 4.2.1, Tables 4.3-4.4, Figure 4.3): exact meshes, known poses, no camera. Run
twice: on a ground plane as the thesis ran it ("we checked for collisions with the ground plane and all other parts
in the pile"), and in the default walled bin, the realistic case."""

import time

import numpy as np

import bestpick

from .config import GROUND, GROUND_DROP_AREA, GROUND_MARGIN, mirror_twins
from .figures import _plot_sim_pile
from .piles import _piles
from .stats import format_p, paired_t_test
from .sweeps import run_tasks

#: The variants of the simulated piles: name -> what they are dropped onto.
VARIANTS = ("ground", "bin")


def _wall_margin(ctx, poses, bin):
    """The smallest distance [m] from any vertex of any part to the bin's walls (in the bin's xy-plane)."""
    vertices = np.asarray(ctx.part.vertices)
    from_bin = np.linalg.inv(np.asarray(bin.world_from_bin))
    margin = np.inf
    for pose in poses:
        v = vertices @ (from_bin @ pose)[:3, :3].T + (from_bin @ pose)[:3, 3]
        margin = min(margin, bin.inner_x / 2 - np.abs(v[:, 0]).max(), bin.inner_y / 2 - np.abs(v[:, 1]).max())
    return float(margin)


def _variant_surface(ctx, variant):
    """(bin, drop area) of a variant: the ground plane's wide bin and release area, or the run's walled bin."""
    return (GROUND, GROUND_DROP_AREA) if variant == "ground" else (ctx.bin, None)


def _sets(ctx):
    """The grasp sets planned on every simulated pile: {G} (the top fraction), {N}, and {G_FULL} as F."""
    if "sim_sets" not in ctx.memo:
        ctx.memo["sim_sets"] = {"G": ctx.grasps.top_fraction(ctx.sizes.top_fraction), "N": ctx.nominal, "F": ctx.grasps}
    return ctx.memo["sim_sets"]


def _plan_pile(ctx, variant, poses, candidates):
    """A sweep's task: each grasp set's clear grasps per candidate on one pile, and how many candidates have one."""
    start = time.perf_counter()
    pile = bestpick.PileModel.from_parts(ctx.part_model, poses, _variant_surface(ctx, variant)[0])
    row = {}
    for name, grasp_set in _sets(ctx).items():
        # Clearance level 1 (no buffer): the earlier work had no clearance computation, the poses are exact.
        picks = bestpick.plan_picks(grasp_set, pile, ctx.gripper, eta=None, clearance=[1], candidates=candidates)
        clear = [int(picks["clear_per_candidate"][c]) for c in candidates]
        row[f"clear_{name}"] = clear
        row[f"valid_{name}"] = int(sum(c > 0 for c in clear))
    row["planning_seconds"] = time.perf_counter() - start
    return row


def _run_variant(ctx, variant, candidates):
    s = ctx.sizes
    bin, area = _variant_surface(ctx, variant)
    sets = _sets(ctx)
    progress = ctx.progress(f"simulated piles ({variant})")
    progress(0, s.sim_piles)
    what = "sim-piles" if variant == "bin" else "sim-piles-ground"
    dropped = []

    def checked_piles():
        """The piles as they are dropped (or read from the cache), each checked against the walls here."""
        for seed, poses, seconds, cached in _piles(
            ctx, s.sim_piles, s.sim_parts, ctx.seed, what, bin=bin, drop_area=area
        ):
            margin = _wall_margin(ctx, poses, bin)
            if variant == "ground" and margin < GROUND_MARGIN:
                raise bestpick.Error(
                    f"sim piles on the ground plane: pile of seed {seed} came within {margin:.3f} m "
                    f"of the walls (at least {GROUND_MARGIN} m expected): the walls would count"
                )
            dropped.append(
                (poses, {"seed": seed, "simulation_seconds": seconds, "cached": cached, "wall_margin": margin})
            )
            yield variant, poses, candidates

    piles = []
    for i, planned in enumerate(run_tasks(ctx, _plan_pile, checked_piles())):
        poses, row = dropped[i]
        row.update(planned)
        piles.append(row)
        progress(i + 1, s.sim_piles)
    example = (dropped[0][0], piles[0])
    valid_G = np.array([p["valid_G"] for p in piles])
    valid_N = np.array([p["valid_N"] for p in piles])
    t, p, df = paired_t_test(valid_G, valid_N)
    top = sets["G"]
    out = {
        "variant": variant,
        "surface": (
            "a ground plane (a 1.6 x 1.6 m bin whose walls no part comes near), the parts released over 0.40 x 0.30 m"
            if variant == "ground"
            else "the default 0.40 x 0.30 m walled bin"
        ),
        "full_set": {
            "grasps": len(sets["F"]),
            "mean_valid_F": float(np.mean([p_["valid_F"] for p_ in piles])),
            "p": paired_t_test([p_["valid_F"] for p_ in piles], valid_N)[1],
        },
        "sizes": {
            "piles": s.sim_piles,
            "parts": s.sim_parts,
            "candidates": s.sim_candidates,
            "top_fraction": s.top_fraction,
            "grasps_G": len(top),
            "grasps_N": len(sets["N"]),
            "clearance_level": 1,
        },
        # How {G} approaches: grasps within 25 degrees of the part's +z or -z (its thickness axis).
        "approach_plus_z": int((np.asarray(top.poses)[:, 2, 2] > 0.9).sum()),
        "approach_minus_z": int((np.asarray(top.poses)[:, 2, 2] < -0.9).sum()),
        "mean_valid_G": float(valid_G.mean()),
        "mean_valid_N": float(valid_N.mean()),
        "std_valid_G": float(valid_G.std(ddof=1)) if len(piles) > 1 else 0.0,
        "std_valid_N": float(valid_N.std(ddof=1)) if len(piles) > 1 else 0.0,
        "t": t,
        "p": p,
        "df": df,
        "piles_G_more": int((valid_G > valid_N).sum()),
        "piles_equal": int((valid_G == valid_N).sum()),
        "piles_N_more": int((valid_G < valid_N).sum()),
        "mean_clear_grasps_per_candidate_G": float(np.mean([c for p_ in piles for c in p_["clear_G"]])),
        "mean_clear_grasps_per_candidate_N": float(np.mean([c for p_ in piles for c in p_["clear_N"]])),
        "min_wall_margin": float(min(p_["wall_margin"] for p_ in piles)),
        "simulation_seconds": float(sum(p_["simulation_seconds"] for p_ in piles)),
        "planning_seconds_mean": float(np.mean([p_["planning_seconds"] for p_ in piles])),
        "piles": piles,
    }
    name = "fig4_3_sim_pile.png" if variant == "ground" else "fig4_3_sim_pile_bin.png"
    _plot_sim_pile(ctx, example[0], example[1], candidates, ctx.figure(name), walls=variant == "bin")
    ctx.log(
        f"sim piles ({variant}): {len(piles)} piles of {s.sim_parts}, mean valid candidates {{G}} "
        f"{out['mean_valid_G']:.2f} vs {{N}} {out['mean_valid_N']:.2f}, paired t-test p = {format_p(p)}"
    )
    return out


def run_sim_piles(ctx):
    s = ctx.sizes
    if not 1 <= s.sim_candidates <= s.sim_parts:
        raise bestpick.InputError(f"sim piles: expected 1..{s.sim_parts} candidates, got {s.sim_candidates}")
    candidates = list(range(s.sim_parts - s.sim_candidates, s.sim_parts))  # the last ones dropped
    out = {variant: _run_variant(ctx, variant, candidates) for variant in VARIANTS}
    twins = mirror_twins(ctx, _sets(ctx)["G"])
    # Since the grid is closed under the twin, {G}'s twins are generated samples: how many of them are in {G} too.
    out["twins"] = {
        "grasps": len(twins),
        "stable": int(((np.asarray(twins.q) > 0) & np.asarray(twins.feasible)).sum()),
        "robust": int(np.asarray(twins.robust).sum()),
    }
    return out
