"""Simulated piles (MuJoCo, :func:`bestpick.sim.drop_pile`), cached by everything that decides them."""

import concurrent.futures
import hashlib
import json
import multiprocessing
import os
import sys
import time
from pathlib import Path

import numpy as np

import bestpick
from bestpick._outputs import atomic_path


def pile_cache_dir():
    """Where dropped piles are cached: ``$BESTPICK_CACHE_DIR/piles`` or ``~/.cache/bestpick/piles``."""
    from bestpick import sim

    return sim.default_cache_dir().parent / "piles"


def _pile_key(mesh, n, seed, bin, drop_area=None):
    """A hash of what decides a dropped pile: the mesh, the number of parts, the seed, the bin (and the drop area
    when it is not the bin's floor), the simulation's source and the versions of MuJoCo and CoACD."""
    from importlib import metadata

    from bestpick import sim

    versions = {}
    for name in ("mujoco", "coacd"):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    what = {
        "mesh": bestpick.content_hash(mesh),
        "n": int(n),
        "seed": int(seed),
        "bin": [
            bin.inner_x,
            bin.inner_y,
            bin.wall_height,
            bin.wall_thickness,
            bin.floor_thickness,
            np.asarray(bin.world_from_bin).round(12).tolist(),
        ],
        "sim": hashlib.sha256(Path(sim.__file__).read_bytes()).hexdigest(),
        "versions": versions,
    }
    if drop_area is not None:
        what["drop_area"] = [float(v) for v in drop_area]
    text = json.dumps(what, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def _save_npz_atomic(path, **arrays):
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as temporary, open(temporary, "wb") as f:
        np.savez(f, **arrays)


def _cache_path(mesh, n, seed, bin, cache_dir, drop_area=None):
    cache = Path(cache_dir) if cache_dir is not None else pile_cache_dir()
    return cache / f"pile_{n}_{seed}_{_pile_key(mesh, n, seed, bin, drop_area)}.npz"


def _read_cached(path):
    """(world_from_parts, seconds) of a cached pile, raises bestpick.Error for a cached failure, None when the
    cache has no (readable) entry."""
    try:
        with np.load(path) as z:
            if "error" in z.files:
                raise bestpick.Error(str(z["error"]))
            return np.array(z["world_from_parts"]), float(z["seconds"])
    except (FileNotFoundError, OSError, KeyError, ValueError):
        return None


def simulated_pile(mesh, n, seed, bin, cache_dir=None, drop_area=None):
    """``n`` parts dropped one at a time (:func:`bestpick.sim.drop_pile`, seed ``seed``, over ``drop_area`` when
    given): (world_from_parts n x 4 x 4 in drop order, seconds the simulation took, whether it came from the cache).
    Cached by :func:`_pile_key`, a failed drop too (its :class:`bestpick.Error` is raised again from the cache). Each
    entry is written atomically when its pile is done, so an interrupted run keeps every pile it finished."""
    from bestpick import sim

    path = _cache_path(mesh, n, seed, bin, cache_dir, drop_area)
    cached = _read_cached(path)
    if cached is not None:
        return cached[0], cached[1], True
    start = time.perf_counter()
    try:
        pile = sim.drop_pile(mesh, n, seed, bin=bin, drop_area=drop_area)
    except bestpick.InputError:
        raise
    except bestpick.Error as e:
        _save_npz_atomic(path, error=np.array(str(e)), seconds=np.array(time.perf_counter() - start))
        raise
    poses = np.asarray(pile.world_from_parts, dtype=np.float64)
    _save_npz_atomic(path, world_from_parts=poses, seconds=np.array(pile.simulation_seconds))
    return poses, float(pile.simulation_seconds), False


def _bin_fields(bin):
    return (
        bin.inner_x,
        bin.inner_y,
        bin.wall_height,
        bin.wall_thickness,
        bin.floor_thickness,
        np.asarray(bin.world_from_bin, dtype=np.float64),
    )


def _drop_in_worker(vertices, faces, n, seed, bin_fields, cache_dir, drop_area):
    """One pile in a worker process (spawned: a fresh interpreter, no OpenMP state inherited): the mesh and the bin
    rebuilt from their fields (the same content hash, so the same cache entry), the pile dropped and cached."""
    mesh = bestpick.Mesh(vertices=vertices, faces=faces)
    bin = bestpick.Bin(*bin_fields)
    try:
        simulated_pile(mesh, n, seed, bin, cache_dir, drop_area)
    except bestpick.InputError:
        raise
    except bestpick.Error:
        pass  # cached as a failure; the caller reads it from the cache
    return seed


def _drop_task(vertices, faces, n, seed, bin_fields, drop_area):
    """One pile as an engine's task (:mod:`bestpick.catalog.engine`; on Ray, a worker that shares no file system
    with this process): dropped there and returned with the code that decided it, for the caller to cache."""
    from bestpick import sim
    from bestpick.catalog.tasks import code_version

    mesh = bestpick.Mesh(vertices=vertices, faces=faces)
    start = time.perf_counter()
    outcome = {"code": code_version("pile")}
    try:
        pile = sim.drop_pile(mesh, n, seed, bin=bestpick.Bin(*bin_fields), drop_area=drop_area)
    except bestpick.InputError as e:
        outcome["input_error"] = str(e)
    except bestpick.Error as e:
        outcome.update(error=str(e), seconds=time.perf_counter() - start)
    else:
        outcome.update(
            world_from_parts=np.asarray(pile.world_from_parts, dtype=np.float64), seconds=float(pile.simulation_seconds)
        )
    return outcome


def _simulate_on(engine, mesh, bin, missing, parts, cache_dir, drop_area, report=None):
    """The piles of the seeds `missing` as tasks of `engine`, each written to the cache as it comes back (an
    interrupted run keeps the piles that came back) and counted to `report`(done, total)."""
    report = report or (lambda done, total: None)
    from bestpick.catalog.engine import EngineError
    from bestpick.catalog.tasks import code_version

    vertices, faces = np.array(mesh.vertices), np.array(mesh.faces)
    mesh_handles = (engine.put(vertices), engine.put(faces))
    handles = {
        engine.submit(_drop_task, *mesh_handles, parts, seed, _bin_fields(bin), drop_area): seed for seed in missing
    }
    try:
        while handles:
            for handle in engine.wait(list(handles), timeout=1.0):
                seed = handles.pop(handle)
                try:
                    outcome = engine.result(handle)
                except EngineError as e:
                    raise bestpick.Error(f"pile of seed {seed}: the engine lost the task: {e}") from None
                if outcome["code"] != code_version("pile"):
                    raise bestpick.InputError(
                        f"pile of seed {seed}: the worker's simulation ({outcome['code']}) is not this process's "
                        f"({code_version('pile')}): install the same bestpick and bestpick[sim] on every node"
                    )
                if "input_error" in outcome:
                    raise bestpick.InputError(outcome["input_error"])
                path = _cache_path(mesh, parts, seed, bin, cache_dir, drop_area)
                if "error" in outcome:
                    _save_npz_atomic(path, error=np.array(outcome["error"]), seconds=np.array(outcome["seconds"]))
                else:
                    _save_npz_atomic(
                        path, world_from_parts=outcome["world_from_parts"], seconds=np.array(outcome["seconds"])
                    )
                report(len(missing) - len(handles), len(missing))
    except BaseException:
        engine.cancel(list(handles))
        raise


def default_workers():
    """The number of processes the piles are dropped in by default: one per core."""
    return max(1, os.cpu_count() or 1)


def simulate_piles(mesh, bin, seeds, parts, cache_dir=None, workers=None, drop_area=None, engine=None, progress=None):
    """Drops into the cache every pile of `seeds` (`parts` copies of `mesh` each) that is not there yet, in
    parallel over `workers` processes (default :func:`default_workers`; 1: here, one after the other), or as tasks
    of `engine` (a :class:`bestpick.catalog.RayEngine`: one task per pile on a local Ray instance or a cluster,
    each pile written to the cache here as it comes back). A pile is decided by its seed alone, never by the worker,
    the engine or the order, so the cache holds the same piles either way. ``progress(done, total)``, when given, is
    told of each pile dropped. Returns the seeds it dropped now (the others were cached)."""
    from bestpick import sim

    workers = default_workers() if workers is None else workers
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise bestpick.InputError(f"workers: expected an integer >= 1, got {workers!r}")
    missing = [
        int(s) for s in seeds if _read_cached_or_failure(_cache_path(mesh, parts, s, bin, cache_dir, drop_area)) is None
    ]
    if not missing:
        return []
    report = progress or (lambda done, total: None)
    report(0, len(missing))
    if engine is not None:
        sim.convex_decomposition(mesh)  # into this machine's cache once, before its workers read it
        _simulate_on(engine.start(), mesh, bin, missing, parts, cache_dir, drop_area, report)
        return missing
    # A spawned worker imports the parent's main module again; one read from stdin (`python - < script`) has no
    # file to import, so its piles are dropped here, one after the other (the same piles).
    main_file = getattr(sys.modules.get("__main__"), "__file__", None)
    if main_file is not None and not os.path.isfile(main_file):
        workers = 1
    if workers == 1 or len(missing) == 1:
        for i, seed in enumerate(missing):
            try:
                simulated_pile(mesh, parts, seed, bin, cache_dir, drop_area)
            except bestpick.InputError:
                raise
            except bestpick.Error:
                pass
            report(i + 1, len(missing))
        return missing
    sim.convex_decomposition(mesh)  # once, into its cache, before the workers read it
    vertices, faces = np.array(mesh.vertices), np.array(mesh.faces)
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(
        max_workers=min(int(workers), len(missing)), mp_context=context
    ) as pool:
        futures = [
            pool.submit(
                _drop_in_worker,
                vertices,
                faces,
                parts,
                seed,
                _bin_fields(bin),
                None if cache_dir is None else str(cache_dir),
                drop_area,
            )
            for seed in missing
        ]
        for i, future in enumerate(concurrent.futures.as_completed(futures)):
            future.result()  # an InputError or a crash in a worker ends the run here
            report(i + 1, len(missing))
    return missing


def _read_cached_or_failure(path):
    try:
        return _read_cached(path)
    except bestpick.Error:
        return True  # a cached failure is a finished pile too


def dropped_piles(
    mesh,
    bin,
    count,
    parts,
    base_seed,
    what,
    cache_dir=None,
    failures=None,
    workers=1,
    drop_area=None,
    engine=None,
    progress=None,
):
    """`count` piles of `parts` copies of `mesh` that dropped without error (seeds base_seed, base_seed + 1, ...; a
    failed drop takes the next seed and is appended to `failures`): [(seed, world_from_parts, seconds, cached)].
    The seeds still needed are dropped first, in parallel over `workers` processes or as tasks of `engine`
    (:func:`simulate_piles`), then the piles are yielded one at a time in seed order (the caller works on one while
    the progress bar moves; ``progress(done, total)`` is told of the drops); the piles are the same for any number
    of workers and on any engine."""
    k = 0
    made = 0
    while made < count:
        batch = [base_seed + k + i for i in range(count - made)]
        dropped_now = set(simulate_piles(mesh, bin, batch, parts, cache_dir, workers, drop_area, engine, progress))
        for seed in batch:
            if k >= 2 * count + 10:
                raise bestpick.Error(f"{what}: only {made} of {count} piles dropped without error in {k} tries")
            k += 1
            try:
                poses, seconds, _ = simulated_pile(mesh, parts, seed, bin, cache_dir, drop_area)
            except bestpick.InputError:
                raise
            except bestpick.Error as e:
                if failures is not None:
                    failures.append({"experiment": what, "seed": seed, "error": str(e)})
                continue
            made += 1
            yield seed, poses, seconds, seed not in dropped_now


def _piles(ctx, count, parts, base_seed, what, bin=None, drop_area=None):
    """:func:`dropped_piles` of the context's part and bin (or `bin` over `drop_area`), failures listed in
    ctx.failures, dropped over ctx.workers processes or as tasks of ctx.engine (``--cluster``), each drop counted
    on the run's bar."""
    return dropped_piles(
        ctx.part,
        ctx.bin if bin is None else bin,
        count,
        parts,
        base_seed,
        what,
        ctx.cache_dir,
        ctx.failures,
        ctx.workers,
        drop_area,
        ctx.engine,
        ctx.progress(f"drop piles ({what})"),
    )
