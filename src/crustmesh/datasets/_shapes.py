"""Analytic shapes with exact distance functions and uniform random surface samplers."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import as_points, check_range
from ..errors import InputError


@dataclass(frozen=True)
class Sample:
    """Random samples of a shape's surface.

    Attributes
    ----------
    points : (N, 3) ndarray of float64
        Samples, with noise when asked for.
    normals : (N, 3) ndarray of float64
        Outward unit normals of the noise-free samples.
    shape : Shape
        The shape sampled (its exact distance function, genus, bounding box).
    """

    points: np.ndarray
    normals: np.ndarray
    shape: Shape


class Shape:
    """A closed smooth surface: sampling, exact unsigned distance and outward normals."""

    name: str = "shape"
    genus: int = 0

    def distance(self, points: np.ndarray) -> np.ndarray:
        """(N,) unsigned distance from (N, 3) points to the surface, same units."""
        return np.abs(self.signed_distance(as_points(points)))

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """(N,) signed distance of (N, 3) points, negative inside."""
        raise NotImplementedError

    def bbox_diagonal(self) -> float:
        """Length of the bounding-box diagonal of the noise-free surface."""
        lo, hi = self.bounds()
        return float(np.linalg.norm(hi - lo))

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper (3,) corners of the surface's bounding box."""
        raise NotImplementedError

    def _sample_surface(self, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def sample(self, n: int, *, noise: float = 0.0, rng=None) -> Sample:
        """Draw `n` points uniformly (by area) on the surface.

        Parameters
        ----------
        n : int
            Number of samples, >= 4.
        noise : float
            Standard deviation of isotropic Gaussian noise added to each coordinate, as a
            fraction of the bounding-box diagonal. Default: 0.
        rng : int or numpy.random.Generator, optional
            Seed or generator.

        Returns
        -------
        Sample
        """
        if int(n) != n or n < 4:
            raise InputError(f"n must be an integer >= 4; got {n!r}")
        check_range(noise, "noise", 0.0)
        rng = np.random.default_rng(rng)
        points, normals = self._sample_surface(int(n), rng)
        if noise > 0:
            points = points + rng.normal(scale=noise * self.bbox_diagonal(), size=points.shape)
        return Sample(np.ascontiguousarray(points), normals, self)


class Sphere(Shape):
    """Sphere of a given radius centred at the origin."""

    name = "sphere"
    genus = 0

    def __init__(self, radius: float = 1.0) -> None:
        self.radius = check_range(radius, "radius", 0.0, low_open=True)

    def signed_distance(self, points):
        return np.linalg.norm(points, axis=1) - self.radius

    def bounds(self):
        return np.full(3, -self.radius), np.full(3, self.radius)

    def _sample_surface(self, n, rng):
        normals = rng.normal(size=(n, 3))
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        return self.radius * normals, normals


class Torus(Shape):
    """Torus around the z axis: major radius R (to the tube's centre), minor radius r."""

    name = "torus"
    genus = 1

    def __init__(self, major_radius: float = 1.0, minor_radius: float = 0.35) -> None:
        self.major_radius = check_range(major_radius, "major_radius", 0.0, low_open=True)
        self.minor_radius = check_range(
            minor_radius, "minor_radius", 0.0, self.major_radius, low_open=True, high_open=True
        )

    def signed_distance(self, points):
        ring = np.hypot(points[:, 0], points[:, 1]) - self.major_radius
        return np.hypot(ring, points[:, 2]) - self.minor_radius

    def bounds(self):
        R, r = self.major_radius, self.minor_radius
        return np.array([-R - r, -R - r, -r]), np.array([R + r, R + r, r])

    def _sample_surface(self, n, rng):
        R, r = self.major_radius, self.minor_radius
        u = np.empty(0)
        v = np.empty(0)
        while len(u) < n:  # area element (R + r cos v): rejection sampling on v
            cand = rng.uniform(0, 2 * np.pi, size=2 * n)
            keep = rng.uniform(0, R + r, size=2 * n) < R + r * np.cos(cand)
            v = np.concatenate([v, cand[keep]])
            u = np.concatenate([u, rng.uniform(0, 2 * np.pi, size=int(keep.sum()))])
        u, v = u[:n], v[:n]
        normals = np.stack([np.cos(v) * np.cos(u), np.cos(v) * np.sin(u), np.sin(v)], axis=1)
        centre = np.stack([R * np.cos(u), R * np.sin(u), np.zeros(n)], axis=1)
        return centre + r * normals, normals


class KnotTube(Shape):
    """Tube of radius `tube_radius` around a trefoil knot.

    The core curve is c(t) = (sin t + 2 sin 2t, cos t - 2 cos 2t, -sin 3t), t in [0, 2 pi).
    """

    name = "knot"
    genus = 1
    _N_CURVE = 20000

    def __init__(self, tube_radius: float = 0.4) -> None:
        self.tube_radius = check_range(
            tube_radius, "tube_radius", 0.0, 0.6, low_open=True, high_open=True
        )
        t = np.linspace(0.0, 2 * np.pi, self._N_CURVE, endpoint=False)
        self._t = t
        self._curve = self.curve(t)
        from scipy.spatial import cKDTree  # here, not at import: it costs 0.25 s

        self._tree = cKDTree(self._curve)

    @staticmethod
    def curve(t: np.ndarray) -> np.ndarray:
        """(len(t), 3) points of the trefoil core curve."""
        return np.stack(
            [np.sin(t) + 2 * np.sin(2 * t), np.cos(t) - 2 * np.cos(2 * t), -np.sin(3 * t)], axis=1
        )

    @staticmethod
    def _tangent(t):
        return np.stack(
            [np.cos(t) + 4 * np.cos(2 * t), -np.sin(t) + 4 * np.sin(2 * t), -3 * np.cos(3 * t)],
            axis=1,
        )

    @staticmethod
    def _second(t):
        return np.stack(
            [-np.sin(t) - 8 * np.sin(2 * t), -np.cos(t) + 8 * np.cos(2 * t), 9 * np.sin(3 * t)],
            axis=1,
        )

    def distance_to_curve(self, points: np.ndarray) -> np.ndarray:
        """(N,) distance from points to the core curve (polyline seed + Newton refinement)."""
        _, idx = self._tree.query(points)
        t = self._t[idx]
        for _ in range(4):  # Newton on f(t) = (c(t) - x) . c'(t)
            diff = self.curve(t) - points
            d1, d2 = self._tangent(t), self._second(t)
            f = np.einsum("ij,ij->i", diff, d1)
            df = np.einsum("ij,ij->i", d1, d1) + np.einsum("ij,ij->i", diff, d2)
            t = t - f / df
        return np.linalg.norm(self.curve(t) - points, axis=1)

    def signed_distance(self, points):
        return self.distance_to_curve(points) - self.tube_radius

    def bounds(self):
        lo = self._curve.min(axis=0) - self.tube_radius
        hi = self._curve.max(axis=0) + self.tube_radius
        return lo, hi

    def _frame(self, t):
        tangent = self._tangent(t)
        tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
        helper = np.where(np.abs(tangent[:, 2:3]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]])
        e1 = np.cross(tangent, helper)
        e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
        return e1, np.cross(tangent, e1)

    def _position(self, t, theta):
        e1, e2 = self._frame(t)
        normal = np.cos(theta)[:, None] * e1 + np.sin(theta)[:, None] * e2
        return self.curve(t) + self.tube_radius * normal, normal

    def _sample_surface(self, n, rng):
        # Area element |c'(t)| (1 - a kappa cos(angle to the principal normal)): rejection
        # sampling against its bound, evaluated exactly from c', c''.
        a = self.tube_radius
        pts, nrm = [], []
        count = 0
        speed_max = np.linalg.norm(self._tangent(self._t), axis=1).max()
        while count < n:
            t = rng.uniform(0, 2 * np.pi, size=2 * n)
            theta = rng.uniform(0, 2 * np.pi, size=2 * n)
            x, normal = self._position(t, theta)
            d1, d2 = self._tangent(t), self._second(t)
            speed = np.linalg.norm(d1, axis=1)
            accel_perp = d2 - (np.einsum("ij,ij->i", d2, d1) / speed**2)[:, None] * d1
            stretch = 1.0 - a * np.einsum("ij,ij->i", accel_perp, normal) / speed**2
            weight = speed * stretch
            keep = rng.uniform(0, speed_max * (1 + a * 10.0), size=2 * n) < weight
            pts.append(x[keep])
            nrm.append(normal[keep])
            count += int(keep.sum())
        return np.concatenate(pts)[:n], np.concatenate(nrm)[:n]


