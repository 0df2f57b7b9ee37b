"""The catalogue's memory: every task's outcome under ``OUT/tasks/<kind>/<key>.json`` (its grasp set beside it,
compressed, ``<key>.grasps.json.gz``), written atomically as each task ends, so that an interrupted run loses only
the tasks in flight and a rerun skips what is done. The key (:func:`task_key`) is a hash of everything that decides
the outcome, so a changed part, gripper, parameter or code gets a new key and is redone; outcomes under old keys stay
(a cache: going back to an earlier gripper finds its results again). The folder may be deleted to start afresh.

Also the manifest of the files the catalogue made from the outcomes (``tasks/views.json``: the grasp set files under
their parts' names, the thumbnails), so that a rerun rewrites only those that changed and removes those of parts
that left the catalogue."""

import gzip
import hashlib
import json
from pathlib import Path

from bestpick._outputs import atomic_path, write_text_atomic

FORMAT = "bestpick.catalog-task"
VERSION = 1
#: The failures that are results, kept like results: the same input fails the same way. Others (an internal error,
#: a worker lost) are reported but not kept, so that a rerun tries them again.
KEPT_FAILURES = ("mesh", "generation", "no-grasps", "pile")


def task_key(kind, what):
    """The key of a task: a hash of its kind and `what` decides it (a JSON-ready dict)."""
    text = json.dumps({"kind": kind, **what}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:32]


class TaskStore:
    """The outcomes of a catalogue's tasks in the folder `folder` (``OUT/tasks``)."""

    def __init__(self, folder):
        self.folder = Path(folder)

    def _record(self, kind, key):
        return self.folder / kind / f"{key}.json"

    def _payload(self, kind, key):
        return self.folder / kind / f"{key}.grasps.json.gz"

    def get(self, kind, key):
        """The outcome kept for the task, or None (none kept, or unreadable, or its payload missing or of another
        size: the task is then redone). The payload itself is read by :meth:`payload` when it is needed."""
        try:
            record = json.loads(self._record(kind, key).read_text(encoding="utf-8"))
            if record.get("format") != FORMAT or record.get("version") != VERSION or record.get("key") != key:
                return None
            if record.get("payload") and self._payload(kind, key).stat().st_size != record["payload"]["size"]:
                return None
            return record
        except (OSError, ValueError, KeyError, TypeError, AttributeError):
            return None

    def payload(self, kind, key):
        """The payload kept with a task's outcome (the compressed grasp set file), checked against its hash."""
        record = json.loads(self._record(kind, key).read_text(encoding="utf-8"))
        data = self._payload(kind, key).read_bytes()
        if hashlib.sha256(data).hexdigest() != record["payload"]["sha256"]:
            raise RuntimeError(
                f"{self._payload(kind, key)}: changed since it was written (delete it and its .json "
                "beside it to redo the task)"
            )
        return data

    def put(self, kind, key, outcome):
        """Keeps an outcome (when it is a result or a failure that is one, :data:`KEPT_FAILURES`): its payload first,
        then the record, each atomically; the record, written last, says the task is done. Returns whether it was
        kept."""
        error = outcome.get("error")
        if outcome["status"] != "ok" and (error or {}).get("kind") not in KEPT_FAILURES:
            return False
        (self.folder / kind).mkdir(parents=True, exist_ok=True)
        payload = outcome.get("payload")
        if payload:
            with atomic_path(self._payload(kind, key)) as path:
                path.write_bytes(payload)
        record = {
            "format": FORMAT,
            "version": VERSION,
            "kind": kind,
            "key": key,
            "status": outcome["status"],
            "result": outcome["result"],
            "error": error,
            "warnings": outcome.get("warnings", []),
            "payload": {"sha256": hashlib.sha256(payload).hexdigest(), "size": len(payload)} if payload else None,
            "seconds": outcome.get("seconds"),
            "host": outcome.get("host"),
        }
        write_text_atomic(self._record(kind, key), json.dumps(record, indent=1) + "\n")
        return True


def grasp_file_text(payload, name, path):
    """The grasp set file of a part under its name and path: the kept file (which has neither, since they do not
    decide it) with the two fields of its "part" object filled in, every other byte as the core wrote it."""
    text = gzip.decompress(payload).decode("utf-8")
    blank = ' "part": {\n  "name": "",\n'
    at = text.find(blank)
    end = text.find('  "path": "",\n', at)
    if at < 0 or end < 0:
        raise RuntimeError("a kept grasp set file does not start as the core writes one")
    head = text[:at] + f' "part": {{\n  "name": {json.dumps(name, ensure_ascii=False)},\n'
    middle = text[at + len(blank) : end]
    tail = f'  "path": {json.dumps(str(path), ensure_ascii=False)},\n' + text[end + len('  "path": "",\n') :]
    return head + middle + tail


class Views:
    """The manifest of the files made from the outcomes (``tasks/views.json``): per file (relative to OUT) what it
    was made from and its size and modification time when it was written. A file is up to date when both still
    hold."""

    def __init__(self, output, folder):
        self.output = Path(output)
        self.path = Path(folder) / "views.json"
        try:
            self.before = json.loads(self.path.read_text(encoding="utf-8"))["files"]
            if not isinstance(self.before, dict):
                raise ValueError
        except (OSError, ValueError, KeyError, TypeError):
            self.before = {}
        self.now = {}

    def current(self, relative, source):
        """Whether the file `relative` is there as made from `source` (a JSON-ready value); it stays either way."""
        entry = self.before.get(relative)
        target = self.output / relative
        try:
            stat = target.stat()
        except OSError:
            return False
        if (
            entry
            and entry.get("source") == source
            and entry.get("size") == stat.st_size
            and entry.get("mtime_ns") == stat.st_mtime_ns
        ):
            self.now[relative] = entry
            return True
        return False

    def write(self, relative, source, write):
        """Makes the file `relative` with `write(path)` (atomically) unless it is current; returns whether it
        wrote it."""
        if self.current(relative, source):
            return False
        target = self.output / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(target) as path:
            write(path)
        stat = target.stat()
        self.now[relative] = {"source": source, "size": stat.st_size, "mtime_ns": stat.st_mtime_ns}
        return True

    def finish(self):
        """Removes the files made before that this run did not make or keep (the grasp sets of parts or grippers
        no longer in the catalogue), and their empty folders; writes the manifest."""
        for relative in sorted(set(self.before) - set(self.now)):
            target = self.output / relative
            try:
                target.unlink()
            except OSError:
                continue
            parent = target.parent
            while parent != self.output and parent.is_dir() and not any(parent.iterdir()):
                parent.rmdir()
                parent = parent.parent
        self.path.parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(self.path, json.dumps({"files": self.now}, indent=1, sort_keys=True) + "\n")
