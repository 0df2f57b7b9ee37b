#!/usr/bin/env bash
# Builds the documentation site into build/docs/html (open build/docs/html/index.html): the pages of docs/ (MyST
# Markdown), the Python API reference from the installed package's docstrings (autodoc imports bestpick from
# .venv, which scripts/setup.sh makes) and the C++ API reference from the public headers (Doxygen's XML, rendered
# by breathe). Strict: any warning of Doxygen or Sphinx (a broken link, a missing reference or page, a docstring
# that is not valid reStructuredText) fails the build. The site's tools are pinned in docs/requirements.txt.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh docs
if ! .venv/bin/python -c "import bestpick" 2> /dev/null; then
  bash scripts/setup.sh
fi
.venv/bin/python -m pip install -q -r docs/requirements.txt

out=build/docs
rm -rf "$out/doxygen" "$out/html" "$out/doctrees"
mkdir -p "$out"
doxygen docs/Doxyfile
BESTPICK_DOXYGEN_XML="$PWD/$out/doxygen/xml" .venv/bin/python -m sphinx -W --keep-going -q -b html \
  -d "$out/doctrees" docs "$out/html"
echo "docs: the site is in $out/html (index.html)"
