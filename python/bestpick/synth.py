"""Synthetic bins, to run and check the online stage without a real cell: a simulated pile, its rendered stereo
pair and depth map, and the candidates a vision system would report, written as the online stage's input
(``scene.json`` and the files it names).

The pile comes from :func:`bestpick.sim.drop_pile` (MuJoCo, the ``bestpick[sim]`` extra); rendering, calibration
and the scene file are the C++ core's.
"""

import json
import os
import time
from dataclasses import dataclass, field
from typing import Optional
from pathlib import Path

import numpy as np

import bestpick

# The core's rendering and sensor models (bestpick._core.synth: render, RenderScene, ...), part of this module too.
from bestpick._core.synth import *  # noqa: F401,F403
from bestpick._outputs import StagedOutputs, output_folder

#: The depth PNG's scale: 0.1 mm per count (6.5 m of range in 16 bits).
DEPTH_METRES_PER_COUNT = 1e-4
#: How many more seeds :func:`synthesize` tries when a pile does not come to rest: the next ones after its seed.
SEED_RETRIES = 3


@dataclass
class Synthesis:
    """What :func:`synthesize` made: the scene (also written as ``scene.json``), the rendered images and the
    seconds each stage took."""

    scene: "bestpick.Scene"
    left: np.ndarray
    right: np.ndarray
    depth: Optional[np.ndarray]  # the depth sensor's map, metres, 0 = no depth (None when not rendered)
    true_depth: np.ndarray  # the exact depth of the left camera, metres
    instance: np.ndarray  # -1 nothing, -2 the bin or its table, i = part i
    visible_fractions: np.ndarray
    timings: dict = field(default_factory=dict)
    render_scene: Optional["bestpick.RenderScene"] = None  # what was rendered: the parts, the bin and its table


def _random_rotation(rng, sigma):
    """A rotation by a random rotation vector with independent N(0, sigma²) components (radians)."""
    v = rng.normal(0.0, sigma, 3) if sigma > 0 else np.zeros(3)
    angle = np.linalg.norm(v)
    if angle == 0:
        return np.eye(3)
    k = v / angle
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def choose_candidates(fractions, k, camera_from_parts, seed, sigma_translation=0.0, sigma_rotation=0.0):
    """The k most visible parts (ties by index), each with its camera-frame pose perturbed by pose-estimation noise:
    N(0, sigma_translation²) per axis (metres) and a rotation by N(0, sigma_rotation²) per rotation-vector component
    (radians), both in the part frame. Returns [bestpick.SceneCandidate]."""
    if k < 0:
        raise bestpick.InputError(f"candidates: expected a number >= 0, got {k}")
    if sigma_translation < 0 or sigma_rotation < 0:
        raise bestpick.InputError("pose noise: expected sigmas >= 0")
    order = sorted(range(len(fractions)), key=lambda i: (-fractions[i], i))
    chosen = [i for i in order if fractions[i] > 0][:k]
    if len(chosen) < k:
        raise bestpick.InputError(f"candidates: asked for {k}, but only {len(chosen)} parts are visible to the camera")
    rng = np.random.default_rng([seed, 1])  # its own stream: the noise does not change the pile
    candidates = []
    for rank, part in enumerate(chosen):
        noise = np.eye(4)
        noise[:3, :3] = _random_rotation(rng, sigma_rotation)
        noise[:3, 3] = rng.normal(0.0, sigma_translation, 3) if sigma_translation > 0 else 0.0
        pose = camera_from_parts[part] @ noise
        candidates.append(bestpick.SceneCandidate(rank, pose, part_index=part, visible_fraction=float(fractions[part])))
    return candidates


def table_mesh(bin, margin=0.3):
    """The table the bin stands on: a 2 cm slab reaching `margin` metres beyond the bin on every side, its top at the
    bin's bottom, bin frame. Real cells have one, and it gives the camera texture around the bin."""
    hx = 0.5 * bin.inner_x + bin.wall_thickness + margin
    hy = 0.5 * bin.inner_y + bin.wall_thickness + margin
    top, bottom = -bin.floor_thickness, -bin.floor_thickness - 0.02
    corners = np.array([[x, y, z] for z in (bottom, top) for y in (-hy, hy) for x in (-hx, hx)], dtype=float)
    # Corner index bits: x, y, z; outward triangles.
    faces = np.array(
        [
            [0, 2, 3],
            [0, 3, 1],
            [4, 5, 7],
            [4, 7, 6],
            [0, 1, 5],
            [0, 5, 4],
            [2, 6, 7],
            [2, 7, 3],
            [0, 4, 6],
            [0, 6, 2],
            [1, 3, 7],
            [1, 7, 5],
        ],
        dtype=np.int32,
    )
    return bestpick.Mesh(corners, faces)


