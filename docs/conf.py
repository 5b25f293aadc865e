"""Sphinx configuration of the crustmesh documentation (built by ``bash scripts/docs.sh``).

The API reference documents the crustmesh installed in the environment that runs Sphinx. The
gallery (``docs/examples``) reads the shared models from ``$CRUSTMESH_DATA``, or from
``../shared/data`` beside the checkout; an example whose file is absent prints a note instead of
a picture.
"""

import os
import sys
from pathlib import Path

import crustmesh

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

if "CRUSTMESH_DATA" not in os.environ:
    beside = HERE.parent.parent / "shared" / "data"
    if beside.is_dir():
        os.environ["CRUSTMESH_DATA"] = str(beside)



def toplevel_names():
    """Map ``crustmesh.SUB.NAME`` to ``crustmesh.NAME`` for the objects both export.

    The API reference documents such an object once, under its top-level name (an object
    described twice is a duplicate that -W turns into an error).
    """
    import importlib
    import inspect
    import pkgutil

    top = {id(getattr(crustmesh, name)): f"crustmesh.{name}" for name in crustmesh.__all__
           if not inspect.ismodule(getattr(crustmesh, name))}
    names = {}
    for info in pkgutil.iter_modules(crustmesh.__path__):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"crustmesh.{info.name}")
        for name in getattr(module, "__all__", None) or vars(module):
            alias = top.get(id(getattr(module, name, None)))
            if alias is not None:
                names[f"{module.__name__}.{name}"] = alias
    return names


project = "crustmesh"
author = "crustmesh developers"
copyright = "crustmesh developers, GPL-3.0-or-later"
release = crustmesh.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "constant_docs",
    "numpydoc",
    "sphinxarg.ext",
    "sphinx_gallery.gen_gallery",
    "myst_parser",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "examples/README.txt", "**/GALLERY_HEADER.rst"]
templates_path = ["_templates"]
default_role = "py:obj"

# API reference: one page per public name, the members of each module taken from its __all__.
autosummary_generate = True
autosummary_ignore_module_all = False
autosummary_imported_members = True
autosummary_context = {"toplevel_names": toplevel_names()}
autodoc_default_options = {"members": False}
autodoc_typehints = "none"  # the numpydoc type lines carry the shapes and units
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# Docstrings that numpydoc cannot parse fail the build (-W), and so do these checks: unknown
# or misordered sections (GL06, GL07), documented parameters the signature lacks (PR02), a
# colon without a space before it (PR10), no summary line (SS01).
numpydoc_validation_checks = {"GL06", "GL07", "PR02", "PR10", "SS01"}
myst_heading_anchors = 3

sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "image_scrapers": ("gallery_scraper.png_files",),
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "show_signature": False,
    "min_reported_time": 1,
}

html_theme = "pydata_sphinx_theme"
html_title = f"crustmesh {release}"
html_theme_options = {
    "navbar_align": "left",
    "header_links_before_dropdown": 4,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
}
html_show_sourcelink = False
