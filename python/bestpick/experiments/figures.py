"""The figures (matplotlib, the ``plot`` extra), each written atomically."""

from pathlib import Path

import numpy as np

from .paper import PAPER, paper_table_4_7
from .stats import gamma_pdf


def _finish(plt, fig, path, dpi):
    """Lays the figure out, writes it atomically and closes it, also when writing fails."""
    from bestpick.plots import _save_atomic

    fig.tight_layout()
    try:
        _save_atomic(fig, Path(path), dpi)
    finally:
        plt.close(fig)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _plot_sim_pile(ctx, poses, row, candidates, path, walls=True):
    """Figure 4.3: the first simulated pile from above, its candidates outlined, the valid ones coloured and
    numbered by their rating (the number of clear grasps), for {G} and {N}; with `walls` the default bin's outline,
    without (a pile on the ground plane) the pile's own extent."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    v, f = np.asarray(ctx.part.vertices), np.asarray(ctx.part.faces)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
    order = np.argsort([pose[2, 3] for pose in poses])  # lowest first: the top ones drawn over them
    hx, hy = ctx.bin.inner_x / 2, ctx.bin.inner_y / 2
    if not walls:
        corners = np.concatenate([v @ pose[:3, :3].T + pose[:3, 3] for pose in poses])
        hx, hy = np.abs(corners[:, 0]).max() + 0.005, np.abs(corners[:, 1]).max() + 0.005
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
                ax.text(
                    centre[0],
                    centre[1],
                    label,
                    ha="center",
                    va="center",
                    fontsize=8,
                    fontweight="bold",
                    color="white" if k in rank else "black",
                )
        if walls:
            ax.plot([-hx, hx, hx, -hx, -hx], [-hy, -hy, hy, hy, -hy], color="black", linewidth=1)
        ax.set_xlim(-hx - 0.01, hx + 0.01)
        ax.set_ylim(-hy - 0.01, hy + 0.01)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(
            f"{{{name}}}: {len(valid)} of {len(candidates)} candidates valid (1 = most clear grasps)",
            fontsize=9,
            loc="left",
        )
    fig.suptitle(
        f"simulated pile (seed {row['seed']}) from above: light grey = other parts, grey = candidates "
        "without a clear grasp",
        fontsize=9,
    )
    _finish(plt, fig, path, 90)


def _plot_fig4_4(summary, piles, levels, path):
    """Figure 4.4: mean clear picks of {N} and {G} per level, error bars +-sigma of the gamma fit (alpha = 2);
    beside it the paper's figure redrawn from Table 4.8."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=False)
    x = np.arange(len(levels))
    ours = (
        [summary[str(L)]["mean_N"] for L in levels],
        [summary[str(L)]["mean_G"] for L in levels],
        [summary[str(L)]["sigma_gamma_N"] for L in levels],
        [summary[str(L)]["sigma_gamma_G"] for L in levels],
    )
    paper = tuple([PAPER["table_4_8"][L][j] for L in levels] for j in range(4))
    for ax, (mn, mg, sn, sg), title in (
        (axes[0], ours, f"bestpick ({len(piles)} simulated stereo piles)"),
        (axes[1], paper, "the paper (30 real piles, Table 4.8)"),
    ):
        ax.bar(x - 0.18, mn, 0.36, yerr=sn, capsize=4, label="{N} nominal", color="#999999")
        ax.bar(x + 0.18, mg, 0.36, yerr=sg, capsize=4, label="{G} generated", color="#1f77b4")
        ax.set_xticks(x)
        ax.set_xticklabels([f"level {L}" for L in levels])
        ax.set_ylabel("clear picks per pile (mean, ±σ gamma α=2)")
        ax.set_title(title, fontsize=10, loc="left")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=8)
    _finish(plt, fig, path, 90)


def _plot_figB_1(summary, piles, levels, path):
    """Figure B.1: histograms of the clear picks per pile, {N} and {G} at each level, 4 bins as in the paper, with
    the gamma density (alpha = 2, the sample mean) scaled to the counts; the paper's, from its Table 4.7, above
    ours."""
    plt = _pyplot()
    paper = paper_table_4_7()
    rows = [
        (name, source, data)
        for name in ("N", "G")
        for source, data in (("paper, Table 4.7", paper), ("bestpick", piles))
    ]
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
            ax.plot(
                y,
                gamma_pdf(y, mean) * len(values) * (edges[1] - edges[0]),
                color="black",
                linewidth=1,
                label=f"gamma α=2, mean {mean:.1f}",
            )
            ax.set_title(f"{source}: {{{name}}}, level {L}", fontsize=8)
            ax.set_xlabel("clear picks", fontsize=8)
            ax.set_ylabel("piles", fontsize=8)
            ax.legend(fontsize=7)
    _finish(plt, fig, path, 80)


def _plot_noise(noise, levels, path):
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    x = [1000 * e["sigma_translation"] for e in noise]
    for ax, name in zip(axes, ("G", "N")):
        for L in levels:
            clear = [e[name][str(L)]["mean_clear"] for e in noise]
            hit = [e[name][str(L)]["mean_hit"] for e in noise]
            (line,) = ax.plot(x, clear, marker="o", label=f"level {L}: planned clear")
            ax.plot(x, hit, marker="x", linestyle="--", color=line.get_color(), label=f"level {L}: hit in truth")
        ax.set_xlabel("pose noise σ per axis: translation [mm], rotation [°]")
        ax.set_ylabel("picks per pile (mean)")
        ax.set_title(f"{{{name}}}", fontsize=10, loc="left")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7)
    _finish(plt, fig, path, 80)
