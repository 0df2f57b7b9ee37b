"""What the catalogue writes from its tasks' outcomes: ``catalog.json`` (:func:`catalog_document`; the same bytes
for the same inputs whatever ran the tasks: no timings, entries in name order), ``CATALOG.md`` (:func:`markdown`:
the parts by pickability, a thumbnail each), the thumbnails (:func:`draw_thumbnail`) and the progress bar over all
tasks (:class:`TaskProgress`)."""

import math
import sys
import time

import numpy as np

FORMAT = "bestpick.catalog"
VERSION = 1

#: Exit statuses of ``bestpick catalog`` (and CatalogResult.status), the most serious that applies.
EXIT_OK = 0  # every part and gripper has its grasp set (and piles)
EXIT_INTERNAL = 1  # an internal error (a bug) or a lost worker in some task (not kept: a rerun tries it again)
EXIT_BAD_INPUT = 2  # bad input: refused before any work, or a part's mesh that cannot be read or repaired
EXIT_FAILED = 3  # the catalogue is complete, but some results failed (no robust grasps, a pile that did not drop)

#: The kind of a failure -> the exit status it gives.
FAILURE_STATUS = {
    "internal": EXIT_INTERNAL,
    "engine": EXIT_INTERNAL,
    "mesh": EXIT_BAD_INPUT,
    "generation": EXIT_FAILED,
    "no-grasps": EXIT_FAILED,
    "pile": EXIT_FAILED,
}


def exit_status(kinds):
    """The exit status of failures of these kinds: the most serious one (1, then 2, then 3), 0 for none."""
    statuses = {FAILURE_STATUS.get(kind, EXIT_INTERNAL) for kind in kinds}
    for status in (EXIT_INTERNAL, EXIT_BAD_INPUT, EXIT_FAILED):
        if status in statuses:
            return status
    return EXIT_OK


def _message(error, part):
    """A failure as recorded: its kind and its message with the part's file named."""
    from .tasks import PART_TOKEN

    if error is None:
        return None
    return {"kind": error["kind"], "message": error["message"].replace(PART_TOKEN, str(part.path))}


def pile_summary(piles, seeds, pile_outcomes, picks_outcomes, part):
    """The piles of one part and gripper: per seed the valid candidates (or the pile's failure), and the share of
    all candidates of the dropped piles that have a clear grasp."""
    rows, valid, candidates = [], 0, 0
    for seed in seeds:
        pile = pile_outcomes[seed]
        if pile["status"] != "ok":
            rows.append({"seed": seed, "status": "failed", "error": _message(pile["error"], part)})
            continue
        picks = picks_outcomes.get(seed)
        if picks is None:
            rows.append({"seed": seed, "status": "skipped", "error": None})
            continue
        if picks["status"] != "ok":
            rows.append({"seed": seed, "status": "failed", "error": _message(picks["error"], part)})
            continue
        rows.append(
            {"seed": seed, "status": "ok", "valid": picks["result"]["valid"], "clear": picks["result"]["clear"]}
        )
        valid += picks["result"]["valid"]
        candidates += piles.candidates
    dropped = sum(row["status"] == "ok" for row in rows)
    return {
        "count": len(seeds),
        "evaluated": dropped,
        "candidates": candidates,
        "valid": valid,
        "valid_share": valid / candidates if candidates else None,
        "per_pile": rows,
    }


def result_entry(part, gripper, grasps, piles, seeds, pile_outcomes, picks_outcomes, grasps_file):
    """The entry of one part and gripper in catalog.json."""
    entry = {"gripper": gripper.name, "status": grasps["status"], "error": _message(grasps["error"], part)}
    result = grasps["result"] or {}
    entry["grasps_file"] = grasps_file
    for key in (
        "robust_grasps",
        "best_Q",
        "best_q",
        "funnel",
        "grid",
        "preparation",
        "wireframe",
        "coverage",
        "resting_pickable",
        "resting_poses",
    ):
        entry[key] = result.get(key)
    entry["piles"] = None
    if seeds and grasps["status"] == "ok":
        entry["piles"] = pile_summary(piles, seeds, pile_outcomes, picks_outcomes, part)
        failed = [row for row in entry["piles"]["per_pile"] if row["status"] == "failed"]
        if failed and not entry["piles"]["evaluated"]:
            entry["status"], entry["error"] = "failed", failed[0]["error"]
    if entry["status"] == "ok":
        share = entry["piles"]["valid_share"] if entry["piles"] else None
        entry["pickability"] = share if share is not None else result.get("resting_pickable")
        entry["pickability_from"] = "piles" if share is not None else "resting poses"
    else:
        entry["pickability"], entry["pickability_from"] = None, None
    entry["warnings"] = grasps.get("warnings", [])
    return entry


