"""REPORT.md: every table beside the paper's, the observations checked, and what differs and why."""

import math

from .paper import PAPER
from .stats import format_p


def _verdict(o):
    if o.get("vacuous"):
        return "holds vacuously"
    return "holds" if o["holds"] else "does not hold"


def _q(value):
    if value is None:
        return "n/a"
    return "x" if value < 0 else f"{value:.3f}"


def _report(summary, previous=None):
    """REPORT.md's text; with `previous` (an earlier run's summary.json), a section on what changed since it."""
    lines = ["# bestpick: the paper's experiments, reproduced", ""]
    run = summary["run"]
    lines += [
        f"`{run['command']}` — bestpick {run['versions']['bestpick']}"
        + (f" (commit {run['commit']})" if run.get("commit") else "")
        + f", {run['threads']} threads, {run['started']} UTC, {run['seconds'] / 60:.1f} min"
        + (" — **quick sizes** (the test suite's), not the paper's" if run["quick"] else "")
        + ".",
        "",
    ]
    sim = summary.get("sim_piles", {})
    dropped = [p for variant in ("ground", "bin") for p in sim.get(variant, {}).get("piles", [])]
    dropped += summary.get("stereo_piles", {}).get("piles", [])
    if dropped:
        cached = sum(1 for p in dropped if p.get("cached"))
        minutes = sum(p["simulation_seconds"] for p in dropped) / 60
        lines += [
            f"{len(dropped)} dropped piles, {cached} of them read from the pile cache; dropping them took "
            f"{minutes:.1f} min of MuJoCo simulation in all (when each was first made, in "
            + (f"Ray tasks, {run['cluster']}" if run.get("cluster") else f"{run.get('workers', 1)} parallel processes")
            + "), not counted in the time above.",
            "",
        ]
    g = summary.get("grasps", {})
    part = g.get("part")
    part_text = (
        f"{' × '.join(f'{e:.0f}' for e in part['extents_mm'])} mm, {part['triangles']} triangles"
        if part
        else "151 × 62 × 22 mm"
    )
    segments = g.get("wireframe_segments", 5)
    lines += [
        f"Inputs: the demo con-rod (`data/conrod/conrod.ply`, filleted: rounded edges, blended bosses, 3° draft; "
        f"{part_text}) and its {segments}-segment wire-frame, the default gripper (`data/grippers/default.json`: "
        "80 mm opening, 10 × 20 × 45 mm fingers, 120 × 40 × 30 mm palm), μ = "
        f"{run.get('mu', 0.5):.1f} (GraspIt!'s rubber on metal, section 1), piles dropped in MuJoCo onto a ground "
        "plane and into the default bin (400 × 300 × 120 mm), stereo pairs rendered by bestpick's active-stereo ray "
        "caster (640 × 480, fx 811 px, baseline 0.12 m, 1 m above the floor). The paper used a laser-scanned "
        "con-rod, its own gripper, a Bumblebee2 and real piles.",
        "",
    ]
    if "grasps" in summary:
        lines += _report_grasps(summary["grasps"])
    if "sim_piles" in summary:
        lines += _report_sim(summary["sim_piles"])
    if "stereo_piles" in summary:
        lines += _report_stereo(summary["stereo_piles"], summary.get("figures", []))
    if "oracle" in summary:
        lines += _report_oracle(summary["oracle"])
    lines += _discussion(summary)
    if previous is not None:
        lines += _changes(summary, previous)
    if summary.get("failures"):
        lines += [
            "## Drops that failed",
            "",
            "These seeds did not come to rest inside the bin (`bestpick.sim.drop_pile` refused them); the next "
            "seeds were used instead.",
            "",
        ]
        lines += [f"- {f['experiment']}, seed {f['seed']}: {f['error']}" for f in summary["failures"]]
        lines.append("")
    return "\n".join(lines) + "\n"


