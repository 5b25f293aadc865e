"""pandas ``DataFrame``: columns x, y, z (any case) and the other numeric columns."""

from __future__ import annotations

import logging
from typing import Any

import numpy as np

from ..errors import InputError, InputTypeError
from ._convert import group_fields, type_name

logger = logging.getLogger(__name__)

_AXES = ("x", "y", "z")


def _axis_columns(obj: Any, name: str) -> list[Any]:
    columns = getattr(obj, "columns", None)
    if columns is None:  # a Series or another pandas object
        raise InputTypeError(
            f"{name}: {type_name(obj)} is not a DataFrame with columns x, y, z"
        )
    found = []
    for axis in _AXES:
        matches = [c for c in columns if str(c).lower() == axis]
        if not matches:
            listed = ", ".join(repr(str(c)) for c in columns[:12])
            raise InputError(
                f"{name}: {type_name(obj)} has no column {axis!r} (any case); its columns: "
                f"{listed or 'none'}"
            )
        if len(matches) > 1:
            raise InputError(
                f"{name}: {type_name(obj)} has several columns named {axis!r} in some case: "
                f"{matches}"
            )
        column = obj[matches[0]]
        if column.dtype.kind not in "iuf":
            raise InputTypeError(
                f"{name}: {type_name(obj)} column {matches[0]!r} must hold numbers; got dtype "
                f"{column.dtype}"
            )
        found.append(matches[0])
    return found


def coordinates(obj: Any, name: str) -> np.ndarray:
    """(N, 3) float64 from the x, y, z columns."""
    columns = _axis_columns(obj, name)
    return np.column_stack([obj[c].to_numpy(dtype=np.float64, na_value=np.nan)
                            for c in columns])


def point_data(obj: Any) -> dict[str, np.ndarray]:
    """Return the numeric and boolean columns but x, y, z (others are left out, logged)."""
    axes = set(_axis_columns(obj, "points"))
    fields, skipped = {}, []
    for column in obj.columns:
        if column in axes:
            continue
        values = obj[column]
        if values.dtype.kind in "biuf":
            fields[str(column)] = values.to_numpy()
        else:
            skipped.append(str(column))
    if skipped:
        logger.info("DataFrame columns %s are not numbers and are not kept", skipped)
    return group_fields(fields)
