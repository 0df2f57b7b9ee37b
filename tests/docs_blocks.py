"""The code blocks of the README and the docs pages, and which of them are runnable.

A block is runnable when the line just before its opening fence is ``<!-- runnable -->`` (an HTML comment, which
GitHub and the docs site both hide). The tests run every runnable block: tests/python/test_docs_examples.py the
``bash`` and ``python`` ones, the CTest ``packaging.readme_cpp_start`` the README's ``cmake`` and ``cpp`` pair.

As a command, writes the first runnable block of a language to a file (for the CTest):
    python3 tests/docs_blocks.py README.md cpp main.cpp
"""

import re
import sys
from dataclasses import dataclass
from pathlib import Path

MARKER = "<!-- runnable -->"
_FENCE = re.compile(r"^(?P<indent> {0,3})(?P<fence>`{3,}|~{3,})\s*(?P<info>[^`]*)$")


@dataclass
class Block:
    path: Path
    line: int  # of the opening fence, 1-based
    language: str
    code: str
    runnable: bool
    heading: str  # the nearest heading above the block

    def where(self):
        return f"{self.path.name}:{self.line}"


def blocks(path):
    """Every fenced code block of a Markdown file, in order."""
    path = Path(path)
    lines = path.read_text(encoding="utf-8").splitlines()
    found, heading, i = [], "", 0
    while i < len(lines):
        line = lines[i]
        opening = _FENCE.match(line)
        if opening is None:
            if line.startswith("#"):
                heading = line.lstrip("#").strip()
            i += 1
            continue
        fence = opening["fence"]
        info = opening["info"].strip()
        language = info.split()[0] if info else ""
        runnable = i > 0 and lines[i - 1].strip() == MARKER
        body, j = [], i + 1
        while j < len(lines) and not (
            lines[j].strip().startswith(fence[0] * len(fence)) and lines[j].strip().strip(fence[0]) == ""
        ):
            body.append(lines[j])
            j += 1
        found.append(Block(path, i + 1, language, "\n".join(body) + "\n", runnable, heading))
        i = j + 1
    return found


def main(argv):
    if len(argv) != 4:
        print("usage: python3 tests/docs_blocks.py FILE LANGUAGE OUTPUT", file=sys.stderr)
        return 2
    _, source, language, output = argv
    chosen = [b for b in blocks(source) if b.runnable and b.language == language]
    if not chosen:
        print(f"docs_blocks: {source} has no runnable {language} block", file=sys.stderr)
        return 1
    Path(output).write_text(chosen[0].code, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
