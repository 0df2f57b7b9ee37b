"""A part catalogue: the grasp sets and the pickability of many parts with several grippers, as
independent tasks on Ray (a local instance or a cluster) or one after the other in this process, with the same
results either way::

    from bestpick.catalog import RayEngine, run_catalog
    result = run_catalog("parts/", "catalogue/", grippers=["wide.json"], options={"step": 0.006},
                         piles=2, engine=RayEngine(num_cpus=2))
    result.status, result.document["parts"][0]["pickability"], result.ran

Tasks (:mod:`bestpick.catalog.tasks`): one per part and gripper (the grasp set, its funnel, coverage and resting-pose
table), one per part and simulated pile (MuJoCo), and one per part, gripper and pile (the pile's candidates with a
clear grasp). The part meshes travel to the workers as bytes, the results come back to this process, which writes
every file: ``catalog.json`` and ``CATALOG.md`` (:mod:`bestpick.catalog.report`), the grasp set files
``grasps/PART/GRIPPER.json``, the thumbnails ``thumbnails/PART.png`` and ``timings.json`` (the only file that
differs between two runs on the same inputs). Each task's outcome is kept in ``tasks/`` under a hash of what decides
it (:mod:`bestpick.catalog.store`) as soon as it comes back: a rerun runs only the tasks whose part, gripper,
parameters or code changed, and an interrupted run loses only the tasks in flight. A failure (a bad mesh, no robust
grasps, a pile that did not drop) is a result: recorded with its error, the rest goes on, and the exit status says so
(:data:`report.EXIT_OK` 0, :data:`report.EXIT_INTERNAL` 1, :data:`report.EXIT_BAD_INPUT` 2,
:data:`report.EXIT_FAILED` 3)."""

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import bestpick
from bestpick._outputs import StagedOutputs, output_folder, write_text_atomic

from .engine import (
    CONNECT_TIMEOUT,
    INSTALL_HINT,
    EngineError,
    RayEngine,
    SequentialEngine,  # noqa: F401
    check_address,
    have_ray,
    make_engine,
)
from .inputs import (
    DEFAULT_OPTIONS,
    MESH_SUFFIXES,
    GripperSpec,
    Part,
    PileSettings,
    generation_options,  # noqa: F401
    read_grippers,
    read_parts,
)
from .report import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_INTERNAL,
    EXIT_OK,
    THUMBNAIL_VERSION,
    TaskProgress,  # noqa: F401
    catalog_document,
    draw_thumbnail,
    exit_status,
    markdown,
    part_entry,
    result_entry,
)
from .store import TaskStore, Views, grasp_file_text, task_key
from .tasks import PILE_CLEARANCE, code_version, run_task

__all__ = [
    "CatalogResult",
    "EXIT_BAD_INPUT",
    "EXIT_FAILED",
    "EXIT_INTERNAL",
    "EXIT_OK",
    "EngineError",
    "GripperSpec",
    "Part",
    "PileSettings",
    "RayEngine",
    "SequentialEngine",
    "check_address",
    "have_ray",
    "make_engine",
    "read_grippers",
    "read_parts",
    "run_catalog",
]


@dataclass
class _Task:
    kind: str
    key: str
    part: Part
    gripper: GripperSpec = None
    seed: int = None
    needs: tuple = ()  # the keys of the tasks whose results it takes (picks: the grasp set and the pile)
    outcome: dict = None
    kept: bool = False  # done before this run

    @property
    def label(self):
        return (self.kind, self.part.name, self.gripper.name if self.gripper else None, self.seed)


@dataclass
class CatalogResult:
    """What run_catalog did: the exit status (:func:`report.exit_status`), catalog.json's content, the output
    folder, the tasks run now as (kind, part, gripper, seed) (none on a rerun with nothing changed), how many were
    done before, the engine's description and the run's wall time."""

    status: int
    document: dict
    output: Path
    ran: list = field(default_factory=list)
    kept: int = 0
    engine: str = ""
    seconds: float = 0.0
    thumbnails: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)


def _pile_settings(piles):
    if piles is None:
        return PileSettings()
    if isinstance(piles, PileSettings):
        return piles.check()
    if isinstance(piles, dict):
        return PileSettings(**piles).check()
    return PileSettings(count=piles).check()


def _check_code(outcome, kind):
    """Refuses a worker whose code differs from this process's (its results would not be those the keys say)."""
    mine, theirs = code_version(kind), outcome.get("code") or {}
    if theirs != mine:
        differ = ", ".join(
            f"{name} {theirs.get(name)} there, {mine.get(name)} here"
            for name in sorted(mine)
            if theirs.get(name) != mine.get(name)
        )
        raise bestpick.InputError(
            f"the worker on {outcome.get('host')} runs other code than this process ({differ}): "
            "install the same bestpick wheel (and Ray) on every node of the cluster"
        )


