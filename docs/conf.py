"""Sphinx configuration of the rotorbody documentation site (``sphinx-build -W docs ...``)."""

from __future__ import annotations

import os
from importlib import metadata

project = "rotorbody"
author = "the rotorbody developers"
release = metadata.version("rotorbody")
extensions = [
    "myst_parser",  # the user guide is the repository's Markdown pages
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",  # numpydoc sections
    "sphinx.ext.mathjax",
    "sphinx_gallery.gen_gallery",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = [
    "_build",
    "auto_examples/*.ipynb",
    "auto_examples/*.py",
    "studies",
    "examples",  # the gallery's sources (it reads them itself)
    "sg_execution_times.rst",
]
root_doc = "index"
html_theme = "alabaster"
autosummary_generate = True
autosummary_ignore_module_all = False  # a module's page lists its __all__: the public API
autodoc_default_options = {
    "members": True,
    "undoc-members": False,
}
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the numpydoc sections say the types
napoleon_numpy_docstring = True
napoleon_google_docstring = False
napoleon_use_ivar = True  # a dataclass's Attributes section, not a second description
myst_heading_anchors = 3
# The Markdown pages link to the repository's files (``../rotorbody/...``, ``tests/...``),
# which are not pages of the site: those links cannot resolve here and say nothing wrong.
suppress_warnings = ["myst.xref_missing"]
# A short name in a docstring (``modes``, ``name``) that several modules define is linked to
# none of them rather than guessed: the ambiguity is said in the text, not worth a warning.
suppress_warnings += ["ref.python"]
sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
}
os.environ.setdefault("ROTORBODY_WORKERS", "2")
