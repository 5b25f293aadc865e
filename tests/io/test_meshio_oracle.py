"""OBJ, OFF and STL against meshio, an independent reader and writer of the same formats."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh import Mesh
from crustmesh.io import read_mesh, write_mesh

meshio = pytest.importorskip("meshio")
# meshio tells ASCII from binary STL by reading bytes 80-84 as a uint32 facet count and
# multiplying it by 50 in uint32, which overflows (a warning) on most ASCII files.
pytestmark = pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")

CASES = [(".obj", False), (".off", False), (".stl", False), (".stl", True)]


def corners(vertices, faces, binary):
    """The triangles' corner coordinates, as binary STL (float32) stores them when `binary`."""
    return (vertices.astype(np.float32) if binary else vertices)[faces]


@pytest.mark.parametrize(("suffix", "binary"), CASES)
def test_meshio_reads_what_we_write(tmp_path, random_mesh, suffix, binary):
    path = tmp_path / f"ours{suffix}"
    write_mesh(path, random_mesh, binary=binary)
    theirs = meshio.read(path)
    triangles = theirs.get_cells_type("triangle")
    assert len(triangles) == random_mesh.n_faces
    np.testing.assert_array_equal(theirs.points[triangles],
                                  corners(random_mesh.vertices, random_mesh.faces, binary))
    if suffix != ".stl":  # indexed formats keep the vertices and the faces as they are
        np.testing.assert_array_equal(theirs.points, random_mesh.vertices)
        np.testing.assert_array_equal(triangles, random_mesh.faces)


@pytest.mark.parametrize(("suffix", "binary"), CASES)
def test_we_read_what_meshio_writes(tmp_path, rng, suffix, binary):
    vertices = rng.normal(size=(60, 3)) * 10.0 ** rng.integers(-6, 6, (60, 1))
    faces = np.concatenate([np.arange(60).reshape(20, 3), rng.integers(0, 60, (40, 3))])
    path = tmp_path / f"theirs{suffix}"
    options = {"binary": binary} if suffix == ".stl" else {}
    meshio.write(path, meshio.Mesh(vertices, [("triangle", faces)]), **options)
    ours = read_mesh(path)
    np.testing.assert_array_equal(ours.vertices[ours.faces], corners(vertices, faces, binary))
    if suffix != ".stl":
        np.testing.assert_array_equal(ours.vertices, vertices)
        np.testing.assert_array_equal(ours.faces, faces)


def test_meshio_quads_are_fan_triangulated(tmp_path):
    vertices = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1.0]])
    path = tmp_path / "quads.obj"
    meshio.write(path, meshio.Mesh(vertices, [("quad", [[0, 1, 2, 3]]), ("triangle",
                                                                         [[0, 1, 4]])]))
    mesh = read_mesh(path)
    assert isinstance(mesh, Mesh)
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2], [0, 2, 3], [0, 1, 4]])