def _plan(parts, grippers, options, piles):
    """Every task of the catalogue (one per distinct key) and the keys of each part's."""
    tasks, keys = {}, {}
    candidates = piles.candidate_indices
    for part in parts:
        for gripper in grippers:
            key = task_key(
                "grasps",
                {
                    "code": code_version("grasps"),
                    "part": part.hash,
                    "gripper": [gripper.hash, _text_hash(gripper.text)],
                    "options": options,
                },
            )
            keys[("grasps", part.name, gripper.name)] = key
            tasks.setdefault(key, _Task("grasps", key, part, gripper))
        for seed in piles.seeds:
            key = task_key(
                "pile",
                {"code": code_version("pile"), "part": part.hash, "parts": piles.parts, "seed": seed, "bin": "default"},
            )
            keys[("pile", part.name, seed)] = key
            tasks.setdefault(key, _Task("pile", key, part, seed=seed))
        for gripper in grippers:
            for seed in piles.seeds:
                needs = (keys[("grasps", part.name, gripper.name)], keys[("pile", part.name, seed)])
                key = task_key(
                    "picks",
                    {
                        "code": code_version("picks"),
                        "needs": list(needs),
                        "candidates": candidates,
                        "clearance": PILE_CLEARANCE,
                    },
                )
                keys[("picks", part.name, gripper.name, seed)] = key
                tasks.setdefault(key, _Task("picks", key, part, gripper, seed, needs))
    return tasks, keys


def _text_hash(text):
    import hashlib

    return hashlib.sha256(("default" if text is None else text).encode()).hexdigest()[:16]


def _state(tasks, task):
    """done, ready (its inputs are), waiting (for its inputs) or skipped (an input failed)."""
    if task.outcome is not None:
        return "done"
    needs = [tasks[key] for key in task.needs]
    if any(n.outcome is not None and n.outcome["status"] != "ok" for n in needs):
        return "skipped"
    return "ready" if all(n.outcome is not None for n in needs) else "waiting"


class _Run:
    """One run of the catalogue's tasks on an engine: submitted as their inputs are ready, a window of them in
    flight, each outcome kept as it comes back."""

    def __init__(self, tasks, store, engine, options, piles, progress, idle):
        self.tasks, self.store, self.engine = tasks, store, engine
        self.options, self.piles, self.progress, self.idle = options, piles, progress, idle
        self.inflight = {}
        # What several tasks send, put on the engine once (Ray's object store) and dropped after its last user:
        # a part's mesh, a grasp set for its piles. (what, key) -> [handle or None, tasks still to use it]
        self.shared = {}
        self.ran = []

    def state(self, task):
        return _state(self.tasks, task)

    def _uses(self, task):
        uses = [("mesh", task.part.hash)]
        if task.kind == "picks":
            uses.append(("grasps", task.needs[0]))
        return uses

    def _count(self, tasks):
        for task in tasks:
            for use in self._uses(task):
                self.shared.setdefault(use, [None, 0])[1] += 1

    def _get(self, use, read):
        entry = self.shared[use]
        if entry[0] is None:
            entry[0] = self.engine.put(read())
        return entry[0]

    def _release(self, task):
        for use in self._uses(task):
            entry = self.shared[use]
            entry[1] -= 1
            if entry[1] <= 0:
                del self.shared[use]

    def submit(self, task):
        spec = {"suffix": task.part.suffix, "unit": task.part.unit}
        blob = None
        if task.kind == "grasps":
            spec.update(gripper=task.gripper.text, gripper_hash=task.gripper.hash, options=self.options)
        elif task.kind == "pile":
            spec.update(parts=self.piles.parts, seed=task.seed)
        else:
            grasps, pile = (self.tasks[key] for key in task.needs)
            spec.update(
                gripper=task.gripper.text,
                poses=pile.outcome["result"]["world_from_parts"],
                candidates=self.piles.candidate_indices,
            )
            blob = self._get(("grasps", grasps.key), lambda: self.store.payload("grasps", grasps.key))
        mesh = self._get(("mesh", task.part.hash), task.part.read_bytes)
        handle = self.engine.submit(run_task, task.kind, spec, mesh, blob, self.engine.task_threads)
        self.inflight[handle] = task

    def finish(self, handle):
        task = self.inflight.pop(handle)
        self._release(task)
        try:
            outcome = self.engine.result(handle)
        except EngineError as e:
            if "No module named 'bestpick" in str(e):
                raise bestpick.InputError(
                    "the Ray workers cannot import bestpick: install the same bestpick wheel "
                    "(and Ray) on every node of the cluster"
                ) from None
            outcome = {
                "status": "failed",
                "result": None,
                "payload": None,
                "warnings": [],
                "error": {"kind": "engine", "message": f"the engine lost the task: {e}"},
            }
        else:
            _check_code(outcome, task.kind)
        # As it would read back from the store: JSON's lists and numbers.
        outcome["result"] = json.loads(json.dumps(outcome["result"]))
        self.store.put(task.kind, task.key, outcome)
        outcome["payload"] = None  # kept in the store; read from there when needed
        task.outcome = outcome
        self.ran.append(task)

    def run(self):
        tasks = list(self.tasks.values())
        todo = [t for t in tasks if t.outcome is None]
        self._count(todo)
        capacity, checked = self.engine.capacity(), time.monotonic()
        try:
            while True:
                if time.monotonic() - checked > 30:  # a cluster that grows or shrinks
                    capacity, checked = self.engine.capacity(), time.monotonic()
                window = 2 * capacity if self.engine.kind == "ray" else 1
                still = []
                for task in todo:
                    state = self.state(task)
                    if state == "ready" and len(self.inflight) < window:
                        self.submit(task)
                    elif state in ("ready", "waiting"):
                        still.append(task)
                    elif state == "skipped":
                        self._release(task)
                todo = still
                self._report(tasks)
                if not self.inflight:
                    break
                done = self.engine.wait(list(self.inflight), timeout=0.5)
                for handle in done:
                    self.finish(handle)
                if not done:
                    self.idle()
        except BaseException:
            self.engine.cancel(list(self.inflight))
            raise
        finally:
            self.progress.close()
        return self.ran

    def _report(self, tasks):
        states = [self.state(t) for t in tasks]
        total = sum(s != "skipped" for s in states)
        done = [t for t, s in zip(tasks, states) if s == "done"]
        failed = sum(t.outcome["status"] != "ok" for t in done)
        self.progress(len(done), failed, total, running=len(self.inflight), kept=sum(t.kept for t in done))


