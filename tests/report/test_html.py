import base64
import json
import re
from html.parser import HTMLParser

import numpy as np
import pytest
from quality._meshes import icosphere, torus

from crustmesh import Mesh
from crustmesh.report import write_report

from ._fixtures import medial_axis, open_grid, reconstruction_like, sweep


class _Collector(HTMLParser):
    VOID = {"meta", "img", "br", "input", "hr", "link", "rect", "line"}

    def __init__(self):
        super().__init__()
        self.tags, self.stack, self.errors = [], [], []
        self.scripts, self.text = [], []
        self._in_script = False

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))
        if tag not in self.VOID:
            self.stack.append(tag)
        self._in_script = tag == "script"
        if tag == "script":
            self.scripts.append([dict(attrs), ""])

    def handle_startendtag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))

    def handle_endtag(self, tag):
        if tag in self.VOID:
            return
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"unexpected </{tag}> with open {self.stack[-3:]}")
            if tag in self.stack:
                while self.stack and self.stack.pop() != tag:
                    pass
        else:
            self.stack.pop()
        self._in_script = False

    def handle_data(self, data):
        if self._in_script:
            self.scripts[-1][1] += data
        else:
            self.text.append(data)


def _parse(path):
    parser = _Collector()
    parser.feed(path.read_text(encoding="utf-8"))
    parser.close()
    return parser


def _payload(parser):
    ((attrs, text),) = [s for s in parser.scripts if s[0].get("type") == "application/json"]
    assert attrs["id"] == "crustmesh-data"
    return json.loads(text)


def _layer_arrays(layer):
    pos = np.frombuffer(base64.b64decode(layer["positions"]), "<f4").reshape(-1, 3)
    idx = None
    if "indices" in layer:
        width = 3 if layer["kind"] == "triangles" else 2
        idx = np.frombuffer(base64.b64decode(layer["indices"]), "<u4").reshape(-1, width)
    return pos, idx


@pytest.fixture(scope="module")
def full_report(tmp_path_factory):
    pytest.importorskip("matplotlib")
    mesh = reconstruction_like()
    path = tmp_path_factory.mktemp("report") / "sub" / "report.html"
    points = mesh.vertices + 0.01
    out = write_report(
        path,
        mesh,
        points=points,
        medial_axis=medial_axis(),
        sweep=sweep(),
        reference=mesh.vertices * 1.001,
        title="A <test> report",
    )
    return out, mesh


def test_self_contained(full_report):
    path, _ = full_report
    text = path.read_text(encoding="utf-8")
    assert "http://" not in text and "https://" not in text
    assert not re.search(r"<script[^>]*\bsrc\s*=", text, re.I)
    assert not re.search(r"<link\b", text, re.I)
    parser = _parse(path)
    for tag, attrs in parser.tags:
        for key in ("src", "href"):
            if key in attrs:
                assert attrs[key].startswith("data:"), (tag, attrs[key][:40])
    assert not parser.errors, parser.errors
    assert parser.stack == []  # every element closed


def test_tables_and_plots(full_report):
    path, mesh = full_report
    parser = _parse(path)
    text = " ".join(parser.text)
    # Diagnostics, including timings per stage and removed/warnings.
    for needle in (
        "Diagnostics",
        "Timings per stage",
        "delaunay",
        "0.125",
        "normal filter",
        "a warning for the report",
        "crust",
    ):
        assert needle in text, needle
    # Quality table.
    for needle in (
        "Topology",
        "Euler characteristic",
        "genus",
        "Triangle quality",
        "min_angle_deg",
        "Normals vs pole vectors",
        "Distance to reference",
        "Hausdorff",
        "surface area",
        "volume",
    ):
        assert needle in text, needle
    assert "A <test> report" in text  # escaped in the page, text again once parsed
    # Four inline SVG histograms, two PNG sweep plots.
    svgs = [t for t, _ in parser.tags if t == "svg"]
    assert len(svgs) == 4
    imgs = [a for t, a in parser.tags if t == "img"]
    assert len(imgs) == 2 and all(a["src"].startswith("data:image/png;base64,") for a in imgs)
    assert {a["alt"] for a in imgs} == {
        "Bad poles vs noise threshold",
        "Total poles vs noise threshold",
    }
    assert "published (bad / total)" in text and "909 / 1528" in text


