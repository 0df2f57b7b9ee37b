"""Part 3: stereo piles (Section 4.2.2, Tables 4.5-4.8, Figures 4.4, 4.5, B.1, the four observations), and the
beyond-the-paper studies on them (cycle time, pose noise, mirror twins)."""

import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

import bestpick

from .config import STEREO_SEED_OFFSET, mirror_twins
from .figures import _plot_fig4_4, _plot_figB_1, _plot_noise
from .paper import paper_table_4_7
from ..picking import clear_by_level
from .piles import _piles
from .stats import format_p, gamma_sigma, paired_t_test
from .sweeps import run_tasks


def _render_scene(ctx, poses, seed, folder):
    """What ``bestpick synth`` writes (:func:`bestpick.synth.render_pile`) for a pile already dropped, without the
    depth sensor: the default stereo head 1 m above the bin, the most visible parts as candidates (exact poses).
    Returns (scene path, visible fractions, camera_from_parts of every part, the rendered scene)."""
    from bestpick import synth

    rendered = synth.render_pile(
        ctx.part,
        poses,
        folder,
        Path(ctx.part_path).resolve(),
        ctx.sizes.stereo_candidates,
        seed,
        bin=ctx.bin,
        depth_sensor=False,
        generator={
            "command": "bestpick experiment stereo-piles",
            "seed": int(seed),
            "parts": len(poses),
            "candidates": ctx.sizes.stereo_candidates,
        },
    )
    camera_from_world = np.linalg.inv(rendered.scene.camera.world_from_left)
    camera_from_parts = np.array([camera_from_world @ pose for pose in poses])
    return folder / "scene.json", rendered.visible_fractions, camera_from_parts, rendered.render_scene


def _surface_error(pile, render_scene, camera):
    """The pile surface against the rendered true depth on the surface's own grid, over the cells the sensor
    measured (the fill's holes are a conservative guess, not a measurement): mean, median and 95th percentile of
    |surface − truth| in mm, and the share of the grid measured."""
    grid = bestpick.StereoCamera(pile.surface_camera, camera.baseline, camera.world_from_left)
    truth = np.asarray(bestpick.render(render_scene, grid, mode="depth")["depth"])
    measured = (np.asarray(pile.measured_depth) > 0) & (truth > 0)
    everywhere = 1000.0 * np.abs(np.asarray(pile.surface_depth) - truth)
    error = everywhere[measured]
    return {
        "mean_mm": float(error.mean()),
        "median_mm": float(np.median(error)),
        "p95_mm": float(np.percentile(error, 95)),
        "measured_fraction": float(measured.mean()),
        "all_cells_mean_mm": float(everywhere[truth > 0].mean()),
    }


def _resolution_study(ctx, scene_path, render_scene, cycle, levels):
    """The same cycle with SGBM on the pyramid level of the model's grid (stereo_level -1), refined at
    full resolution ("model") and not ("model_raw"), beside the default, full resolution: {G}'s clear picks per
    level, the surface error, SGBM's time."""
    s = ctx.sizes

    def on_level(refine):
        return bestpick.run_cycle(
            str(scene_path),
            ctx.grasps,
            ctx.gripper,
            eta=s.eta,
            clearance=levels,
            pile_options=bestpick.PileOptions(stereo_level=-1, stereo_refine=refine),
            part=ctx.part_model,
        )

    camera = cycle.scene.camera  # the scene as the cycle read it
    out = {}
    for name, run in (("model", on_level(True)), ("model_raw", on_level(False)), ("full", cycle)):
        counts = _level_counts(run.picks, levels)
        out[name] = {
            "clear": {str(L): int(counts[L][0]) for L in levels},
            "surface": _surface_error(run.pile, render_scene, camera),
            "sgbm_seconds": float(dict(run.stages)["disparity (SGBM)"]),
            "refine_seconds": float(dict(run.stages).get("refine (full resolution)", 0.0)),
        }
    return out


