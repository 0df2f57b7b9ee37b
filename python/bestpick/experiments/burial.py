"""Burial against ground truth: on rendered piles, the burial the pile model measures for every part
at its true pose (:func:`bestpick.measure_burial`, from the depth sensor's map and from the stereo pair through
SGBM) beside the share of the part that is really covered (1 − the renderer's visible fraction: the pixels of the
part in the full render over those of the part rendered alone).

    python -m bestpick.experiments.burial --piles 15 -o burial.json

The piles are dropped by MuJoCo (:func:`bestpick.experiments.simulated_pile`, cached) like the stereo piles of
``bestpick experiment``: 13 demo con-rods in the default bin, the default stereo head 1 m above its floor.
"""

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import bestpick

#: The sources of depth the pile model is built from.
SOURCES = ("depth_sensor", "stereo")


def burial_agreement(part, world_from_parts, bin, folder, tolerance=0.005, seed=0):
    """One rendered pile: renders it (:func:`bestpick.synth.render_pile` into `folder`, the depth sensor's map and
    the stereo pair), builds the pile model from each source and measures the burial of every part at its true pose.
    `part` is a :class:`bestpick.Mesh`. Returns one row per part: {"part", "true_covered", "visible_fraction",
    "<source>": {"burial", "unmeasured", "silhouette"}} (burial NaN where the model cannot judge it)."""
    from bestpick import synth

    folder = Path(folder)
    rendered = synth.render_pile(part, world_from_parts, folder, "part.ply", candidates=0, seed=seed, bin=bin)
    scene = rendered.scene
    camera_from_world = np.linalg.inv(scene.camera.world_from_left)
    camera_from_parts = np.array([camera_from_world @ np.asarray(pose) for pose in world_from_parts])
    model = bestpick.PartModel(part)
    # Every part an instance (the burial ignores them; it needs the pile's part), as a cycle builds it from each.
    disparity = bestpick.compute_disparity(rendered.left, rendered.right, scene.stereo)
    piles = {
        "depth_sensor": bestpick.PileModel.from_depth(
            rendered.depth,
            scene.camera.intrinsics.K,
            candidates=camera_from_parts,
            part=model,
            bin=bin,
            world_from_camera=scene.camera.world_from_left,
        ),
        "stereo": bestpick.PileModel.from_disparity(
            disparity, scene.camera, scene.stereo.min_disparity, candidates=camera_from_parts, part=model, bin=scene.bin
        ),
    }
    found = {
        name: bestpick.measure_burial(pile, camera_from_parts, tolerance=tolerance) for name, pile in piles.items()
    }
    rows = []
    for i, visible in enumerate(rendered.visible_fractions):
        row = {"part": i, "visible_fraction": float(visible), "true_covered": 1.0 - float(visible)}
        for name, burial in found.items():
            row[name] = {
                "burial": float(burial.burial[i]),
                "unmeasured": float(burial.unmeasured[i]),
                "silhouette": int(burial.silhouette[i]),
                "measured": int(burial.measured[i]),
                "covered": int(burial.covered[i]),
            }
        rows.append(row)
    return rows


def agreement(truth, measured, threshold=0.3):
    """How well measured burial shares agree with the true covered shares (pairs where the measure is NaN are
    left out): {"n", "mean_abs_diff", "median_abs_diff", "correlation" (Pearson), "classification" (the share of
    pairs on the same side of `threshold`), "confusion": {"buried_both", "buried_truth_only", "buried_measure_only",
    "clear_both"}}."""
    truth, measured = np.asarray(truth, dtype=float), np.asarray(measured, dtype=float)
    keep = np.isfinite(measured) & np.isfinite(truth)
    truth, measured = truth[keep], measured[keep]
    out = {"n": int(truth.size), "threshold": float(threshold)}
    if truth.size == 0:
        return out
    diff = np.abs(measured - truth)
    out["mean_abs_diff"] = float(diff.mean())
    out["median_abs_diff"] = float(np.median(diff))
    varied = truth.size > 1 and truth.std() > 0 and measured.std() > 0
    out["correlation"] = float(np.corrcoef(truth, measured)[0, 1]) if varied else None
    buried_truth, buried_measure = truth > threshold, measured > threshold
    out["classification"] = float((buried_truth == buried_measure).mean())
    out["confusion"] = {
        "buried_both": int((buried_truth & buried_measure).sum()),
        "buried_truth_only": int((buried_truth & ~buried_measure).sum()),
        "buried_measure_only": int((~buried_truth & buried_measure).sum()),
        "clear_both": int((~buried_truth & ~buried_measure).sum()),
    }
    return out


