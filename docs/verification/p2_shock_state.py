"""The inert shocked state of problem 2 in SPH and in the 1D grid code (p2_sph_vs_grid.md §7
with the paper's kernel gradient, ``sph.gradient='kernel'``; §9 with the deck's corrected one).

    python docs/verification/p2_shock_state.py screen U N H_FACTOR sph|grid [KEY=VALUE ...]
    python docs/verification/p2_shock_state.py self N H_FACTOR sph [KEY=VALUE ...]

``screen``: the problem-2 deck with the reactant made inert (``lx17-reactant``) behind the Al
screen at U km/s; prints the pressure and density in the middle of the shocked HE at 1.2 us
(30-70 % of the way from the contact to the front) and the screen pressure 1-3 mm behind the
contact.  ``self``: the reactant on itself at 2u (no contact between materials), against the
exact Hugoniot state at the particle velocity u = 1.0892 km/s.
"""

import json
import sys
import tempfile

import numpy as np

import detsph
from detsph.io import read_run
from detsph.materials import get as get_material
from detsph.reference.hugoniot import eos_functions, shock_state
from detsph.reference.lagrange1d import run_deck
from detsph.workflows.p2 import al_screen_state, input_pressure


def final_snapshot(prob, code):
    if code == "grid":
        return run_deck(prob).profiles[-1].to_snapshot()
    d = tempfile.mkdtemp()
    detsph.Simulation(prob).run(d, progress=False)
    return read_run(d)[-1]


def shocked(snap):
    """Masks of the middle of the shocked HE and of the screen 1-3 mm behind the contact."""
    x, p, mat = snap["x"][:, 0], snap["p"], snap["material"]
    he = mat == 1
    front, contact = x[he & (p > 1.0)].max(), x[he].min()
    mid = he & (x > contact + 0.3 * (front - contact)) & (x < contact + 0.7 * (front - contact))
    return mid, (~he) & (x > contact - 3.0) & (x < contact - 1.0)


def main(argv):
    reactant = get_material("lx17-reactant")
    pfun, _ = eos_functions(reactant)
    common = ["materials.he.from='lx17-reactant'", "time.end='1.2 us'",
              "output.times=['1.2 us']"]
    if argv[0] == "screen":
        U, n, hf, code, extra = float(argv[1]), int(argv[2]), float(argv[3]), argv[4], argv[5:]
        st = al_screen_state(U)
        prob = detsph.load_deck("p2", [
            f"resolution.n={n}", f"sph.h_factor={hf}", *common,
            f"regions.0.density='{st['density']} g/cm3'",
            f"regions.0.energy='{st['energy']} kJ/g'",
            f"regions.0.velocity=['{U} km/s', '0 km/s']", *extra])
        snap = final_snapshot(prob, code)
        mid, screen = shocked(snap)
        print(json.dumps({"code": code, "U": U, "n": n, "h_factor": hf,
                          "p_impedance_match": input_pressure(U, "lx17-ig1997"),
                          "p_he": float(np.mean(snap["p"][mid])),
                          "rho_he": float(np.mean(snap["rho"][mid])),
                          "p_screen": float(np.mean(snap["p"][screen]))}))
        return
    n, hf, code, extra = int(argv[1]), float(argv[2]), argv[3], argv[4:]
    u = 1.0892
    exact = shock_state(pfun, reactant.rho0, u)
    prob = detsph.load_deck("p2", [
        f"resolution.n={n}", f"sph.h_factor={hf}", *common,
        "materials.screen.from='lx17-reactant'", f"regions.0.density='{reactant.rho0} g/cm3'",
        "regions.0.energy='0 kJ/g'", f"regions.0.velocity=['{2 * u} km/s', '0 km/s']",
        *extra])
    snap = final_snapshot(prob, code)
    mid, _ = shocked(snap)
    print(json.dumps({"code": code, "n": n, "h_factor": hf, "u": float(np.mean(snap["v"][mid, 0])),
                      "p_rel": float(np.mean(snap["p"][mid]) / exact.p - 1),
                      "rho_rel": float(np.mean(snap["rho"][mid]) / exact.rho - 1)}))


if __name__ == "__main__":
    main(sys.argv[1:])
