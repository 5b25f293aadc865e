"""Merging nearly coincident poles: a greedy cover of the polar balls, largest first."""

from __future__ import annotations

import logging

import numpy as np

from ..delaunay import native_module
from ._poles import Poles

logger = logging.getLogger(__name__)


def merge_poles(centres: np.ndarray, radii: np.ndarray, merge_radii: np.ndarray) -> np.ndarray:
    """Map every polar ball to a kept ball: itself or a larger one nearby.

    Balls are visited by decreasing radius; a ball is kept unless a kept ball's centre lies
    within its merge radius, so a merged ball lies inside its replacement grown by that
    distance. Uniform tubes and spheres give thousands of almost equal poles along a medial
    curve or at a centre, which this reduces to a few per feature size.

    Parameters
    ----------
    centres : (P, 3) ndarray of float64
        Ball centres.
    radii : (P,) ndarray of float64
        Ball radii, same units as the centres.
    merge_radii : (P,) ndarray of float64
        Distance within which each ball may be replaced; a ball with a merge radius that is
        not positive and finite is kept.

    Returns
    -------
    (P,) ndarray of int64
        Index of the replacing ball (``keeper[i] == i`` for kept balls). Without the native
        module every ball is kept.
    """
    native = native_module()
    if native is None:
        logger.info("pole merging needs the native module; keeping all %d poles", len(radii))
        return np.arange(len(radii), dtype=np.int64)
    return native.merge_poles(
        np.ascontiguousarray(centres, dtype=np.float64),
        np.ascontiguousarray(np.square(radii), dtype=np.float64),
        np.ascontiguousarray(merge_radii, dtype=np.float64),
    )


def pole_feature_sizes(poles: Poles, pole_indices: np.ndarray) -> np.ndarray:
    """Local feature size estimate of each pole: the smallest polar radius of its samples.

    Parameters
    ----------
    poles : Poles
        Poles of every sample.
    pole_indices : (P,) ndarray of int64
        Sorted distinct tetrahedra whose circumcentres are poles.

    Returns
    -------
    (P,) ndarray of float64
        Over the samples claiming each pole (as p+ or p-), the smallest of their finite polar
        radii; inf when no claiming sample has one.
    """
    return poles.pole_table(pole_indices).feature_sizes