def run_catalog(parts, output, grippers=None, unit="m", options=None, piles=None, engine=None, log=None, progress=None):
    """Makes or brings up to date the catalogue in the folder `output` and returns a :class:`CatalogResult`.

    parts: a folder of meshes or a CSV of path,unit,name rows (:func:`read_parts`; `unit` for the folder's files and
    the rows without one). grippers: gripper files (default: the built-in default gripper). options: generation
    parameters by name (``{"step": 0.006}``; default: the library's, with pad contacts, as ``bestpick generate``).
    piles: the number of simulated piles per part, or a :class:`PileSettings` (default: none). engine: a
    :class:`RayEngine` or :class:`SequentialEngine` (default :func:`make_engine`: a local Ray instance when Ray is
    installed, else sequential); one given is left running, one made here is closed. log: a function of one line
    (default: silent); progress: a :class:`TaskProgress` (default: one on stderr).

    Bad input (a missing folder, a CSV row with a bad unit or path, an unreachable cluster) raises InputError before
    any work. A part that fails is a result (CatalogResult.status says so). catalog.json and CATALOG.md are written
    together at the end; each task's outcome as it comes back."""
    start = time.perf_counter()
    log = log or (lambda line: None)
    if getattr(engine, "address", None) is not None:
        check_address(engine.address)  # an unreachable cluster fails in seconds, before anything else
    parts = read_parts(parts, unit)
    grippers = read_grippers(grippers)
    options = generation_options(options)
    piles = _pile_settings(piles)
    if piles.count:  # fail now, not after the grasp sets
        from bestpick import sim

        sim._import_mujoco()
        sim._import_coacd()
    out = output_folder(output, create=False)  # made once the engine has started
    store = TaskStore(out / "tasks")
    tasks, keys = _plan(parts, grippers, options, piles)
    for task in tasks.values():
        record = store.get(task.kind, task.key)
        if record is not None:
            task.outcome, task.kept = record, True
    views = Views(out, out / "tasks")
    thumbnails, notes = {}, []
    to_draw = _thumbnails_to_draw(parts, views, thumbnails, notes)

    def draw_one():
        if to_draw:
            _draw(to_draw.pop(0), views, thumbnails)

    made_engine = engine is None
    kept = sum(t.kept for t in tasks.values())
    to_run = sum(_state(tasks, t) in ("ready", "waiting") for t in tasks.values())
    ran, description = [], "none (nothing to run)"
    log(
        f"catalog: {len(parts)} part{'s' if len(parts) != 1 else ''} x {len(grippers)} gripper"
        f"{'s' if len(grippers) != 1 else ''}"
        + (f", {piles.count} pile{'s' if piles.count != 1 else ''} per part" if piles.count else "")
        + f": {len(tasks)} tasks, {to_run} to run, {kept} done before"
    )
    if to_run:
        engine = engine or make_engine()
        try:
            engine.start()
            description = f"{engine.kind}: {engine.describe()}"
            log(f"engine: {description}")
            output_folder(out)
            progress = progress or TaskProgress()
            idle = draw_one if engine.kind == "ray" else (lambda: None)
            ran = _Run(tasks, store, engine, options, piles, progress, idle).run()
        finally:
            if made_engine:
                engine.close()
    output_folder(out)
    while to_draw:
        draw_one()

    # The grasp set files under the parts' names, and the catalogue.
    entries = []
    for part in parts:
        results, mesh = [], None
        pile_outcomes = {seed: tasks[keys[("pile", part.name, seed)]].outcome for seed in piles.seeds}
        for gripper in grippers:
            grasps = tasks[keys[("grasps", part.name, gripper.name)]]
            outcome = grasps.outcome
            mesh = mesh or (outcome["result"] or {}).get("part")
            grasps_file = None
            if outcome["status"] == "ok":
                grasps_file = f"grasps/{part.name}/{gripper.name}.json"
                views.write(
                    grasps_file,
                    {"task": grasps.key, "name": part.name, "path": str(part.path)},
                    lambda path, key=grasps.key, part=part: path.write_text(
                        grasp_file_text(store.payload("grasps", key), part.name, part.path), encoding="utf-8"
                    ),
                )
            picks = {seed: tasks[keys[("picks", part.name, gripper.name, seed)]].outcome for seed in piles.seeds}
            results.append(
                result_entry(
                    part,
                    gripper,
                    outcome,
                    piles,
                    piles.seeds,
                    pile_outcomes,
                    {s: o for s, o in picks.items() if o is not None},
                    grasps_file,
                )
            )
        entries.append(part_entry(part, results, mesh))
    code = code_version("pile" if piles.count else "grasps")
    document = catalog_document(parts, grippers, options, piles, code, entries)
    with StagedOutputs() as outputs:
        outputs.path(out / "catalog.json").write_text(json.dumps(document, indent=1) + "\n", encoding="utf-8")
        outputs.path(out / "CATALOG.md").write_text(markdown(document, thumbnails), encoding="utf-8")
    views.finish()
    seconds = time.perf_counter() - start
    timings = {
        "engine": description,
        "seconds": seconds,
        "tasks": len(tasks),
        "ran": len(ran),
        "kept": kept,
        "per_task": [
            {
                "kind": t.kind,
                "part": t.part.name,
                "gripper": t.gripper.name if t.gripper else None,
                "seed": t.seed,
                "seconds": t.outcome.get("seconds"),
                "host": t.outcome.get("host"),
                "ran_now": not t.kept,
            }
            for t in tasks.values()
            if t.outcome is not None
        ],
    }
    write_text_atomic(out / "timings.json", json.dumps(timings, indent=1) + "\n")
    return CatalogResult(
        status=document["summary"]["exit_status"],
        document=document,
        output=out,
        ran=[t.label for t in ran],
        kept=kept,
        engine=description,
        seconds=seconds,
        thumbnails=thumbnails,
        notes=notes,
    )


def _thumbnails_to_draw(parts, views, thumbnails, notes):
    """The parts whose thumbnail must be drawn (the others are current: recorded in `thumbnails`); none, with a
    note, without matplotlib."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        notes.append('thumbnails skipped: no matplotlib; pip install "bestpick[plot]" to draw them')
        return []
    todo = []
    for part in parts:
        relative = f"thumbnails/{part.name}.png"
        if views.current(relative, {"part": part.hash, "version": THUMBNAIL_VERSION}):
            thumbnails[part.name] = relative
        else:
            todo.append(part)
    return todo


def _draw(part, views, thumbnails):
    relative = f"thumbnails/{part.name}.png"
    try:
        mesh = bestpick.Mesh.load(str(part.path), unit=part.unit)
    except bestpick.InputError:
        return  # a bad mesh has no picture (its failure is in the catalogue)
    views.write(relative, {"part": part.hash, "version": THUMBNAIL_VERSION}, lambda path: draw_thumbnail(mesh, path))
    thumbnails[part.name] = relative