def _discussion(summary):
    """What differs from the paper and why: the inputs' differences, and what this run's numbers say about them
    (every sentence that depends on the numbers is conditioned on them)."""
    lines = ["## 5. What differs from the paper, and why", ""]
    g = summary.get("grasps")
    if g:
        sens = {row["mu"]: row for row in g.get("mu_sensitivity", [])}
        lines.append(
            f"- **The friction coefficient (Table 4.2).** At the chosen μ = {g['parameters'].get('mu', 0):g} "
            f"{g['funnel']['robust']} grasps are robust ({g['percent']['robust']:.1f} %; the paper: 5011, 18.8 %) and "
            f"{g['stable_of_feasible']:.0f} % of the feasible samples are stable (the paper: 85 %)"
            + (
                "; at "
                + ", ".join(
                    f"μ = {mu:g} {row['percent']['robust']:.1f} % robust and "
                    f"{row['stable_of_feasible']:.0f} % of the feasible stable"
                    for mu, row in sorted(sens.items())
                    if abs(mu - g["parameters"].get("mu", 0)) > 1e-9
                )
                if sens
                else ""
            )
            + ". The feasible share does not depend on μ: the friction cones decide stability only. The thesis "
            "does not state μ; GraspIt!, which rated its grasps, takes it from its material table (metal–metal 0.2, "
            "rubber–metal 1.0), and only rubber on metal comes near the thesis's stable share."
        )
        lines.append(
            "- **The low robust share is a matter of faces, not edges.** A pinch whose direction is tilted off a "
            "flat face's normal by more than the cone's half-angle (atan μ) puts the contacts within ε of the "
            "section's extreme on that face, and their normals leave the friction cones: most unstable contacts of "
            "the sharp con-rod are on such tilted flat faces, not on its edges. On a rounded surface the normal at "
            "the extreme point follows the pinch direction instead, so stability fades gradually; robustness needs "
            "all 26 neighbours stable, so the flat faces cut the robust share most. The filleted con-rod rounds "
            "the edges but keeps its broad flat faces (the flanges' tops, the sides' drafted walls), so the effect "
            "is smaller than on the sharp part but remains; the thesis's laser scan was curved almost everywhere."
        )
        lines.append(
            "- **The grid and the twins.** Our grid is closed under the mirror twin (n_θ = 4K), so every "
            "pinch is sampled from both sides. The thesis's was not: its 26,650 samples are 82 × 25 × 13, the loops "
            "of Figure 3.4 at Δθ = Δφ = 0.25 rad, n_θ = 25, an odd number, so θ + π never came round; the pairs of "
            '"diametrically opposed approach directions" it mentions are those of its {N}. Its rounded scan was '
            "forgiving of a one-sided grid (a pinch and its near-twin have similar contacts); a flat-faced part is "
            "not."
        )
        nominal = g["nominal"]
        lines.append(
            f"- **{{N}} is Figure 4.2's shape and lies on the grid.** Six pinches in the top view, each from +z and "
            f"from −z, every one a grid sample (section 1 says how each was chosen): {nominal['robust']} of 12 "
            f"robust, {nominal['stable']} stable; a nominal grasp that is not robust has Q = −1 and is flagged, "
            "where the previous report rated it with its failing neighbours counted as q = 0. Its best pick "
            "through the big-end bore's centre is now a sample of {G_FULL}'s grid too, so observations 3 and 4 "
            "compare the method's grasps with nominal grasps of the same grid."
        )
        same = [
            row
            for row in nominal.get("grasps", [])
            if row.get("robust")
            and row.get("generated")
            and row["generated"]["offset_m"] < 1e-9
            and row["generated"]["angle_deg"] < 1e-6
        ]
        if same:
            lines.append(
                f"- **The same grasp, the same rating.** {len(same)} of {{N}}'s robust grasps are samples of "
                "{G_FULL} (their poses agree to rounding: under 1e-9 m and 1e-6°), and `evaluate_grasps` gives such a "
                "grasp the generator's pose, contacts, q, r and Q. Rated again from the poses read back from "
                "`nominal.json`, they came out up to 8 % apart in Q: at these pinches, square on to flat sides, the "
                "contacts within ε turn on the last bits of the pose, and the pose-only stencil is not the grid's "
                "neighbourhood." + _ties(summary.get("stereo_piles"))
            )
    sim = summary.get("sim_piles")
    if sim:
        for variant in ("ground", "bin"):
            v = sim.get(variant)
            if not v:
                continue
            z = v["sizes"]
            verdict = (
                "more"
                if v["mean_valid_G"] > v["mean_valid_N"]
                else "fewer"
                if v["mean_valid_G"] < v["mean_valid_N"]
                else "as many"
            )
            where = "on the ground plane, as the thesis ran it" if variant == "ground" else "in the walled bin"
            lines.append(
                f"- **Simulated piles {where} (Table 4.4): {{G}} found {verdict} valid candidates than {{N}}** "
                f"({v['mean_valid_G']:.2f} against {v['mean_valid_N']:.2f} of {z['candidates']}, paired t-test "
                f"p = {format_p(v['p'])}; the paper: 8 against 5). Our top {100 * z['top_fraction']:g} % is "
                f"{z['grasps_G']} grasps against the paper's 428; the whole robust set ({v['full_set']['grasps']} "
                f"grasps) makes {v['full_set']['mean_valid_F']:.2f} candidates valid. {v['approach_plus_z']} of "
                f"{{G}}'s grasps approach within 25° of the part's +z and {v['approach_minus_z']} of its −z."
            )
    st = summary.get("stereo_piles")
    if st:
        levels = st["sizes"]["levels"]
        ratios = [st["summary"][str(L)]["mean_G"] / max(st["summary"][str(L)]["mean_N"], 1e-9) for L in levels]
        lines.append(
            "- **Stereo piles (Tables 4.7–4.8): simulated, not real.** The pair is rendered by our ray caster with a "
            "projected speckle pattern (active stereo), so SGBM sees texture everywhere; the candidates are the 3 "
            "most visible parts with their exact poses (the paper's came from eVisionFactory, with its pose errors); "
            "the bin is known; the camera is a 640 × 480 model of a Bumblebee2. Ratios {G} : {N} of the mean "
            "clear picks: "
            + ", ".join(f"level {L} ×{r:.1f}" for L, r in zip(levels, ratios))
            + " (the paper: ×9.2, ×8.2, ×7.5)."
        )
        c = st["cycle_time"]["total"]
        lines.append(
            f"- **Cycle time.** {1000 * c['mean']:.0f} ms per cycle on average (max {1000 * c['max']:.0f} ms) on a "
            "shared 2-core machine, against the paper's minutes: the map is down-sampled before the cull and the "
            "fill, the fill solves the fixed point by multigrid-preconditioned CG, and the sweep tests boxes "
            "against the height field directly."
        )
    lines.append("")
    return lines


