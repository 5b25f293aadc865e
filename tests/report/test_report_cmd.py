import argparse

import pytest
from quality._meshes import icosphere

from crustmesh import Mesh


def _run(argv):
    """Run through crustmesh's own CLI when `report` is wired in, else through its parser."""
    from crustmesh.cli import _main

    parser = _main.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    if "report" in sub.choices:
        return _main.main(argv)
    from crustmesh.cli import _report_cmd

    parser = argparse.ArgumentParser(prog="crustmesh")
    parser.add_argument("-q", "--quiet", action="store_true")
    _report_cmd.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except (ValueError, TypeError, FileNotFoundError):
        return 2


def test_report_and_png(tmp_path, capsys):
    io = pytest.importorskip("crustmesh.io")
    pytest.importorskip("matplotlib")
    v, f = icosphere(2)
    mesh_path = tmp_path / "ball.obj"
    io.write_mesh(mesh_path, Mesh(v, f))
    out = tmp_path / "out" / "report.html"
    pngs = tmp_path / "png"
    assert (
        _run(
            [
                "report",
                str(mesh_path),
                "-o",
                str(out),
                "--png",
                str(pngs),
                "--reference",
                str(mesh_path),
                "--title",
                "Ball",
            ]
        )
        == 0
    )
    assert out.is_file() and "<title>Ball</title>" in out.read_text()
    assert (pngs / "ball.png").is_file()
    assert "wrote" in capsys.readouterr().out


def test_report_bad_input(tmp_path):
    assert _run(["report", str(tmp_path / "none.ply"), "-o", str(tmp_path / "r.html")]) == 2
