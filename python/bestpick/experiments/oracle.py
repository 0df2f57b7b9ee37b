"""Beyond the paper: the planner against a perfect-perception oracle. Synthetic piles of the zoo's sheet-metal
brackets and of the demo con-rod, seen by a 2064 x 1544 depth sensor and by the 640 x 480 stereo head, planned twice:

- on the **measured** pile, as a cell plans it: the pile model of the sensor's map, the candidates (the parts at
  least half visible, at their true poses) as instances;
- on the **oracle** pile: the same measured map with every true part's pixels removed (the fill makes up what lies
  under them from the measured background) and every true part an exact instance, with the bin.

Per part and sensor: the candidates with a clear pick on each, their clear picks, and the false clears, picks planned
on the measured pile whose level-1 gripper meets a true part at its true pose or the bin. Both sweep the whole robust
set (eta None), so that the comparison is one of the pile models, not of eta."""

import time

import numpy as np

import bestpick

from .piles import dropped_piles

#: The parts of the oracle benchmark: the zoo's T- and L-bracket (thin parts, where the measured surface costs most)
#: and the demo con-rod.
PARTS = ("t-bracket", "l-bracket", "con-rod")
#: The depth sensor: 2064 x 1544 pixels, fx = fy = 2600 px (a 3 MP structured-light camera), at the stereo head's pose.
DEPTH_CAMERA = (2064, 1544, 2600.0, 2600.0, 1031.5, 771.5)
SENSORS = ("depth", "stereo")
#: A part is a candidate when at least this share of it is visible (the vision system finds it).
MIN_VISIBLE = 0.5
#: Pile k of part i is dropped with seed + ORACLE_SEED_OFFSET + 1000 i + k.
ORACLE_SEED_OFFSET = 20000
#: The goals: the measured pile finds a clear pick on this share of the candidates the oracle finds one on, with at
#: most this share of its picks false clears.
GOAL_RECALL = 0.90
GOAL_FALSE_CLEARS = 0.01


def check_parts(names, bin=None):
    """The oracle's part names, each a zoo part (bestpick example-part --list) or "con-rod" that fits the bin.
    Raises InputError naming the option otherwise."""
    bin = bin or bestpick.Bin()
    known = tuple(bestpick.example_part_names()) + ("con-rod",)
    names = tuple(names)
    if not names:
        raise bestpick.InputError("--oracle-parts: expected at least one part")
    for name in names:
        if name not in known:
            raise bestpick.InputError(
                f"--oracle-parts: {name!r} is no part the renderer can drop: expected one of {', '.join(known)}"
            )
        extents = np.ptp(np.asarray(_mesh(name).vertices), axis=0)
        if max(extents) > min(bin.inner_x, bin.inner_y):
            raise bestpick.InputError(
                f"--oracle-parts: {name} is {1000 * max(extents):.0f} mm across, too large to "
                f"drop into the {1000 * bin.inner_x:.0f} x {1000 * bin.inner_y:.0f} mm bin"
            )
    return names


def _mesh(name):
    if name == "con-rod":
        return bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
    return bestpick.example_part(name)


def _part(ctx, name):
    """(mesh, part model, grasp set) of a part: the context's own for the con-rod, else the zoo part with its grasp
    set generated at the run's μ on the wire-frame chosen from its shape, with pad contacts (what `bestpick
    generate` does: the gripper may then stop short of what a plate lies on)."""
    key = f"oracle part {name}"
    if key not in ctx.memo:
        if name == "con-rod":
            ctx.memo[key] = (ctx.part, ctx.part_model, ctx.grasps)
        else:
            mesh = _mesh(name)
            grasps = bestpick.generate_grasps(
                part=mesh, wireframe=None, gripper=ctx.gripper, mu=float(ctx.mu), contact_model="pad"
            )
            ctx.memo[key] = (mesh, bestpick.PartModel(mesh), grasps)
    return ctx.memo[key]


def _cameras(bin):
    """The stereo head 1 m above the floor's centre and the depth sensor at its pose."""
    stereo = bestpick.StereoCamera.looking_down(np.asarray(bin.world_from_bin)[:3, 3], 1.0)
    width, height, fx, fy, cx, cy = DEPTH_CAMERA
    depth = bestpick.StereoCamera(
        intrinsics=bestpick.PinholeCamera(width, height, fx, fy, cx, cy),
        baseline=stereo.baseline,
        world_from_left=np.asarray(stereo.world_from_left),
    )
    return {"stereo": stereo, "depth": depth}