def resolution_summary(piles, levels):
    """Over the piles: mean clear picks per level at each resolution and their change against full resolution, the
    mean surface errors."""
    rows = [p["resolution"] for p in piles if "resolution" in p]
    out = {"piles": len(rows), "levels": {}}
    if not rows:
        return out
    names = [name for name in ("full", "model", "model_raw") if name in rows[0]]
    for L in levels:
        full = np.array([r["full"]["clear"][str(L)] for r in rows], dtype=float)
        out["levels"][str(L)] = {"mean_full": float(full.mean())}
        for name in names[1:]:
            other = np.array([r[name]["clear"][str(L)] for r in rows], dtype=float)
            key = name[len("model") :]  # "" or "_raw"
            out["levels"][str(L)]["mean_model" + key] = float(other.mean())
            out["levels"][str(L)]["change_percent" + key] = 100.0 * float(
                (other.sum() - full.sum()) / max(full.sum(), 1)
            )
    for name in names:
        out[name] = {key: float(np.mean([r[name]["surface"][key] for r in rows])) for key in rows[0][name]["surface"]}
        out[name]["sgbm_ms"] = 1000.0 * float(np.mean([r[name]["sgbm_seconds"] for r in rows]))
        out[name]["refine_ms"] = 1000.0 * float(np.mean([r[name].get("refine_seconds", 0.0) for r in rows]))
    return out


def _level_counts(picks, levels):
    """Per clearance level L: (clear picks at L, Q of the best of them or None), from picking.clear_by_level."""
    return {row["level"]: (row["clear"], row["best_Q"]) for row in clear_by_level(picks, levels)}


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


def _mirror_set(ctx):
    """{M}: the mirror twins of {G} (the top eta), evaluated once per context."""
    if "mirror_set" not in ctx.memo:
        ctx.memo["mirror_set"] = mirror_twins(ctx, ctx.grasps.top(ctx.sizes.eta))
    return ctx.memo["mirror_set"]


def _stereo_pile(ctx, index, seed, poses, seconds, cached, figure_names):
    """A sweep's task: one stereo pile rendered, its cycle run, {N} and {M} swept on its pile model, the resolution
    and noise studies. Returns its row, its noise rows, and the figures `figure_names` asks for ({"N": name, "G":
    name}: the best pick of each set drawn) as PNG bytes, for the caller to write."""
    from bestpick.plots import show_picks

    s = ctx.sizes
    levels = list(s.clearance)
    scratch = Path(tempfile.mkdtemp(prefix="bestpick-experiment-"))
    try:
        folder = scratch / f"pile_{index:03d}"
        folder.mkdir()
        start = time.perf_counter()
        scene_path, fractions, camera_from_parts, render_scene = _render_scene(ctx, poses, seed, folder)
        render_seconds = time.perf_counter() - start

        # The online cycle as production runs it (run_cycle, as `bestpick pick`): the part model built once, the
        # pile model from the stereo pair, the sweep of {G} (top eta); {N} swept on the same pile model.
        start = time.perf_counter()
        cycle = bestpick.run_cycle(
            str(scene_path),
            ctx.grasps,
            ctx.gripper,
            eta=s.eta,
            clearance=levels,
            pile_options=bestpick.PileOptions(),
            part=ctx.part_model,
        )
        cycle_seconds = time.perf_counter() - start
        pile, picks_G = cycle.pile, cycle.picks
        sweep_G = dict(cycle.stages)["sweep"]
        pile_seconds = cycle_seconds - sweep_G
        start = time.perf_counter()
        picks_N = bestpick.plan_picks(ctx.nominal, pile, ctx.gripper, eta=None, clearance=levels)
        sweep_N = time.perf_counter() - start
        picks_M = bestpick.plan_picks(_mirror_set(ctx), pile, ctx.gripper, eta=None, clearance=levels)
        counts_G, counts_N = _level_counts(picks_G, levels), _level_counts(picks_N, levels)
        counts_M = _level_counts(picks_M, levels)
        row = {
            "seed": seed,
            "simulation_seconds": seconds,
            "cached": cached,
            "render_seconds": render_seconds,
            "candidates": [int(c.part_index) for c in bestpick.Scene.load(str(scene_path)).candidates],
            "filled_fraction": float(pile.filled_fraction),
            "stages": [[name, float(sec)] for name, sec in pile.stage_times],
            "pile_model_seconds": pile_seconds,
            "sweep_G_seconds": sweep_G,
            "sweep_N_seconds": sweep_N,
            "cycle_seconds": cycle_seconds,
            "checks_G": int(picks_G["checks"]),
            "checks_N": int(picks_N["checks"]),
            "levels": {str(L): {"N": list(counts_N[L]), "G": list(counts_G[L])} for L in levels},
            "mirror": {str(L): list(counts_M[L]) for L in levels},
            "resolution": _resolution_study(ctx, scene_path, render_scene, cycle, levels),
            "eta_choice": _eta_choice_study(ctx, pile, picks_G, levels),
        }
        figures = {}
        if figure_names:
            scene = bestpick.Scene.load(str(scene_path))
            top = max(levels)
            for name, picks in (("N", picks_N), ("G", picks_G)):
                mask = np.asarray(picks["clearance_level"]) >= top
                chosen = {k: (np.asarray(v)[mask] if isinstance(v, np.ndarray) else v) for k, v in picks.items()}
                drawn = scratch / figure_names[name]
                show_picks(scene, chosen, ctx.gripper, output=str(drawn), top=1, dpi=55)
                figures[figure_names[name]] = drawn.read_bytes()
        noise = _noise_study(ctx, scene_path, fractions, camera_from_parts, seed, levels)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return {"row": row, "noise": noise, "figures": figures}