def test_embedded_geometry(full_report):
    path, mesh = full_report
    data = _payload(_parse(path))
    layers = {layer["label"]: layer for layer in data["layers"]}
    assert set(layers) >= {
        "mesh",
        "input points",
        "poles p+",
        "poles p\u2212",
        "samples with bad poles",
        "vertices without an umbrella",
        "medial axis",
    }
    pos, tri = _layer_arrays(layers["mesh"])
    np.testing.assert_allclose(pos[tri], mesh.vertices[mesh.faces].astype(np.float32), rtol=1e-6)
    assert layers["mesh"]["n"] == mesh.n_faces and layers["mesh"]["visible"]
    neg, _ = _layer_arrays(layers["poles p\u2212"])
    assert len(neg) == np.isfinite(mesh.vertex_data["pole_negative"]).all(axis=1).sum()
    bad, _ = _layer_arrays(layers["samples with bad poles"])
    np.testing.assert_allclose(bad, mesh.vertices[mesh.vertex_data["bad_pole"]], rtol=1e-6)
    ma = layers["medial axis"]
    assert ma["kind"] == "triangles" and "values" in ma and ma["alpha"] < 1
    values = np.frombuffer(base64.b64decode(ma["values"]), "<f4")
    assert values.min() == 0 and values.max() == pytest.approx(1)
    lo, hi = np.array(data["bbox"])
    np.testing.assert_allclose(lo, mesh.vertices.min(0))
    np.testing.assert_allclose(hi, mesh.vertices.max(0))


def test_boundary_edges_layer(tmp_path):
    mesh = open_grid()
    out = write_report(tmp_path / "grid.html", mesh)
    data = _payload(_parse(out))
    layers = {layer["label"]: layer for layer in data["layers"]}
    pos, seg = _layer_arrays(layers["boundary edges"])
    assert layers["boundary edges"]["kind"] == "lines" and len(seg) == 20
    # Every segment joins two boundary vertices of the 6 x 4 grid.
    ends = pos[seg].reshape(-1, 3)
    on_edge = (ends[:, 0] == 0) | (ends[:, 0] == 6) | (ends[:, 1] == 0) | (ends[:, 1] == 4)
    assert on_edge.all()
    assert "No diagnostics" in out.read_text()


def test_medial_curve_is_drawn_as_lines(tmp_path):
    angle = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    circle = np.c_[np.cos(angle), np.sin(angle), np.zeros(40)]
    curve = Mesh(circle, np.zeros((0, 3), int), vertex_data={"radius": np.full(40, 0.2)},
                 edges=np.c_[np.arange(40), (np.arange(40) + 1) % 40])
    out = write_report(tmp_path / "tube.html", open_grid(), medial_axis=curve)
    layers = {layer["label"]: layer for layer in _payload(_parse(out))["layers"]}
    pos, seg = _layer_arrays(layers["medial axis"])
    assert layers["medial axis"]["kind"] == "lines" and len(seg) == 40
    np.testing.assert_allclose(np.linalg.norm(pos, axis=1), 1.0, rtol=1e-6)


def test_large_mesh_view_is_reduced_metrics_are_not(tmp_path):
    v, f = torus(120, 60)  # 14,400 faces
    mesh = Mesh(v, f)
    out = write_report(tmp_path / "big.html", mesh, max_view_faces=3000)
    parser = _parse(out)
    text = " ".join(parser.text)
    assert "The 3D view is reduced" in text
    layer = next(x for x in _payload(parser)["layers"] if x["label"] == "mesh")
    _, tri = _layer_arrays(layer)
    assert 1000 < len(tri) <= 3000
    assert layer["n"] == len(f)
    assert "14400" in text  # the quality table counts every face
    small = write_report(tmp_path / "small.html", mesh)
    assert "The 3D view is reduced" not in small.read_text()


def test_point_cloud_only(tmp_path):
    v, _ = icosphere(2)
    empty = Mesh(v, np.empty((0, 3), np.int64))
    out = write_report(tmp_path / "points.html", empty, points=v)
    data = _payload(_parse(out))
    (layer,) = data["layers"]
    assert layer["label"] == "input points" and layer["visible"]


def test_sweep_without_matplotlib_or_reference(tmp_path, monkeypatch):
    mesh = open_grid()
    import crustmesh.report._sweep as sweep_module

    def unavailable():
        raise ImportError("plotting needs matplotlib")

    monkeypatch.setattr(sweep_module, "_require_matplotlib", unavailable)
    out = write_report(tmp_path / "s.html", mesh, sweep=sweep(with_reference=False))
    text = out.read_text()
    assert "Plots unavailable" in text and "<img" not in text
    assert "published" not in text and "2194" in text


def test_invalid_input(tmp_path):
    mesh = reconstruction_like()
    with pytest.raises(ValueError, match="max_view_faces"):
        write_report(tmp_path / "x.html", mesh, max_view_faces=0)
    mesh.vertex_data["bad_pole"] = np.zeros(3, bool)
    with pytest.raises(ValueError, match="bad_pole"):
        write_report(tmp_path / "x.html", mesh)
    assert not (tmp_path / "x.html").exists()