def _measured_pile(sensor, render_scene, camera, candidates, model, bin):
    """The pile model a cell builds from the sensor's view of the pile, the candidates as instances."""
    if sensor == "depth":
        depth = bestpick.render(render_scene, camera, mode="depth_sensor")["depth"]
        return bestpick.PileModel.from_depth(
            depth, camera.intrinsics.K, candidates, model, bin, world_from_camera=np.asarray(camera.world_from_left)
        )
    view = bestpick.render(render_scene, camera, mode="stereo")
    parameters = bestpick.SgbmParameters()
    disparity = bestpick.compute_disparity(view["left"], view["right"], parameters)
    return bestpick.PileModel.from_disparity(disparity, camera, parameters.min_disparity, candidates, model, bin)


def _oracle_pile(measured, render_scene, camera, camera_from_parts, model, bin):
    """The measured grid with every true part's cells removed, every true part an exact instance, the bin."""
    grid = bestpick.StereoCamera(
        intrinsics=measured.surface_camera, baseline=camera.baseline, world_from_left=np.asarray(camera.world_from_left)
    )
    instance = np.asarray(bestpick.render(render_scene, grid, mode="depth")["instance"])
    depth = np.array(measured.measured_depth, dtype=np.float32)
    depth[instance >= 0] = 0  # the parts' cells: left to the fill, from the background around them
    return bestpick.PileModel.from_depth(
        depth,
        grid.intrinsics.K,
        camera_from_parts,
        model,
        bin,
        world_from_camera=np.asarray(camera.world_from_left),
        options=bestpick.PileOptions(downsample=1),
    )


def _false_clears(picks, truth, gripper, world_from_camera):
    """How many picks' level-1 gripper meets a true part at its true pose, or the bin (the truth pile, world frame)."""
    bodies = gripper.bodies(clearance=1)
    poses = np.asarray(world_from_camera) @ np.asarray(picks["camera_from_gripper"])
    hits = np.zeros(len(poses), dtype=bool)
    for _, size, gripper_from_body in bodies:
        if len(poses):
            hits |= np.asarray(truth.collides(np.asarray(size), poses @ np.asarray(gripper_from_body)))
    return int(hits.sum())


def _blocker(picks, c):
    """What stopped most of candidate c's grasps: "surface", "bin", "instances", "filters" or "" (it has a pick)."""
    if picks["clear_per_candidate"][c] > 0:
        return ""
    blocked = picks["blocked_per_candidate"][c]
    counts = {"surface": blocked["surface"], "bin": blocked["bin"], "instances": sum(blocked["instances"].values())}
    return max(counts, key=counts.get) if any(counts.values()) else "filters"


def oracle_pile(ctx, name, seed, world_from_parts):
    """One pile of part `name`, both sensors: per sensor, the candidates and their clear picks on the measured and
    the oracle pile, the false clears, and what blocked the candidates the measured pile lost."""
    mesh, model, grasps = _part(ctx, name)
    bin = ctx.bin
    render_scene = bestpick.RenderScene.from_parts(mesh, world_from_parts, bin)
    from bestpick.synth import table_mesh

    table = render_scene.add_mesh(table_mesh(bin))
    render_scene.add_instance(table, bin.world_from_bin, bestpick.BIN_ID)
    truth = bestpick.PileModel.from_parts(model, world_from_parts, bin)
    rows = {}
    for sensor, camera in _cameras(bin).items():
        start = time.perf_counter()
        camera_from_world = np.linalg.inv(np.asarray(camera.world_from_left))
        camera_from_parts = np.array([camera_from_world @ pose for pose in world_from_parts])
        fractions = np.asarray(bestpick.visible_fractions(render_scene, camera, list(range(len(world_from_parts)))))
        chosen = [int(i) for i in np.flatnonzero(fractions >= MIN_VISIBLE)]
        row = {"candidates": chosen, "visible": [float(fractions[i]) for i in chosen]}
        if not chosen:
            rows[sensor] = {
                **row,
                "measured": [],
                "oracle": [],
                "false_clears": 0,
                "planned": 0,
                "lost": [],
                "unpickable": [],
            }
            continue
        measured = _measured_pile(sensor, render_scene, camera, camera_from_parts[chosen], model, bin)
        on_measured = bestpick.plan_picks(grasps, measured, ctx.gripper, eta=None, clearance=list(ctx.sizes.clearance))
        oracle = _oracle_pile(measured, render_scene, camera, camera_from_parts, model, bin)
        on_oracle = bestpick.plan_picks(
            grasps, oracle, ctx.gripper, eta=None, clearance=list(ctx.sizes.clearance), candidates=chosen
        )
        measured_clear = [int(on_measured["clear_per_candidate"][k]) for k in range(len(chosen))]
        oracle_clear = [int(on_oracle["clear_per_candidate"][i]) for i in chosen]
        lost = [
            {"part": chosen[k], "blocked": _blocker(on_measured, k), "reason": on_measured["reason_per_candidate"][k]}
            for k in range(len(chosen))
            if measured_clear[k] == 0 and oracle_clear[k] > 0
        ]
        # What keeps even the oracle from a pick: the limit of this gripper on this part, not of the perception.
        unpickable = [
            {"part": i, "blocked": _blocker(on_oracle, i), "reason": on_oracle["reason_per_candidate"][i]}
            for i in chosen
            if on_oracle["clear_per_candidate"][i] == 0
        ]
        rows[sensor] = {
            **row,
            "unpickable": unpickable,
            "measured": measured_clear,
            "oracle": oracle_clear,
            "planned": len(on_measured["Q"]),
            "false_clears": _false_clears(on_measured, truth, ctx.gripper, camera.world_from_left),
            "lost": lost,
            "seconds": time.perf_counter() - start,
        }
    return {"seed": int(seed), **rows}


