"""Docs that cannot rot: every runnable block of the README and the docs pages runs here on the shipped data.

A bash block runs with ``bash -euo pipefail`` and a Python block as a script, each in an empty folder of its own,
with the installed ``bestpick`` command first on PATH. The README's quick starts must all be runnable; their C++
start (a CMakeLists.txt and a main.cpp) is built and run against the installed library by the CTest
``packaging.readme_cpp_start``."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))
import docs_blocks  # noqa: E402

PAGES = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
RUNNERS = {"bash": ["bash", "-euo", "pipefail"], "python": [sys.executable]}
RUNNABLE = [b for page in PAGES for b in docs_blocks.blocks(page) if b.runnable and b.language in RUNNERS]


def _environment():
    env = dict(os.environ)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env["MPLBACKEND"] = "Agg"
    return env


def test_the_readme_quick_starts_are_all_runnable():
    readme = docs_blocks.blocks(ROOT / "README.md")
    starts = [b for b in readme if "start" in b.heading.lower()]
    assert {b.language for b in starts} >= {"bash", "python", "cmake", "cpp"}, "a quick start is missing"
    unmarked = [b.where() for b in starts if not b.runnable]
    assert unmarked == [], f"quick-start blocks not marked {docs_blocks.MARKER}"


def test_the_marker_finds_blocks(tmp_path):
    page = tmp_path / "page.md"
    page.write_text(f"# A\n\n{docs_blocks.MARKER}\n```bash\necho 1\n```\n\n```python\nprint(2)\n```\n")
    found = docs_blocks.blocks(page)
    assert [(b.language, b.runnable, b.code, b.line) for b in found] == [
        ("bash", True, "echo 1\n", 4),
        ("python", False, "print(2)\n", 8),
    ]
    out = tmp_path / "out.sh"
    assert docs_blocks.main(["docs_blocks.py", str(page), "bash", str(out)]) == 0
    assert out.read_text() == "echo 1\n"
    assert docs_blocks.main(["docs_blocks.py", str(page), "cpp", str(out)]) == 1


@pytest.mark.parametrize("block", RUNNABLE, ids=[b.where() for b in RUNNABLE])
def test_runnable_block_runs(block, tmp_path):
    script = tmp_path / ("block.sh" if block.language == "bash" else "block.py")
    script.write_text(block.code)
    work = tmp_path / "work"
    work.mkdir()
    result = subprocess.run(
        RUNNERS[block.language] + [str(script)],
        cwd=work,
        env=_environment(),
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert result.returncode == 0, f"{block.where()} failed:\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}"
