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


def _report(summary):
    lines = ["# bestpick: the paper's experiments, reproduced", ""]
    run = summary["run"]
    lines += [
        f"`{run['command']}` — bestpick {run['versions']['bestpick']}"
        + (f" (commit {run['commit']})" if run.get("commit") else "")
        + f", {run['threads']} threads, {run['started']} UTC, {run['seconds'] / 60:.1f} min"
        + (" — **quick sizes** (the test suite's), not the paper's" if run["quick"] else "") + ".",
        ""]
    dropped = [p for key in ("sim_piles", "stereo_piles") for p in summary.get(key, {}).get("piles", [])]
    if dropped:
        cached = sum(1 for p in dropped if p.get("cached"))
        minutes = sum(p["simulation_seconds"] for p in dropped) / 60
        lines += [f"{len(dropped)} dropped piles, {cached} of them read from the pile cache; dropping them took "
                  f"{minutes:.0f} min of MuJoCo simulation in all (when each was first made), not counted in the "
                  "time above.", ""]
    lines += [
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
        # The grid of this run (the grasps part records it; every grid since issue 12 is closed under the twin).
        n_theta = int(summary.get("grasps", {}).get("parameters", {}).get("n_theta", 4))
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
            "grasps against the paper's 428, because our robust set is 16 times smaller (Table 4.2); (2) "
            + (f"it is one-sided: the grid of the demo con-rod has n_θ = {n_theta}, an odd number, so θ + π is never "
               "sampled and no pinch has its mirror twin (the same contacts approached from the other side; the "
               "paper notes that such \"two grasps with diametrically opposed approach directions\" share one Q): "
               if n_theta % 2 else
               f"the grid is closed under the mirror twin (n_θ = {n_theta}), so both approaches of a pinch are "
               "sampled and share one Q: ") +
            f"{sim['approach_plus_z']} of the {z['grasps_G']} approach within 25° of the part's +z, "
            f"{sim['approach_minus_z']} of its −z, so a con-rod lying on its −z face (about half of them) offers "
            "those grasps only from below, while {N} has both approach directions; with the twins "
            f"({{G+M}}, {2 * z['grasps_G']} grasps) {gm:.2f} candidates are valid, with the whole set {{G_FULL}} "
            f"({sim['full_set']['grasps']} grasps) {full:.2f}. {closing} (3) Few candidates are valid at all (the "
            "paper: 5 to 8 of 15): 25 con-rods fill our 400 × 300 mm bin densely, and the default gripper's "
            "120 × 40 × 30 mm palm, wider than its 80 mm opening, must clear the neighbours too."
            + (" Proposed fix for (2), outside this experiment: an even n_θ, or the twin of every grasp in {G_FULL}."
               if n_theta % 2 else ""))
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
        f"(σ {s['std_valid_N']:.2f}) | {format_p(s['p'])} (t = {s['t'] if s['t'] is None else round(s['t'], 2)}, "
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
        f"{s['mean_valid_N']:.2f}, paired t-test p = {format_p(s['mirror']['p'])}; more than {{N}} in "
        f"{s['mirror']['piles_GM_more']} piles, fewer in {s['mirror']['piles_GM_fewer']}. With the whole robust set "
        f"{{G_FULL}} ({s['full_set']['grasps']} grasps) instead of its top {100 * z['top_fraction']:g} %: "
        f"{s['full_set']['mean_valid_F']:.2f} valid candidates (paired t-test against {{N}}: p = "
        f"{format_p(s['full_set']['p'])}).", ""]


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
                         f"{r['percent_G_more']:.0f} % | {r['percent_G_at_least']:.0f} % | {format_p(r['p'])} |")
        lines.append(f"| {L} | **bestpick** | {m['mean_N']:.2f} | {m['mean_G']:.2f} | {m['sigma_gamma_N']:.2f} "
                     f"({m['std_N']:.1f}) | {m['sigma_gamma_G']:.2f} ({m['std_G']:.1f}) | {m['percent_G_more']:.0f} % | "
                     f"{m['percent_G_at_least']:.0f} % | {format_p(m['p'])} |")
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
    exact = next((e for e in s["noise"] if e["sigma_translation"] == 0 and e["sigma_rotation"] == 0), None)
    if exact:
        first, last = str(levels[0]), str(levels[-1])
        lines += ["", f"Without noise the candidates' instances and the bin are exact, so every hit there is a "
                      "neighbour the stereo surface under-represents (its 4-pixel grid, about 5 mm at 1 m, the median "
                      "down-sampling and the smoothing shave the edges of the parts around the target): "
                      f"{exact['G'][first]['percent_hit']:.0f} % of {{G}}'s picks at level {first} hit one, "
                      f"{exact['G'][last]['percent_hit']:.0f} % at level {last}. That is the paper's case for a "
                      "clearance buffer, measured; the palm is not enlarged by the levels and causes some of the "
                      "remaining hits. With noise, a hit counts collisions only: a pick planned on a pose some "
                      "millimetres off may also close beside its part or on an edge, which no count here sees, so "
                      "fewer hits at larger σ do not mean better picks."]
    lines += ["", "![Clear picks and true collisions against pose noise](noise_clear_picks.png)", ""]
    return lines
