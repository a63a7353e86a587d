"""Lagrangian tracers (``analysis.tracers``) in both codes, and the Lee-Tarver terms they
report, against independent references: uniform translation (x = x0 + u t), the published
I&G rate law written out in NumPy, the impedance-matched input pressure of problem 2."""

import numpy as np
import pytest

import detsph
from detsph.analysis.tracers import Tracers, cumulative
from detsph.burn import ignition_growth
from detsph.deck import problem_from_dict
from detsph.reference.lagrange1d import Lagrange1D
from detsph.solver.tables import burn_vector
from detsph.workflows.p2 import P2_INTERFACE, input_pressure
from detsph.workflows.p2_compare import compare_sets, run_pair
from detsph.workflows.verify import strip_deck


def _moving_strip(left, right):
    """An ideal-gas strip of 10 mm moving at 1 km/s."""
    return problem_from_dict(strip_deck(
        n=100, length="10 mm", end="0.3 us", left=left, right=right,
        regions=[{"material": "gas", "velocity": ["1 km/s", "0 km/s"]}],
        times=["0.1 us", "0.2 us"]))


def test_tracers_follow_the_material_in_both_codes():
    """A uniform state moving at u = 1 km/s: every tracer is at x0 + u t in SPH; in the grid
    code (walls are not allowed to move, so free ends and a short time) likewise."""
    prob = _moving_strip("periodic", "periodic")
    sim = detsph.Simulation(prob)
    pts = [(3.0, 0.0), (6.0, 0.0)]  # 1 mm and 4 mm from the right end at t = 0.3 us
    tr = Tracers.in_particles(sim.particles, pts, sim.tables)
    sim.run(None, progress=False, monitor=tr.sample_sph)
    tab = tr.table()
    for j in range(2):
        m = tab["tracer"] == j
        assert np.allclose(tab["x_mm"][m], tab["x0_mm"][m] + 1.0 * tab["t_us"][m], atol=1e-9)
        assert np.allclose(tab["u_kms"][m], 1.0, atol=1e-9)
    g = Lagrange1D(_moving_strip("free", "free"))
    tg = Tracers.in_grid(g, [(5.0, 0.0)])
    for t in (0.1, 0.2, 0.3):
        g.advance_to(t)
        tg.sample_grid(g)
    tab = tg.table()
    assert np.allclose(tab["x_mm"], tab["x0_mm"] + tab["t_us"], atol=1e-9)


@pytest.mark.parametrize("seed", [0, 1])
def test_ignition_growth_terms_are_the_published_rate_law(seed):
    """The three terms of Tarver, Kury & Breithaupt (1997) written out here in NumPy, on random
    states of the LX-17 set; ``rate`` is minus their sum."""
    m = detsph.materials.get("lx17-ig1997")
    par = burn_vector(m)
    q = {k: float(v) for k, v in m.burn.params.items()}
    rng = np.random.default_rng(seed)
    for _ in range(200):
        W = rng.uniform(0.0, 1.0)
        P = rng.uniform(0.0, 40.0)
        rho_r = rng.uniform(1.9, 2.9)
        F = 1 - W
        eta = rho_r / m.reactant.rho0 - 1 - q["a"]
        ig = q["I"] * W ** q["b"] * eta ** q["x"] if (F < q["F_igmax"] and eta > 0) else 0.0
        g1 = q["G1"] * W ** q["c"] * F ** q["d"] * P ** q["y"] if 0 < F < q["F_G1max"] else 0.0
        g2 = q["G2"] * W ** q["e"] * F ** q["g"] * P ** q["z"] if F > q["F_G2min"] else 0.0
        got = ignition_growth.terms(W, P, rho_r, par)
        assert np.allclose(got, (ig, g1, g2), rtol=1e-12, atol=0.0)
        assert ignition_growth.rate(W, P, rho_r, 0.0, 0.0, par) == -(got[0] + got[1] + got[2])


def test_cumulative_is_exact_for_linear_rates():
    t = np.linspace(0.0, 2.0, 11)
    assert np.allclose(cumulative(t, 3.0 + 2.0 * t), 3.0 * t + t ** 2, atol=1e-12)


def test_p2_tracers_see_the_impedance_matched_input_pressure():
    """Problem 2 at U = 0.72 km/s (slow reaction, x* about 20 mm), n = 300: in both codes the
    tracer 2 mm into the HE sees, 0.1-0.2 us after its shock, the pressure of the impedance
    match of the screen's release with the reactant Hugoniot (``p2.input_pressure``, from the
    EOS alone) within 8 %."""
    U = 0.72
    sets = compare_sets(U, "lx17-ig1997", 0.8, ["resolution.n=300"])
    res = run_pair(sets, [(P2_INTERFACE + 2.0, 0.0)], 0.5, 7.58)
    p_in = input_pressure(U, "lx17-ig1997")
    for code in ("grid", "sph"):
        arr = np.array(res[code]["tracers"])
        t, p, W = arr[:, 0], arr[:, 5], arr[:, 9]
        ta = t[np.argmax(p > 1.0)]
        late = (t > ta + 0.1) & (t < ta + 0.2)
        assert late.sum() >= 3
        assert abs(np.mean(p[late]) / p_in - 1) < 0.08, (code, np.mean(p[late]), p_in)
        assert np.all(W > 0.9)  # slow kinetics: barely reacted


def test_p2_tracers_study_writes_its_tables_and_figures(tmp_path):
    """`detsph study p2-tracers` end to end on a tiny case: the tables have both codes' rows
    and the figures are drawn (no detonation in 0.4 us, so x* is NaN for both)."""
    import csv

    from detsph.workflows.p2_compare import study_p2_tracers

    rows = study_p2_tracers(tmp_path, ["resolution.n=200", "velocities=[0.72]", "depths=[2.0]",
                                       "end=0.4", "profile_time=0.3"], progress=False)
    assert len(rows) == 1 and rows[0]["n"] == 200 and np.isnan(rows[0]["ratio"])
    with (tmp_path / "tracers.csv").open() as f:
        codes = {r["code"] for r in csv.DictReader(f)}
    assert codes == {"grid", "sph"}
    for name in ("fronts.csv", "xstar.csv", "tracers_U0.72.png", "profile_U0.72.png"):
        assert (tmp_path / name).stat().st_size > 0, name