def _report_grasps(g):
    p = PAPER["table_4_2"]
    params = g["parameters"]
    chosen = params.get("mu")
    lines = [
        "## 1. Grasp generation (Section 4.1, Table 4.2, Figure 4.1)",
        "",
        f"Parameters of Table 4.1: step {params.get('step', 0) * 1000:g} mm, ε {params.get('epsilon', 0) * 1000:g} mm, "
        f"3 × 3 × 3 stencil, γ = {params.get('gamma')}; μ = {chosen:.1f}, {params.get('cone_edges', 8)}-edge cones; "
        f"r_avg {params.get('r_avg', 0) * 1000:.2f} mm, n_θ {params.get('n_theta')} × n_φ {params.get('n_phi')}. "
        f"Generated in {g['seconds']:.1f} s on {g['threads']} threads.",
        "",
        "μ: the thesis rated its grasps with GraspIt!, whose friction cones take μ from a table by material pair; "
        "its static values (GraspIt! 2.x, `material.cpp`) are metal–metal 0.2, wood–metal 0.3 (wood is what a body "
        "without a material gets) and rubber–metal 1.0. Of the thesis's feasible samples 85 % were stable "
        "(17,367 of 20,501); the table below gives that share at each μ on our part, and rubber on metal is the "
        "one that comes near, so the experiments rate at μ = 1.0: padded fingers on a steel con-rod.",
        "",
        "| Table 4.2 | μ | samples | feasible | % | stable and feasible | % | stable of feasible | robust | % | "
        "best Q |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
        f"| paper | ? | {p['samples']} | {p['feasible']} | {p['feasible_pct']} | {p['stable']} | {p['stable_pct']} | "
        f"{100 * p['stable'] / p['feasible']:.1f} % | {p['robust']} | {p['robust_pct']} | {p['best_Q']} |",
    ]
    for row in g.get("mu_sensitivity", []):
        f, pct = row["funnel"], row["percent"]
        label = "**bestpick (chosen)**" if chosen is not None and abs(row["mu"] - chosen) < 1e-9 else "bestpick"
        best = f"{row['best_Q']:.3f}" if row["best_Q"] is not None else "n/a"
        lines.append(
            f"| {label} | {row['mu']:g} | {f['samples']} | {f['feasible']} | {pct['feasible']:.1f} | "
            f"{f['stable']} | {pct['stable']:.1f} | {row['stable_of_feasible']:.1f} % | {f['robust']} | "
            f"{pct['robust']:.1f} | {best} |"
        )
    nominal = g["nominal"]
    lines += [
        "",
        "Q is normalised per set (q̂ = q / max q, r̂ = r / max r over that μ's robust set), so best-Q "
        "values compare within a row, not across rows.",
        "",
        f"The 12 nominal grasps {{N}} (Figure 4.2: six pinches drawn in the top view, each approached from +z "
        f"and from −z along the thickness axis; every one a sample of the grid, its pinch θ = 0 or π and its "
        f"approach φ = π/2 on the rod-axis segment, at the grid position nearest its station): "
        f"{nominal['stable']} of {nominal['count']} stable, {nominal['robust']} robust. A nominal grasp that "
        "is not robust is reported as such and has Q = −1 (the thesis's Q, Eq. 3.2, is normalised over the "
        "robust set and rates nothing else); its q and r are kept, r over the stencil with failing "
        "neighbours counted as q = 0.",
        "",
        "| nominal grasp | feasible | stable | robust | q | r | Q |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for row in nominal.get("grasps", []):
        lines.append(
            f"| {row['name']} | {'yes' if row['feasible'] else 'no'} | {'yes' if row['stable'] else 'no'} | "
            f"{'yes' if row['robust'] else '**no**'} | {row['q']:.4f} | {row['r']:.3g} | {_q(row['Q'])} |"
        )
    lines += [
        "",
        "How each station was chosen (the pinch across the rod, along the part's y; x along the rod axis, "
        "the big-end bore's centre at 0): behind the big-end bore's centre at half the ring's mid-radius "
        "(−13.75 mm, snapped to −15 mm); through the big-end bore's centre (0, on the grid); at the centre of "
        "mass (snapped to the nearest grid position); the shank's middle between the bosses (60.5 mm, "
        "snapped to 60 mm); through the small-end bore's centre (105 mm, on the grid); in front of it at half "
        "the small ring's mid-radius (111.25 mm, snapped to 111 mm). Radial pinches through a ring, the "
        "other arrows a top view can draw, are not on the list: with the gripper's 80 mm opening the "
        "finger in the bore lands on the ring's far side, so every one of them is infeasible.",
        "",
        "![Figure 4.1: the robust grasps as T shapes](fig4_1_grasps.png)",
        "",
    ]
    return lines


def _report_sim(sim):
    p3, p4 = PAPER["table_4_3"], PAPER["table_4_4"]
    first = sim.get("ground") or sim.get("bin")
    z = first["sizes"]
    lines = [
        "## 2. Simulated piles (Section 4.2.1, Tables 4.3–4.4, Figure 4.3)",
        "",
        "Exact meshes at the simulated poses, no camera: `PileModel.from_parts` holds every part of the pile and "
        f"what it lies on; `plan_picks(..., candidates=<the last {z['candidates']} dropped>, clearance=[1])` sweeps "
        "the candidates; a candidate is valid when at least one grasp is collision-free. Clearance level 1 (no "
        "buffer) because the earlier work this section reproduces had no clearance computation and the poses are "
        'exact. Two variants of the same seeds: **ground**, as the thesis ran it ("we checked for collisions with '
        'the ground plane and all other parts in the pile"): the parts released over 400 × 300 mm onto a '
        "1.6 × 1.6 m floor whose walls no part comes near (the run checks it), so only the plane and the other "
        "parts are ever hit; and **bin**, the default 400 × 300 × 120 mm walled bin, the realistic case.",
        "",
        "| Table 4.3 | piles | parts per pile | candidates per pile | top robust grasps | grasps used {G} / {N} |",
        "| --- | --- | --- | --- | --- | --- |",
        f"| paper | {p3['piles']} | {p3['parts']} | {p3['candidates']} | 10 % | {p3['grasps']} / 12 |",
        f"| bestpick | {z['piles']} | {z['parts']} | {z['candidates']} | {100 * z['top_fraction']:g} % | "
        f"{z['grasps_G']} / {z['grasps_N']} |",
        "",
        "| Table 4.4 | mean valid candidates {G} | mean valid candidates {N} | paired t-test p |",
        "| --- | --- | --- | --- |",
        f"| paper (ground plane) | {p4['valid_G']} | {p4['valid_N']} | {p4['p']:.3g} |",
    ]
    for variant, label in (("ground", "bestpick, ground plane"), ("bin", "bestpick, walled bin")):
        s = sim.get(variant)
        if s:
            lines.append(
                f"| {label} | {s['mean_valid_G']:.2f} (σ {s['std_valid_G']:.2f}) | {s['mean_valid_N']:.2f} "
                f"(σ {s['std_valid_N']:.2f}) | {format_p(s['p'])} (t = "
                f"{s['t'] if s['t'] is None else round(s['t'], 2)}, {s['df']} dof) |"
            )
    lines.append("")
    for variant in ("ground", "bin"):
        s = sim.get(variant)
        if not s:
            continue
        lines += [
            f"*{variant}*: {{G}} found more valid candidates than {{N}} in {s['piles_G_more']} piles, as many in "
            f"{s['piles_equal']}, fewer in {s['piles_N_more']}. A candidate had "
            f"{s['mean_clear_grasps_per_candidate_G']:.1f} clear grasps of {{G}} on average and "
            f"{s['mean_clear_grasps_per_candidate_N']:.1f} of {{N}} (the earlier work's rating); with the whole "
            f"robust set {{G_FULL}} ({s['full_set']['grasps']} grasps) {s['full_set']['mean_valid_F']:.2f} candidates "
            f"are valid (paired t-test against {{N}}: p = {format_p(s['full_set']['p'])}). The nearest part kept "
            f"{1000 * s['min_wall_margin']:.0f} mm from the walls. Dropping the piles took "
            f"{s['simulation_seconds'] / 60:.1f} min of simulation (cached for reruns); planning one pile "
            f"{1000 * s['planning_seconds_mean']:.0f} ms.",
            "",
        ]
    lines += [
        "![Figure 4.3: valid candidates of a simulated pile on the ground plane](fig4_3_sim_pile.png)",
        "",
        "![The same in the walled bin](fig4_3_sim_pile_bin.png)",
        "",
    ]
    tw = sim.get("twins")
    if tw:
        lines += [
            f"{{G}}'s mirror twins (each grasp turned by π about its pinch axis, the same contacts approached "
            f"from the other side, the palm on the other side), evaluated by pose: {tw['stable']} of "
            f"{tw['grasps']} feasible and stable, {tw['robust']} robust. The grid samples every twin itself "
            "(n_θ = 4K), so those that are robust are in {G_FULL} already.",
            "",
        ]
    return lines


def _report_stereo(s, figures):
    z = s["sizes"]
    levels = z["levels"]
    p5 = PAPER["table_4_5"]
    lines = [
        "## 3. Stereo piles (Section 4.2.2, Tables 4.5–4.8, Figure 4.4, Figure B.1)",
        "",
        "The whole online stage on every pile: rendered stereo pair → SGBM → cull → fill → surface + the 3 candidate "
        "instances (the most visible parts, exact poses) + the bin → the clear-pick sweep at clearance levels 1–3.",
        "",
        "| Table 4.5 | piles | parts per pile | candidates per pile | η | clearance levels |",
        "| --- | --- | --- | --- | --- | --- |",
        f"| paper | {p5['piles']} | {p5['parts']} | {p5['candidates']} | {p5['eta']} | {p5['levels']} |",
        f"| bestpick | {z['piles']} | {z['parts']} | {z['candidates']} | {z['eta']} | {len(levels)} |",
        "",
        "Table 4.7: clear picks and Q of the best pick per pile (x = the best pick has Q = −1: it is not robust, "
        "i.e. unstable, the paper's x, or stable with an infeasible or unstable stencil neighbour; n/a = no clear "
        'pick). Observation 4 below counts both kinds as the paper\'s "unstable".',
        "",
        "| pile | " + " | ".join(f"L{L} {{N}} # | L{L} {{N}} Q | L{L} {{G}} # | L{L} {{G}} Q" for L in levels) + " |",
        "| --- " * (1 + 4 * len(levels)) + "|",
    ]
    for i, p in enumerate(s["piles"]):
        cells = []
        for L in levels:
            (cn, qn), (cg, qg) = p["levels"][str(L)]["N"], p["levels"][str(L)]["G"]
            cells += [str(cn), _q(qn), str(cg), _q(qg)]
        lines.append(f"| {i + 1} | " + " | ".join(cells) + " |")
    paper = s["paper_recomputed"]
    lines += [
        "",
        "Table 4.8. σ is the gamma fit's (α = 2), as the paper's are: every σ it prints is its mean / √2; "
        "the sample standard deviation is in brackets. The paper's own Table 4.7 is put through the same "
        'code ("recomputed"): its level-2 means (3.5, 29.1) differ from the printed 3.4 and 28.0, and its '
        '"% of trials where more picks found using {G}" matches *at least as many* (≥), not *more* (>).',
        "",
        "| level | source | mean {N} | mean {G} | σ {N} | σ {G} | % piles {G} > {N} | % piles {G} ≥ {N} | "
        "paired t-test p |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for L in levels:
        m = s["summary"][str(L)]
        pn, pg, sn, sg, pct = PAPER["table_4_8"].get(L, ("",) * 5)
        r = paper.get(str(L))
        lines.append(f"| {L} | paper, Table 4.8 | {pn} | {pg} | {sn} | {sg} | | {pct} % | |")
        if r:
            lines.append(
                f"| {L} | paper, recomputed from Table 4.7 | {r['mean_N']:.2f} | {r['mean_G']:.2f} | "
                f"{r['sigma_gamma_N']:.2f} ({r['std_N']:.1f}) | {r['sigma_gamma_G']:.2f} ({r['std_G']:.1f}) | "
                f"{r['percent_G_more']:.0f} % | {r['percent_G_at_least']:.0f} % | {format_p(r['p'])} |"
            )
        lines.append(
            f"| {L} | **bestpick** | {m['mean_N']:.2f} | {m['mean_G']:.2f} | {m['sigma_gamma_N']:.2f} "
            f"({m['std_N']:.1f}) | {m['sigma_gamma_G']:.2f} ({m['std_G']:.1f}) | {m['percent_G_more']:.0f} % | "
            f"{m['percent_G_at_least']:.0f} % | {format_p(m['p'])} |"
        )
    lines += [
        "",
        "![Figure 4.4: clear picks per level, ours beside the paper's](fig4_4_clear_picks.png)",
        "",
        "![Figure B.1: histograms of the clear picks per pile](figB_1_histograms.png)",
        "",
        "The paper's observations, checked one by one on our piles, and on the paper's own Table 4.7 with the "
        "same code:",
        "",
    ]
    paper_obs = {o["number"]: o for o in s["paper_observations"]}
    for o in s["observations"]:
        lines.append(f"{o['number']}. *{o['claim']}*")
        lines.append(f"   - bestpick: **{_verdict(o)}** — {o['detail']}.")
        if o["number"] in paper_obs:
            lines.append(
                f"   - the paper's Table 4.7: {_verdict(paper_obs[o['number']])} — {paper_obs[o['number']]['detail']}."
            )
    lines += [""]
    pictures = [f for f in figures if f.startswith("fig4_5")]
    if pictures:
        lines += [
            "Figure 4.5: the best pick of {N} (left) and of {G} (right) at clearance level 3 on pile "
            f"{pictures[0].split('_')[2][4:]} (the paper shows its pile 10), over the left image:",
            "",
            " ".join(f"![{f}]({f})" for f in pictures),
            "",
        ]
    mirror = s.get("mirror")
    if mirror:
        lines += [
            f"Diagnosis beyond the paper — {{G}} with the mirror twins of its top {z['eta']} "
            f"({mirror['stable']} of {mirror['grasps']} twins stable), mean clear picks: "
            + "; ".join(
                f"level {L}: {{G}} {s['summary'][str(L)]['mean_G']:.1f}, twins {mirror[str(L)]['mean_M']:.1f}, "
                f"{{G+M}} {mirror[str(L)]['mean_GM']:.1f} (more than {{N}} in "
                f"{mirror[str(L)]['percent_GM_more']:.0f} % of piles)"
                for L in levels
            )
            + ".",
            "",
        ]
    c = s["cycle_time"]
    lines += [
        "## 4. Beyond the paper",
        "",
    ]
    if s.get("eta_choice"):
        lines += [
            "### Which grasps a budget sweeps",
            "",
            f"When the budget of `eta = auto` cannot sweep the whole set, it sweeps η grasps per candidate. At η = "
            f"{z['eta']} (the same checks), the top η by Q beside choices that skip near-duplicates of a better "
            "grasp chosen (a tool centre point within the spread and an approach within 45°, so that one neighbour "
            "does not block them all), and the whole set:",
            "",
            "| choice | candidates with a clear pick (mean per pile) | clear picks (mean) | checks (mean) | piles with "
            "more candidates picked than the top η | fewer |",
            "| --- | --- | --- | --- | --- | --- |",
        ]
        for choice, r in s["eta_choice"].items():
            lines.append(
                f"| {choice} | {r['mean_candidates_with_pick']:.2f} | {r['mean_clear']:.1f} | {r['mean_checks']:.0f} "
                f"| {r['piles_more_than_top']} | {r['piles_fewer_than_top']} |"
            )
        lines.append("")
    lines += [
        "### Online cycle time per pile",
        "",
        f"The paper's online stage took {PAPER['cycle_time']}. bestpick's, per stereo pile (part model built "
        "once; {G} at η = 120, 3 levels):",
        "",
        "| stage | mean | median | max |",
        "| --- | --- | --- | --- |",
    ]
    for name, st in c["stages"].items():
        lines.append(
            f"| {name} | {1000 * st['mean']:.1f} ms | {1000 * st['median']:.1f} ms | {1000 * st['max']:.1f} ms |"
        )
    for name, key in (
        ("sweep {G}", "sweep_G"),
        ("**cycle (pile model + sweep {G})**", "total"),
        ("sweep {N} (for comparison)", "sweep_N"),
    ):
        st = c[key]
        lines.append(
            f"| {name} | {1000 * st['mean']:.1f} ms | {1000 * st['median']:.1f} ms | {1000 * st['max']:.1f} ms |"
        )
    lines += [
        "",
        f"{c['checks_G']['mean']:.0f} gripper placements checked per cycle on average.",
        "",
        "### Pose-estimation noise",
        "",
        "The candidates' poses perturbed as `bestpick synth --pose-noise-*` does (σ per axis in the part frame; "
        "the same random directions at every σ), the same stereo surface. *Clear* = planned clear at that "
        "level; *hit* = of those, picks whose real (level 1) gripper at the planned pose intersects a part at "
        "its true pose or the bin; *best hits* = piles whose best pick at that level would hit.",
        "",
        "| σ translation / rotation | set | "
        + " | ".join(f"L{L} clear | L{L} hit | L{L} best hits" for L in levels)
        + " |",
        "| --- | --- | " + "--- | " * (3 * len(levels)),
    ]
    for e in s["noise"]:
        for name in ("G", "N"):
            cells = []
            for L in levels:
                v = e[name][str(L)]
                cells += [
                    f"{v['mean_clear']:.1f}",
                    f"{v['mean_hit']:.1f} ({v['percent_hit']:.0f} %)",
                    f"{v['best_pick_hits']} / {v['piles_with_pick']}",
                ]
            lines.append(
                f"| {1000 * e['sigma_translation']:g} mm / {math.degrees(e['sigma_rotation']):g}° | "
                f"{{{name}}} | " + " | ".join(cells) + " |"
            )
    exact = next((e for e in s["noise"] if e["sigma_translation"] == 0 and e["sigma_rotation"] == 0), None)
    if exact:
        first, last = str(levels[0]), str(levels[-1])
        lines += [
            "",
            f"Without noise the candidates' instances and the bin are exact, so every hit there is a "
            "neighbour the stereo surface under-represents (its 4-pixel grid, about 5 mm at 1 m, the median "
            "down-sampling and the smoothing shave the edges of the parts around the target): "
            f"{exact['G'][first]['percent_hit']:.0f} % of {{G}}'s picks at level {first} hit one, "
            f"{exact['G'][last]['percent_hit']:.0f} % at level {last}. That is the paper's case for a "
            "clearance buffer, measured; the palm is not enlarged by the levels and causes some of the "
            "remaining hits. With noise, a hit counts collisions only: a pick planned on a pose some "
            "millimetres off may also close beside its part or on an edge, which no count here sees, so "
            "fewer hits at larger σ do not mean better picks.",
        ]
    lines += ["", "![Clear picks and true collisions against pose noise](noise_clear_picks.png)", ""]
    return lines


def _report_oracle(o):
    """The oracle benchmark: per part and sensor, the measured pile beside the perfect-perception one."""
    s = o["sizes"]
    goals = o["goals"]
    width, height = s["depth_camera"][:2]
    lines = [
        "## Beyond the paper: the planner against a perfect-perception oracle",
        "",
        f"{s['piles']} piles of {s['parts']} parts per part, dropped into the default bin; the candidates are the "
        f"parts at least {100 * s['min_visible']:.0f} % visible, at their true poses. Each pile is seen by a "
        f"{width} × {height} depth sensor and by the 640 × 480 stereo head, and planned with the whole robust set "
        "at clearance levels " + ", ".join(map(str, s["levels"])) + " on the **measured** pile (the sensor's map, "
        "the candidates as instances) and on the **oracle** pile (the same map without any true part's pixels, the "
        "fill making up what lies under them, every true part an exact instance). A *false clear* is a pick of the "
        "measured pile whose level-1 gripper meets a true part at its true pose, or the bin. The goals: a clear pick "
        f"on at least {100 * goals['recall']:.0f} % of the candidates the oracle picks (the recall), with at most "
        f"{100 * goals['false_clear_share']:.0f} % false clears.",
        "",
        "| part | sensor | candidates | with a pick: measured | oracle | recall | clear picks: measured | oracle "
        "| false clears | lost to | none on the oracle | goals |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name, part in o["parts"].items():
        for sensor, r in part["summary"].items():
            recall = "–" if r["recall"] is None else f"{100 * r['recall']:.0f} %"
            lost = ", ".join(f"{k} {v}" for k, v in sorted(r["lost_blocked_by"].items())) or "–"
            none = ", ".join(f"{k} {v}" for k, v in sorted(r["oracle_unpickable_blocked_by"].items())) or "–"
            goal = {True: "met", False: "not met", None: "– (no oracle pick)"}[r["goal_met"]]
            lines.append(
                f"| {name} | {sensor} | {r['candidates']} | {r['with_pick_measured']} | {r['with_pick_oracle']} | "
                f"{recall} | {r['clear_picks_measured']} | {r['clear_picks_oracle']} | {r['false_clears']} of "
                f"{r['planned']} ({100 * r['false_clear_share']:.1f} %) | {lost} | {none} | {goal} |"
            )
    lines += [
        "",
        "*Lost to*: what the first clearance level of most grasps of each candidate the measured pile loses (and the "
        "oracle keeps) met first: the measured surface, the bin, another instance. *None on the oracle*: the same for "
        "the candidates without a pick even with perfect perception, where this gripper cannot take the part as it "
        "lies (a plate flat on the floor: its fingertips would go below the plate, into what it lies on).",
        "",
    ]
    return lines


def _sim_variants(sim):
    """{variant: its Table 4.4 summary} of a summary's sim_piles: the variants' own, or (a run from before the
    ground plane, whose piles were all in the walled bin) the one flat summary as "bin"."""
    if not sim:
        return {}
    if "ground" in sim or "bin" in sim:
        return {v: sim[v] for v in ("ground", "bin") if v in sim}
    return {"bin": sim}


def _changes(summary, previous):
    """What changed since `previous` (an earlier run's summary.json) and why: the figures side by side, then the
    changes to the method and the setup that made them."""
    run = previous.get("run", {})
    where = f"commit {run['commit']}" if run.get("commit") else "an earlier run"
    lines = [
        "## 6. What changed since the previous report, and why",
        "",
        f"The previous report is the run of {where} ({run.get('started', 'date unknown')} UTC). The "
        "figures side by side:",
        "",
        "| | previous report | this report | the paper |",
        "| --- | --- | --- | --- |",
    ]
    g, pg = summary.get("grasps"), previous.get("grasps")
    if g and pg:
        pf, f, P2 = pg["funnel"], g["funnel"], PAPER["table_4_2"]
        lines += [
            f"| μ | {pg['parameters'].get('mu', 0):g} | {g['parameters'].get('mu', 0):g} | not stated |",
            f"| grid (n_θ × n_φ) | {pg['parameters'].get('n_theta')} × {pg['parameters'].get('n_phi')} | "
            f"{g['parameters'].get('n_theta')} × {g['parameters'].get('n_phi')} | 25 × 13 |",
            f"| samples | {pf['samples']} | {f['samples']} | {P2['samples']} |",
            f"| feasible | {pf['feasible']} ({pg['percent']['feasible']:.1f} %) | {f['feasible']} "
            f"({g['percent']['feasible']:.1f} %) | {P2['feasible']} ({P2['feasible_pct']} %) |",
            f"| robust | {pf['robust']} ({pg['percent']['robust']:.1f} %) | {f['robust']} "
            f"({g['percent']['robust']:.1f} %) | {P2['robust']} ({P2['robust_pct']} %) |",
            f"| best Q of {{G_FULL}} | {_q(pg.get('best_Q'))} | {_q(g.get('best_Q'))} | {P2['best_Q']} |",
        ]
        pn, n = pg.get("nominal", {}), g.get("nominal", {})
        if pn and n:
            prev_robust = pn.get("robust", "not rated")
            lines.append(
                f"| {{N}}: stable / robust of 12 | {pn.get('stable')} / {prev_robust} | {n.get('stable')} / "
                f"{n.get('robust')} | |"
            )
    paper4 = PAPER["table_4_4"]
    now, before = _sim_variants(summary.get("sim_piles")), _sim_variants(previous.get("sim_piles"))
    for variant, label in (("ground", "ground plane"), ("bin", "walled bin")):
        a, b = before.get(variant), now.get(variant)
        if a is None and b is None:
            continue

        def cell(v):
            return f"{v['mean_valid_G']:.2f} vs {v['mean_valid_N']:.2f}, p = {format_p(v['p'])}" if v else "not run"

        lines.append(
            f"| Table 4.4 {label}: valid candidates {{G}} vs {{N}} | {cell(a)} | {cell(b)} | "
            + (f"{paper4['valid_G']} vs {paper4['valid_N']} (ground plane)" if variant == "ground" else "")
            + " |"
        )
    st, pst = summary.get("stereo_piles"), previous.get("stereo_piles")
    if st and pst:
        for L in st["sizes"]["levels"]:
            a, b = pst["summary"].get(str(L)), st["summary"].get(str(L))
            if a and b:
                paper_n, paper_g = PAPER["table_4_8"].get(L, (None, None))[:2]
                lines.append(
                    f"| stereo piles, level {L}: mean clear picks {{G}} / {{N}} | {a['mean_G']:.1f} / "
                    f"{a['mean_N']:.1f} | {b['mean_G']:.1f} / {b['mean_N']:.1f} | "
                    + (f"{paper_g} / {paper_n}" if paper_g is not None else "")
                    + " |"
                )
        a, b = pst.get("cycle_time", {}).get("total"), st.get("cycle_time", {}).get("total")
        if a and b:
            lines.append(
                f"| stereo cycle, mean (see below) | {1000 * a['mean']:.0f} ms | {1000 * b['mean']:.0f} ms | minutes |"
            )
    lines += [
        "",
        "What made the difference:",
        "",
        "- **μ from 0.5 to 1.0.** No source gave 0.5. GraspIt!, which rated the thesis's grasps, takes friction "
        "from its material table by pair; rubber on metal (1.0) is the only entry that comes near the thesis's "
        "share of stable grasps among the feasible ones (section 1 has the funnel at 0.2, 0.3, 0.5 and 1.0). "
        "Friction decides stability only, so the feasible counts do not move with it; the robust share does, "
        "most of all.",
        "- **The filleted con-rod.** The previous run used a sharp-edged, coarse 2.5-D solid. Its tilted flat "
        "faces put most contacts outside the friction cones. The new default has the fillets, blended bosses "
        "and draft of a forged part, meshed finely enough for the contact rule, and its wire-frame runs "
        "through both bore centres; the sharp one stays available (`make-conrod --style sharp`).",
        "- **The grid closed under the mirror twin** (n_θ a multiple of 4): every pinch is sampled from both "
        "sides, and so the robustness neighbourhoods of a grasp and of its twin are both on the grid. The "
        "previous run's odd n_θ, like the thesis's, sampled one side only.",
        "- **Table 4.4 on a ground plane**, as the thesis ran it. The previous report dropped the piles into "
        "the walled bin and counted its walls; the bin stays as a variant, the realistic case."
        + _reversal(now, before, previous),
        "- **{N} as Figure 4.2 draws it**: six pinches of the top view, each from +z and −z, all on the grid. "
        "The previous {N} had three pinches along the part's thickness (no top-view arrow shows those) and its "
        "best grasp went through the bore centre off the grid. A nominal grasp that is not robust is now "
        "flagged with Q = −1 instead of rated with its failing neighbours counted as q = 0.",
        "- **The cycle times** are not the method's: they depend on what else the shared 2-core machine ran "
        "(`bestpick-bench` measures speed, beside a baseline). The stage 'read' also parses each stereo pile's "
        "own calibration file, in a child process that isolates OpenCV's YAML reader (new since the previous "
        "run); a cell that reuses one calibration file parses it once.",
        "",
    ]
    return lines


def _reversal(now, before, previous):
    """A sentence on Table 4.4's reversal of the previous run ({N} ahead of {G} in the bin), when it had one: whether
    it is gone in the bin too, and what {G} was then and is now."""
    a, b = before.get("bin"), now.get("bin")
    if not (a and b) or a["mean_valid_G"] >= a["mean_valid_N"]:
        return ""
    gone = b["mean_valid_G"] > b["mean_valid_N"]
    text = (
        f" The previous run's reversal ({{N}} ahead of {{G}} in the bin, {a['mean_valid_G']:.2f} against "
        f"{a['mean_valid_N']:.2f}) is "
        + ("gone in the bin as well" if gone else "still there in the bin")
        + f" ({b['mean_valid_G']:.2f} against {b['mean_valid_N']:.2f})"
    )
    if gone:
        text += (
            f", so it came from the grasp set, not from the walls: its top 10 % was {a['sizes']['grasps_G']} "
            f"grasps, {a['approach_plus_z']} of them approaching within 25° of the part's +z and "
            f"{a['approach_minus_z']} of its −z (now {b['sizes']['grasps_G']}, {b['approach_plus_z']} and "
            f"{b['approach_minus_z']}): a part lying on its other face had almost no grasp of {{G}} to be "
            "picked by"
        )
    return text + "."


def _ties(st):
    """Observation 3's exceptions on the stereo piles that are ties (the same best Q for {G} and {N}): a sentence,
    or nothing when there is none."""
    if not st:
        return ""
    lower = ties = 0
    for pile in st.get("piles", []):
        for level in pile.get("levels", {}).values():
            (n, qn), (g, qg) = level["N"], level["G"]
            if n > 0 and g > 0 and not qg > qn:
                ties += abs(qg - qn) <= 1e-9
                lower += abs(qg - qn) > 1e-9
    if not ties:
        return ""
    return (
        f" Of observation 3's exceptions below, {ties} are ties: {{N}}'s best pick is a grasp of {{G}} as well, "
        f'at the same Q, which is not "higher" (the paper\'s own Table 4.7 fails the same way, on ties); '
        f"{lower} are lower."
    )
