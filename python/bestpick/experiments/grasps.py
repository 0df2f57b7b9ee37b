"""Part 1: grasp generation (Section 4.1, Table 4.2, Figure 4.1), the funnel's sensitivity to μ, and {N}."""

import numpy as np

import bestpick

from .config import MU_SENSITIVITY, generate_at
from .sweeps import run_tasks


def _funnel(g):
    funnel = {k: int(v) for k, v in g.funnel.items()}
    samples = max(funnel["samples"], 1)
    return funnel, {k: 100.0 * funnel[k] / samples for k in ("feasible", "stable", "robust")}


def _row(mu, grasp_set):
    f, pct = _funnel(grasp_set)
    return {
        "mu": mu,
        "funnel": f,
        "percent": pct,
        "stable_of_feasible": 100.0 * f["stable"] / max(f["feasible"], 1),
        "best_Q": float(grasp_set.Q[0]) if len(grasp_set) else None,
        "best_q": float(np.max(grasp_set.q)) if len(grasp_set) else None,
    }


def _sensitivity_row(ctx, mu):
    """The funnel of {G_FULL} at friction coefficient `mu` (a sweep's task: the grasp set stays in the worker)."""
    return _row(mu, generate_at(ctx, mu))


_sensitivity_row.needs_sets = False


def nominal_rows(nominal, generated=None):
    """Per nominal grasp: name, feasible, stable, robust, q, r, Q (−1 when not robust); with `generated` (the
    grasp set), also the generated grasp nearest its pose: how far (metres, degrees) and its q, r and Q, the same
    grasp rated by the generator where the pose is a grid sample of the set."""
    poses = np.asarray(generated.poses) if generated is not None and len(generated) else None
    rows = []
    for i, (name, feasible, robust, q, r, Q) in enumerate(
        zip(nominal.names, nominal.feasible, nominal.robust, nominal.q, nominal.r, nominal.Q)
    ):
        row = {
            "name": str(name),
            "feasible": bool(feasible),
            "stable": bool(feasible and q > 0),
            "robust": bool(robust),
            "q": float(q),
            "r": float(r),
            "Q": float(Q),
        }
        if poses is not None:
            pose = np.asarray(nominal.poses)[i]
            offsets = np.linalg.norm(poses[:, :3, 3] - pose[:3, 3], axis=1)
            cosines = (np.einsum("nij,ij->n", poses[:, :3, :3], pose[:3, :3]) - 1) / 2
            angles = np.degrees(np.arccos(np.clip(cosines, -1.0, 1.0)))
            j = int(np.argmin(offsets + 1e-3 * angles))  # a millimetre weighs as much as a degree
            row["generated"] = {
                "offset_m": float(offsets[j]),
                "angle_deg": float(angles[j]),
                "q": float(generated.q[j]),
                "r": float(generated.r[j]),
                "Q": float(generated.Q[j]),
            }
        rows.append(row)
    return rows


def run_grasps(ctx):
    from bestpick.plots import show_grasps

    g = ctx.grasps
    funnel, percent = _funnel(g)
    params = g.parameters
    others = [mu for mu in MU_SENSITIVITY if abs(mu - ctx.mu) >= 1e-12]
    sweep = ctx.progress("mu sensitivity")  # a grasp set per mu: this part's longest step
    if others:
        sweep(0, len(others))
    rows = {}
    for i, row in enumerate(run_tasks(ctx, _sensitivity_row, [(mu,) for mu in others])):
        rows[others[i]] = row
        sweep(i + 1, len(others))
    sensitivity = [rows[mu] if mu in rows else _row(mu, g) for mu in MU_SENSITIVITY]
    nominal = nominal_rows(ctx.nominal, ctx.grasps)
    rated = [row["Q"] for row in nominal if row["robust"]]
    out = {
        "funnel": funnel,
        "percent": percent,
        "stable_of_feasible": 100.0 * funnel["stable"] / max(funnel["feasible"], 1),
        "best_Q": float(g.Q[0]) if len(g) else None,
        "best_q": float(np.max(g.q)) if len(g) else None,
        "seconds": ctx.generation_seconds,
        "threads": bestpick.get_num_threads(),
        "parameters": {
            k: params[k]
            for k in ("step", "epsilon", "gamma", "mu", "cone_edges", "r_avg", "n_theta", "n_phi")
            if k in params
        },
        "wireframe_segments": len(ctx.wireframe),
        "part": {"triangles": ctx.part.num_faces, "extents_mm": [1000.0 * e for e in np.asarray(ctx.part.extents)]},
        "mu_sensitivity": sensitivity,
        "nominal": {
            "count": len(ctx.nominal),
            "stable": int(sum(row["stable"] for row in nominal)),
            "robust": int(sum(row["robust"] for row in nominal)),
            "grasps": nominal,
            "names": [row["name"] for row in nominal],
            "Q": [row["Q"] for row in nominal],
            # Q of a non-robust nominal grasp is -1 (flagged robust: false); the best rated one:
            "best_Q": float(max(rated)) if rated else -1.0,
        },
    }
    show_grasps(
        g,
        ctx.part,
        wireframe=ctx.wireframe,
        output=str(ctx.figure("fig4_1_grasps.png")),
        dpi=80,
        progress=ctx.progress_handler,
    )
    ctx.log(
        f"grasps: {funnel['samples']} samples, {funnel['feasible']} feasible, {funnel['stable']} stable, "
        f"{funnel['robust']} robust ({percent['robust']:.1f} %) at mu {ctx.mu:g} in {ctx.generation_seconds:.1f} s; "
        f"best Q {out['best_Q']:.4f}; mu sensitivity: "
        + ", ".join(f"{s['mu']:g}: {s['percent']['robust']:.1f} % robust" for s in sensitivity)
    )
    return out