def part_entry(part, results, mesh):
    ok = [r for r in results if r["status"] == "ok"]
    best = max(ok, key=lambda r: r["pickability"], default=None)  # the first gripper on a tie
    status = "ok" if len(ok) == len(results) else ("failed" if not ok else "partly failed")
    return {
        "name": part.name,
        "file": str(part.path),
        "unit": part.unit,
        "hash": part.hash,
        "status": status,
        "pickability": best["pickability"] if best else None,
        "best_gripper": best["gripper"] if best else None,
        "mesh": mesh,
        "results": results,
    }


def catalog_document(parts, grippers, options, piles, code, entries):
    """catalog.json as a dict: the parameters, the grippers and per part (by name) its results per gripper (in the
    order given), with a summary and the exit status."""
    failures = {}
    for entry in entries:
        for result in entry["results"]:
            if result["status"] != "ok":
                kind = result["error"]["kind"]
                failures[kind] = failures.get(kind, 0) + 1
    results = sum(len(e["results"]) for e in entries)
    return {
        "format": FORMAT,
        "version": VERSION,
        "code": code,
        "parameters": {"generation": options, "piles": piles.to_json() if piles.count else None},
        "grippers": [
            {"name": g.name, "file": str(g.path) if g.path else None, "gripper": g.gripper_name, "hash": g.hash}
            for g in grippers
        ],
        "parts": sorted(entries, key=lambda e: e["name"]),
        "summary": {
            "parts": len(entries),
            "grippers": len(grippers),
            "results": results,
            "ok": results - sum(failures.values()),
            "failed": sum(failures.values()),
            "failures": dict(sorted(failures.items())),
            "parts_ok": sum(e["status"] == "ok" for e in entries),
            "exit_status": exit_status(failures),
        },
    }


def _ranking(entry):
    """Parts by pickability, then coverage and grasps of their best gripper, then name; failed ones last."""
    best = next((r for r in entry["results"] if r["gripper"] == entry["best_gripper"]), None)
    if best is None:
        return (1, 0.0, 0.0, 0, entry["name"])
    coverage = (best.get("coverage") or {}).get("covered_fraction") or 0.0
    return (0, -entry["pickability"], -coverage, -best["robust_grasps"], entry["name"])


def _percent(x):
    return "-" if x is None else f"{100 * x:.0f} %"


def _cell(result):
    if result["status"] != "ok":
        message = result["error"]["message"]
        short = message if len(message) <= 90 else message[:87] + "..."
        return f"failed ({result['error']['kind']}): {_escape(short)}"
    parts = [
        f"**{result['pickability']:.2f}**",
        f"{result['robust_grasps']} grasps",
        f"{_percent((result['coverage'] or {}).get('covered_fraction'))} covered",
        f"{_percent(result['resting_pickable'])} of rests",
    ]
    piles = result["piles"]
    if piles:
        parts.append(f"piles {piles['valid']}/{piles['candidates']}" if piles["candidates"] else "piles -")
    return "<br>".join(parts)


