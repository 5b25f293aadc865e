"""The documentation site builds with warnings as errors, and holds what it promises.

One full ``sphinx-build -W`` of a copy of ``docs/`` (so the checkout is left as it was): a
docstring numpydoc rejects, a broken reference or a failing gallery example fails it. The
pages are then checked against the package itself: every public module and name has its page,
every subcommand and option of the command line is on the CLI page, and the gallery shows the
pictures its examples make (fewer, each replaced by a note, without the shared data).
"""

from __future__ import annotations

import importlib
import inspect
import os
import pkgutil
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import shared_data_dir

import crustmesh

for _module in ("sphinx", "numpydoc", "sphinxarg", "sphinx_gallery", "myst_parser",
                "pydata_sphinx_theme", "matplotlib"):
    pytest.importorskip(_module, reason=f"{_module} (the docs extra) is not installed")

DOCS = Path(__file__).resolve().parents[2] / "docs"
GENERATED = ("_build", "generated", "auto_examples", "sg_execution_times.rst")
SHARED_FILES = ("bunny.ply", "bun000.ply", "armadillo.obj", "fertility.off", "fandisk.off",
                "spot.obj", "knot.mat", "hippo.mat", "knot.pts")

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """Build a copy of docs/ once; return (html folder, data folder or None, copied source).

    Without the whole shared data set, $CRUSTMESH_DATA names a missing folder, so that every
    example that needs a file prints its note.
    """
    root = tmp_path_factory.mktemp("docs")
    source = root / "docs"
    shutil.copytree(DOCS, source, ignore=shutil.ignore_patterns(*GENERATED, "*.png", "*.ply",
                                                                "*.html"))
    data = shared_data_dir()
    if data is not None and not all((data / name).is_file() for name in SHARED_FILES):
        data = None  # a partial data folder: the counts below assume all or none
    data_env = str(data) if data is not None else str(root / "no-data")
    env = dict(os.environ, MPLBACKEND="agg", CRUSTMESH_DATA=data_env)
    html = root / "html"
    result = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
         str(source), str(html)],
        env=env, capture_output=True, text=True, check=False,
    )
    assert result.returncode == 0, f"sphinx-build -W failed:\n{result.stdout}\n{result.stderr}"
    return html, data, source, data_env


def _public_modules():
    names = ["crustmesh"]
    for info in pkgutil.iter_modules(crustmesh.__path__):
        if not info.name.startswith("_") and info.name != "cli":
            names.append(f"crustmesh.{info.name}")
    return names


def _exported(module):
    """``__all__`` without modules; else the public classes and functions defined in it."""
    names = getattr(module, "__all__", None)
    if names is None:
        names = [name for name, obj in vars(module).items() if not name.startswith("_")
                 and getattr(obj, "__module__", None) == module.__name__]
    return [name for name in names if not inspect.ismodule(getattr(module, name))]


def test_every_public_name_is_documented(site):
    html = site[0]
    pages = html / "generated"
    for module_name in _public_modules():
        module = importlib.import_module(module_name)
        module_page = pages / f"{module_name}.html"
        assert module_page.is_file(), f"no API page for {module_name}"
        text = module_page.read_text(encoding="utf-8")
        for name in _exported(module):
            # Documented on its own page, or linked from here to the top-level name's page.
            own = pages / f"{module_name}.{name}.html"
            top = pages / f"crustmesh.{name}.html"
            assert own.is_file() or (top.is_file() and f"crustmesh.{name}.html" in text), (
                f"{module_name}.{name} has no page"
            )


def test_numpydoc_sections_are_rendered(site):
    html = site[0]
    text = (html / "generated" / "crustmesh.reconstruct.html").read_text(encoding="utf-8")
    for section in ("Parameters", "Returns", "Raises"):
        assert f">{section}" in text
    for parameter in inspect.signature(crustmesh.reconstruct).parameters:
        assert f">{parameter}<" in text, f"parameter {parameter} missing from the page"


def test_cli_page_lists_every_subcommand_and_option(site):
    from crustmesh.cli._main import build_parser

    html = site[0]
    text = (html / "cli.html").read_text(encoding="utf-8")
    parser = build_parser()
    subparsers = next(a for a in parser._actions if a.dest == "command")
    assert len(subparsers.choices) >= 6
    for name, subparser in subparsers.choices.items():
        assert f'id="{name}"' in text, f"subcommand {name} missing"
        for action in subparser._actions:
            for option in action.option_strings:
                assert option in text, f"crustmesh {name} {option} missing"


def _images(html: Path, example: str) -> list[str]:
    page = (html / "auto_examples" / f"{example}.html").read_text(encoding="utf-8")
    return sorted(set(re.findall(rf"sphx_glr_{example}_\d{{3}}\.png", page)))


def test_gallery_shows_the_pictures_its_examples_make(site):
    html, data, source, data_env = site
    with_data = {"plot_1_shared_models": 8, "plot_2_noisy_inputs": 3, "plot_3_pole_sweep": 4,
                 "plot_4_power_shape": 4, "plot_5_command_line": 1}
    without_data = {"plot_1_shared_models": 0, "plot_2_noisy_inputs": 3, "plot_3_pole_sweep": 2,
                    "plot_4_power_shape": 0, "plot_5_command_line": 0}
    expected = with_data if data is not None else without_data
    assert sorted(p.stem for p in (source / "examples").glob("plot_*.py")) == sorted(expected)
    for example, count in expected.items():
        images = _images(html, example)
        assert len(images) == count, f"{example}: {images}"
        for image in images:
            png = html / "_images" / image
            assert png.stat().st_size > 5000, f"{image} looks empty"
        page = (html / "auto_examples" / f"{example}.html").read_text(encoding="utf-8")
        # The note is the example's output: "skipped: <data folder>/<file> is absent ...".
        skipped = expected[example] < with_data[example]
        assert (f"skipped: {data_env}/" in page) == skipped, example
    # The scraper moved every picture out of the examples folder.
    assert not list((source / "examples").glob("*.png"))
