"""Every docstring example of the installed package runs and prints what it says.

pytest's ``--doctest-modules`` would import ``src/crustmesh`` (the source tree, without the
compiled module) rather than the installed package the other tests use, so the examples are
collected here, from the modules as imported.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import crustmesh

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def _examples() -> list[doctest.DocTest]:
    finder = doctest.DocTestFinder()
    found = []
    names = [crustmesh.__name__] + [
        m.name for m in pkgutil.walk_packages(crustmesh.__path__, prefix="crustmesh.")
    ]
    for name in sorted(names):
        if name == "crustmesh._native":
            continue  # compiled: its docstrings are nanobind's signatures
        module = importlib.import_module(name)
        found += [t for t in finder.find(module, name) if t.examples
                  and t.name.startswith(name)]  # not the ones of imported objects again
    return sorted(found, key=lambda t: t.name)


EXAMPLES = _examples()


def test_examples_were_found():
    # reconstruct's and Frame's examples at least (they exist since issues 1 and 13).
    names = {t.name for t in EXAMPLES}
    assert {"crustmesh.methods._api.reconstruct",
            "crustmesh._normalise.Frame"} <= names, sorted(names)


@pytest.mark.parametrize("example", EXAMPLES, ids=[t.name for t in EXAMPLES])
def test_docstring_example(example, native):
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    report: list[str] = []
    runner.run(example, out=report.append, clear_globs=True)
    failed = runner.summarize(verbose=False).failed
    assert failed == 0, "".join(report)
