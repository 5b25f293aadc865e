"""crustmesh: watertight surface reconstruction from point clouds with Voronoi poles.

The main entry point is `reconstruct`; `normals` gives oriented normals of the samples,
`interop` the conversions from and to Open3D, trimesh, PyVista, pandas and laspy, and
`datasets` analytic test shapes.
"""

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


def __getattr__(name: str) -> str:
    # __version__ on first use: importlib.metadata alone is a sixth of the CLI's start-up.
    if name == "__version__":
        from importlib.metadata import PackageNotFoundError, version

        try:
            return version("crustmesh")
        except PackageNotFoundError:  # pragma: no cover - running from a source tree
            return "0+unknown"
    raise AttributeError(f"module 'crustmesh' has no attribute {name!r}")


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
    "normals",
    "interop",
    "io",
    "read_mesh",
    "read_points",
    "reconstruct",
    "write_mesh",
    "write_points",
]
