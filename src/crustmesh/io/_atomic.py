"""Atomic file output: write to a temporary file beside the target, then rename it into place."""

from __future__ import annotations

import contextlib
import logging
import os
import secrets
from collections.abc import Iterator
from pathlib import Path
from typing import BinaryIO

from ..errors import InputError, WriteError

__all__ = ["atomic_output", "write_text_atomic"]

logger = logging.getLogger(__name__)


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
    # A name of our own, opened exclusively: the new file gets the usual 0o666 & ~umask mode.
    tmp = path.parent / f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp"
    try:
        handle = open(tmp, "xb")
    except OSError as exc:
        raise WriteError(f"{path}: cannot create a temporary file in {path.parent}: {exc}") from exc
    try:
        with handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        if path.exists():
            os.chmod(tmp, path.stat().st_mode & 0o7777)
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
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
