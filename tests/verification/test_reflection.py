"""A plane shock reflected from a rigid wall and from a symmetry plane in 2D
(``detsph.boundaries``: mirror ghosts; docs/method.md §2).

Ideal gas 1.4 at rho0 = 1, p0 = 1 moving at U towards a stationary wall (or symmetry plane) at
the low side of the x or of the y axis.  Exact answer: the Riemann problem of the gas and its
mirror image, (rho0, U, p0) | (rho0, -U, p0), solved by ``detsph.reference.riemann`` (Toro ch.
4): two shocks with u* = 0, so the reflected shock leaves the gas at rest at p*, rho* and runs
away from the wall at the shock speed s.  U = 1: p* = 2.9266, rho* = 2.0792, s = 0.9266;
U = 2: p* = 6.7705, rho* = 3.2593, s = 0.8852.  The far wall recedes from the gas; its
rarefaction does not reach the sampled plateau by t = 0.2 us.

Run: a strip 1 mm long, 200 particles along it, 4 across (periodic), alpha = 1, beta = 2,
h = 1.33 dx.  Sampled on the plateau 0.3 x_s < d < 0.7 x_s (d the distance from the wall,
x_s = s t): away from the wall-heating layer (density within 0.01 mm of the wall 4.9 % low
for U = 1, 11 % for U = 2: the usual artificial-viscosity wall heating; pressure is uniform
across it).  Measured at
U = 1, the same for the wall and the symmetry plane and for either axis: p +0.59 %,
rho +0.33 %, |u| 2e-4 U, shock position 0.03 dx behind the exact one.  At U = 2:
p +0.23 %, rho +0.02 %, |u| 1.2e-3 U, shock 0.61 dx ahead.
Tolerances: p and rho 1.5 %, |u| 0.01 U, shock position within one dx, energy drift 1e-4.
"""

import numpy as np
import pytest

from detsph import Simulation
from detsph.deck import problem_from_dict
from detsph.reference.riemann import riemann_wave_speeds

GAMMA, RHO0, P0, T_END, N, L = 1.4, 1.0, 1.0, 0.2, 200, 1.0


def _deck(kind, axis, u):
    w = 4 * L / N
    vel = [f"{-u} km/s", "0 km/s"] if axis == 0 else ["0 km/s", f"{-u} km/s"]
    if axis == 0:
        dom, res = {"x": ["0 mm", f"{L} mm"], "y": ["0 mm", f"{w} mm"]}, {"n": N}
        bnd = {"left": kind, "right": "wall", "bottom": "periodic", "top": "periodic"}
    else:
        dom, res = {"x": ["0 mm", f"{w} mm"], "y": ["0 mm", f"{L} mm"]}, {"n": 4}
        bnd = {"left": "periodic", "right": "periodic", "bottom": kind, "top": "wall"}
    return {"time": {"end": f"{T_END} us", "cfl": 0.3}, "resolution": res, "domain": dom,
            "boundary": bnd, "sph": {"alpha": 1.0, "beta": 2.0, "h_factor": 1.33},
            "materials": {"gas": {"from": "ideal-gas-1.4"}},
            "regions": [{"material": "gas", "energy": f"{P0 / (GAMMA - 1) / RHO0} kJ/g",
                         "velocity": vel}]}


@pytest.mark.parametrize(("kind", "axis", "u"), [("wall", 0, 1.0), ("symmetry", 0, 1.0),
                                                 ("wall", 1, 1.0), ("wall", 0, 2.0)])
def test_reflected_shock_matches_exact_riemann(kind, axis, u):
    ex = riemann_wave_speeds((RHO0, u, P0), (RHO0, -u, P0), GAMMA)
    assert ex["u_star"] == pytest.approx(0.0, abs=1e-12)
    assert ex["left_wave"] == ex["right_wave"] == "shock"
    prob = problem_from_dict(_deck(kind, axis, u))
    dx = prob.domain.dx
    sim = Simulation(prob)
    sim.run(progress=False)
    p = sim.particles
    d = p.x[:, axis]  # distance from the wall
    xs = ex["s_r_head"] * T_END
    plateau = (d > 0.3 * xs) & (d < 0.7 * xs)
    assert plateau.sum() >= 4 * 10
    assert abs(p.p[plateau].mean() / ex["p_star"] - 1) < 0.015
    assert abs(p.rho[plateau].mean() / ex["rho_star_r"] - 1) < 0.015
    assert np.max(np.abs(p.v[plateau])) < 0.01 * u
    # shock position: the first particle from the wall below the mid pressure
    o = np.argsort(d)
    x_shock = d[o][np.argmax(p.p[o] < 0.5 * (ex["p_star"] + P0))]
    assert abs(x_shock - xs) < dx, (x_shock, xs)
    # ahead of the shock the gas still streams in, untouched
    ahead = (d > xs + 4 * dx) & (d < xs + 0.1)
    assert np.allclose(p.v[ahead, axis], -u, atol=0.01 * u)
    assert abs(sim.energy_error()) < 1e-4
