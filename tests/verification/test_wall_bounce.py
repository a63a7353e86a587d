"""Particles that cross a wall or symmetry plane are mirrored back (``boundaries.reflect``).

Exact answer: pressureless gas (ideal gas at zero internal energy, so P = 0) with no artificial
viscosity exerts no force, so each particle moves ballistically and bounces elastically off
the box's mirror sides.  Its position at t is the free flight x0 + v t folded into [0, L]
(period 2 L: y = (x0 + v t) mod 2L, x = y if y <= L, else 2L - y), its velocity is v0 with
the sign of each component flipped at every bounce, and the kinetic energy is unchanged.  The
mirror ghosts alone cannot give this: at P = 0 they push nothing back, so without the
reflection the particles leave the box and the soundness check ends the run.
"""

import numpy as np
import pytest

from detsph import Simulation
from detsph.boundaries import GhostMap, reflect
from detsph.deck import problem_from_dict

L, T_END, STEP = 1.0, 1.0, 0.01


def _deck(bottom):
    return {"time": {"end": f"{T_END} us"}, "resolution": {"n": 4},
            "domain": {"x": ["0 mm", f"{L} mm"], "y": ["0 mm", f"{L} mm"]},
            "boundary": {"left": "wall", "right": "wall", "bottom": bottom, "top": "wall"},
            "sph": {"alpha": 0.0, "beta": 0.0},
            "materials": {"gas": {"from": "ideal-gas-1.4"}},
            "regions": [{"material": "gas", "energy": "0 kJ/g",
                         "velocity": ["-3 km/s", "2 km/s"]}]}


@pytest.mark.parametrize("bottom", ["wall", "symmetry"])
def test_pressureless_gas_bounces_elastically_in_a_box(bottom):
    sim = Simulation(problem_from_dict(_deck(bottom)))
    p = sim.particles
    o = np.argsort(p.id)
    x0, v0 = p.x[o].copy(), p.v[o].copy()
    ke0 = sim.stepper.energy()[0]
    while sim.t < T_END - 1e-12:  # steps of at most 0.01 us (0.03 mm): one bounce a step
        sim.advance(min(T_END, sim.t + STEP))
    assert sim.t == pytest.approx(T_END, abs=1e-12)
    p = sim.particles
    o = np.argsort(p.id)
    free = x0 + v0 * sim.t
    k = np.floor(free / L)  # the number of sides crossed is |k|
    y = np.mod(free, 2 * L)
    fold = np.where(y > L, 2 * L - y, y)
    assert np.abs(p.x[o] - fold).max() < 1e-12
    assert np.array_equal(p.v[o], v0 * np.where(np.mod(k, 2) == 0, 1.0, -1.0))
    assert sim.stepper.energy()[0] == pytest.approx(ke0, rel=1e-14)
    assert sim.stepper.stats()["wall_reflections"] == int(np.abs(k).sum()) > 16


def test_reflect_mirrors_only_across_mirror_sides():
    """Periodic and free sides have no limit (+-inf); a particle inside is left alone."""
    prob = problem_from_dict({**_deck("wall"), "boundary": {
        "left": "wall", "right": "free", "bottom": "periodic", "top": "periodic"}})
    lims = GhostMap(prob.domain, prob.boundary).mirror_limits()
    assert lims == (0.0, -np.inf, np.inf, np.inf)
    x = np.array([[-0.1, 0.5], [0.3, -0.2], [1.4, 1.5], [0.2, 0.2]])
    v = np.array([[-1.0, 2.0], [1.0, -1.0], [3.0, 1.0], [-4.0, 5.0]])
    assert reflect(4, x, v, *lims) == 1
    assert np.array_equal(x, [[0.1, 0.5], [0.3, -0.2], [1.4, 1.5], [0.2, 0.2]])
    assert np.array_equal(v, [[1.0, 2.0], [1.0, -1.0], [3.0, 1.0], [-4.0, 5.0]])
