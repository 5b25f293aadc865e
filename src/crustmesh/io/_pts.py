"""Power Crust ``.pts``: one ``x y z`` per line.

Lines starting with ``%`` or ``#`` and blank lines are ignored; extra fields after z are
ignored. A Leica-style first line holding only the number of points is accepted and checked.
"""

from __future__ import annotations

from pathlib import Path

from ._pointcloud import PointCloud
from ._registry import register_reader, register_writer
from ._xyz import read_delimited, write_xyz


def read_pts(path: Path) -> PointCloud:
    """Read a ``.pts`` file.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    PointCloud
    """
    return read_delimited(path, format_name="pts", header=False, count_line=True)


register_reader(".pts", name="pts", points=read_pts)
register_writer(".pts", name="pts", points=write_xyz)
