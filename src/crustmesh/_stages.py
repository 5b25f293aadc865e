"""Named, timed pipeline stages: the library logs them; the CLI may show them as progress."""

from __future__ import annotations

import logging
import time
from collections.abc import Iterator
from contextlib import contextmanager

logger = logging.getLogger("crustmesh.stages")


class StageTimer:
    """Collects wall-clock seconds per stage and logs each stage's start and end.

    Examples
    --------
    >>> timer = StageTimer()
    >>> with timer.stage("delaunay"):
    ...     pass
    >>> list(timer.timings)
    ['delaunay']
    """

    def __init__(self) -> None:
        self.timings: dict[str, float] = {}

    @contextmanager
    def stage(self, name: str) -> Iterator[None]:
        """Time the enclosed block under `name` (repeated names accumulate)."""
        logger.info("%s ...", name, extra={"stage": name, "event": "start"})
        start = time.perf_counter()
        finished = False
        try:
            yield
            finished = True
        finally:
            elapsed = time.perf_counter() - start
            self.timings[name] = self.timings.get(name, 0.0) + elapsed
            logger.info("%s %s in %.2f s", name, "done" if finished else "stopped", elapsed,
                        extra={"stage": name, "event": "end"})