def _escape(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def markdown(document, thumbnails):
    """CATALOG.md: the parts by pickability, a thumbnail each (`thumbnails`: part name -> path relative to the
    catalogue, or missing), a cell per gripper; then every failure in full."""
    grippers = [g["name"] for g in document["grippers"]]
    piles = document["parameters"]["piles"]
    options = document["parameters"]["generation"]
    summary = document["summary"]
    lines = ["# Part catalogue", ""]
    lines.append(
        f"{summary['parts']} parts × {summary['grippers']} gripper{'s' if summary['grippers'] != 1 else ''} "
        f"({', '.join(grippers)}): {summary['ok']} of {summary['results']} results ok"
        + (f", {summary['failed']} failed" if summary["failed"] else "")
        + ". "
        f"Grasp sets at step {1000 * options['step']:g} mm, ε {1000 * options['epsilon']:g} mm, "
        f"μ {options['mu']:g}, {options['contact_model']} contacts, automatic wire-frame "
        f"({options['wireframe_method']})."
    )
    lines.append("")
    if piles:
        rule = (
            f"the share of the candidates (the last {piles['candidates']} of {piles['parts']} parts dropped into "
            f"the default bin, {piles['count']} simulated pile{'s' if piles['count'] != 1 else ''} per part) "
            "that have a clear grasp (exact poses, clearance level 1)"
        )
    else:
        rule = (
            "the probability that the part comes to rest on a flat surface in a pose with a robust grasp from "
            "above (its resting-pose table)"
        )
    lines += [
        f"Sorted by pickability (the best gripper's): {rule}. A cell: pickability, robust grasps, the share of "
        "the surface within reach of a grasp, the share of resting poses with a grasp from above"
        + (", valid candidates of the piles" if piles else "")
        + ".",
        "",
    ]
    lines.append("| | part | pickability | best gripper | " + " | ".join(grippers) + " |")
    lines.append("|---|---|---|---|" + "---|" * len(grippers))
    for entry in sorted(document["parts"], key=_ranking):
        picture = thumbnails.get(entry["name"])
        image = f'<img src="{picture}" width="96" alt="{entry["name"]}">' if picture else ""
        score = "-" if entry["pickability"] is None else f"{entry['pickability']:.2f}"
        cells = {r["gripper"]: _cell(r) for r in entry["results"]}
        lines.append(
            f"| {image} | {_escape(entry['name'])} | {score} | {entry['best_gripper'] or '-'} | "
            + " | ".join(cells.get(g, "") for g in grippers)
            + " |"
        )
    failures = [(entry, r) for entry in document["parts"] for r in entry["results"] if r["status"] != "ok"]
    if failures:
        lines += ["", "## Failures", ""]
        for entry, r in failures:
            lines.append(
                f"- **{entry['name']}** with {r['gripper']} ({r['error']['kind']}): {_escape(r['error']['message'])}"
            )
    lines += ["", f"Exit status {summary['exit_status']}; every number is in catalog.json.", ""]
    return "\n".join(lines)


THUMBNAIL_PIXELS = 128
#: The drawing's version, part of a thumbnail's source: a change redraws them all.
THUMBNAIL_VERSION = 1


def draw_thumbnail(mesh, path):
    """A small picture of a part (THUMBNAIL_PIXELS square PNG): its silhouette and outline seen along its thinnest
    extent (how a flat part lies), on white. Needs matplotlib (ImportError naming the extra otherwise)."""
    try:
        from matplotlib.collections import LineCollection, PolyCollection
        from matplotlib.figure import Figure
    except ImportError as e:
        raise ImportError('thumbnails need matplotlib: pip install "bestpick[plot]"') from e
    from bestpick.plots import _contour_edges

    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    faces = np.asarray(mesh.faces, dtype=np.int64)
    extents = vertices.max(axis=0) - vertices.min(axis=0)
    axis = int(np.argmin(extents))
    h, v = [i for i in range(3) if i != axis]
    dpi = 64
    fig = Figure(figsize=(THUMBNAIL_PIXELS / dpi, THUMBNAIL_PIXELS / dpi), dpi=dpi)
    ax = fig.add_axes((0.03, 0.03, 0.94, 0.94))
    ax.add_collection(
        PolyCollection(
            vertices[faces][:, :, [h, v]],
            closed=True,
            facecolors="0.72",
            edgecolors="0.72",
            linewidths=0.2,
            antialiaseds=False,
        )
    )
    outline = _contour_edges(vertices, faces, axis)
    if len(outline):
        ax.add_collection(LineCollection(vertices[outline][:, :, [h, v]], colors="0.25", linewidths=0.6))
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    centre, half = (lo + hi) / 2, 0.52 * max(extents[h], extents[v], 1e-9)
    ax.set_xlim(centre[h] - half, centre[h] + half)
    ax.set_ylim(centre[v] - half, centre[v] + half)
    ax.set_aspect("equal")
    ax.set_axis_off()
    fig.savefig(path, format="png", dpi=dpi)


def _duration(seconds):
    seconds = int(round(seconds))
    if seconds < 60:
        return f"{seconds} s"
    if seconds < 3600:
        return f"{seconds // 60} min {seconds % 60:02d} s"
    return f"{seconds // 3600} h {seconds % 3600 // 60:02d} min"


class TaskProgress:
    """One bar over all the tasks of a run: done, failed, remaining, and the time left at the rate of the tasks
    done so far in this run. On a terminal it is redrawn in place; elsewhere a line is written at most every
    `every` seconds and at the end."""

    def __init__(self, label="catalog", stream=None, interactive=None, width=24, every=15.0):
        self.stream = stream if stream is not None else sys.stderr
        self.interactive = (
            (hasattr(self.stream, "isatty") and self.stream.isatty()) if interactive is None else interactive
        )
        self.label, self.width, self.every = label, width, every
        self.start = time.monotonic()
        self._last = -math.inf
        self._drawn = False
        self.line = ""

    def __call__(self, done, failed, total, running=0, kept=0):
        """`done` of `total` tasks are done (`failed` of them failed, `kept` found done before this run); `running`
        are in flight."""
        now = time.monotonic()
        fraction = done / total if total else 1.0
        filled = int(round(self.width * fraction))
        bar = "#" * filled + "-" * (self.width - filled)
        ran = done - kept
        remaining = total - done
        if remaining == 0:
            left = f"{_duration(now - self.start)} in all"
        elif ran > 0:
            left = f"~{_duration((now - self.start) / ran * remaining)} left"
        else:
            left = "time left: estimating"
        self.line = (
            f"{self.label}: [{bar}] {done}/{total} done, {failed} failed, {remaining} to go"
            + (f" ({running} running)" if running else "")
            + f", {left}"
        )
        if self.interactive:
            self.stream.write("\r" + self.line + "\033[K")
            self._drawn = True
            if remaining == 0:
                self.stream.write("\n")
                self._drawn = False
            self.stream.flush()
        elif remaining == 0 or now - self._last >= self.every:
            self.stream.write(self.line + "\n")
            self.stream.flush()
            self._last = now

    def close(self):
        if self._drawn:
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = False
