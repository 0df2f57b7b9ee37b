"""Pictures of grasp sets and scenes (needs matplotlib: ``pip install bestpick[plot]``).

:func:`show_grasps` draws a grasp set the way Figure 4.1 of the thesis does: every grasp is a T at its grasp
position, the stem along the approach direction, the bar along the pinching direction, its size and colour
given by the grasp's overall quality Q; the part is a light silhouette underneath and the wire-frame dark lines.
"""

import math
import os
from pathlib import Path

import numpy as np

from . import InputError, Scene, counts_to_depth, read_depth_png, read_gray_image
from ._outputs import atomic_path

__all__ = ["show_grasps", "show_scene", "show_picks", "show_pile", "pile_image", "VIEWS", "FIGURE_WIDTH", "DPI"]

# view name -> (index of the horizontal axis, index of the vertical axis, panel title)
VIEWS = {
    "top": (0, 1, "top (looking down −z)"),
    "side": (0, 2, "side (xz)"),
    "front": (1, 2, "front (yz)"),
}
_AXIS_NAMES = "xyz"

FIGURE_WIDTH = 10.0  # inches; the height follows from the views so every panel has the same mm scale
DPI = 150
T_FRACTION = 0.10  # the best grasp's T is this fraction of the part's largest extent
T_MIN_FRACTION = 0.2  # the smallest T drawn, as a fraction of the best grasp's T
COLORMAP = "viridis"


def _views(views):
    if isinstance(views, str):
        views = (views,)
    try:
        views = tuple(views)
    except TypeError:
        raise InputError(f"views: expected a sequence of view names, got {views!r}") from None
    if not views:
        raise InputError("views: no view to draw (expected some of " + ", ".join(VIEWS) + ")")
    for v in views:
        if v not in VIEWS:
            raise InputError(f"views: unknown view {v!r} (expected one of " + ", ".join(VIEWS) + ")")
    return views


def _output(output):
    try:
        path = Path(os.fspath(output))
    except TypeError:
        raise InputError(f"output: expected a file path, got {output!r}") from None
    if path.name == "" or path.is_dir():
        raise InputError(f"output: {path} is a folder, expected a file path")
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"output: the folder {folder} does not exist")
    return path


def _grasp_arrays(grasps, max_grasps):
    try:
        n = len(grasps)
        poses = np.asarray(grasps.poses, dtype=np.float64)
        Q = np.asarray(grasps.Q, dtype=np.float64)
    except AttributeError:
        raise InputError(f"grasps: expected a bestpick.GraspSet, got {type(grasps).__name__}") from None
    if n == 0:
        raise InputError("no grasps to draw")
    if poses.shape != (n, 4, 4) or Q.shape != (n,):
        raise InputError(f"grasps: poses {poses.shape} and Q {Q.shape} do not match {n} grasps")
    if max_grasps is not None:
        if isinstance(max_grasps, bool) or not isinstance(max_grasps, (int, np.integer)) or max_grasps < 1:
            raise InputError(f"max_grasps: expected a positive integer, got {max_grasps!r}")
    order = np.argsort(-np.where(np.isfinite(Q), Q, -np.inf), kind="stable")  # best first
    if max_grasps is not None:
        order = order[: int(max_grasps)]
    return poses[order], Q[order]


def _t_lengths(Q, largest_extent):
    """Stem and bar length per grasp (metres): ∝ Q, the best about T_FRACTION of the part, none below the minimum."""
    full = T_FRACTION * largest_extent
    finite = np.isfinite(Q)
    q_max = Q[finite].max() if finite.any() else 0.0
    if q_max > 0:
        rel = np.where(finite, np.clip(Q, 0.0, None) / q_max, 0.0)
    else:  # no positive quality to scale by: all the same size
        rel = np.ones_like(Q)
    return full * np.maximum(rel, T_MIN_FRACTION)


