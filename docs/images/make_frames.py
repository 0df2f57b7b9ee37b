"""Draws docs/images/frames.png: the frames of one pick, in a side view of a camera above a bin (not to scale).

    python docs/images/make_frames.py [OUTPUT.png]

Needs matplotlib only. Plot coordinates: horizontal = world x, vertical = world z (up); world y points into the
page. Each frame is drawn with its two in-plane axes and a dot (axis out of the page) or a cross (into it).
"""

import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import FancyArrowPatch, Polygon, Rectangle
from matplotlib.transforms import Affine2D

AXIS = 70  # length of a frame's drawn axes
COLOURS = {"x": "#c0392b", "z": "#1f5fbf"}


def rot(deg):
    a = np.radians(deg)
    return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])


def frame(ax, origin, x_dir, z_dir, name, third, label_at, x_name="x", z_name="z"):
    """A frame: x and z arrows from `origin`, the third axis as a dot (out of the page) or a cross (into it)."""
    o = np.asarray(origin, float)
    for axis, direction, text in (("x", x_dir, x_name), ("z", z_dir, z_name)):
        d = np.asarray(direction, float)
        d = d / np.linalg.norm(d)
        tip = o + AXIS * d
        ax.annotate(
            "",
            xy=tip,
            xytext=o,
            zorder=6,
            arrowprops={"arrowstyle": "-|>", "lw": 2.2, "color": COLOURS[axis], "mutation_scale": 16},
        )
        ax.text(
            *(o + (AXIS + 16) * d),
            text,
            color=COLOURS[axis],
            fontsize=12,
            ha="center",
            va="center",
            fontweight="bold",
            zorder=7,
            bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.75},
        )
    ax.plot(*o, "o", ms=15, mfc="white", mec="black", mew=1.4, zorder=7)
    ax.plot(*o, "." if third == "out" else "x", ms=9 if third == "out" else 7, color="black", mew=1.6, zorder=8)
    ax.text(
        *label_at,
        name,
        fontsize=13,
        fontweight="bold",
        ha="center",
        va="center",
        zorder=7,
        bbox={"boxstyle": "round,pad=0.25", "fc": "white", "ec": "#888888", "lw": 0.8},
    )


def pose_arrow(ax, start, end, label, label_at, rad, colour="black", style="-", fontsize=12):
    ax.add_patch(
        FancyArrowPatch(
            start,
            end,
            connectionstyle=f"arc3,rad={rad}",
            arrowstyle="-|>",
            mutation_scale=20,
            lw=2.0,
            color=colour,
            linestyle=style,
            zorder=5,
            shrinkA=12,
            shrinkB=12,
        )
    )
    ax.text(
        *label_at,
        label,
        fontsize=fontsize,
        family="monospace",
        color=colour,
        ha="center",
        va="center",
        zorder=7,
        bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.9},
    )


def box(ax, centre, size, angle, **style):
    """A rectangle of full `size` (w, h) centred at `centre`, turned by `angle` degrees."""
    w, h = size
    patch = Rectangle((-w / 2, -h / 2), w, h, **style)
    patch.set_transform(Affine2D().rotate_deg(angle).translate(*centre) + ax.transData)
    ax.add_patch(patch)


