"""Sphinx configuration of bestpick's documentation site (built by scripts/docs.sh into build/docs/)."""

import os

import bestpick

project = "bestpick"
author = "the bestpick developers"
copyright = "2026, the bestpick developers"
release = bestpick.__version__
version = release

extensions = [
    "myst_parser",  # the pages are Markdown
    "sphinx.ext.autodoc",  # the Python reference, from the bindings' docstrings
    "breathe",  # the C++ reference, from Doxygen's XML of the public headers
]

# Markdown pages; README-style headings get anchors so that [text](page.md#a-heading) links resolve.
source_suffix = {".md": "markdown"}
myst_heading_anchors = 3
myst_enable_extensions = ["colon_fence", "dollarmath"]
root_doc = "index"
exclude_patterns = ["_build", "results/summary.json", "results/oracle/summary.json"]

# A warning is an error (scripts/docs.sh builds with -W): broken links and missing references fail the build.
nitpicky = False
suppress_warnings = []

autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": True, "show-inheritance": False}
autodoc_docstring_signature = True

breathe_projects = {"bestpick": os.environ.get("BESTPICK_DOXYGEN_XML", "../build/docs/doxygen/xml")}
breathe_default_project = "bestpick"
breathe_default_members = ("members",)

html_theme = "furo"
html_title = f"bestpick {release}"
html_static_path = []
