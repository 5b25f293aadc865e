"""Filtering the crust into a manifold, oriented, watertight surface (umbrella filter)."""

from ._filter import FilterResult, filter_crust

__all__ = ["FilterResult", "filter_crust"]
