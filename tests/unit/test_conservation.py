"""Conservation laws of the discrete equations (2)-(4) in a closed periodic box: momentum to
round-off; total energy to 1e-4 over 100 steps, with the error falling at the integrator's
second order as dt is halved."""

import math

import numpy as np
import pytest

from detsph import Simulation
from detsph.deck import problem_from_dict
from detsph.geometry import build_particles


def _box(n=24, variable_h=False, energy="paper"):
    deck = {
        "time": {"end": "1 us"},
        "resolution": {"n": n},
        "domain": {"x": ["0 mm", "1 mm"], "y": ["0 mm", "1 mm"]},
        "boundary": {s: "periodic" for s in ("left", "right", "bottom", "top")},
        "sph": {"alpha": 1.0, "beta": 2.0, "h_factor": 1.33, "variable_h": variable_h,
                "energy": energy},
        "materials": {"gas": {"from": "ideal-gas-1.4"}},
        "regions": [{"material": "gas", "energy": "2.5 kJ/g"}],
    }
    prob = problem_from_dict(deck)
    parts = build_particles(prob)
    rng = np.random.default_rng(42)
    parts.v[:] = rng.normal(scale=0.3, size=parts.v.shape)  # Mach ~0.2 random field
    return Simulation(prob, particles=parts)


def _run(sim, dt, steps):
    for _ in range(steps):
        sim.advance(sim.t + dt)
    return sim


def _momentum(sim):
    p = sim.particles
    return (p.mass[:, None] * p.v).sum(axis=0), float((p.mass * np.hypot(*p.v.T)).sum())


@pytest.mark.parametrize(("variable_h", "energy"),
                         [(False, "paper"), (True, "paper"), (False, "pdv")])
def test_momentum_to_roundoff_and_energy(variable_h, energy):
    """Both energy forms (eq. (4) and the P_i-only form) conserve the total."""
    sim = _box(variable_h=variable_h, energy=energy)
    p0, scale = _momentum(sim)
    _run(sim, 2e-3, 100)
    p1, _ = _momentum(sim)
    assert np.all(np.abs(p1 - p0) < 1e-12 * scale)
    assert abs(sim.energy_error()) < 1e-4
    assert sim.limiter == "output"  # the fixed dt was below the CFL limit


def test_energy_error_second_order_in_dt():
    errs = []
    # CFL limit here is about 5e-3; measured errors 3.7e-5, 9.3e-6, 2.3e-6: order 2.0
    for dt in (2e-3, 1e-3, 5e-4):
        sim = _run(_box(), dt, round(0.2 / dt))
        errs.append(abs(sim.energy_error()))
    orders = [math.log2(errs[k] / errs[k + 1]) for k in range(2)]
    assert errs[0] > errs[1] > errs[2]
    assert min(orders) > 1.7, (errs, orders)


def test_torn_particle_density_stays_positive():
    """The density update of ``solver.stepper.advance``: an ordinary step is the linear update; a
    step that would remove more than half the density (a particle torn off a free surface)
    integrates d ln rho/dt = drho/rho0 exactly, rho0 exp(dt drho/rho0) (the continuity
    equation at constant velocity divergence), floored at RHO_TORN rho_ref."""
    from detsph.solver.stepper import RHO_TORN, advance

    n, dt = 3, 0.1
    z2, z1 = np.zeros((n, 2)), np.zeros(n)
    rho0 = np.array([1.0, 1.0, 1.0])
    drho = np.array([-2.0, -8.0, -400.0])  # dt drho / rho0 = -0.2, -0.8, -40
    x, v, rho, e = z2.copy(), z2.copy(), z1.copy(), z1.copy()
    advance(n, dt, z2, z2, rho0, z1, z2, z2, drho, z1, x, v, rho, e, np.full(n, 1.8), False)
    assert rho[0] == pytest.approx(0.8, abs=1e-15)          # linear
    assert rho[1] == pytest.approx(math.exp(-0.8), rel=1e-14)  # exact log form, not 0.2
    assert rho[2] == pytest.approx(RHO_TORN * 1.8, rel=1e-14)  # the floor
