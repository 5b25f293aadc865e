import io
import logging

from crustmesh._stages import StageTimer
from crustmesh.cli._progress import install_progress


class FakeTTY(io.StringIO):
    def isatty(self):
        return True


def run_stages():
    timer = StageTimer()
    with timer.stage("delaunay"):
        pass
    with timer.stage("poles"):
        pass
    return timer


def teardown_function():
    install_progress(quiet=True, verbose=False)  # removes the CLI handler again
    logging.getLogger("crustmesh").setLevel(logging.NOTSET)


def test_progress_on_a_terminal():
    stream = FakeTTY()
    install_progress(quiet=False, verbose=False, stream=stream)
    timer = run_stages()
    text = stream.getvalue()
    assert "delaunay ..." in text and "delaunay done in" in text and "poles done in" in text
    assert set(timer.timings) == {"delaunay", "poles"}


def test_quiet_when_piped_or_asked():
    for stream, quiet in ((io.StringIO(), False), (FakeTTY(), True)):
        install_progress(quiet=quiet, verbose=False, stream=stream)
        run_stages()
        assert stream.getvalue() == ""
