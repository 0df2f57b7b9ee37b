"""Output files written atomically (bad input never leaves a partial output file: docs/bad-input.md): each is made
under a temporary name beside its target and renamed into place once it is whole. One file: :func:`atomic_path` or
:func:`write_text_atomic`; several files all together or not at all: :class:`StagedOutputs`. An error that names
a temporary file is raised again naming its target, the file the user asked for."""

import errno
import itertools
import os
from contextlib import contextmanager
from pathlib import Path

from ._core.core import Error, InputError

_serial = itertools.count()

#: The errors of a write that fails for want of room or of a working disk (a full disk, a file size limit, a quota,
#: a read-only or failing device): a writer's file object reports them without a file name.
_WRITE_ERRORS = {getattr(errno, name) for name in ("ENOSPC", "EFBIG", "EDQUOT", "EROFS", "EIO") if hasattr(errno, name)}


def _naming_target(error, temporary, target, writing=True):
    """`error` told again with the file the user asked for, `target`, where it names `temporary` (what was written
    under that name is no concern of theirs), or where it is a write error without a file name and `temporary` is
    the file being written; None otherwise."""
    if isinstance(error, OSError) and error.filename is None and writing and error.errno in _WRITE_ERRORS:
        return OSError(error.errno, error.strerror, os.fspath(target))
    if isinstance(error, OSError) and error.filename is not None and os.fspath(error.filename) == os.fspath(temporary):
        return OSError(error.errno, error.strerror, os.fspath(target))  # the subclass of its errno
    if isinstance(error, Error) and str(temporary) in str(error):
        return type(error)(str(error).replace(str(temporary), str(target)))
    return None


def temporary_path(target):
    """A new temporary name for `target`, ``.{stem}.tmp{pid}-{n}{suffix}``: in the same folder, so that the rename
    into place is atomic, and with the same extension, which names the format to the writers that go by it (a mesh,
    a PNG). The process id and a counter keep two writers of one target apart."""
    target = Path(target)
    return target.with_name(f".{target.stem}.tmp{os.getpid()}-{next(_serial)}{target.suffix}")


@contextmanager
def atomic_path(target):
    """A temporary path to write `target` under (:func:`temporary_path`), renamed over `target` when the block ends
    without an exception. On any exception (KeyboardInterrupt too) the temporary file is removed and `target`
    stays as it was, missing or whole.

        with atomic_path("grasps.png") as path:
            figure.savefig(path)
    """
    temporary = temporary_path(target)
    try:
        yield temporary
        os.replace(temporary, target)
    except BaseException as error:
        renamed = _naming_target(error, temporary, target)
        if renamed is None:
            raise
        raise renamed.with_traceback(error.__traceback__) from None
    finally:
        temporary.unlink(missing_ok=True)


def write_text_atomic(path, text):
    """Writes `text` (UTF-8) to the file `path` atomically (:func:`atomic_path`). Returns `path` as a Path."""
    with atomic_path(path) as temporary:
        temporary.write_text(text, encoding="utf-8")
    return Path(path)


def output_folder(path, create=True):
    """The output folder `path` as a Path, made with its parents when missing (unless `create` is false). Raises
    InputError when it exists and is not a folder."""
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise InputError(f"{folder}: exists and is not a folder")
    if create:
        folder.mkdir(parents=True, exist_ok=True)
    return folder


class StagedOutputs:
    """Files written under temporary names beside their targets (:func:`temporary_path`) and renamed into place
    only once every one of them is made: a failure on the way leaves none of them, and the files that were there
    stay as they were.

        with StagedOutputs() as outputs:
            save(outputs.path("picks.json"))
            draw(outputs.path("best.png"))
    """

    def __init__(self):
        self._pending = []  # (temporary, target)

    def path(self, target):
        """The temporary name to write `target` under: the same folder and extension (which names the format)."""
        target = Path(target)
        temporary = temporary_path(target)
        self._pending.append((temporary, target))
        return temporary

    def __enter__(self):
        return self

    def __exit__(self, kind, value, traceback):
        try:
            if kind is None:
                for temporary, target in self._pending:
                    try:
                        os.replace(temporary, target)
                    except OSError as error:
                        value, traceback = error, error.__traceback__
                        break
        finally:
            for temporary, _ in self._pending:
                temporary.unlink(missing_ok=True)
        if value is not None:
            for i, (temporary, target) in enumerate(self._pending):
                # A write error without a file name is the file handed out last's, the one being written.
                renamed = _naming_target(value, temporary, target, writing=i == len(self._pending) - 1)
                if renamed is not None:
                    raise renamed.with_traceback(traceback) from None
            if kind is None:
                raise value
        return False
