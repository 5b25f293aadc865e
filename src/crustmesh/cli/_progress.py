"""Stage progress on a terminal: shown on stderr when it is a TTY, silent when piped or quiet."""

from __future__ import annotations

import logging
import sys
import time


class _StageProgress(logging.Handler):
    """Writes "stage ..." / "stage done in t s" lines for `crustmesh.stages` records.

    A record's ``event`` is "start", "end", "progress" (a step within a stage, such as a
    finished tile, shown until the next line) or "note" (a line that stays, such as a retried
    tile).
    """

    def __init__(self, stream) -> None:
        super().__init__(logging.INFO)
        self.stream = stream
        self.started: dict[str, float] = {}

    def emit(self, record: logging.LogRecord) -> None:
        stage = getattr(record, "stage", None)
        if stage is None:
            return
        if record.event == "start":
            self.started[stage] = time.perf_counter()
            self.stream.write(f"\r\033[K  {stage} ...")
        elif record.event == "progress":  # a step within the stage: overwritten by the next
            self.stream.write(f"\r\033[K  {record.getMessage()}")
        else:  # "end", or a "note" that stays on the screen
            self.stream.write(f"\r\033[K  {record.getMessage()}\n")
        self.stream.flush()


def install_progress(*, quiet: bool, verbose: bool, stream=None) -> None:
    """Configure logging for a CLI run: progress on a TTY, every record with `verbose`."""
    stream = sys.stderr if stream is None else stream
    root = logging.getLogger("crustmesh")
    for handler in list(root.handlers):
        if getattr(handler, "_crustmesh_cli", False):
            root.removeHandler(handler)
    if verbose:
        handler: logging.Handler = logging.StreamHandler(stream)
        handler.setFormatter(logging.Formatter("%(levelname)s %(name)s: %(message)s"))
        handler.setLevel(logging.DEBUG)
        root.setLevel(logging.DEBUG)
    elif not quiet and stream.isatty():
        handler = _StageProgress(stream)
        root.setLevel(logging.INFO)
    else:
        return
    handler._crustmesh_cli = True
    root.addHandler(handler)