def run_stereo_piles(ctx):
    s = ctx.sizes
    levels = list(s.clearance)
    G = ctx.grasps
    N = ctx.nominal
    M = _mirror_set(ctx)
    example_index = min(9, s.stereo_piles - 1)  # the paper's Figure 4.5 shows pile 10
    progress = ctx.progress("stereo piles")
    progress(0, s.stereo_piles)
    generator = _piles(ctx, s.stereo_piles, s.stereo_parts, ctx.seed + STEREO_SEED_OFFSET, "stereo-piles")
    items = (
        (
            i,
            seed,
            poses,
            seconds,
            cached,
            {name: f"fig4_5_pile{i + 1}_{name}.png" for name in ("N", "G")} if i == example_index else None,
        )
        for i, (seed, poses, seconds, cached) in enumerate(generator)
    )
    piles, noise_rows = [], []
    for i, result in enumerate(run_tasks(ctx, _stereo_pile, items)):
        piles.append(result["row"])
        noise_rows.append(result["noise"])
        for name, png in result["figures"].items():
            ctx.figure(name).write_bytes(png)
        progress(i + 1, s.stereo_piles)

    out = {
        "sizes": {
            "piles": s.stereo_piles,
            "parts": s.stereo_parts,
            "candidates": s.stereo_candidates,
            "eta": s.eta,
            "levels": levels,
            "grasps_G": min(s.eta, len(G)),
            "grasps_N": len(N),
        },
        "piles": piles,
    }
    out["summary"] = stereo_summary(piles, levels)
    out["eta_choice"] = eta_choice_summary(piles)
    out["observations"] = check_observations(piles, levels, out["summary"])
    paper_levels = [L for L in levels if L in (1, 2, 3)]
    out["paper_recomputed"] = stereo_summary(paper_table_4_7(), paper_levels)
    out["paper_observations"] = check_observations(paper_table_4_7(), paper_levels, out["paper_recomputed"])
    out["cycle_time"] = _cycle_time(piles)
    out["resolution"] = resolution_summary(piles, levels)
    out["mirror"] = {"grasps": len(M), "stable": int((np.asarray(M.Q) >= 0).sum())}
    for L in levels:
        g = np.array([p["levels"][str(L)]["G"][0] for p in piles], dtype=float)
        m = np.array([p["mirror"][str(L)][0] for p in piles], dtype=float)
        n = np.array([p["levels"][str(L)]["N"][0] for p in piles], dtype=float)
        out["mirror"][str(L)] = {
            "mean_M": float(m.mean()),
            "mean_GM": float((g + m).mean()),
            "percent_GM_more": 100.0 * float((g + m > n).mean()),
        }
    out["noise"] = _noise_summary(noise_rows, s.noise, levels)
    for name, plot in (("fig4_4_clear_picks.png", _plot_fig4_4), ("figB_1_histograms.png", _plot_figB_1)):
        plot(out["summary"], piles, levels, ctx.figure(name))
    _plot_noise(out["noise"], levels, ctx.figure("noise_clear_picks.png"))
    summary = out["summary"]
    ctx.log(
        "stereo piles: "
        + "; ".join(
            f"level {L}: {{N}} {summary[str(L)]['mean_N']:.1f} vs {{G}} {summary[str(L)]['mean_G']:.1f} clear picks"
            for L in levels
        )
        + f"; cycle {out['cycle_time']['total']['mean'] * 1000:.0f} ms on average"
    )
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
    true_bin = bestpick.Bin(
        ctx.bin.inner_x,
        ctx.bin.inner_y,
        ctx.bin.wall_height,
        ctx.bin.wall_thickness,
        ctx.bin.floor_thickness,
        camera_from_world @ np.asarray(ctx.bin.world_from_bin),
    )
    truth = bestpick.PileModel.from_parts(ctx.part_model, camera_from_parts, true_bin)
    rows = []
    for sigma_t, sigma_r in s.noise:
        chosen = synth.choose_candidates(
            fractions, s.stereo_candidates, list(camera_from_parts), seed, sigma_t, sigma_r
        )
        poses = np.array([c.camera_from_part for c in chosen])
        pile = bestpick.PileModel.from_disparity(
            disparity, scene.camera, scene.stereo.min_disparity, candidates=poses, part=ctx.part_model, bin=scene.bin
        )
        row = {"sigma_translation": sigma_t, "sigma_rotation": sigma_r}
        for name, grasp_set, eta in (("G", ctx.grasps, s.eta), ("N", ctx.nominal, None)):
            picks = bestpick.plan_picks(grasp_set, pile, ctx.gripper, eta=eta, clearance=levels)
            hit = _true_collisions(ctx, picks, truth)
            level = np.asarray(picks["clearance_level"])
            row[name] = {
                str(L): {
                    "clear": int((level >= L).sum()),
                    "hit": int(((level >= L) & hit).sum()),
                    "best_hits": bool(hit[np.flatnonzero(level >= L)[0]]) if (level >= L).any() else None,
                }
                for L in levels
            }
        rows.append(row)
    return rows


