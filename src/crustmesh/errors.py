"""Exceptions and warnings raised by crustmesh.

`InputError` and its subclasses mean the caller's input or options break a documented rule (the
command line exits 2 for them); any other exception from crustmesh is a bug to report.
"""


class CrustmeshError(Exception):
    """Base class of every error crustmesh raises on purpose."""


class InputError(CrustmeshError, ValueError):
    """An argument or input breaks a rule; the message names it, the rule and what was received."""


class InputTypeError(InputError, TypeError):
    """An argument has the wrong type; the message names it and the type received."""


class DegenerateInputError(InputError):
    """The points cannot be reconstructed (too few distinct points, flat, no faces result)."""


class BackendUnavailableError(CrustmeshError, ImportError):
    """A requested computational backend is not installed; the message says how to get it."""


class MemoryLimitError(CrustmeshError, MemoryError):
    """The work would not fit in the memory available; it was refused before it started."""


class TileError(CrustmeshError, RuntimeError):
    """A tile of a tiled reconstruction failed on every try; the message names it and its bounds."""


class ReadError(InputError):
    """A file could not be read; the message names the file, the line or field, and the value."""


class WriteError(CrustmeshError, OSError):
    """A file could not be written; nothing is left half-written."""


class CrustmeshWarning(UserWarning):
    """A recoverable event, such as falling back to another backend."""