def summarize(rows, threshold=0.3):
    """:func:`agreement` per source over the rows of :func:`burial_agreement`: of the burial (pixels without a
    measurement left out, the definition bestpick uses), and, for comparison, of the covered share of the whole
    silhouette (the holes counted as not covered)."""
    truth = [r["true_covered"] for r in rows]
    out = {}
    for name in SOURCES:
        as_uncovered = [r[name]["covered"] / r[name]["silhouette"] if r[name]["silhouette"] else math.nan for r in rows]
        out[name] = {
            "burial": agreement(truth, [r[name]["burial"] for r in rows], threshold),
            "holes_as_uncovered": agreement(truth, as_uncovered, threshold),
            "mean_unmeasured": float(np.nanmean([r[name]["unmeasured"] for r in rows])) if rows else None,
        }
    return out


def validate_burial(piles=15, parts=13, seed=1, tolerance=0.005, threshold=0.3, cache_dir=None, log=None):
    """Drops `piles` piles of `parts` demo con-rods (seeds seed, seed + 1, ...; a failed drop takes the next
    seed), renders each and compares the measured burial of every part with the truth. Returns {"rows",
    "summary" (:func:`summarize`), "settings"}."""
    from .piles import dropped_piles

    say = log or (lambda message: None)
    mesh = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    bin = bestpick.Bin()
    rows = []
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="bestpick-burial-") as scratch:
        for made, (pile_seed, world_from_parts, _, _) in enumerate(
            dropped_piles(mesh, bin, piles, parts, seed, "burial", cache_dir)
        ):
            folder = Path(scratch) / f"pile_{made:03d}"
            folder.mkdir()
            for row in burial_agreement(mesh, world_from_parts, bin, folder, tolerance, pile_seed):
                rows.append({"pile": made, "seed": pile_seed, **row})
            say(f"pile {made + 1}/{piles} (seed {pile_seed}) in {time.perf_counter() - start:.0f} s")
    return {
        "settings": {"piles": piles, "parts": parts, "seed": seed, "tolerance": tolerance, "threshold": threshold},
        "summary": summarize(rows, threshold),
        "rows": rows,
    }


def _table(summary):
    lines = [
        "source        estimate             parts  mean |diff|  correlation  agreement  truth/measure buried: "
        "both, truth only, measure only, neither"
    ]
    for name, by in summary.items():
        for estimate, label in (("burial", "burial"), ("holes_as_uncovered", "(holes as uncovered)")):
            a = by[estimate]
            if not a["n"]:
                lines.append(f"{name:<12}  {label:<20} {0:5d}")
                continue
            corr = "-" if a["correlation"] is None else f"{a['correlation']:.3f}"
            c = a["confusion"]
            lines.append(
                f"{name:<12}  {label:<20} {a['n']:5d}  {a['mean_abs_diff']:11.3f}  {corr:>11}  "
                f"{100 * a['classification']:7.1f} %  {c['buried_both']}, {c['buried_truth_only']}, "
                f"{c['buried_measure_only']}, {c['clear_both']}"
            )
        lines.append(f"{'':12}  unmeasured share of the silhouettes: {100 * by['mean_unmeasured']:.0f} % on average")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m bestpick.experiments.burial",
        description="burial measured on rendered piles against ground truth",
    )
    parser.add_argument("--piles", type=int, default=15, help="rendered piles (default 15)")
    parser.add_argument("--parts", type=int, default=13, help="con-rods per pile (default 13)")
    parser.add_argument("--seed", type=int, default=1, help="first pile seed (default 1)")
    parser.add_argument("--tolerance", type=float, default=0.005, help="burial tolerance [m] (default 0.005)")
    parser.add_argument("--threshold", type=float, default=0.3, help="buried above this share (default 0.3)")
    parser.add_argument("--cache", default=None, help="cache folder of dropped piles")
    parser.add_argument("-o", "--output", help="JSON of every part's figures and the summary")
    args = parser.parse_args(argv)
    result = validate_burial(
        args.piles,
        args.parts,
        args.seed,
        args.tolerance,
        args.threshold,
        args.cache,
        log=lambda message: print(message, file=sys.stderr),
    )
    print(
        f"{args.piles} piles of {args.parts} con-rods, tolerance {1000 * args.tolerance:g} mm, buried above "
        f"{args.threshold:g}"
    )
    truth = np.array([r["true_covered"] for r in result["rows"]])
    print(
        f"true covered share of the {truth.size} parts: mean {truth.mean():.2f}, {(truth > args.threshold).sum()} "
        f"above {args.threshold:g} (buried), {(truth < 0.01).sum()} below 0.01"
    )
    print(_table(result["summary"]))
    if args.output:
        from bestpick._outputs import write_text_atomic

        write_text_atomic(args.output, json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
