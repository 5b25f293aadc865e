"""Exceptions and warnings raised by crustmesh."""


class CrustmeshError(Exception):
    """Base class of every error crustmesh raises on purpose."""


class DegenerateInputError(CrustmeshError, ValueError):
    """The points cannot be triangulated in 3D (too few distinct points, coplanar, collinear)."""


class BackendUnavailableError(CrustmeshError, ImportError):
    """A requested computational backend is not installed; the message says how to get it."""


class ReadError(CrustmeshError, ValueError):
    """A file could not be read; the message names the file, the line or field, and the value."""


class WriteError(CrustmeshError, OSError):
    """A file could not be written; nothing is left half-written."""


class CrustmeshWarning(UserWarning):
    """A recoverable event, such as falling back to another backend."""
