"""The experiments' sweeps as tasks of an engine (``bestpick experiment --cluster``, :mod:`bestpick.catalog.engine`):
the μ funnel's grasp sets, and the planning on every simulated and stereo pile. Without an engine they run here, one
after the other, on the run's own context.

A task carries only its item (a μ, a pile's poses). The worker builds the experiment's context once per process
from the data bestpick ships: the demo con-rod, its wire-frame, the default gripper, {G_FULL} and {N}
(:func:`bestpick.experiments.config._prepare`, seconds). That context is the driver's, bit for bit, because results
never depend on the number of threads; every result carries the fingerprint of the worker's {G_FULL}, and the driver
refuses one that differs from its own (another bestpick on that node)."""

import hashlib
from dataclasses import asdict

import numpy as np

import bestpick

#: This process's context as a worker: (key, context); one at a time (a worker serves one run).
_WORKER = {}


def fingerprint(grasp_set):
    """A short hash of a grasp set's poses and ratings: equal sets, equal fingerprints."""
    digest = hashlib.sha256()
    for values in (grasp_set.poses, grasp_set.q, grasp_set.r, grasp_set.Q):
        digest.update(np.ascontiguousarray(np.asarray(values, dtype=np.float64)).tobytes())
    return digest.hexdigest()[:16]


def context_fingerprint(ctx):
    """The fingerprint of the context's {G_FULL}, computed once."""
    if "fingerprint" not in ctx.memo:
        ctx.memo["fingerprint"] = fingerprint(ctx.grasps)
    return ctx.memo["fingerprint"]


def _worker_context(spec, sets):
    """This process's context for the run `spec`: the part, wire-frame and gripper, and with `sets` {G_FULL} and
    {N} (prepared when a task first needs them)."""
    from .config import Context, Sizes, _prepare, prepare_sets

    key = (spec["mu"], spec["seed"], tuple(sorted(spec["sizes"].items())))
    if _WORKER.get("key") != key:
        ctx = Context(
            sizes=Sizes(**spec["sizes"]),
            seed=spec["seed"],
            output=None,
            outputs=None,
            cache_dir=None,
            log=lambda *args: None,
            mu=spec["mu"],
        )
        _prepare(ctx, sets=False)
        _WORKER.clear()
        _WORKER.update(key=key, ctx=ctx)
    ctx = _WORKER["ctx"]
    if sets and ctx.grasps is None:
        prepare_sets(ctx)
    return ctx


def _task(function, spec, threads, *item):
    """One item of a sweep in a worker: `function`(context, *item) on the worker's context. A function marked
    ``needs_sets = False`` does not use {G_FULL} or {N}: its worker need not generate them (nor fingerprint them)."""
    if threads:
        bestpick.set_num_threads(int(threads))
    sets = getattr(function, "needs_sets", True)
    ctx = _worker_context(spec, sets)
    return {"fingerprint": context_fingerprint(ctx) if sets else None, "result": function(ctx, *item)}


def run_tasks(ctx, function, items):
    """Yields `function`(ctx, *item) for every item of `items` (an iterable, read as it comes), in their order:
    here, one after the other, when the run has no engine; else as tasks of ctx.engine, each submitted as its item
    comes and run on a worker's own context. `function` is a module-level function (a worker imports it)."""
    if ctx.engine is None:
        for item in items:
            yield function(ctx, *item)
        return
    from bestpick.catalog.engine import EngineError

    engine = ctx.engine.start()
    spec = {"mu": float(ctx.mu), "seed": int(ctx.seed), "sizes": asdict(ctx.sizes)}
    expected = context_fingerprint(ctx)
    handles, done = {}, {}
    submitted = next_index = 0

    def collect(timeout):
        for handle in engine.wait(list(handles), timeout=timeout):
            index = handles.pop(handle)
            try:
                outcome = engine.result(handle)
            except EngineError as e:
                raise bestpick.Error(f"{function.__name__}, item {index + 1}: the engine lost the task: {e}") from None
            if outcome["fingerprint"] not in (None, expected):
                raise bestpick.InputError(
                    f"{function.__name__}: a worker's grasp set ({outcome['fingerprint']}) is not this process's "
                    f"({expected}): install the same bestpick on every node"
                )
            done[index] = outcome["result"]

    try:
        for item in items:
            handles[engine.submit(_task, function, spec, engine.task_threads, *item)] = submitted
            submitted += 1
            collect(0)
            while next_index in done:
                yield done.pop(next_index)
                next_index += 1
        while next_index < submitted:
            if next_index not in done:
                collect(1.0)
            while next_index in done:
                yield done.pop(next_index)
                next_index += 1
    except BaseException:
        engine.cancel(list(handles))
        raise