def _contour_edges(vertices, faces, axis):
    """Vertex index pairs of the mesh edges on its outline seen along the given axis: an edge between a face
    turned towards the viewer and one turned away (or an open edge)."""
    tri = vertices[faces]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    facing = normal[:, axis] > 1e-9 * np.linalg.norm(normal, axis=1)
    edges = np.sort(faces[:, [[0, 1], [1, 2], [2, 0]]].reshape(-1, 2), axis=1)
    unique, inverse, counts = np.unique(edges, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    side = np.repeat(facing, 3).astype(np.int8)
    low = np.full(len(unique), 1, dtype=np.int8)
    high = np.zeros(len(unique), dtype=np.int8)
    np.minimum.at(low, inverse, side)
    np.maximum.at(high, inverse, side)
    return unique[(low != high) | (counts == 1)]


# Figure layout, in inches.
_LEFT = 0.85  # room for the y tick labels and label
_RIGHT = 1.45  # room for the colour bar and its label
_GAP = 0.35  # between panels in a row
_ABOVE = 0.35  # a panel's title
_BELOW = 0.6  # a panel's x tick labels and label
_SUPTITLE = 0.45
_MAX_HEIGHT = 14.0


def _layout(widths, heights, with_title):
    """Panel rectangles (figure fractions) at one common scale, in a column or a row, whichever draws larger."""
    plot_width = FIGURE_WIDTH - _LEFT - _RIGHT
    top = _SUPTITLE if with_title else 0.1
    n = len(widths)
    column_scale = min(plot_width / max(widths), (_MAX_HEIGHT - top - n * (_ABOVE + _BELOW)) / sum(heights))
    row_scale = min(
        (plot_width - (n - 1) * (_GAP + _LEFT)) / sum(widths), (_MAX_HEIGHT - top - _ABOVE - _BELOW) / max(heights)
    )
    rects = []  # (x, y from the top, w, h) in inches
    if column_scale >= row_scale:
        scale, y = column_scale, top
        for w, h in zip(widths, heights):
            y += _ABOVE
            rects.append((_LEFT, y, w * scale, h * scale))
            y += h * scale + _BELOW
        height = y
    else:
        scale, x = row_scale, _LEFT
        for w, h in zip(widths, heights):
            rects.append((x, top + _ABOVE, w * scale, h * scale))
            x += w * scale + _GAP + _LEFT
        height = top + _ABOVE + max(heights) * scale + _BELOW
    height = max(height, 2.0)
    panels = [(x / FIGURE_WIDTH, 1 - (y + h) / height, w / FIGURE_WIDTH, h / height) for x, y, w, h in rects]
    right = max(x + w for x, _, w, _ in rects)
    y_top = min(y for _, y, _, _ in rects)
    y_bottom = max(y + h for _, y, _, h in rects)
    colorbar = ((right + 0.25) / FIGURE_WIDTH, 1 - y_bottom / height, 0.18 / FIGURE_WIDTH, (y_bottom - y_top) / height)
    return {"height": height, "panels": panels, "colorbar": colorbar}


def show_grasps(
    grasps,
    part,
    wireframe=None,
    output="grasps.png",
    views=("top", "side", "front"),
    max_grasps=None,
    title=None,
    dpi=DPI,
    progress=None,
):
    """Draws a grasp set like Figure 4.1 of the thesis and saves it as a PNG; returns the output path.

    grasps: a :class:`bestpick.GraspSet` (its poses in the part frame); part: the :class:`bestpick.Mesh` they
    belong to (drawn as a light silhouette); wireframe: a :class:`bestpick.Wireframe` drawn as dark lines, or None.
    Each grasp is a T at its grasp centre: the stem runs along the approach direction (gripper z, from the palm
    side towards the fingertips, ending at the centre), the bar along the pinching direction (gripper x, centred at
    the centre). Its size is ∝ Q (the best about 10 % of the part's largest extent, a visible minimum for the
    worst) and its colour shows Q. views: some of "top" (xy, looking down −z), "side" (xz), "front" (yz), one
    panel each, equal aspect, in millimetres. max_grasps: draw only the best so many. title: None for one saying
    what is shown, False for none. dpi: the picture is FIGURE_WIDTH · dpi pixels wide. The PNG is written
    atomically (the Agg renderer; no display needed, pyplot and its backend are left alone). progress: a handler
    like that of :func:`bestpick.set_progress_handler` (the CLI's progress bar), told of each panel and the PNG.
    """
    views = _views(views)
    output = _output(output)
    poses, Q = _grasp_arrays(grasps, max_grasps)
    if isinstance(dpi, bool) or not isinstance(dpi, (int, float, np.integer, np.floating)) or not 10 <= dpi <= 2000:
        raise InputError(f"dpi: expected a number in [10, 2000], got {dpi!r}")
    try:
        vertices = np.asarray(part.vertices, dtype=np.float64)
        faces = np.asarray(part.faces, dtype=np.int64)
    except AttributeError:
        raise InputError(f"part: expected a bestpick.Mesh, got {type(part).__name__}") from None
    if vertices.ndim != 2 or vertices.shape[1] != 3 or len(vertices) == 0:
        raise InputError("part: the mesh has no vertices")
    if wireframe is not None:
        try:
            seg_a = np.asarray(wireframe.a, dtype=np.float64).reshape(-1, 3)
            seg_b = np.asarray(wireframe.b, dtype=np.float64).reshape(-1, 3)
        except AttributeError:
            raise InputError(
                f"wireframe: expected a bestpick.Wireframe or None, got {type(wireframe).__name__}"
            ) from None

    report = progress or (lambda stage, done, total: None)
    steps = len(views) + 1  # the panels, then the PNG (rendering it takes most of the time)
    report("draw grasps", 0, steps)
    try:
        from matplotlib import cm, colormaps, colors, patheffects
        from matplotlib.collections import LineCollection, PolyCollection
        from matplotlib.figure import Figure
    except ImportError as e:  # pragma: no cover - matplotlib is an optional dependency
        raise ImportError("bestpick.plots needs matplotlib: pip install 'bestpick[plot]'") from e

    mm = 1000.0
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    largest = float((hi - lo).max())
    if not largest > 0:
        raise InputError("part: the mesh has no extent")
    length = _t_lengths(Q, largest)
    centre = poses[:, :3, 3]
    pinch = poses[:, :3, 0]
    approach = poses[:, :3, 2]
    stem = np.stack([centre - length[:, None] * approach, centre], axis=1)  # palm side -> centre
    half = 0.5 * length[:, None] * pinch
    bar = np.stack([centre - half, centre + half], axis=1)
    tris = vertices[faces] if len(faces) else np.empty((0, 3, 3))

    # Everything drawn, for the panel limits: the part, the wire-frame and the T shapes.
    points = [vertices, stem.reshape(-1, 3), bar.reshape(-1, 3)]
    if wireframe is not None and len(seg_a):
        points += [seg_a, seg_b]
    points = np.concatenate(points)
    margin = 0.04 * largest
    box_lo, box_hi = points.min(axis=0) - margin, points.max(axis=0) + margin
    size = box_hi - box_lo

    widths = [float(size[VIEWS[v][0]]) for v in views]
    heights = [float(size[VIEWS[v][1]]) for v in views]
    layout = _layout(widths, heights, title is not False)
    fig = Figure(figsize=(FIGURE_WIDTH, layout["height"]), dpi=dpi)

    finite = np.isfinite(Q)
    q_lo = float(Q[finite].min()) if finite.any() else 0.0
    q_hi = float(Q[finite].max()) if finite.any() else 1.0
    if not q_hi > q_lo:
        q_lo, q_hi = q_lo - 0.5, q_hi + 0.5
    norm = colors.Normalize(vmin=q_lo, vmax=q_hi)
    # The colour map without its palest end, which would vanish against the white background.
    cmap = colors.ListedColormap(colormaps[COLORMAP](np.linspace(0.0, 0.9, 256)), name="bestpick_q")
    t_colors = cmap(norm(np.where(finite, Q, q_lo)))
    draw = np.argsort(np.where(finite, Q, -np.inf), kind="stable")  # worst first, so the best lie on top
    n_drawn = len(Q)
    linewidth = float(np.clip(2.2 - 0.3 * math.log10(max(n_drawn, 1)), 0.7, 1.8))

    for row, view in enumerate(views):
        h, v, name = VIEWS[view]
        ax = fig.add_axes(layout["panels"][row])
        if len(tris):
            silhouette = PolyCollection(
                tris[:, :, [h, v]] * mm,
                closed=True,
                facecolors="0.80",
                edgecolors="0.80",
                linewidths=0.3,
                alpha=1.0,
                zorder=1,
                antialiaseds=False,
            )
            ax.add_collection(silhouette)
            # A little shading: faces seen edge-on darker, so the part's relief shows through.
            ax.add_collection(
                PolyCollection(
                    tris[:, :, [h, v]] * mm, closed=True, facecolors="0.55", edgecolors="none", alpha=0.04, zorder=1.5
                )
            )
        if len(tris):
            outline = _contour_edges(vertices, faces, 3 - h - v)
            if len(outline):
                ax.add_collection(
                    LineCollection(vertices[outline][:, :, [h, v]] * mm, colors="0.45", linewidths=0.6, zorder=1.8)
                )
        if wireframe is not None and len(seg_a):
            wires = np.stack([seg_a[:, [h, v]], seg_b[:, [h, v]]], axis=1) * mm
            ax.add_collection(LineCollection(wires, colors="0.1", linewidths=1.1, alpha=0.85, zorder=4))
            ends = np.concatenate([seg_a, seg_b])[:, [h, v]] * mm
            ax.plot(ends[:, 0], ends[:, 1], "o", color="0.1", markersize=2.5, zorder=4)
        # Each T as one stem-and-bar pair, worst first, with a thin white halo so overlapping Ts stay apart.
        t_lines = np.concatenate([stem[draw], bar[draw]], axis=1)[:, :, [h, v]].reshape(-1, 2, 2) * mm
        t_widths = np.tile([linewidth, 1.5 * linewidth], len(draw))
        ax.add_collection(
            LineCollection(
                t_lines,
                colors=np.repeat(t_colors[draw], 2, axis=0),
                linewidths=t_widths,
                zorder=3,
                capstyle="butt",
                path_effects=[patheffects.withStroke(linewidth=linewidth + 0.8, foreground="white")],
            )
        )
        ax.set_xlim(box_lo[h] * mm, box_hi[h] * mm)
        ax.set_ylim(box_lo[v] * mm, box_hi[v] * mm)
        ax.set_aspect("equal", adjustable="datalim")  # the panel already has the data's shape
        ax.set_xlabel(f"{_AXIS_NAMES[h]} (mm)")
        ax.set_ylabel(f"{_AXIS_NAMES[v]} (mm)")
        ax.set_title(name, fontsize=10, loc="left")
        ax.grid(True, color="0.92", linewidth=0.5, zorder=0)
        ax.set_axisbelow(True)
        report("draw grasps", row + 1, steps)

    bar_ax = fig.add_axes(layout["colorbar"])
    mappable = cm.ScalarMappable(norm=norm, cmap=cmap)
    mappable.set_array(Q[finite])
    colorbar = fig.colorbar(mappable, cax=bar_ax)
    colorbar.set_label("grasp quality Q (T size ∝ Q)")
    if title is None:
        total = len(grasps)
        shown = f"best {n_drawn} of {total}" if n_drawn < total else f"{total}"
        title = f"{shown} robust grasps — stem: approach, bar: pinch; best Q = {q_hi:.3g}"
    if title:
        fig.suptitle(str(title), fontsize=11)

    saved = _save_atomic(fig, output, dpi)
    report("draw grasps", steps, steps)
    return saved


def _save_atomic(fig, output, dpi):
    """Renders into a temporary file beside the output, then renames it over the output."""
    with atomic_path(output) as path:
        fig.savefig(path, format="png", dpi=dpi)
    return output


def show_scene(scene, output="scene.png", dpi=110):
    """A scene file's left image with its candidates marked, beside its depth map (white: no depth).
    `scene` is a path or a :class:`bestpick.Scene`. Returns the PNG's path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    output = _output(output)
    if not isinstance(scene, Scene):
        scene = Scene.load(os.fspath(scene))
    if not scene.left_path or not scene.depth_path:
        raise InputError("show_scene: the scene has no left image or no depth map")
    left = read_gray_image(scene.resolve(scene.left_path))
    depth = counts_to_depth(read_depth_png(scene.resolve(scene.depth_path)), scene.depth_metres_per_count)
    fig, (ax_left, ax_depth) = plt.subplots(1, 2, figsize=(12, 4.6))
    ax_left.imshow(left, cmap="gray", vmin=0, vmax=255)
    ax_left.set_title("left image (active stereo: projected speckle)", fontsize=10, loc="left")
    for c in scene.candidates:
        u, v = scene.camera.intrinsics.project(c.camera_from_part[:3, 3])
        ax_left.plot(u, v, "o", markersize=7, markerfacecolor="none", markeredgecolor="#ff7f0e", markeredgewidth=2)
        ax_left.annotate(
            f"candidate {c.id}",
            (u, v),
            xytext=(8, -8),
            textcoords="offset points",
            color="#ff7f0e",
            fontsize=9,
            fontweight="bold",
        )
    shown = np.where(depth > 0, depth, np.nan)
    image = ax_depth.imshow(shown, cmap="viridis_r")
    ax_depth.set_title("depth sensor (white: dropouts)", fontsize=10, loc="left")
    fig.colorbar(image, ax=ax_depth, label="depth (m)", fraction=0.035)
    for ax in (ax_left, ax_depth):
        ax.set_xticks([])
        ax.set_yticks([])
    fig.tight_layout()
    try:
        return _save_atomic(fig, output, dpi)
    finally:
        plt.close(fig)


def _hull(points):
    """Convex hull of 2-D points, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(map(tuple, points))
    if len(pts) < 3:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def _read_color_image(path, camera):
    """A colour or grey image (PNG, or JPEG through Pillow) of the camera's size, as matplotlib reads it."""
    import matplotlib.image

    try:
        image = matplotlib.image.imread(path)
    except FileNotFoundError:
        raise InputError(f"{path}: no such image file") from None
    except Exception as e:  # noqa: BLE001 (any decoder's refusal is bad input)
        raise InputError(f"{path}: not a readable image ({e})") from None
    if image.shape[:2] != (camera.height, camera.width):
        raise InputError(
            f"{path}: the colour image is {image.shape[1]} x {image.shape[0]}, the camera's "
            f"{camera.width} x {camera.height}"
        )
    return image


def show_picks(scene, picks, gripper, output="best.png", top=5, dpi=110):
    """The best `top` picks drawn over the scene's left image (its depth map when it has no stereo pair): each
    gripper body's outline projected into the image, with the pick's rank and Q beside its tool centre point.
    `picks` is what plan_picks returns."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    output = _output(output)
    if not isinstance(scene, Scene):
        scene = Scene.load(os.fspath(scene))
    if not scene.left_path and not scene.color_path and not scene.depth_path:
        raise InputError("show_picks: the scene names no image to draw on (images.left, images.color or images.depth)")
    camera = scene.camera.intrinsics
    fig, ax = plt.subplots(figsize=(8, 6.2))
    # The left image, else the colour image, else the depth map, colour-mapped.
    if scene.left_path:
        ax.imshow(read_gray_image(scene.resolve(scene.left_path)), cmap="gray", vmin=0, vmax=255)
        over = "camera view"
    elif scene.color_path:
        ax.imshow(_read_color_image(scene.resolve(scene.color_path), camera), cmap="gray")
        over = "over the colour image"
    else:
        depth = counts_to_depth(read_depth_png(scene.resolve(scene.depth_path)), scene.depth_metres_per_count)
        ax.imshow(np.where(depth > 0, depth, np.nan), cmap="viridis_r")
        over = "over the depth map"
    colours = plt.get_cmap("autumn")(np.linspace(0, 0.8, max(top, 1)))
    n = min(top, len(picks["Q"]))
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    for rank in reversed(range(n)):  # the best drawn last, on top
        pose = picks["camera_from_gripper"][rank]
        for _, size, gHb in gripper.bodies():
            corners = (signs * 0.5 * np.asarray(size)) @ gHb[:3, :3].T + gHb[:3, 3]
            corners = corners @ pose[:3, :3].T + pose[:3, 3]
            if np.any(corners[:, 2] <= 0):
                continue
            uv = np.array([camera.project(c) for c in corners])
            hull = _hull(uv)
            ax.fill(hull[:, 0], hull[:, 1], facecolor=colours[rank], alpha=0.25, edgecolor=colours[rank], linewidth=1.5)
        u, v = camera.project(pose[:3, 3])
        ax.annotate(
            f"#{rank + 1}  Q {picks['Q'][rank]:.3f}",
            (u, v),
            xytext=(14, 10 - 13 * rank),
            textcoords="offset points",
            color=colours[rank],
            fontsize=9,
            fontweight="bold",
        )
    ax.set_xlim(0, camera.width)
    ax.set_ylim(camera.height, 0)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(f"the best {n} of {len(picks['Q'])} clear picks (gripper outlines, {over})", fontsize=10, loc="left")
    fig.tight_layout()
    try:
        return _save_atomic(fig, output, dpi)
    finally:
        plt.close(fig)


#: The tint of the holes in :func:`pile_image`: each hole pixel is its depth colour averaged with this colour.
HOLE_TINT = (255, 0, 255)


def pile_image(pile):
    """The pile model's surface depth on its grid as an RGB image (H x W x 3 uint8, one pixel per grid cell): the
    depth colour-mapped (viridis reversed: near is yellow) over the range of the measured depths, and the holes the
    fill made up (measured_depth == 0) tinted magenta, half and half, so that the filled depth still shows. A
    hole pixel has red > 127 and green < 128, which no viridis colour has."""
    from matplotlib import colormaps

    try:
        depth = np.asarray(pile.surface_depth, dtype=np.float64)
        measured = np.asarray(pile.measured_depth, dtype=np.float64)
    except AttributeError:
        raise InputError(f"pile: expected a bestpick.PileModel, got {type(pile).__name__}") from None
    holes = ~(measured > 0)
    known = measured[~holes]
    near, far = (known.min(), known.max()) if known.size else (depth.min(), depth.max())
    scaled = np.clip((depth - near) / max(far - near, 1e-9), 0.0, 1.0)
    rgb = colormaps["viridis_r"](scaled)[..., :3] * 255.0
    rgb[holes] = 0.5 * rgb[holes] + 0.5 * np.asarray(HOLE_TINT, dtype=np.float64)
    return np.round(rgb).astype(np.uint8)


def show_pile(pile, output="pile.png", dpi=110):
    """A picture of the pile model's depth: :func:`pile_image` (the surface depth on the grid, the filled holes
    tinted magenta) with a depth colour bar. The PNG is 8 x 6.2 inches at `dpi` (880 x 682 pixels at the default
    110), written atomically. Returns its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    output = _output(output)
    if not getattr(pile, "has_surface", False):
        raise InputError("show_pile: the pile model has no surface to draw (a model of known parts)")
    image = pile_image(pile)
    measured = np.asarray(pile.measured_depth)
    known = measured[measured > 0]
    near, far = (float(known.min()), float(known.max())) if known.size else (0.0, 1.0)
    fig, ax = plt.subplots(figsize=(8, 6.2))
    ax.imshow(image, interpolation="nearest")
    ax.set_xticks([])
    ax.set_yticks([])
    rows, cols = image.shape[:2]
    ax.set_title(
        f"pile model: {cols} x {rows} grid, {100 * pile.filled_fraction:.0f}% filled (magenta tint: the "
        "holes the fill made up)",
        fontsize=10,
        loc="left",
    )
    fig.colorbar(ScalarMappable(Normalize(near, far), "viridis_r"), ax=ax, label="depth (m)", fraction=0.035)
    fig.tight_layout()
    try:
        return _save_atomic(fig, output, dpi)
    finally:
        plt.close(fig)
