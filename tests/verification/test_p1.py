"""Problem 1 (plane CJ detonation, programmed burn) at low resolution against the exact
CJ + Taylor-wave solution (``detsph.reference.cj``; docs/method.md §7).

n = 300 (dx = 0.2 mm), t = 1.5 and 3 us.  Measured with the shipped deck (h = 1.33 dx, fixed h,
wall): at t = 3 us the P_CJ/2 front is 0.16 % behind D t and the 0.75 P_CJ front 0.9 %; the wall
plateau 0.39 % above 8.0685 GPa; the peak 0.872 P_CJ; L1(p) 1.5 % of P_CJ; energy drift 3e-4.
Free surface, variable h: p at x = 0 is 3.6 % below 1.0237 GPa at t = 3 us.
"""

import numpy as np
import pytest

import detsph
from detsph.analysis.p1 import P1_CJ, measure


@pytest.fixture(scope="module")
def wall_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("p1wall")
    prob = detsph.load_deck("p1", ["resolution.n=300"])
    res = detsph.Simulation(prob).run(out, progress=False)
    return prob, res, detsph.read_run(out)


def test_cj_state_of_the_deck_material():
    """The shipped HE reproduces the paper's CJ state (docs/method.md §7)."""
    m = detsph.materials.get("he-p1")
    assert abs(P1_CJ.p_cj - 27.1832) < 2e-3
    assert abs(P1_CJ.q - m.burn.Q) < 1e-4 * m.burn.Q
    assert abs(P1_CJ.rho_cj - 2.541208) < 1e-4
    p = detsph.materials.pressure(m, P1_CJ.rho_cj, P1_CJ.q + 0.5 * P1_CJ.u_cj ** 2)
    assert abs(float(p) - 27.1832) < 0.01


def test_snapshots_land_on_output_times(wall_run):
    _, res, run = wall_run
    assert list(run.times) == [0.0, 1.5, 3.0]
    assert res.steps > 100 and run.manifest["status"] == "finished"
    assert run.manifest["particles"] == 300 * 4


def test_front_and_wall_plateau(wall_run):
    prob, _, run = wall_run
    m = measure(run.at(3.0), prob.domain.dx, "wall")
    assert abs(m["front_half_err"]) < 0.005          # within 0.5 % of D t (measured 0.16 %)
    assert abs(m["front_075_err"]) < 0.015           # flow behind the front (measured 0.9 %)
    assert abs(m["plateau_err"]) < 0.02              # wall plateau within 2 % (measured 0.39 %)
    assert 0.80 <= m["peak_ratio"] <= 1.15           # measured 0.872
    assert m["l1_p_rel"] < 0.025                     # measured 0.015
    early = measure(run.at(1.5), prob.domain.dx, "wall")
    assert abs(early["front_half_err"]) < 0.02       # dx / (D t) = 1.8 % here (measured 1.1 %)


def test_energy_conserved_and_front_unburnt_ahead(wall_run):
    prob, res, run = wall_run
    assert abs(res.energy_error) < 0.005
    s = run.at(3.0)
    ahead = s.x[:, 0] > P1_CJ.D * 3.0 + 2 * prob.domain.dx
    # unburnt, and only a trace of viscous preheating ahead of the front (measured 3e-5 P_CJ)
    assert np.all(s.W[ahead] == 1.0) and np.all(s.p[ahead] < 1e-3 * P1_CJ.p_cj)
    assert np.all(s.W[s.x[:, 0] < P1_CJ.D * 3.0 - 2 * prob.domain.dx] == 0.0)


def test_free_surface_pressure_with_variable_h(tmp_path):
    prob = detsph.load_deck("p1", ["resolution.n=300", "boundary.left='free'",
                                   "sph.variable_h=true"])
    detsph.Simulation(prob).run(tmp_path, progress=False)
    m = measure(detsph.read_run(tmp_path).at(3.0), prob.domain.dx, "free")
    assert abs(m["p_surface_err"]) < 0.06           # measured -3.6 %
    assert abs(m["front_half_err"]) < 0.005
