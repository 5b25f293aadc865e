from types import SimpleNamespace

import pytest

from crustmesh.analysis import SEED_TABLE_1

pytest.importorskip("matplotlib")
from crustmesh.analysis._plots import plot_pole_sweep  # noqa: E402


def duck_sweep(**extra):
    return SimpleNamespace(thresholds=[0.6, 0.5, 0.55], n_bad_poles=[14, 909, 131],
                           n_poles=[2191, 1528, 2091], **extra)


def test_plots_any_object_with_the_columns(tmp_path):
    fig_bad, fig_total = plot_pole_sweep(duck_sweep())
    (ax,) = fig_bad.axes
    x, y = ax.lines[0].get_data()
    assert list(x) == [0.5, 0.55, 0.6] and list(y) == [909, 131, 14]  # sorted by threshold
    assert ax.get_xlabel() == "noise threshold r" and ax.get_ylabel() == "bad poles"
    assert fig_total.axes[0].get_ylabel() == "total poles"
    fig_total.savefig(tmp_path / "t.png", dpi=80)
    assert (tmp_path / "t.png").stat().st_size > 1000


def test_reference_is_drawn_and_titled():
    fig_bad, fig_total = plot_pole_sweep(duck_sweep(reference=dict(SEED_TABLE_1),
                                                    source="knot.pts", n_points=1281,
                                                    compat="powercrust"))
    ax = fig_total.axes[0]
    assert len(ax.lines) == 2
    assert list(ax.lines[1].get_data()[1]) == [1528, 2091, 2168, 2191, 2201, 2203]
    assert "knot.pts, 1,281 points, Power Crust compatible" in ax.get_title()
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["crustmesh",
                                                                   "seed paper, Table 1"]
