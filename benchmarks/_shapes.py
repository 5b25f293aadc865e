"""Shapes the tests do not use, for the benchmarks: an ellipsoid with three different axes, a
thin torus, and a closed mesh (a shared model) standing in for an analytic shape."""

from __future__ import annotations

import numpy as np

from crustmesh.datasets import Sample, Shape


class Ellipsoid(Shape):
    """Ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 (genus 0): curvature varying tenfold."""

    name = "ellipsoid"
    genus = 0

    def __init__(self, axes=(1.0, 0.6, 0.3)) -> None:
        self.axes = np.asarray(axes, dtype=float)

    def bounds(self):
        return -self.axes, self.axes

    def signed_distance(self, points):
        # The closest point is x_i = a_i^2 y_i / (a_i^2 + t) with sum (a_i y_i / (a_i^2 + t))^2
        # = 1 (Lagrange); the left side falls monotonically in t > -min a_i^2: bisection.
        a2 = self.axes**2
        y = np.abs(np.asarray(points, dtype=float))
        lo = np.full(len(y), -a2.min())
        hi = np.linalg.norm(y, axis=1) * self.axes.max() + 1.0
        for _ in range(100):
            t = 0.5 * (lo + hi)
            above = np.sum((self.axes * y / (a2 + t[:, None])) ** 2, axis=1) > 1
            lo, hi = np.where(above, t, lo), np.where(above, hi, t)
        d = np.linalg.norm(a2 * y / (a2 + t[:, None]) - y, axis=1)
        return np.where(np.sum(y**2 / a2, axis=1) < 1, -d, d)

    def _sample_surface(self, n, rng):
        a, parts, count = self.axes, [], 0
        while count < n:  # area element of x = a u over the unit sphere: prod(a) |u / a|
            u = rng.normal(size=(2 * n, 3))
            u /= np.linalg.norm(u, axis=1, keepdims=True)
            keep = rng.uniform(0, 1 / a.min(), size=2 * n) < np.linalg.norm(u / a, axis=1)
            parts.append(u[keep])
            count += int(keep.sum())
        x = a * np.concatenate(parts)[:n]
        normals = x / a**2
        return x, normals / np.linalg.norm(normals, axis=1, keepdims=True)


def ellipsoid(n: int, *, noise: float = 0.0, rng=0) -> Sample:
    """Uniform random samples of the (1, 0.6, 0.3) ellipsoid; see `Shape.sample`."""
    return Ellipsoid().sample(n, noise=noise, rng=rng)


def thin_torus(n: int, *, noise: float = 0.0, rng=0) -> Sample:
    """Uniform random samples of a torus with minor radius 0.2 (the built-in one: 0.35)."""
    from crustmesh import datasets

    return datasets.torus(n, minor_radius=0.2, noise=noise, rng=rng)


class MeshTruth:
    """A closed triangle mesh as the truth: its vertices are the clean samples.

    Parameters
    ----------
    path : path-like
        A closed mesh file (OFF, OBJ, PLY, STL).
    """

    def __init__(self, path) -> None:
        from crustmesh import read_mesh
        from crustmesh.quality import mesh_topology

        mesh = read_mesh(path)
        used = np.unique(mesh.faces)
        self.vertices, self.faces = mesh.vertices, mesh.faces
        self.points = mesh.vertices[used]
        self.genus = mesh_topology(mesh.faces, len(mesh.vertices)).genus

    def distance(self, points) -> np.ndarray:
        """(M,) distance from (M, 3) points to the mesh's surface."""
        from crustmesh.quality import point_mesh_distance

        return point_mesh_distance(points, self.vertices, self.faces)[0]

    def bbox_diagonal(self) -> float:
        """Length of the bounding-box diagonal of the mesh's vertices."""
        return float(np.linalg.norm(self.points.max(axis=0) - self.points.min(axis=0)))

    def sample(self, n=None, *, noise: float = 0.0, rng=None) -> Sample:
        """The used vertices (`n` is ignored), with Gaussian noise of `noise` x the diagonal."""
        rng = np.random.default_rng(rng)
        moved = self.points + rng.normal(scale=noise * self.bbox_diagonal(),
                                         size=self.points.shape)
        return Sample(moved, np.full_like(moved, np.nan), self)


def make(name: str):
    """The sampler called `name`: a built-in shape's or one of this module's."""
    from crustmesh import datasets

    return {"ellipsoid": ellipsoid, "thin_torus": thin_torus}.get(name) or getattr(datasets, name)
