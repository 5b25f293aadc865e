import csv
import json

import numpy as np
import pytest

import crustmesh
from crustmesh.cli import _main, _poles_cmd
from crustmesh.cli._poles_cmd import parse_thresholds

SEED = "0.5,0.55,0.58,0.6,0.62,0.65"


def cli(argv):
    """`crustmesh.cli.main` once it registers `poles`; until then the module's own entry."""
    if "_poles_cmd" in getattr(_main, "_SUBCOMMANDS", ()):
        return _main.main(argv)
    assert argv[0] == "poles"
    return _poles_cmd.standalone_main(argv[1:])


@pytest.fixture(scope="module")
def knot(shared_file):
    return str(shared_file("knot.pts"))


def test_table_1_with_files(knot, tmp_path, capsys):
    pytest.importorskip("matplotlib")
    prefix = tmp_path / "table1"
    rc = cli(["poles", knot, "--compat", "powercrust", "--sweep", SEED, "--reference", "seed",
              "--csv", str(tmp_path / "t.csv"), "--json", str(tmp_path / "t.json"),
              "--plot", str(prefix)])
    out = capsys.readouterr()
    assert rc == 0, out.err
    assert "1281 points, Power Crust compatible" in out.out
    assert "seed's Table 1: 6 of the 6 rows at these thresholds match" in out.out
    assert out.err == ""
    rows = list(csv.DictReader((tmp_path / "t.csv").read_text().splitlines()))
    assert [(r["n_bad_poles"], r["n_poles"]) for r in rows] == [
        ("909", "1528"), ("131", "2091"), ("41", "2168"), ("14", "2191"), ("2", "2201"),
        ("0", "2203")]
    assert json.loads((tmp_path / "t.json").read_text())["matches_reference"] == [True] * 6
    for name in ("bad_poles", "total_poles"):
        assert (tmp_path / f"table1_{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert b"<svg" in (tmp_path / f"table1_{name}.svg").read_bytes()[:2000]


def test_single_threshold_default(knot, capsys):
    assert cli(["poles", knot]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "crustmesh poles" in lines[0]
    assert lines[2].split()[0] == "0.60"


def test_csv_to_stdout_prints_only_csv(knot, capsys):
    assert cli(["poles", knot, "--compat", "powercrust", "-R", "0.62", "--csv", "-"]) == 0
    out = capsys.readouterr().out
    # 2 / 2201: Table 1 at 0.62 (DESIGN.md). 4 bad samples: crustmesh's own count (measured;
    # the program prints poles only); more samples than poles, since a pole is counted once
    # per Voronoi vertex and a bad sample's second pole may already be out (DESIGN.md).
    assert out.splitlines() == ["threshold,n_bad_poles,n_poles,n_bad_samples", "0.62,2,2201,4"]


def test_reference_on_other_input_notes_it(tmp_path, capsys):
    path = tmp_path / "torus.xyz"
    np.savetxt(path, crustmesh.datasets.torus(500, rng=0).points)
    assert cli(["poles", str(path), "--sweep", "0.5:0.6:0.05", "--reference", "seed",
                "--backend", "scipy"]) == 0
    captured = capsys.readouterr()
    assert "Table 1 is for knot.pts with --compat powercrust" in captured.err
    assert "0 of the 3 rows at these thresholds match" in captured.out


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--sweep", "0.5:0.4:0.1"], "STEP > 0 and STOP >= START; got '0.5:0.4:0.1'"),
        (["--sweep", "abc"], "--sweep must be START:STOP:STEP or a list R1,R2,...; got 'abc'"),
        (["--sweep", "0.5,-1"], "--sweep thresholds must lie in (0, inf); got -1.0"),
        (["--threshold", "0"], "--threshold must lie in (0, inf); got 0.0"),
        (["--threshold", "nan"], "--threshold must be finite; got nan"),
    ],
)
def test_bad_thresholds_exit_2(knot, capsys, extra, message):
    assert cli(["poles", knot, *extra]) == 2
    assert message in capsys.readouterr().err


def test_usage_errors_exit_2(knot, capsys):
    assert cli(["poles", knot, "--compat", "qhull"]) == 2
    assert cli(["poles", knot, "--threshold", "0.5", "--sweep", "0.5:1:0.1"]) == 2
    assert cli(["poles", "/nonexistent/points.pts"]) == 2
    capsys.readouterr()


def test_mesh_outcome(knot, capsys):
    rc = cli(["poles", knot, "--sweep", "0.5,0.6", "--mesh-outcome"])
    captured = capsys.readouterr()
    assert rc == 0 and "watertight" in captured.out


def test_parse_thresholds():
    assert parse_thresholds("0.5:1.0:0.05") == [0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85,
                                                 0.9, 0.95, 1.0]
    assert parse_thresholds("0.5:1:0.3") == [0.5, 0.8]
    assert parse_thresholds(SEED) == [0.5, 0.55, 0.58, 0.6, 0.62, 0.65]
    assert parse_thresholds(" 0.6 ") == [0.6]
    for bad in ("1:2", "a:b:c", ",", "0.5:inf:0.1", "0.5:1:0"):
        with pytest.raises(ValueError, match="--sweep"):
            parse_thresholds(bad)
    with pytest.raises(ValueError, match="more than 10000"):
        parse_thresholds("0.001:100:0.001")
