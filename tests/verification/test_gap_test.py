"""The gap test of docs/guide.md (problems/gap_test.toml, ``detsph study gap``) at a coarse
lattice: a thin PMMA gap lets the booster detonate the acceptor, a thick one does not, and the
outcome never improves as the gap thickens (a thicker gap must not go where a thinner fails)."""

import csv
import math

import numpy as np
import pytest

from detsph.deck import load_deck
from detsph.geometry import build_particles
from detsph.workflows.problems2d import PROBLEMS_2D, study_2d

COARSE = ["resolution.dx='0.5 mm'"]


def test_gap_deck_layout_and_variants():
    """`detsph run gap_test` finds the deck; every study variant is a contiguous stack
    booster | gap of g mm | 40 mm acceptor named "sample", filling its domain."""
    prob = load_deck("gap_test")
    assert prob.source.endswith("gap_test.toml")
    assert [r.name for r in prob.regions] == ["booster", "gap", "sample"]
    assert prob.materials["sample"].burn.model == "mk"
    assert prob.materials["booster"].burn.programmed and prob.materials["gap"].burn is None
    spec = PROBLEMS_2D["gap"]
    assert spec["deck"] == "gap_test" and len(spec["variants"]) >= 4
    for name, over in spec["variants"].items():
        g = float(name.removeprefix("gap=").removesuffix("mm"))
        p = load_deck("gap_test", [*over, *COARSE])
        booster, gap, sample = p.regions
        assert gap.x == pytest.approx((10.0, 10.0 + g))
        assert sample.x == pytest.approx((10.0 + g, 50.0 + g))
        assert booster.x[1] == gap.x[0] and gap.x[1] == sample.x[0]
        assert p.domain.x == pytest.approx((0.0, sample.x[1]))
        parts = build_particles(p)
        assert np.sum(parts.material == 1) == round(g / 0.5) * 20  # the gap holds g/dx columns


def test_gap_study_go_no_go_and_monotonic(tmp_path):
    """`detsph study gap` at dx = 0.5 mm, to 8 us, over a 1, 4 and 10 mm gap: at 1 mm the detonation
    crosses the whole 40 mm acceptor near D_CJ; at 10 mm almost nothing burns; the burned
    fraction and the detonation's run never grow with the gap."""
    variants = ["gap=1mm", "gap=4mm", "gap=10mm"]
    # 8 us: the 1 mm go arrives at 7.5 us; the no-go shocks are well into the acceptor by then
    rows = study_2d("gap", tmp_path, [*COARSE, "time.end='8 us'"], progress=False,
                    variants=variants)
    with (tmp_path / "outcomes.csv").open() as f:
        table = list(csv.DictReader(f))
    assert [r["variant"] for r in table] == variants
    go, mid, nogo = rows
    d_cj = go["d_cj_kms"]
    # go: the front reached the far end (the run stops there) at a detonation's speed
    assert go["x_det_final_mm"] >= 40.0 - 3 * 0.5, go
    assert go["burned_fraction"] > 0.5 and go["front_speed_kms"] > 0.85 * d_cj, go
    assert go["status"] == "stopped early"
    # no-go: the shock crossed much of the acceptor, the reaction did not follow
    assert not nogo["steady_detonation"] and nogo["burned_fraction"] < 0.05, nogo
    assert nogo["x_shock_final_mm"] > 15.0
    assert math.isnan(nogo["x_det_final_mm"]) or nogo["x_det_final_mm"] < 5.0, nogo
    assert not mid["steady_detonation"] and mid["burned_fraction"] < 0.3, mid
    # monotonic in the gap
    bf = [r["burned_fraction"] for r in rows]
    run = [r["run_mm"] for r in rows]
    assert bf[0] >= bf[1] >= bf[2] and run[0] >= run[1] >= run[2], (bf, run)
    assert (tmp_path / "history.png").is_file() and (tmp_path / "gap_1mm_W_t3.png").is_file()
