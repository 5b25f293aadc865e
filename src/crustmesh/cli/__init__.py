"""The `crustmesh` command line."""

from ._main import main

__all__ = ["main"]