def _versions():
    """The versions that decide the pile: the same ones give the same files."""
    from importlib import metadata

    versions = {"bestpick": bestpick.__version__}
    for name in ("mujoco", "coacd", "numpy"):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def _relative(path, start):
    try:
        return os.path.relpath(path, start)
    except ValueError:  # another drive
        return str(path)


def synthesize(
    part,
    out_dir,
    parts=13,
    candidates=3,
    seed=7,
    unit="m",
    bin=None,
    height=1.0,
    sigma_translation=0.0,
    sigma_rotation=0.0,
    cache_dir=None,
    command=None,
    log=None,
    progress=None,
    max_settle_time=None,
):
    """Drops `parts` copies of the part into the bin, renders the default stereo head's view and a depth sensor's,
    picks the `candidates` most visible parts, and writes left.png, right.png, depth.png, calib.yml and scene.json
    into `out_dir`. The same arguments give the same files. A pile that does not come to rest inside the bin
    (:func:`bestpick.sim.drop_pile` raises :class:`bestpick.sim.UnsettledError`) is dropped again with the next
    seeds, up to :data:`SEED_RETRIES` more; the scene's generator then records the seed used as ``pile_seed`` (which
    also draws the pose noise, so that ``seed=pile_seed`` gives the same files), and when none settles
    :class:`bestpick.InputError` says so in one line and nothing is written. `max_settle_time`: the simulated
    seconds a drop may take to come to rest (default drop_pile's). `progress`, a handler like that of
    :func:`bestpick.set_progress_handler`, is told of the simulation part by part and of the rendering. Returns a
    :class:`Synthesis`."""
    from bestpick import sim

    if isinstance(parts, bool) or not isinstance(parts, (int, np.integer)) or parts < 1:
        raise bestpick.InputError(f"parts: expected a number of parts >= 1, got {parts!r}")
    if isinstance(candidates, bool) or not isinstance(candidates, (int, np.integer)) or not 0 <= candidates <= parts:
        raise bestpick.InputError(f"candidates: expected a number in 0..{parts}, got {candidates!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise bestpick.InputError(f"seed: expected an integer >= 0, got {seed!r}")
    if not (height > 0 and np.isfinite(height)):
        raise bestpick.InputError(f"camera height: expected a positive number of metres, got {height}")
    bin = bin if bin is not None else bestpick.Bin()
    bin.validate()
    part_path = Path(part)
    mesh = bestpick.Mesh.load(str(part_path), unit=unit)
    out = output_folder(out_dir, create=False)  # made once the pile is there: a failed pile leaves no folder
    timings = {}
    say = log or (lambda message: None)

    start = time.perf_counter()
    settle = {} if max_settle_time is None else {"max_settle_time": max_settle_time}
    pile, tried = None, []
    # The given seed, then the next ones (wrapping at the CLI's largest seed): whether a pile comes to rest is a
    # matter of its random drops, and another seed is another pile of the same parts in the same bin.
    for pile_seed in [int(seed)] + [(int(seed) + i) % 2**32 for i in range(1, SEED_RETRIES + 1)]:
        try:
            pile = sim.drop_pile(mesh, parts, pile_seed, bin=bin, cache_dir=cache_dir, progress=progress, **settle)
            break
        except sim.UnsettledError as e:
            tried.append(pile_seed)
            problem = f"part {e.part} of {parts}: {e.reason}"
            say(f"simulate: seed {pile_seed} did not come to rest ({problem})")
    seeds = f"seed{'s' if len(tried) > 1 else ''} {', '.join(map(str, tried))}"
    if pile is None:
        raise bestpick.InputError(
            f"synth: {parts} parts of {part} did not come to rest inside the bin with {seeds} (with seed {tried[-1]}, "
            f"{problem}); try fewer parts (--parts) or a larger bin (--bin)"
        )
    timings["simulate"] = time.perf_counter() - start
    retried = f" with seed {pile_seed} ({seeds} did not)" if tried else ""
    say(f"simulate: {parts} parts dropped and at rest in {timings['simulate']:.1f} s{retried}")

    generator = {
        "command": command or "bestpick.synth.synthesize",
        "seed": int(seed),
        "parts": int(parts),
        "candidates": int(candidates),
        "camera_height": float(height),
        "pose_noise": {"sigma_translation": float(sigma_translation), "sigma_rotation": float(sigma_rotation)},
        "versions": _versions(),
    }
    if tried:  # only then, so that a scene dropped at the first try keeps its old generator
        generator["pile_seed"] = int(pile_seed)
    out = output_folder(out)
    synthesis = render_pile(
        mesh,
        pile.world_from_parts,
        out,
        _relative(part_path.resolve(), out.resolve()),
        candidates=candidates,
        seed=pile_seed,
        unit=unit,
        bin=bin,
        height=height,
        sigma_translation=sigma_translation,
        sigma_rotation=sigma_rotation,
        generator=generator,
        log=say,
        progress=progress,
    )
    synthesis.timings = {**timings, **synthesis.timings}
    return synthesis


def render_pile(
    mesh,
    world_from_parts,
    out,
    part_path,
    candidates,
    seed,
    unit="m",
    bin=None,
    height=1.0,
    sigma_translation=0.0,
    sigma_rotation=0.0,
    depth_sensor=True,
    generator=None,
    log=None,
    progress=None,
):
    """The scene of a pile already dropped, as :func:`synthesize` writes it: the default stereo head `height` above
    the bin's floor, the rendered active-stereo pair (and a depth sensor's map with `depth_sensor`), the
    `candidates` most visible parts (their poses noisy by the sigmas), and left.png, right.png (depth.png),
    calib.yml and scene.json written into the folder `out`, all or none. `part_path` is the scene's part path as
    written. `progress`: a handler like that of :func:`bestpick.set_progress_handler`, told of the rendering.
    Returns a :class:`Synthesis`."""
    say = log or (lambda message: None)
    report = progress or (lambda stage, done, total: None)
    out = Path(out)
    timings = {}
    parts = len(world_from_parts)
    start = time.perf_counter()
    floor_centre = bin.world_from_bin[:3, 3]
    camera = bestpick.StereoCamera.looking_down(floor_centre, height)
    render_scene = bestpick.RenderScene.from_parts(mesh, world_from_parts, bin)
    table = render_scene.add_mesh(table_mesh(bin))
    render_scene.add_instance(table, bin.world_from_bin, bestpick.BIN_ID)  # the cell's fixed structure
    report("render", 0, 3)
    stereo = bestpick.render(render_scene, camera, mode="stereo")
    report("render", 1, 3)
    sensor = bestpick.render(render_scene, camera, mode="depth_sensor")["depth"] if depth_sensor else None
    report("render", 2, 3)
    fractions = np.asarray(bestpick.visible_fractions(render_scene, camera, list(range(parts))))
    report("render", 3, 3)
    timings["render"] = time.perf_counter() - start
    say(f"render:   stereo pair, {'depth sensor ' if depth_sensor else ''}and visibility in {timings['render']:.2f} s")

    start = time.perf_counter()
    camera_from_world = np.linalg.inv(camera.world_from_left)
    camera_from_parts = [camera_from_world @ pose for pose in world_from_parts]
    chosen = choose_candidates(fractions, candidates, camera_from_parts, seed, sigma_translation, sigma_rotation)

    scene = bestpick.Scene()
    scene.part_path = str(part_path)
    scene.part_unit = unit
    scene.camera = camera
    scene.left_path, scene.right_path = "left.png", "right.png"
    scene.calibration_path = "calib.yml"
    if depth_sensor:
        scene.depth_path = "depth.png"
        scene.depth_metres_per_count = DEPTH_METRES_PER_COUNT
    scene.bin = bin
    scene.world_from_parts = list(world_from_parts)
    scene.candidates = chosen
    scene.generator_json = json.dumps(generator or {"command": "bestpick.synth.render_pile", "seed": int(seed)})

    with StagedOutputs() as outputs:  # every file or none
        bestpick.write_png(stereo["left"], str(outputs.path(out / "left.png")))
        bestpick.write_png(stereo["right"], str(outputs.path(out / "right.png")))
        if depth_sensor:
            bestpick.write_png(
                bestpick.depth_to_counts(sensor, DEPTH_METRES_PER_COUNT), str(outputs.path(out / "depth.png"))
            )
        bestpick.save_stereo_calibration(camera, str(outputs.path(out / "calib.yml")))
        scene.save(str(outputs.path(out / "scene.json")))
    scene.directory = str(out)
    timings["write"] = time.perf_counter() - start
    say(f"write:    {len(chosen)} candidates, {5 if depth_sensor else 4} files in {timings['write']:.2f} s")
    return Synthesis(
        scene,
        stereo["left"],
        stereo["right"],
        sensor,
        stereo["depth"],
        stereo["instance"],
        fractions,
        timings,
        render_scene,
    )
