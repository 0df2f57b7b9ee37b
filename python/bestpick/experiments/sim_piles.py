"""Part 2: simulated piles (Section 4.2.1, Tables 4.3-4.4, Figure 4.3): exact meshes, known poses, no camera."""

import time

import numpy as np

import bestpick

from .config import mirror_twins
from .figures import _plot_sim_pile
from .piles import _piles
from .stats import format_p, paired_t_test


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
    _plot_sim_pile(ctx, example[0], example[1], candidates, ctx.figure("fig4_3_sim_pile.png"))
    ctx.log(f"sim piles: {len(piles)} piles of {s.sim_parts}, mean valid candidates {{G}} {out['mean_valid_G']:.2f} "
            f"vs {{N}} {out['mean_valid_N']:.2f}, paired t-test p = {format_p(p)}")
    return out