#: The spreads compared with the top eta by Q at the same eta (the same count of checks), and the whole set.
ETA_CHOICE_SPREADS = (0.01, 0.02)


def _eta_choice_study(ctx, pile, picks_top, levels):
    """Beyond the paper: at the same eta, the top eta by Q against choices that skip near-duplicates (spread), and
    the whole set: per choice, the candidates with a clear pick, the clear picks and the checks."""

    def row(picks):
        return {
            "candidates_with_pick": int(sum(c > 0 for c in picks["clear_per_candidate"])),
            "clear": int(len(picks["Q"])),
            "checks": int(picks["checks"]),
        }

    out = {"top": row(picks_top)}
    for spread in ETA_CHOICE_SPREADS:
        picks = bestpick.plan_picks(ctx.grasps, pile, ctx.gripper, eta=ctx.sizes.eta, clearance=levels, spread=spread)
        out[f"spread {1000 * spread:.0f} mm"] = row(picks)
    out["whole set"] = row(bestpick.plan_picks(ctx.grasps, pile, ctx.gripper, eta=None, clearance=levels))
    return out


def eta_choice_summary(piles):
    """Over the piles: per choice of eta's grasps, the mean candidates with a clear pick, the clear picks and the
    checks per pile, and the piles where it gives more candidates a pick than the top eta, and fewer."""
    rows = [p["eta_choice"] for p in piles if "eta_choice" in p]
    if not rows:
        return {}
    out = {}
    for choice in rows[0]:
        with_pick = np.array([r[choice]["candidates_with_pick"] for r in rows])
        top = np.array([r["top"]["candidates_with_pick"] for r in rows])
        out[choice] = {
            "mean_candidates_with_pick": float(with_pick.mean()),
            "mean_clear": float(np.mean([r[choice]["clear"] for r in rows])),
            "mean_checks": float(np.mean([r[choice]["checks"] for r in rows])),
            "piles_more_than_top": int((with_pick > top).sum()),
            "piles_fewer_than_top": int((with_pick < top).sum()),
        }
    return out


def stereo_summary(piles, levels):
    out = {}
    for L in levels:
        n = np.array([p["levels"][str(L)]["N"][0] for p in piles], dtype=float)
        g = np.array([p["levels"][str(L)]["G"][0] for p in piles], dtype=float)
        t, p, df = paired_t_test(g, n)
        out[str(L)] = {
            "mean_N": float(n.mean()),
            "mean_G": float(g.mean()),
            "sigma_gamma_N": gamma_sigma(n.mean()),
            "sigma_gamma_G": gamma_sigma(g.mean()),
            "std_N": float(n.std(ddof=1)) if len(piles) > 1 else 0.0,
            "std_G": float(g.std(ddof=1)) if len(piles) > 1 else 0.0,
            "percent_G_more": 100.0 * float((g > n).mean()),
            # The paper's "% of trials where more picks found using {G}" (97, 90, 83) is this one: its Table 4.7
            # gives 97, 83 and 73 % for strictly more, 97, 90 and 83 % for at least as many.
            "percent_G_at_least": 100.0 * float((g >= n).mean()),
            "t": t,
            "p": p,
            "df": df,
            "piles_without_pick_N": int((n == 0).sum()),
            "piles_without_pick_G": int((g == 0).sum()),
        }
    return out