def sphere(n: int = 20000, *, radius: float = 1.0, noise: float = 0.0, rng=0) -> Sample:
    """Uniform random samples of a sphere (genus 0). See `Shape.sample`."""
    return Sphere(radius).sample(n, noise=noise, rng=rng)


def torus(
    n: int = 20000,
    *,
    major_radius: float = 1.0,
    minor_radius: float = 0.35,
    noise: float = 0.0,
    rng=0,
) -> Sample:
    """Uniform random samples of a torus (genus 1). See `Shape.sample`."""
    return Torus(major_radius, minor_radius).sample(n, noise=noise, rng=rng)


def knot(n: int = 20000, *, tube_radius: float = 0.4, noise: float = 0.0, rng=0) -> Sample:
    """Uniform random samples of a trefoil-knot tube (genus 1). See `Shape.sample`."""
    return KnotTube(tube_radius).sample(n, noise=noise, rng=rng)


#: The built-in shapes by name (what `shape_by_name` and the CLI's ``--reference`` accept).
SHAPES = {"sphere": Sphere, "torus": Torus, "knot": KnotTube}


def shape_by_name(name: str) -> Shape:
    """Return the built-in shape called `name` ("sphere", "torus" or "knot"), default size."""
    if name not in SHAPES:
        raise InputError(f"shape must be one of {', '.join(map(repr, SHAPES))}; got {name!r}")
    return SHAPES[name]()
