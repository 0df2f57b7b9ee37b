"""Outputs written all together or not at all (DESIGN §6: bad input never leaves a partial output file)."""

import os
from pathlib import Path


class StagedOutputs:
    """Files written under temporary names beside their targets and renamed into place only once every one of
    them is made: a failure on the way leaves none of them, and the files that were there stay as they were.

        with StagedOutputs() as outputs:
            save(outputs.path("picks.json"))
            draw(outputs.path("best.png"))
    """

    def __init__(self):
        self._pending = []  # (temporary, target)

    def path(self, target):
        """The temporary name to write `target` under: the same folder and extension (which names the format)."""
        target = Path(target)
        temporary = target.with_name(f".{target.stem}.tmp{os.getpid()}{target.suffix}")
        self._pending.append((temporary, target))
        return temporary

    def __enter__(self):
        return self

    def __exit__(self, kind, value, traceback):
        try:
            if kind is None:
                for temporary, target in self._pending:
                    os.replace(temporary, target)
        finally:
            for temporary, _ in self._pending:
                temporary.unlink(missing_ok=True)
        return False
