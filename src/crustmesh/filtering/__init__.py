"""Filtering the crust into a manifold, oriented, watertight surface (umbrella filter)."""

from ._crease_flips import CreaseFlips, recover_creases
from ._filter import FilterResult, filter_crust

__all__ = ["CreaseFlips", "FilterResult", "filter_crust", "recover_creases"]
