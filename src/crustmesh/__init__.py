"""crustmesh: watertight surface reconstruction from point clouds with Voronoi poles.

The main entry point is `reconstruct`; `normals` gives oriented normals of the samples,
`interop` the conversions from and to Open3D, trimesh, PyVista, pandas and laspy, and
`datasets` analytic test shapes.

The names below load on first use (PEP 562), so that ``import crustmesh.cli`` and
``crustmesh --help`` need neither NumPy nor the native module.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from ._version import __version__ as __version__

if TYPE_CHECKING:
    from . import datasets, interop, io
    from ._diagnostics import Diagnostics
    from ._mesh import Mesh
    from ._normals import normals
    from .delaunay import Triangulation, delaunay_tetrahedra
    from .errors import (
        BackendUnavailableError,
        CrustmeshError,
        CrustmeshWarning,
        DegenerateInputError,
        InputError,
        InputTypeError,
        MemoryLimitError,
        ReadError,
        TileError,
        WriteError,
    )
    from .io import read_mesh, read_points, write_mesh, write_points
    from .methods import reconstruct
    from .poles import Poles, compute_poles

#: Where each public name lives: a submodule ("") or a name in a module.
_SOURCES = {
    "datasets": "", "interop": "", "io": "",
    "Diagnostics": "._diagnostics",
    "Mesh": "._mesh",
    "normals": "._normals",
    "Triangulation": ".delaunay", "delaunay_tetrahedra": ".delaunay",
    **dict.fromkeys(
        ("BackendUnavailableError", "CrustmeshError", "CrustmeshWarning", "DegenerateInputError",
         "InputError", "InputTypeError", "MemoryLimitError", "ReadError", "TileError",
         "WriteError"),
        ".errors",
    ),
    **dict.fromkeys(("read_mesh", "read_points", "write_mesh", "write_points"), ".io"),
    "reconstruct": ".methods",
    "Poles": ".poles", "compute_poles": ".poles",
}

__all__ = [
    "BackendUnavailableError",
    "CrustmeshError",
    "CrustmeshWarning",
    "DegenerateInputError",
    "Diagnostics",
    "InputError",
    "InputTypeError",
    "MemoryLimitError",
    "Mesh",
    "Poles",
    "ReadError",
    "TileError",
    "Triangulation",
    "WriteError",
    "compute_poles",
    "datasets",
    "delaunay_tetrahedra",
    "interop",
    "io",
    "normals",
    "read_mesh",
    "read_points",
    "reconstruct",
    "write_mesh",
    "write_points",
]


def __getattr__(name: str):
    source = _SOURCES.get(name)
    if source is None:
        raise AttributeError(f"module 'crustmesh' has no attribute {name!r}")
    if source:
        value = getattr(importlib.import_module(source, __name__), name)
    else:
        value = importlib.import_module(f".{name}", __name__)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_SOURCES))