def main(output):
    fig, ax = plt.subplots(figsize=(11.5, 12), dpi=130)
    ax.set_aspect("equal")
    ax.axis("off")

    # The table, the bin (floor and walls, its frame at the centre of the inner floor) and a pile of parts in it.
    ax.add_patch(Rectangle((-620, -75), 1240, 50, fc="#d9cbb0", ec="#8a7a5a"))
    ax.add_patch(Rectangle((-420, -25), 840, 25, fc="#b8c4cc", ec="#56646e"))
    for x0 in (-420, 395):
        ax.add_patch(Rectangle((x0, 0), 25, 260, fc="#b8c4cc", ec="#56646e"))
    ax.text(-560, -50, "table", fontsize=12, ha="left", va="center", color="#5a4a2a")
    ax.text(-385, 240, "bin", fontsize=13, ha="left", va="center", color="#40505a")
    for cx, cy, a in (
        (-300, 22, 3),
        (-170, 40, -14),
        (-300, 75, 22),
        (250, 22, -2),
        (292, 58, 26),
        (-120, 108, 8),
        (150, 26, 0),
    ):
        box(ax, (cx, cy), (190, 40), a, fc="#c9c9c9", ec="#6e6e6e", lw=1)

    # The target part on the pile; its frame p sits where its mesh has its origin (here near one end).
    part_centre = np.array([105.0, 178.0])
    part_angle = -8.0
    R = rot(part_angle)
    box(ax, part_centre, (300, 110), part_angle, fc="#f0b55a", ec="#8a5a10", lw=1.8, zorder=3)
    p_origin = part_centre + R @ [-105, -28]
    px, pz = R @ [1, 0], R @ [0, 1]

    # The gripper: Ψ_g's centre g inside the part, z_g the approach (from the palm towards the fingertips), x_g the
    # pinch across the part; the fingers' inner faces at x = ±opening/2, their tips at z = +tip.
    g_angle = part_angle + 4.0
    G = rot(g_angle)
    gx, gz = G @ [1, 0], G @ [0, -1]
    g_origin = part_centre + R @ [12, 12]
    opening, finger_t, finger_len, tip = 360.0, 26.0, 290.0, 22.0
    for side in (-1, 1):
        centre = g_origin + gx * side * (opening / 2 + finger_t / 2) + gz * (tip - finger_len / 2)
        box(ax, centre, (finger_t, finger_len), g_angle, fc="#7f8c99", ec="#2c3e50", lw=1.4, zorder=4)
        # Clearance level 3: the finger scaled by 1.4 (x, y) and 1.07 (z) about its own centre.
        box(
            ax,
            centre,
            (finger_t * 1.4, finger_len * 1.07),
            g_angle,
            fc="none",
            ec="#2c3e50",
            lw=1.1,
            ls=(0, (4, 3)),
            zorder=4,
        )
    palm_centre = g_origin + gz * (tip - finger_len - 32)
    box(ax, palm_centre, (470, 72), g_angle, fc="#95a5b4", ec="#2c3e50", lw=1.4, zorder=4)
    ax.text(*palm_centre, "palm", fontsize=13, ha="center", va="center", zorder=5)
    ax.text(*(g_origin + gx * (opening / 2 + 40) + gz * -200), "finger", fontsize=12, ha="left", va="center")
    # Ψ_g: the rectangle between the open fingers at z = 0 of g, seen edge-on.
    a, b = g_origin - gx * opening / 2, g_origin + gx * opening / 2
    ax.plot([a[0], b[0]], [a[1], b[1]], color="#1f5fbf", lw=2.6, ls=(0, (2, 1.5)), zorder=6)
    ax.annotate(
        "Ψ$_g$",
        xy=a + gx * 8,
        xytext=a - gx * 95 + [0, -10],
        fontsize=17,
        color="#1f5fbf",
        ha="center",
        va="center",
        zorder=7,
        arrowprops={"arrowstyle": "-", "color": "#1f5fbf", "lw": 1},
    )
    tip_right = g_origin + gx * (opening / 2 + finger_t * 1.2) + gz * -finger_len * 0.55
    ax.annotate(
        "dashed: a finger at\nclearance level 3\n(× 1.4, 1.4, 1.07)",
        xy=tip_right,
        xytext=(430, 560),
        fontsize=11.5,
        ha="left",
        va="center",
        arrowprops={"arrowstyle": "-", "color": "#2c3e50", "lw": 0.9},
    )

    # The camera above the bin, looking down (OpenCV frame: x right, z along the optical axis, y out of the page).
    cam = np.array([-60.0, 1160.0])
    ax.add_patch(
        Polygon(
            [cam + [-60, 0], cam + [60, 0], cam + [95, 75], cam + [-95, 75]],
            closed=True,
            fc="#34495e",
            ec="black",
            zorder=4,
        )
    )
    ax.add_patch(
        Polygon(
            [cam, cam + [-380, -1160], cam + [480, -1160]], closed=True, fc="#f7e9a0", ec="none", alpha=0.3, zorder=0
        )
    )
    ax.text(*(cam + [120, 55]), "stereo camera or depth sensor", fontsize=12, ha="left", va="center")

    world = np.array([-560.0, 520.0])
    frame(ax, cam, (1, 0), (0, -1), "c  (camera)", "out", cam + [-150, -40])
    frame(ax, p_origin, px, pz, "p  (part)", "in", p_origin + [-140, -40])
    frame(
        ax,
        g_origin,
        gx,
        gz,
        "g  (gripper, the TCP)",
        "out",
        g_origin + [-10, 150],
        x_name="x: pinch",
        z_name="z: approach",
    )
    frame(ax, world, (1, 0), (0, 1), "world", "in", world + [0, -45])
    frame(ax, (0.0, 0.0), (1, 0), (0, 1), "bin", "in", (-95, -45))

    # The poses: an arrow from frame a to frame b is a_from_b, the pose of b in a.
    pose_arrow(ax, cam, p_origin, "camera_from_part\n(the vision system's\nestimate)", (-250, 760), rad=0.3)
    pose_arrow(ax, p_origin, g_origin, "", (0, 0), rad=-0.7)
    ax.annotate(
        "part_from_gripper\n(a grasp of the set)",
        xy=(p_origin + g_origin) / 2 + [-6, 48],
        xytext=(-330, 400),
        fontsize=12,
        family="monospace",
        ha="center",
        va="center",
        bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.9},
        arrowprops={"arrowstyle": "-", "color": "black", "lw": 0.9},
        zorder=7,
    )
    pose_arrow(
        ax,
        cam,
        g_origin,
        "camera_from_gripper =\ncamera_from_part\n· part_from_gripper",
        (330, 800),
        rad=-0.3,
        colour="#8e1f1f",
    )
    pose_arrow(
        ax,
        world,
        cam,
        "world_from_camera\n(hand-eye calibration)",
        (-470, 990),
        rad=-0.3,
        colour="#666666",
        style="--",
        fontsize=11.5,
    )
    pose_arrow(
        ax, world, (0.0, 0.0), "world_from_bin", (-500, 230), rad=0.3, colour="#666666", style="--", fontsize=11.5
    )

    ax.text(
        0,
        -130,
        "a_from_b (aHb): the pose of frame b in frame a.    \u25cf axis out of the page,  \u00d7 into it"
        "  (y = z \u00d7 x).    Not to scale.",
        fontsize=12,
        ha="center",
        va="center",
    )
    ax.set_xlim(-680, 700)
    ax.set_ylim(-160, 1260)
    fig.tight_layout()
    fig.savefig(output, dpi=130)
    print(f"wrote {output}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else str(Path(__file__).with_name("frames.png")))
