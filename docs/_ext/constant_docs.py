"""Document a constant that a package re-exports with the ``#:`` comment where it is defined.

autodoc looks for a constant's ``#:`` doc comment only in the module it documents (the public
package, e.g. ``crustmesh.report``), not in the private module that defines the value
(``crustmesh.report._render``), and falls back to the docstring of the value's type (``dict``'s,
for a dict). This finds the defining module among the package's submodules and uses its comment.
"""

from __future__ import annotations

import importlib
import pkgutil
import sys

from sphinx.pycode import ModuleAnalyzer


def _comment_lines(name: str, obj) -> list[str] | None:
    package_name, _, attr = name.rpartition(".")
    package = sys.modules.get(package_name) or importlib.import_module(package_name)
    candidates = [package]
    for info in pkgutil.iter_modules(getattr(package, "__path__", [])):
        candidates.append(importlib.import_module(f"{package_name}.{info.name}"))
    for module in candidates:
        if getattr(module, attr, None) is not obj:
            continue
        try:
            docs = ModuleAnalyzer.for_module(module.__name__).find_attr_docs()
        except Exception:  # a module without source (the native extension)
            continue
        if ("", attr) in docs:
            return list(docs[("", attr)])
    return None


def _process(app, what, name, obj, options, lines):
    if what != "data":
        return
    found = _comment_lines(name, obj)
    lines[:] = found if found is not None else []


def setup(app):
    """Register the handler ahead of numpydoc's (which validates the result)."""
    app.connect("autodoc-process-docstring", _process, priority=100)
    return {"parallel_read_safe": True}
