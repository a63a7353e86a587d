"""The structure of the SPH shock in the unreacted TATB of problem 2 against its Hugoniot
(docs/verification/p2_sph_vs_grid.md): the density overshoot behind the front that drives
the I&G ignition term, with the paper's beta = 1 and with beta = 8 (problem 2's deck), both
with the paper's kernel gradient; and the shocked state with and without the corrected
gradient against the exact Hugoniot."""

import numpy as np
import pytest

import detsph
from detsph.analysis.tracers import Tracers
from detsph.materials import get as get_material
from detsph.reference.hugoniot import eos_functions, find_root, shock_state
from detsph.workflows.p2 import al_screen_state, input_pressure


def _tracer_densities(beta: float, n: int = 600, U: float = 1.0):
    """Density histories of tracers 1-2.5 mm deep in an inert copy of the reactant (no
    reaction: the shock alone), and the Hugoniot density of the impedance-matched input."""
    st = al_screen_state(U)
    prob = detsph.load_deck("p2", [
        f"resolution.n={n}", "materials.he.from='lx17-reactant'",
        f"regions.0.density='{st['density']} g/cm3'", f"regions.0.energy='{st['energy']} kJ/g'",
        f"regions.0.velocity=['{U} km/s', '0 km/s']", "time.end='0.8 us'",
        "output.every='0.8 us'", f"sph.beta={beta}", "sph.gradient='kernel'"])
    sim = detsph.Simulation(prob)
    tr = Tracers.in_particles(sim.particles, [(15.0 + d, 0.0) for d in (1.0, 1.5, 2.0, 2.5)],
                              sim.tables)
    sim.run(None, progress=False, monitor=tr.sample_sph)
    reactant = get_material("lx17-reactant")
    pfun, _ = eos_functions(reactant)
    p_in = input_pressure(U, "lx17-ig1997")
    u = find_root(lambda u: shock_state(pfun, reactant.rho0, u).p - p_in, 0.5, 2.0)
    return tr.table(), shock_state(pfun, reactant.rho0, u).rho


@pytest.mark.parametrize("beta, peak_lo, peak_hi", [(1.0, 0.02, 0.035), (8.0, 0.0, 0.018)])
def test_sph_shock_density_overshoot(beta, peak_lo, peak_hi):
    """Behind the front the density settles on the Hugoniot within 0.5 % with either beta;
    on the way it overshoots by 2.2-2.6 % with beta = 1 and 1.4-1.5 % with beta = 8 (measured at
    n = 600; the I&G ignition rate at the peak is about twice as large with beta = 1)."""
    tab, rho_h = _tracer_densities(beta)
    for j in range(4):
        m = tab["tracer"] == j
        t, p, rho = tab["t_us"][m], tab["p_GPa"][m], tab["rho"][m]
        ta = t[np.argmax(p > 1.0)]
        late = t > ta + 0.1
        assert abs(np.mean(rho[late]) / rho_h - 1) < 0.005, (j, np.mean(rho[late]), rho_h)
        assert peak_lo < rho.max() / rho_h - 1 < peak_hi, (j, rho.max() / rho_h - 1)


def _self_impact(gradient: str, n: int = 600, u: float = 1.0892):
    """The reactant (inert) on itself at 2u, problem 2's strip: mean p, rho and velocity in
    the middle of the shocked layer at 1.2 us (docs/verification/p2_shock_state.py)."""
    reactant = get_material("lx17-reactant")
    prob = detsph.load_deck("p2", [
        f"resolution.n={n}", "materials.he.from='lx17-reactant'",
        "materials.screen.from='lx17-reactant'", f"regions.0.density='{reactant.rho0} g/cm3'",
        "regions.0.energy='0 kJ/g'", f"regions.0.velocity=['{2 * u} km/s', '0 km/s']",
        "time.end='1.2 us'", "output.every='1.2 us'", f"sph.gradient='{gradient}'"])
    sim = detsph.Simulation(prob)
    sim.run(None, progress=False)
    p = sim.particles
    x = p.x[:, 0]
    he = p.material == 1
    front, contact = x[he & (p.p > 1.0)].max(), x[he].min()
    mid = he & (x > contact + 0.3 * (front - contact)) & (x < contact + 0.7 * (front - contact))
    pfun, _ = eos_functions(reactant)
    exact = shock_state(pfun, reactant.rho0, u)
    return (np.mean(p.p[mid]) / exact.p - 1, np.mean(p.rho[mid]) / exact.rho - 1,
            np.mean(p.v[mid, 0]) / u - 1)


def test_corrected_gradient_gives_the_exact_hugoniot_state():
    """The shocked state of a symmetric impact against the exact Hugoniot of the reactant
    (docs/verification/p2_sph_vs_grid.md §8): with the paper's kernel gradient at h = 1.33 dx
    the lattice sum (1.0145) puts the pressure 1 % and the density 0.1 % above the Hugoniot
    at the exact particle velocity; with ``[sph] gradient = "corrected"`` (first-order
    consistent) both are on it: -0.09 % and -0.014 % at n = 600 (where the velocity is 0.05 %
    low with either gradient), 0.004 % and 0.0005 % at n = 1500."""
    dp, drho, du = _self_impact("kernel")
    assert 0.006 < dp < 0.015 and 0.0006 < drho < 0.002 and abs(du) < 1e-3, (dp, drho, du)
    dp, drho, du = _self_impact("corrected")
    assert abs(dp) < 2e-3 and abs(drho) < 3e-4 and abs(du) < 1e-3, (dp, drho, du)