def summarize(piles):
    """Per sensor over the piles of one part: the candidates with a clear pick on each pile, the recall (measured
    among the oracle's), the clear picks, the false clears and their share, and what blocked the lost ones."""
    out = {}
    for sensor in SENSORS:
        rows = [p[sensor] for p in piles]
        measured = np.concatenate([r["measured"] for r in rows]).astype(int) if rows else np.zeros(0, int)
        oracle = np.concatenate([r["oracle"] for r in rows]).astype(int) if rows else np.zeros(0, int)
        both = int(((measured > 0) & (oracle > 0)).sum())
        planned = int(sum(r["planned"] for r in rows))
        false_clears = int(sum(r["false_clears"] for r in rows))
        blocked, unpickable = {}, {}
        for r in rows:
            for lost in r["lost"]:
                blocked[lost["blocked"]] = blocked.get(lost["blocked"], 0) + 1
            for none in r["unpickable"]:
                unpickable[none["blocked"]] = unpickable.get(none["blocked"], 0) + 1
        picked_by_oracle = int((oracle > 0).sum())
        out[sensor] = {
            "candidates": int(len(measured)),
            "with_pick_measured": int((measured > 0).sum()),
            "with_pick_oracle": picked_by_oracle,
            "with_pick_both": both,
            "recall": both / picked_by_oracle if picked_by_oracle else None,
            "clear_picks_measured": int(measured.sum()),
            "clear_picks_oracle": int(oracle.sum()),
            "planned": planned,
            "false_clears": false_clears,
            "false_clear_share": false_clears / planned if planned else 0.0,
            "lost_blocked_by": blocked,
            "oracle_unpickable_blocked_by": unpickable,
        }
        o = out[sensor]
        # No goal to meet where the oracle picks nothing: the measured pile cannot lose what it does not have.
        o["goal_met"] = (
            None
            if o["recall"] is None
            else bool(o["recall"] >= GOAL_RECALL and o["false_clear_share"] <= GOAL_FALSE_CLEARS)
        )
    return out


def run_oracle(ctx):
    """The oracle benchmark on ctx.sizes.oracle_piles piles of ctx.sizes.oracle_parts parts of each of
    ctx.sizes.oracle_part_names, dropped into the run's bin (cached like every pile)."""
    s = ctx.sizes
    names = check_parts(s.oracle_part_names, ctx.bin)
    out = {
        "sizes": {
            "piles": s.oracle_piles,
            "parts": s.oracle_parts,
            "min_visible": MIN_VISIBLE,
            "depth_camera": list(DEPTH_CAMERA),
            "eta": "all",
            "levels": list(s.clearance),
        },
        "goals": {"recall": GOAL_RECALL, "false_clear_share": GOAL_FALSE_CLEARS},
        "parts": {},
    }
    for i, name in enumerate(names):
        mesh, _, grasps = _part(ctx, name)
        progress = ctx.progress(f"oracle piles ({name})")
        progress(0, s.oracle_piles)
        piles = []
        generator = dropped_piles(
            mesh,
            ctx.bin,
            s.oracle_piles,
            s.oracle_parts,
            ctx.seed + ORACLE_SEED_OFFSET + 1000 * i,
            f"oracle-{name}",
            ctx.cache_dir,
            ctx.failures,
            ctx.workers,
            None,
            ctx.engine,
            ctx.progress(f"drop piles (oracle {name})"),
        )
        for k, (seed, poses, _, _) in enumerate(generator):
            piles.append(oracle_pile(ctx, name, seed, poses))
            progress(k + 1, s.oracle_piles)
        summary = summarize(piles)
        out["parts"][name] = {"grasps": len(grasps), "summary": summary, "piles": piles}
        for sensor in SENSORS:
            o = summary[sensor]
            recall = "-" if o["recall"] is None else f"{100 * o['recall']:.0f} %"
            ctx.log(
                f"oracle {name} ({sensor}): a clear pick on {o['with_pick_measured']} measured, "
                f"{o['with_pick_oracle']} oracle of {o['candidates']} candidates (recall {recall}); "
                f"{o['false_clears']} false clears of {o['planned']} picks"
            )
    return out
