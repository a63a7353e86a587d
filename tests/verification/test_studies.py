"""The studies end to end at low resolution, against the trends their references define."""

import csv

from detsph.workflows.p2 import study_p2


def test_study_p2_pipeline_and_pop_plot_trend(tmp_path):
    """`detsph study p2` at low resolution: the table has the issue's columns, the run distance
    falls as the input pressure rises (the Pop plot's defining trend), the impedance-matched
    input pressure rises with the screen velocity, and the figure is written."""
    rows = study_p2(tmp_path, ["resolution.n=300", "velocities=[0.85, 1.15]",
                               "kinetics=['ig-lx17-1997']"], progress=False)
    with (tmp_path / "pop_plot.csv").open() as f:
        table = list(csv.DictReader(f))
    assert {"kinetics", "U_kms", "P_GPa", "xstar_mm", "tstar_us"} <= set(table[0])
    assert [r["kinetics"] for r in table] == ["ig-lx17-1997"] * 2
    assert rows[1]["P_GPa"] > rows[0]["P_GPa"] > 7.0
    assert 0 < rows[1]["xstar_mm"] < rows[0]["xstar_mm"] < 45.0
    assert rows[1]["tstar_us"] < rows[0]["tstar_us"]
    assert (tmp_path / "pop_plot.png").stat().st_size > 10_000
