import pytest
from quality._meshes import torus

from crustmesh import Mesh

from ._png import read_png

pytest.importorskip("matplotlib")

from crustmesh.report import VIEWS, render_png  # noqa: E402


def test_montage(tmp_path):
    v, f = torus(48, 16)
    out = render_png(Mesh(v, f), tmp_path / "docs" / "torus.png", size=(640, 480))
    img = read_png(out)
    assert img.shape[:2] == (480, 640)
    rgb = img[..., :3].astype(int)
    # Four panels, each with some of the shaded surface in it.
    for panel in (rgb[:240, :320], rgb[:240, 320:], rgb[240:, :320], rgb[240:, 320:]):
        surface = panel[..., 2] - panel[..., 0] > 20
        assert surface.mean() > 0.03
        assert panel[surface].std() > 3  # shaded, not flat


def test_single_view_and_decimation(tmp_path):
    v, f = torus(200, 100)  # 40,000 faces
    out = render_png(
        Mesh(v, f), tmp_path / "one.png", views=("iso",), size=(300, 300), max_faces=5000
    )
    assert read_png(out).shape[:2] == (300, 300)


def test_invalid_input(tmp_path):
    v, f = torus(8, 4)
    with pytest.raises(ValueError, match="views must be one of"):
        render_png(Mesh(v, f), tmp_path / "x.png", views=("diagonal",))
    with pytest.raises(ValueError, match="size"):
        render_png(Mesh(v, f), tmp_path / "x.png", size=(0, 10))
    with pytest.raises(ValueError, match="up must be one of"):
        render_png(Mesh(v, f), tmp_path / "x.png", up="w")
    assert set(VIEWS) >= {"front", "side", "top", "iso"}
