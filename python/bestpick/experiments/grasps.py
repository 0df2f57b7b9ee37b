"""Part 1: grasp generation (Section 4.1, Table 4.2, Figure 4.1)."""

import numpy as np

import bestpick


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
    show_grasps(g, ctx.part, wireframe=ctx.wireframe, output=str(ctx.figure("fig4_1_grasps.png")), dpi=80)
    ctx.log(f"grasps: {funnel['samples']} samples, {funnel['feasible']} feasible, {funnel['stable']} stable, "
            f"{funnel['robust']} robust ({out['percent']['robust']:.1f} %) in {ctx.generation_seconds:.1f} s; "
            f"best Q {out['best_Q']:.4f}")
    return out
