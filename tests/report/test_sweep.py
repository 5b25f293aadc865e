from types import SimpleNamespace

import numpy as np
import pytest

from ._fixtures import PUBLISHED, sweep

pytest.importorskip("matplotlib")

from crustmesh.report import plot_pole_sweep  # noqa: E402


def _lines(ax):
    return {line.get_label(): line for line in ax.get_lines()}


def test_titles_labels_and_data(tmp_path):
    fig_bad, fig_total = plot_pole_sweep(sweep())
    (ax_bad,), (ax_total,) = fig_bad.axes, fig_total.axes
    assert ax_bad.get_title() == "Bad poles vs noise threshold"
    assert ax_total.get_title() == "Total poles vs noise threshold"
    for ax in (ax_bad, ax_total):
        assert ax.get_xlabel() == "noise threshold" and ax.get_ylabel()
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        assert legend == ["crustmesh", "published (seed Table 1)"]
    ours = _lines(ax_bad)["crustmesh"]
    np.testing.assert_allclose(ours.get_xdata(), sorted(PUBLISHED))
    np.testing.assert_allclose(ours.get_ydata(), [900, 131, 41, 14, 2, 0])
    published = _lines(ax_total)["published (seed Table 1)"]
    assert published.get_linestyle() == "None"  # markers only
    np.testing.assert_allclose(published.get_ydata(), [v[1] for _, v in sorted(PUBLISHED.items())])
    # The caller saves them as PNG and SVG.
    fig_bad.savefig(tmp_path / "bad.png")
    fig_total.savefig(tmp_path / "total.svg")
    assert (tmp_path / "bad.png").stat().st_size > 1000
    assert (tmp_path / "total.svg").read_text().lstrip().startswith("<?xml")


def test_without_reference_and_unsorted():
    s = SimpleNamespace(thresholds=[0.7, 0.5, 0.6], n_bad_poles=[0, 10, 3], n_poles=[9, 5, 7])
    fig_bad, _ = plot_pole_sweep(s)
    lines = _lines(fig_bad.axes[0])
    assert list(lines) == ["crustmesh"]
    np.testing.assert_allclose(lines["crustmesh"].get_xdata(), [0.5, 0.6, 0.7])
    np.testing.assert_allclose(lines["crustmesh"].get_ydata(), [10, 3, 0])


def test_invalid_input():
    with pytest.raises(TypeError, match="n_poles"):
        plot_pole_sweep(SimpleNamespace(thresholds=[0.5], n_bad_poles=[1]))
    with pytest.raises(ValueError, match="one length"):
        plot_pole_sweep(SimpleNamespace(thresholds=[0.5, 0.6], n_bad_poles=[1], n_poles=[2]))
