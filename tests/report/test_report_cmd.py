
import pytest
from quality._meshes import icosphere

from crustmesh import Mesh
from crustmesh.cli import main


def test_report_and_png(tmp_path, capsys):
    from crustmesh import io

    pytest.importorskip("matplotlib")
    v, f = icosphere(2)
    mesh_path = tmp_path / "ball.obj"
    io.write_mesh(mesh_path, Mesh(v, f))
    out = tmp_path / "out" / "report.html"
    pngs = tmp_path / "png"
    assert (
        main(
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
    assert main(["report", str(tmp_path / "none.ply"), "-o", str(tmp_path / "r.html")]) == 2
