"""Sphinx configuration of the rollslip_analytic documentation site.

Build (from the repository root, with the ``docs`` extra installed)::

    python -m sphinx -W --keep-going -b html docs docs/_build/html

The Markdown pages ``docs/*.md`` are read by MyST; the API reference is generated
from ``rollslip_analytic.__all__`` (``docs/_ext/apigen.py``) and the list of committed
result files from their own provenance (``docs/_ext/provenance.py``), both into
``docs/generated/`` at every build; the example gallery ``docs/examples/*.py`` is run
by sphinx-gallery into ``docs/auto_examples/`` (every example, at every build).
Generated folders are gitignored.  Every page shows the package version and the
commit (``git rev-parse --short HEAD``, ``+dirty`` for uncommitted changes; the
environment variable ``ROLLSLIP_DOCS_COMMIT`` overrides it, and without git it says
"unknown commit").
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
# the package of this checkout (an installed copy would do as well; this one is the
# one the pages describe)
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(DOCS / "_ext"))

import rollslip_analytic  # noqa: E402

import apigen  # noqa: E402
import links  # noqa: E402
import provenance  # noqa: E402


project = "rollslip_analytic"
author = "the rollslip_analytic authors"
copyright = "the rollslip_analytic authors, MIT licence"
version = release = rollslip_analytic.__version__
commit = os.environ.get("ROLLSLIP_DOCS_COMMIT") or provenance.git_commit(ROOT)

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

root_doc = "index"
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
templates_path = ["_templates"]
exclude_patterns = ["_build", "figures/PROVENANCE.md",
                    "auto_examples/*.ipynb", "auto_examples/*.py", "auto_examples/*.zip",
                    "auto_examples/*.md5", "auto_examples/*.json"]
nitpicky = False
highlight_language = "none"         # a fence without a language is plain text, not Python

# -- generated pages ---------------------------------------------------------------
apigen.write_reference(DOCS / "generated", rollslip_analytic)
apigen.write_cli(DOCS / "generated" / "cli.md")
provenance.write_page(DOCS / "generated" / "files.md", ROOT)

# -- autodoc / numpydoc --------------------------------------------------------------
autosummary_generate = True
autodoc_default_options = {"members": True, "inherited-members": False}
autodoc_typehints = "none"          # the numpydoc Parameters sections carry the types
autodoc_member_order = "bysource"
numpydoc_show_class_members = False  # autodoc's :members: lists them, once
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# -- MyST ------------------------------------------------------------------------------
myst_enable_extensions = ["colon_fence"]
myst_heading_anchors = 3            # the pages link to their sections by GitHub anchors

# -- sphinx-gallery ------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": str(DOCS / "examples"),
    "gallery_dirs": str(DOCS / "auto_examples"),
    "filename_pattern": r"/plot_",
    "abort_on_example_error": True,
    "run_stale_examples": True,      # every build runs every example (no MD5 cache)
    "only_warn_on_example_error": False,
    "download_all_examples": False,
    "within_subsection_order": "FileNameSortKey",
    "image_scrapers": ("matplotlib",),
    "reset_modules": ("matplotlib",),
    "show_memory": False,
    "remove_config_comments": True,
}

# -- HTML ------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = "rollslip_analytic"
html_static_path = ["_static"]
html_css_files = ["rollslip.css"]
html_show_sourcelink = False
html_context = {"rollslip_commit": commit, "default_mode": "light"}
html_theme_options = {
    "navbar_start": ["navbar-logo", "version-commit"],
    "navbar_end": ["search-button", "theme-switcher"],
    "navbar_persistent": [],
    "header_links_before_dropdown": 4,
    "footer_start": ["copyright"],
    "footer_end": ["version-commit"],
    "secondary_sidebar_items": ["page-toc"],
    "show_toc_level": 2,
    "navigation_with_keys": False,
}
html_sidebars = {"index": []}


# -- pages outside docs/ -----------------------------------------------------------------
# The README is the site's "Getting started" page and the Markdown reports under
# benchmarks/results/ are rendered too; relative links are made to work on the site.
links.write_copies(ROOT, DOCS)


def _rewrite_links(app, docname: str, source: list[str]) -> None:
    """The links of the docs pages themselves (``docs/*.md``)."""
    if not docname.startswith(("generated/", "auto_examples/")) and "/" not in docname:
        source[0] = links.rewrite(source[0], DOCS, DOCS, ROOT, DOCS)


def setup(app):
    app.connect("source-read", _rewrite_links)
    return {"parallel_read_safe": True}
