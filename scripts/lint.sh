#!/usr/bin/env bash
# The style checks: clang-format (the tree's .clang-format, 120 columns) on every C++ file, ruff's formatter and
# linter (pyproject.toml's [tool.ruff]) on every Python file. Both tools come pinned from PyPI into a venv of their
# own, build/lint, so that every machine formats alike. Fails on the first file that is not formatted.
#   bash scripts/lint.sh          check
#   bash scripts/lint.sh --fix    format the tree in place, and apply ruff's safe fixes
set -euo pipefail
cd "$(dirname "$0")/.."

CLANG_FORMAT=clang-format==21.1.8
RUFF=ruff==0.15.22

fix=0
case ${1:-} in
  --fix) fix=1 ;;
  "") ;;
  *) echo "lint: error: unknown argument '$1' (usage: bash scripts/lint.sh [--fix])" >&2; exit 2 ;;
esac

PYTHON=${PYTHON:-python3}
venv=build/lint
pins="$CLANG_FORMAT $RUFF"
if [ ! -x "$venv/bin/ruff" ] || [ "$(cat "$venv/pins" 2>/dev/null)" != "$pins" ]; then
  echo "lint: making the linters' venv $venv ($pins)"
  rm -rf "$venv"
  mkdir -p build
  "$PYTHON" -m venv "$venv"
  # shellcheck disable=SC2086
  "$venv/bin/python" -m pip install -q $pins || { echo "lint: error: could not install $pins" >&2; exit 1; }
  echo "$pins" > "$venv/pins"
fi

mapfile -t cpp < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.c')
mapfile -t py < <(git ls-files '*.py')
if [ "$fix" -eq 1 ]; then
  "$venv/bin/clang-format" -i "${cpp[@]}"
  "$venv/bin/ruff" check --fix --quiet "${py[@]}" || true
  "$venv/bin/ruff" format --quiet "${py[@]}"
  echo "lint: formatted ${#cpp[@]} C++ and ${#py[@]} Python files"
  exit 0
fi
status=0
"$venv/bin/clang-format" --dry-run --Werror "${cpp[@]}" || { echo "lint: C++ not formatted: bash scripts/lint.sh --fix"; status=1; }
"$venv/bin/ruff" format --check --quiet "${py[@]}" || { echo "lint: Python not formatted: bash scripts/lint.sh --fix"; status=1; }
"$venv/bin/ruff" check --quiet "${py[@]}" || { echo "lint: ruff found problems (above)"; status=1; }
[ "$status" -eq 0 ] && echo "lint: ${#cpp[@]} C++ and ${#py[@]} Python files formatted and clean"
exit "$status"