def check_observations(piles, levels, summary):
    """The paper's four observations (Section 4.2.2), checked one by one, and the trend it states after them."""
    obs = []
    more = all(summary[str(L)]["mean_G"] > summary[str(L)]["mean_N"] for L in levels)
    significant = all(summary[str(L)]["p"] is not None and summary[str(L)]["p"] < 0.05 for L in levels)
    obs.append(
        {
            "number": 1,
            "claim": "Using {G} generated significantly more picks, on average, than using {N}, for all "
            "three clearance levels.",
            "holds": bool(more and significant),
            "detail": "; ".join(
                f"level {L}: {summary[str(L)]['mean_G']:.1f} vs {summary[str(L)]['mean_N']:.1f}, "
                f"paired t-test p = {format_p(summary[str(L)]['p'])}"
                for L in levels
            ),
        }
    )
    obs.append(
        {
            "number": 2,
            "claim": "In the majority of trials, more picks were found using {G} than using {N}, for all "
            "three clearance levels (paper: 97 %, 90 %, 83 %).",
            "holds": all(summary[str(L)]["percent_G_more"] > 50 for L in levels),
            "detail": ", ".join(
                f"level {L}: {summary[str(L)]['percent_G_more']:.0f} % more "
                f"({summary[str(L)]['percent_G_at_least']:.0f} % at least as many)"
                for L in levels
            ),
        }
    )
    both, exceptions = 0, []
    for i, p in enumerate(piles):
        for L in levels:
            (cn, qn), (cg, qg) = p["levels"][str(L)]["N"], p["levels"][str(L)]["G"]
            if cn > 0 and cg > 0:
                both += 1
                if not qg > qn:
                    exceptions.append(f"pile {i + 1} level {L} ({{G}} {qg:.3f}, {{N}} {qn:.3f})")
    obs.append(
        {
            "number": 3,
            "claim": "In all trials where both grasp sets found at least one pick, the quality of the best "
            "pick found using {G} was higher than that using {N}.",
            "holds": not exceptions,
            "detail": f"{both - len(exceptions)} of {both} (pile, level) cases where both found a pick"
            + (
                ": exceptions " + ", ".join(exceptions[:8]) + (" ..." if len(exceptions) > 8 else "")
                if exceptions
                else ""
            ),
        }
    )
    n_more, exceptions = 0, []
    for i, p in enumerate(piles):
        for L in levels:
            (cn, qn), (cg, qg) = p["levels"][str(L)]["N"], p["levels"][str(L)]["G"]
            if cn > cg:
                n_more += 1
                if qn is not None and qn >= 0:
                    exceptions.append(f"pile {i + 1} level {L} ({{N}} {cn} picks, best Q {qn:.3f})")
    obs.append(
        {
            "number": 4,
            "claim": "In all trials where using {N} generated more picks, the best pick found using {N} was unstable.",
            "holds": not exceptions,
            "detail": (
                f"{n_more} (pile, level) cases where {{N}} found more picks"
                + (
                    f", {n_more - len(exceptions)} of them with a best {{N}} pick of Q = −1 (not robust)"
                    if n_more
                    else ""
                )
                + (
                    ": exceptions " + ", ".join(exceptions[:8]) + (" ..." if len(exceptions) > 8 else "")
                    if exceptions
                    else ""
                )
            ),
            "vacuous": n_more == 0,
        }
    )
    monotone = all(
        p["levels"][str(a)][name][0] >= p["levels"][str(b)][name][0]
        for p in piles
        for name in ("N", "G")
        for a, b in zip(levels, levels[1:])
    )
    obs.append(
        {
            "number": 5,
            "claim": "For all piles and both grasp sets, the number of clear picks decreases as the "
            "minimum required clearance increases.",
            "holds": monotone,
            "detail": "never increases from one level to the next (it is non-increasing by "
            "construction: a level's fingers contain the lower levels')",
        }
    )
    return obs


def _stats(values):
    values = np.asarray(values, dtype=float)
    return {
        "mean": float(values.mean()),
        "median": float(np.median(values)),
        "max": float(values.max()),
        "min": float(values.min()),
    }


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
                    "mean_clear": float(clear.mean()),
                    "mean_hit": float(hit.mean()),
                    "percent_hit": 100.0 * float(hit.sum() / clear.sum()) if clear.sum() else 0.0,
                    "piles_with_pick": len(best),
                    "best_pick_hits": int(sum(best)),
                }
        out.append(entry)
    return out
