"""Atomic file output: write to a temporary file beside the target, then rename it into place."""

from __future__ import annotations

import contextlib
import logging
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import BinaryIO

from ..errors import InputError, WriteError

__all__ = ["atomic_output", "write_text_atomic"]

logger = logging.getLogger(__name__)

_UMASK: int | None = None


def _umask() -> int:
    # os.umask can only be read by setting it; do it once and restore it at once.
    global _UMASK
    if _UMASK is None:
        current = os.umask(0o022)
        os.umask(current)
        _UMASK = current
    return _UMASK


@contextlib.contextmanager
def atomic_output(path: Path) -> Iterator[BinaryIO]:
    """Open a temporary file in the folder of `path`; on success rename it to `path`.

    Parameters
    ----------
    path : Path
        The destination. An existing file there is replaced only once the new content is
        complete.

    Yields
    ------
    BinaryIO
        The open temporary file.

    Raises
    ------
    WriteError
        If the file system fails (an OSError) or the content breaks a rule of the format (an
        `InputError` from the writer), naming `path`. Any other exception (a bug in a writer,
        KeyboardInterrupt) is re-raised as it is. In every case the temporary file is removed
        and an existing `path` is left as it was.
    """
    directory = path.parent if str(path.parent) else Path(".")
    try:
        handle = tempfile.NamedTemporaryFile(
            mode="wb", dir=directory, prefix=f".{path.name}.", suffix=".tmp", delete=False
        )
    except OSError as exc:
        raise WriteError(f"{path}: cannot create a temporary file in {directory}: {exc}") from exc
    tmp_name = handle.name
    try:
        with handle:
            yield handle  # type: ignore[misc]
            handle.flush()
            os.fsync(handle.fileno())
        # NamedTemporaryFile creates the file 0600; give the result the usual permissions.
        mode = path.stat().st_mode & 0o7777 if path.exists() else 0o666 & ~_umask()
        os.chmod(tmp_name, mode)
        os.replace(tmp_name, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp_name)
        if isinstance(exc, WriteError) or not isinstance(exc, (OSError, InputError)):
            raise
        raise WriteError(f"{path}: write failed, nothing written: {exc}") from exc
    logger.debug("wrote %s", path)


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """Write `text` as UTF-8 to `path` through `atomic_output`; return the path."""
    target = Path(os.fspath(path))
    with atomic_output(target) as handle:
        handle.write(text.encode("utf-8"))
    return target
